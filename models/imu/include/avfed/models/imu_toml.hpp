// Scenario loading for the IMU modules. Table (e.g. [imu.rate_gyro]) keys:
//   enabled          bool, default true (false for angular_accelerometer)
//   rate_hz          number >= 0, default 0 (wrapper's default rate)
//   model            "perfect" (default) | "error"
//   bias_sigma       number or [x, y, z] >= 0, SI units (rad, rad/s, m/s^2, rad/s^2), default 0
//   noise_sigma      number or [x, y, z] >= 0, SI units, default 0
//   scale_sigma_pct  number or [x, y, z] >= 0, percent; attitude and rate_gyro only
// Any other key, a negative sigma or an unknown model throws ConfigError naming the key.
#pragma once
#include <toml++/toml.h>

#include <array>
#include <string_view>

#include "avfed/models/imu.hpp"

namespace avfed::models::imu {

// `table` is the module's table; `path` its full key for messages (e.g. "imu.rate_gyro").
ImuConfig LoadImuConfig(const toml::table& table, Kind kind, std::string_view path);

// The whole [imu] section: sub-tables attitude, rate_gyro, linear_accelerometer,
// angular_accelerometer (each optional), in Kind order. Other keys throw.
std::array<ImuConfig, 4> LoadImuSection(const toml::table& imu, std::string_view path);

}  // namespace avfed::models::imu
