# The models' config readers (TOML -> plain structs), the one room where model settings are read.
add_subdirectory(config)

# The pilot's evdev joystick: a device of the federate layer (the pilot model sees stick samples).
add_library(avfed_joystick STATIC src/joystick.cpp)
target_include_directories(avfed_joystick PUBLIC include)
target_link_libraries(avfed_joystick PUBLIC avfed_fedkit avfed_models_pilot)

# The avionics federates of the TM X-3491 loop: thin wrappers that move IDL samples in and out of
# the pure models, one plugin. Each wrapper registers its kind next to its definition.
avfed_plugin(NAME avfed_avionics
  SOURCES src/plant.cpp src/sensors.cpp src/printer.cpp src/loop.cpp src/fixedwing.cpp
  LIBS avfed_joystick avfed_model_config avfed_models_helicopter avfed_models_helicopter_msg
  avfed_models_winds avfed_models_imu avfed_models_sensors avfed_models_navaid avfed_models_navigator
  avfed_models_sensor_msgs avfed_mcap avfed_models_estimator avfed_models_guidance avfed_models_control
  avfed_models_pilot avfed_models_cockpit avfed_models_loop_msgs
  avfed_types_helicopter_cyclone avfed_types_sensors_cyclone avfed_types_loop_cyclone
  avfed_models_fixedwing avfed_models_fixedwing_autopilot avfed_types_fixedwing_cyclone)
target_include_directories(avfed_avionics PRIVATE include)

# The control computer's gain schedule for equipment that stands in for it (docs/hardware-proxy.md).
add_executable(avfed-control-gains src/control_gains_main.cpp)
target_link_libraries(avfed-control-gains PRIVATE avfed_fedkit avfed_model_config avfed_models_control CLI11::CLI11)
install(TARGETS avfed-control-gains RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
