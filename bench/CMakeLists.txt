# Helicopter and winds (issue 3): step cost and STABDER table generation time.
find_package(benchmark REQUIRED)
add_executable(avfed_helicopter_bench helicopter_bench.cpp)
target_compile_definitions(avfed_helicopter_bench PRIVATE AVFED_BENCH_SOURCE_DIR="${AVFED_SOURCE_DIR}")
target_link_libraries(avfed_helicopter_bench PRIVATE avfed_models_helicopter avfed_models_winds avfed_stabder benchmark::benchmark)
