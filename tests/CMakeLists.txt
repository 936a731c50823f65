# Test-only federates (known answers) that prove the federation core.
add_library(avfed_testfeds STATIC federates/src/testfeds.cpp)
target_include_directories(avfed_testfeds PUBLIC federates/include)
target_link_libraries(avfed_testfeds PUBLIC avfed_fedkit avfed_types_test avfed_types_test_cyclone)
add_executable(avfed-test-federate federates/src/main.cpp)
target_link_libraries(avfed-test-federate PRIVATE avfed_testfeds)

avfed_add_test(NAME clock_test SOURCES unit/clock/rational_test.cpp unit/clock/schedule_test.cpp
  LIBS avfed_clock LABELS core)
avfed_add_test(NAME random_test SOURCES unit/models/random_test.cpp LIBS avfed_models_common LABELS core)
avfed_add_test(NAME idl_codec_test SOURCES unit/idl/codec_test.cpp
  LIBS avfed_types_core avfed_types_core_cyclone avfed_types_core_fastdds LABELS core)
target_include_directories(idl_codec_test PRIVATE support)

# Federation tests: real processes over real DDS, each run in its own domain and partition.
add_library(avfed_test_support STATIC support/process.cpp)
target_include_directories(avfed_test_support PUBLIC support)
target_compile_definitions(avfed_test_support PRIVATE AVFED_SOURCE_DIR_DEFAULT="${AVFED_SOURCE_DIR}")
avfed_add_test(NAME federation_digest_test SOURCES federation/digest_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 600)
add_dependencies(federation_digest_test avfed avfed-test-federate)
avfed_add_test(NAME federation_bad_input_test SOURCES federation/bad_input_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 600)
add_dependencies(federation_bad_input_test avfed avfed-test-federate)
avfed_add_test(NAME federation_fault_test SOURCES federation/fault_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 600)
add_dependencies(federation_fault_test avfed avfed-test-federate)
pkg_check_modules(NFQ REQUIRED IMPORTED_TARGET libnetfilter_queue)
add_executable(nfq_delay tools/nfq_delay.cpp)
target_link_libraries(nfq_delay PRIVATE PkgConfig::NFQ)
avfed_add_test(NAME federation_netns_test SOURCES federation/netns_test.cpp LIBS avfed_test_support
  LABELS federation TIMEOUT 900)
add_dependencies(federation_netns_test avfed avfed-test-federate nfq_delay)
