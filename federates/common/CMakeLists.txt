# The federation kit: core API, scenario loading, executives, clock protocol and DDS backends.
add_library(avfed_fedkit STATIC
  src/scenario.cpp src/core.cpp src/transport.cpp src/cyclone_transport.cpp src/fastdds_transport.cpp
  src/runner.cpp src/master.cpp src/inprocess.cpp src/launcher.cpp)
target_include_directories(avfed_fedkit PUBLIC include)
target_link_libraries(avfed_fedkit
  PUBLIC avfed_clock avfed_base avfed_types_core avfed_types_core_cyclone avfed_all_types tomlplusplus::tomlplusplus
  PRIVATE avfed_mcap CycloneDDS::ddsc fastrtps fastcdr CLI11::CLI11 PkgConfig::XXHASH)
