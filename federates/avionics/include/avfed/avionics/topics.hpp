// The avionics federates' default topic names, one constant per topic: every wrapper that
// publishes or reads a topic names it through these (a scenario may rename most of them with the
// wrappers' *_topic keys).
#pragma once

namespace avfed::avionics::topics {

// The vehicle interface (docs/vehicle-interface.md): the helicopter's or the airplane's state.
inline constexpr const char* kHelicopter = "helicopter";
inline constexpr const char* kVehicle = kHelicopter;
inline constexpr const char* kWind = "wind";
inline constexpr const char* kImuAttitude = "imu_attitude";
inline constexpr const char* kImuRateGyro = "imu_rate_gyro";
inline constexpr const char* kImuLinearAccelerometer = "imu_linear_accelerometer";
inline constexpr const char* kImuAngularAccelerometer = "imu_angular_accelerometer";
inline constexpr const char* kAirData = "air_data";
inline constexpr const char* kGroundspeed = "groundspeed";
inline constexpr const char* kHeadingReference = "heading_reference";
inline constexpr const char* kAbsoluteAltitude = "absolute_altitude";
inline constexpr const char* kNavigator = "navigator";
inline constexpr const char* kEstimator = "estimator";
inline constexpr const char* kGuidance = "guidance";
inline constexpr const char* kControlSticks = "control_sticks";
inline constexpr const char* kPilotSticks = "pilot_sticks";
inline constexpr const char* kPilotOverride = "pilot_override";
inline constexpr const char* kAtcOverride = "atc_override";
inline constexpr const char* kCockpit = "cockpit";
// The fixed-wing airplane's own topics.
inline constexpr const char* kSurfaceCommands = "surface_commands";
inline constexpr const char* kAirplaneStatus = "airplane";
inline constexpr const char* kControlFeel = "control_feel";

}  // namespace avfed::avionics::topics
