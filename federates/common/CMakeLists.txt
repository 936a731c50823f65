# The federation kit: core API, scenario loading, executives, clock protocol and DDS backends.
add_library(avfed_fedkit STATIC
  src/scenario.cpp src/core.cpp src/transport.cpp src/cyclone_transport.cpp src/fastdds_transport.cpp
  src/runner.cpp src/protocol_client.cpp src/input_cache.cpp src/stepper.cpp src/wire_checks.cpp
  src/memory_transport.cpp src/master.cpp src/master_admission.cpp src/inprocess.cpp src/launcher.cpp)
target_include_directories(avfed_fedkit PUBLIC include)
target_link_libraries(avfed_fedkit
  PUBLIC avfed_clock avfed_models_common avfed_types_core avfed_types_core_cyclone avfed_all_types tomlplusplus::tomlplusplus
  PRIVATE avfed_mcap CycloneDDS::ddsc fastrtps fastcdr CLI11::CLI11 PkgConfig::XXHASH)
