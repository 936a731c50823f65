// The avionics federates' default topic names, one constant per topic: every wrapper that
// publishes or reads a topic names it through these (a scenario may rename most of them with the
// wrappers' *_topic keys).
#pragma once

namespace avfed::avionics::topics {

inline constexpr const char* kHelicopter = "helicopter";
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

}  // namespace avfed::avionics::topics
