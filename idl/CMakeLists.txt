add_library(avfed_codec INTERFACE)
target_include_directories(avfed_codec INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(avfed_codec PROPERTIES EXPORT_NAME codec)
add_library(avfed::codec ALIAS avfed_codec)

# One registry of sample types per process (a shared library: executables and plugins share it).
add_library(avfed_type_registry SHARED src/type_registry.cpp)
target_link_libraries(avfed_type_registry PUBLIC avfed_codec)
set_target_properties(avfed_type_registry PROPERTIES EXPORT_NAME type_registry)
add_library(avfed::type_registry ALIAS avfed_type_registry)

# avfed_tree_idl(NAME ... FILES ... [DEPENDS ...]): the tree's IDL, exported as avfed::<name>.
function(avfed_tree_idl)
  cmake_parse_arguments(A "" "NAME" "FILES;DEPENDS" ${ARGN})
  avfed_idl(NAME ${A_NAME} FILES ${A_FILES} ROOT ${AVFED_IDL_INCLUDE_DIR} DEPENDS ${A_DEPENDS} ${AVFED_WIRE_CHECKS})
  string(REGEX REPLACE "^avfed_" "" short ${A_NAME})
  set_target_properties(${A_NAME} PROPERTIES EXPORT_NAME ${short})
  set_target_properties(${A_NAME}_cyclone PROPERTIES EXPORT_NAME ${short}_cyclone)
  add_library(avfed::${short} ALIAS ${A_NAME})
  add_library(avfed::${short}_cyclone ALIAS ${A_NAME}_cyclone)
  if(TARGET ${A_NAME}_fastdds)
    add_library(avfed::${short}_fastdds ALIAS ${A_NAME}_fastdds)
  endif()
  set_property(GLOBAL APPEND PROPERTY AVFED_EXPORTED_TYPES ${A_NAME} ${A_NAME}_cyclone)
endfunction()

avfed_tree_idl(NAME avfed_types_core FILES avfed/stamp.idl avfed/clock.idl)
# type_ops.hpp names the generated Stamp.
target_link_libraries(avfed_type_registry PUBLIC avfed_types_core)
avfed_tree_idl(NAME avfed_types_test FILES avfed/testfed.idl DEPENDS avfed::types_core)
# Sensors, navaids and navigation computer.
avfed_tree_idl(NAME avfed_types_sensors
  FILES avfed/imu.idl avfed/sensors.idl avfed/navaid.idl avfed/navigator.idl
  DEPENDS avfed::types_core)
avfed_tree_idl(NAME avfed_types_helicopter FILES avfed/helicopter.idl avfed/winds.idl DEPENDS avfed::types_core)
# Estimator, guidance, pilot and cockpit instruments; stick commands reuse StickCommand.
avfed_tree_idl(NAME avfed_types_loop FILES avfed/loop.idl DEPENDS avfed::types_core)
# Fixed-wing airplane: surface commands, control feel, airplane status.
avfed_tree_idl(NAME avfed_types_fixedwing FILES avfed/fixedwing.idl DEPENDS avfed::types_core)
# Hardware in the loop: the proxy's audit of its equipment.
avfed_tree_idl(NAME avfed_types_hardware FILES avfed/hardware.idl DEPENDS avfed::types_core)
