# Pure models: C++ and Eigen only. They must never link a DDS library, the federation kit or a
# config reader: they take plain config structs (read by federates/avionics/config).

# Sensors, navaids and navigation computer.
add_library(avfed_models_sensor_errors INTERFACE)
target_include_directories(avfed_models_sensor_errors INTERFACE sensor_errors/include)
target_link_libraries(avfed_models_sensor_errors INTERFACE avfed_base)

add_library(avfed_models_imu STATIC imu/src/imu.cpp)
target_include_directories(avfed_models_imu PUBLIC imu/include)
target_link_libraries(avfed_models_imu PUBLIC avfed_models_sensor_errors)

add_library(avfed_models_sensors STATIC sensors/src/onboard_sensors.cpp)
target_include_directories(avfed_models_sensors PUBLIC sensors/include)
target_link_libraries(avfed_models_sensors PUBLIC avfed_models_sensor_errors)

add_library(avfed_models_navaid STATIC navaid/src/navaid_geometry.cpp navaid/src/navaid.cpp)
target_include_directories(avfed_models_navaid PUBLIC navaid/include)
target_link_libraries(avfed_models_navaid PUBLIC avfed_models_sensor_errors Eigen3::Eigen)

add_library(avfed_models_navigator STATIC navigator/src/navigator.cpp)
target_include_directories(avfed_models_navigator PUBLIC navigator/include)
target_link_libraries(avfed_models_navigator PUBLIC avfed_models_sensor_errors Eigen3::Eigen)

# Model outputs -> IDL samples for the federate wrappers (plain generated structs, no DDS).
add_library(avfed_models_sensor_msgs STATIC sensor_msgs/src/sensor_msgs.cpp)
target_include_directories(avfed_models_sensor_msgs PUBLIC sensor_msgs/include)
target_link_libraries(avfed_models_sensor_msgs PUBLIC avfed_models_imu avfed_models_sensors avfed_models_navaid
  avfed_models_navigator avfed_types_sensors)
# Helicopter and winds.
add_subdirectory(helicopter)
add_subdirectory(winds)
# Fixed-wing airplane after Whirlwind Report R-64.
add_subdirectory(fixedwing)

# Estimator, guidance, control computer, pilot and cockpit instruments. Pure models.
add_library(avfed_models_guidance STATIC guidance/src/guidance.cpp)
target_include_directories(avfed_models_guidance PUBLIC guidance/include)
target_link_libraries(avfed_models_guidance PUBLIC avfed_models_sensor_errors)

add_library(avfed_models_cockpit STATIC cockpit/src/cockpit.cpp)
target_include_directories(avfed_models_cockpit PUBLIC cockpit/include)
target_link_libraries(avfed_models_cockpit PUBLIC avfed_models_sensor_errors)

add_library(avfed_models_control STATIC control/src/control.cpp)
target_include_directories(avfed_models_control PUBLIC control/include)
target_link_libraries(avfed_models_control PUBLIC avfed_models_helicopter avfed_models_sensor_errors Eigen3::Eigen)

add_library(avfed_models_estimator STATIC estimator/src/estimator.cpp)
target_include_directories(avfed_models_estimator PUBLIC estimator/include)
target_link_libraries(avfed_models_estimator PUBLIC avfed_models_navigator avfed_models_navaid
  avfed_models_sensor_errors Eigen3::Eigen)

add_library(avfed_models_pilot STATIC pilot/src/pilot.cpp)
target_include_directories(avfed_models_pilot PUBLIC pilot/include)
target_link_libraries(avfed_models_pilot PUBLIC avfed_models_sensor_errors)

# Loop model outputs <-> IDL samples for the federate wrappers (plain generated structs, no DDS).
add_library(avfed_models_loop_msgs STATIC loop_msgs/src/loop_msgs.cpp loop_msgs/src/loop_print.cpp)
target_include_directories(avfed_models_loop_msgs PUBLIC loop_msgs/include)
target_link_libraries(avfed_models_loop_msgs PUBLIC avfed_models_estimator avfed_models_guidance avfed_models_control
  avfed_models_pilot avfed_models_cockpit avfed_types_loop avfed_types_helicopter)
