add_library(avfed_clock STATIC src/rational.cpp src/ticks.cpp src/schedule.cpp)
target_include_directories(avfed_clock PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(avfed_clock PROPERTIES EXPORT_NAME clock)
