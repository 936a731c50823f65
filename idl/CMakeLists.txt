add_library(avfed_codec INTERFACE)
target_include_directories(avfed_codec INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

avfed_idl(NAME avfed_types_core FILES avfed/stamp.idl avfed/clock.idl)
avfed_idl(NAME avfed_types_test FILES avfed/testfed.idl DEPENDS avfed_types_core)

# Sensors, navaids and navigation computer (issue 4).
avfed_idl(NAME avfed_types_sensors
  FILES avfed/imu.idl avfed/sensors.idl avfed/navaid.idl avfed/navigator.idl
  DEPENDS avfed_types_core)
avfed_idl(NAME avfed_types_helicopter FILES avfed/helicopter.idl avfed/winds.idl DEPENDS avfed_types_core)

# Estimator, guidance, pilot and cockpit instruments (issue 5); stick commands reuse StickCommand.
avfed_idl(NAME avfed_types_loop FILES avfed/loop.idl DEPENDS avfed_types_core)
