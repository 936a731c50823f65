# The federation kit (a shared library: the programs and the federate plugins they load share one
# kind registry): core API, scenario loading, plugins, executives, clock protocol, DDS backends.
add_library(avfed_fedkit SHARED
  src/scenario.cpp src/core.cpp src/log.cpp src/plugins.cpp src/transport.cpp src/cyclone_transport.cpp src/fastdds_transport.cpp
  src/runner.cpp src/protocol_client.cpp src/input_cache.cpp src/stepper.cpp src/wire_checks.cpp
  src/memory_transport.cpp src/master.cpp src/master_admission.cpp src/inprocess.cpp src/rendezvous.cpp src/realtime.cpp
  src/security.cpp src/iceoryx.cpp)
target_include_directories(avfed_fedkit PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(avfed_fedkit PRIVATE AVFED_PLUGIN_SUBDIR="${AVFED_PLUGIN_SUBDIR}"
  AVFED_DATA_FROM_LIBDIR="${AVFED_DATA_FROM_LIBDIR}")
target_link_libraries(avfed_fedkit
  PUBLIC avfed_clock avfed_base avfed_types_core avfed_types_core_cyclone tomlplusplus::tomlplusplus
  PRIVATE CycloneDDS::ddsc iceoryx_binding_c::iceoryx_binding_c fastrtps fastcdr CLI11::CLI11 PkgConfig::XXHASH spdlog::spdlog OpenSSL::Crypto ${CMAKE_DL_LIBS})
# Reproducible floating point for every core built against the kit, in this tree or outside it.
target_compile_options(avfed_fedkit INTERFACE -ffp-contract=off -fno-fast-math)
set_target_properties(avfed_fedkit PROPERTIES EXPORT_NAME fedkit)
add_library(avfed::fedkit ALIAS avfed_fedkit)
