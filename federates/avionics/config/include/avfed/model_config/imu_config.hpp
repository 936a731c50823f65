// The IMU modules' config. Table (a federate's config, or [imu.rate_gyro] of a section) keys:
//   enabled          bool, default true (false for angular_accelerometer)
//   rate_hz          number >= 0, default 0 (wrapper's default rate)
//   model            "perfect" (default) | "error"
//   bias_sigma       number or [x, y, z] >= 0, SI units (rad, rad/s, m/s^2, rad/s^2), default 0
//   noise_sigma      number or [x, y, z] >= 0, SI units, default 0
//   scale_sigma_pct  number or [x, y, z] >= 0, percent; attitude and rate_gyro only
// A negative sigma, an unknown model or a scale factor on an accelerometer is an error naming the
// key; unknown keys are reported by the table's owner (Config::RejectUnknownKeys).
#pragma once
#include <array>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/imu.hpp"

namespace avfed::model_config {

models::imu::ImuConfig ReadImuConfig(const fedkit::Config& c, models::imu::Kind kind);

// A whole [imu] section: sub-tables attitude, rate_gyro, linear_accelerometer,
// angular_accelerometer (each optional), in Kind order.
std::array<models::imu::ImuConfig, 4> ReadImuSection(const fedkit::Config& imu);

}  // namespace avfed::model_config
