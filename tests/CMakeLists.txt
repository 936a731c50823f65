avfed_add_test(NAME clock_test SOURCES unit/clock/rational_test.cpp unit/clock/schedule_test.cpp
  LIBS avfed_clock LABELS core)
avfed_add_test(NAME random_test SOURCES unit/models/random_test.cpp LIBS avfed_models_common LABELS core)
avfed_add_test(NAME idl_codec_test SOURCES unit/idl/codec_test.cpp
  LIBS avfed_types_core avfed_types_core_cyclone avfed_types_core_fastdds LABELS core)
target_include_directories(idl_codec_test PRIVATE support)

# Sensors, navaids and navigation computer (issue 4).
avfed_add_test(NAME sensors_wire_test SOURCES unit/sensors/wire_sensors_test.cpp
  LIBS avfed_types_sensors avfed_types_sensors_cyclone avfed_types_sensors_fastdds LABELS sensors)
target_include_directories(sensors_wire_test PRIVATE support)
avfed_add_test(NAME sensors_imu_test SOURCES unit/sensors/imu_test.cpp LIBS avfed_models_imu LABELS sensors)
avfed_add_test(NAME sensors_onboard_test SOURCES unit/sensors/onboard_sensors_test.cpp
  LIBS avfed_models_sensors LABELS sensors)
# GeographicLib (Debian ships a find module, not a config file): the independent reference for
# the navaid geometry tests only.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
avfed_add_test(NAME sensors_navaid_test SOURCES unit/sensors/navaid_test.cpp
  LIBS avfed_models_navaid ${GeographicLib_LIBRARIES} LABELS sensors)
target_include_directories(sensors_navaid_test PRIVATE ${GeographicLib_INCLUDE_DIRS})
avfed_add_test(NAME sensors_navigator_test SOURCES unit/sensors/navigator_test.cpp
  LIBS avfed_models_navigator LABELS sensors)
avfed_add_test(NAME sensors_memo_example_test SOURCES unit/sensors/memo_example_test.cpp
  LIBS avfed_models_imu avfed_models_navigator LABELS sensors)
avfed_add_test(NAME sensors_msgs_test SOURCES unit/sensors/sensor_msgs_test.cpp
  LIBS avfed_models_sensor_msgs LABELS sensors)
