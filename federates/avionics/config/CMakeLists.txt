# TOML (through fedkit::Config) into the models' plain config structs: the only place where model
# settings are read. Used by the avionics wrappers, avfed-stabder, the benchmarks and the tests.
add_library(avfed_model_config STATIC
  src/common.cpp src/imu_config.cpp src/onboard_sensors_config.cpp src/navaid_config.cpp src/navigator_config.cpp
  src/guidance_config.cpp src/control_config.cpp src/estimator_config.cpp src/cockpit_config.cpp src/pilot_config.cpp
  src/helicopter_config.cpp src/winds_config.cpp src/fixedwing_config.cpp)
target_include_directories(avfed_model_config PUBLIC include)
target_link_libraries(avfed_model_config PUBLIC avfed_fedkit avfed_base avfed_models_imu avfed_models_sensors
  avfed_models_navaid avfed_models_navigator avfed_models_guidance avfed_models_control avfed_models_estimator
  avfed_models_cockpit avfed_models_pilot avfed_models_helicopter avfed_models_winds
  avfed_models_fixedwing avfed_models_fixedwing_autopilot
  PRIVATE tomlplusplus::tomlplusplus)
