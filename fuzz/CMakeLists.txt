# libFuzzer harnesses (clang; the whole build instrumented with ASan + UBSan by AVFED_FUZZ):
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
#     -DAVFED_FUZZ=ON -DBUILD_TESTING=OFF -DAVFED_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz --target avfed_fuzzers && fuzz/run.sh build-fuzz 60
set(AVFED_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
function(avfed_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${AVFED_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${AVFED_FUZZ_FLAGS})
  add_dependencies(avfed_fuzzers ${name})
endfunction()
add_custom_target(avfed_fuzzers)

avfed_fuzzer(scenario_fuzz scenario_fuzz.cpp)
target_link_libraries(scenario_fuzz PRIVATE avfed_fedkit)

avfed_fuzzer(protocol_fuzz protocol_fuzz.cpp)
target_link_libraries(protocol_fuzz PRIVATE avfed_fedkit)
target_include_directories(protocol_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/federates/common/src)

# Every type library of the tree (each registers its types when loaded): no list kept here.
get_property(avfed_type_libs GLOBAL PROPERTY AVFED_EXPORTED_TYPES)
list(FILTER avfed_type_libs INCLUDE REGEX "_cyclone$")
avfed_fuzzer(cdr_fuzz cdr_fuzz.cpp)
target_link_libraries(cdr_fuzz PRIVATE avfed_mcap avfed_type_registry ${avfed_type_libs})

avfed_fuzzer(mcap_reader_fuzz ${PROJECT_SOURCE_DIR}/recording/fuzz/mcap_reader_fuzz.cpp)
target_link_libraries(mcap_reader_fuzz PRIVATE avfed_mcap)
