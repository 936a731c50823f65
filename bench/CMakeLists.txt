add_executable(avfed-pingpong pingpong.cpp)
target_link_libraries(avfed-pingpong PRIVATE avfed_fedkit avfed_types_test avfed_types_test_cyclone CLI11::CLI11)
# Cost per call of the sensor, navaid and navigator models.
if(NOT benchmark_FOUND)
  find_package(benchmark REQUIRED)
endif()
add_executable(sensors_bench sensors_bench.cpp)
target_link_libraries(sensors_bench PRIVATE avfed_models_imu avfed_models_sensors avfed_models_navaid
  avfed_models_navigator benchmark::benchmark)
# Recording benchmarks (avfed_mcap): writer samples/s and MB/s with and without zstd, reader scan.
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED)
endif()
add_executable(mcap_writer_bench mcap_writer_bench.cpp)
target_link_libraries(mcap_writer_bench PRIVATE avfed_mcap benchmark::benchmark)
# Helicopter and winds: step cost and STABDER table generation time.
find_package(benchmark REQUIRED)
add_executable(avfed_helicopter_bench helicopter_bench.cpp)
target_compile_definitions(avfed_helicopter_bench PRIVATE AVFED_BENCH_SOURCE_DIR="${AVFED_SOURCE_DIR}")
target_link_libraries(avfed_helicopter_bench PRIVATE avfed_models_helicopter avfed_models_winds avfed_stabder avfed_model_config benchmark::benchmark)
# Loop models: estimator, guidance, control computer, cockpit step cost.
add_executable(loop_bench loop_bench.cpp)
target_compile_definitions(loop_bench PRIVATE AVFED_BENCH_SOURCE_DIR="${AVFED_SOURCE_DIR}")
target_link_libraries(loop_bench PRIVATE avfed_models_estimator avfed_models_guidance avfed_models_control
  avfed_models_cockpit avfed_model_config benchmark::benchmark)
# Fixed-wing airplane: step cost per frame for both data sets, trim time.
add_executable(fixedwing_bench fixedwing_bench.cpp)
target_compile_definitions(fixedwing_bench PRIVATE AVFED_BENCH_SOURCE_DIR="${AVFED_SOURCE_DIR}")
target_link_libraries(fixedwing_bench PRIVATE avfed_model_config avfed_models_fixedwing benchmark::benchmark)
# Real-time floors for bench/realtime.sh: bare absolute wake-ups and a bare UDP ping-pong.
add_executable(avfed-rtfloor rtfloor.cpp)
target_link_libraries(avfed-rtfloor PRIVATE avfed_fedkit CLI11::CLI11)
