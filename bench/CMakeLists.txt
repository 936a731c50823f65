# Recording benchmarks (avfed_mcap): writer samples/s and MB/s with and without zstd, reader scan.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED)
endif()
add_executable(mcap_writer_bench mcap_writer_bench.cpp)
target_link_libraries(mcap_writer_bench PRIVATE avfed_mcap benchmark::benchmark)
