# The models' config readers (TOML -> plain structs), the one room where model settings are read.
add_subdirectory(config)

# The avionics federates: thin wrappers that move IDL samples in and out of the pure models.
add_library(avfed_avionics STATIC src/plant.cpp src/sensors.cpp src/printer.cpp src/loop.cpp src/register.cpp
  src/joystick.cpp)
target_include_directories(avfed_avionics PUBLIC include)
target_compile_definitions(avfed_avionics PRIVATE AVFED_HELICOPTER_DATA="${AVFED_SOURCE_DIR}/models/helicopter/data")
target_link_libraries(avfed_avionics PUBLIC avfed_fedkit avfed_model_config avfed_models_helicopter avfed_models_helicopter_msg
  avfed_models_winds avfed_models_imu avfed_models_sensors avfed_models_navaid avfed_models_navigator
  avfed_models_sensor_msgs avfed_mcap avfed_models_estimator avfed_models_guidance avfed_models_control
  avfed_models_pilot avfed_models_cockpit avfed_models_loop_msgs)
add_executable(avfed-avionics src/main.cpp)
target_link_libraries(avfed-avionics PRIVATE avfed_avionics)
