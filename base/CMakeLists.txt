# The base library: what models, the federation kit and the tests share and that depends on
# nothing of theirs (counter-based random streams). C++ only.
add_library(avfed_base STATIC src/random.cpp)
target_include_directories(avfed_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(avfed_base PROPERTIES EXPORT_NAME base)
