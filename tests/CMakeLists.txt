avfed_add_test(NAME clock_test SOURCES unit/clock/rational_test.cpp unit/clock/schedule_test.cpp
  LIBS avfed_clock LABELS core)
avfed_add_test(NAME random_test SOURCES unit/models/random_test.cpp LIBS avfed_models_common LABELS core)
avfed_add_test(NAME idl_codec_test SOURCES unit/idl/codec_test.cpp
  LIBS avfed_types_core avfed_types_core_cyclone avfed_types_core_fastdds LABELS core)
target_include_directories(idl_codec_test PRIVATE support)
avfed_add_test(NAME mcap_recording_test
  SOURCES unit/recording/mcap_roundtrip_test.cpp unit/recording/mcap_damage_test.cpp
          unit/recording/cdr_idl_test.cpp unit/recording/mcap_tools_test.cpp unit/recording/mcap_crash_test.cpp
  LIBS avfed_mcap avfed_types_core LABELS record)
# GCC 12 reports a false -Warray-bounds/-Wstringop-overflow inside avfed/codec.hpp's CdrWriter
# constructor (vector::insert of the 4-byte header, inlined); idl_codec_test shows the same.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(mcap_recording_test PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
endif()

# Node check: the official TypeScript MCAP reader (@mcap/core) and @foxglove/omgidl-serialization
# open a file written by avfed_mcap. Skipped (exit 77) when tests/node/node_modules is missing:
# run `npm ci` in tests/node.
add_executable(mcap_node_fixture node/mcap_node_fixture.cpp)
target_link_libraries(mcap_node_fixture PRIVATE avfed_mcap avfed_types_core)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(mcap_node_fixture PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
endif()
set(AVFED_MCAP_NODE_FIXTURE_DIR ${CMAKE_BINARY_DIR}/mcap_node_fixture)
add_test(NAME mcap_node_fixture COMMAND mcap_node_fixture ${AVFED_MCAP_NODE_FIXTURE_DIR})
set_tests_properties(mcap_node_fixture PROPERTIES LABELS record FIXTURES_SETUP mcap_node_files TIMEOUT 60)
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME mcap_node_check
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/node/mcap_check.mjs ${AVFED_MCAP_NODE_FIXTURE_DIR})
else()
  add_test(NAME mcap_node_check COMMAND ${CMAKE_COMMAND} -E echo "SKIP: node is not installed")
  set_tests_properties(mcap_node_check PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endif()
set_tests_properties(mcap_node_check PROPERTIES LABELS record FIXTURES_REQUIRED mcap_node_files
  SKIP_RETURN_CODE 77 TIMEOUT 120)
