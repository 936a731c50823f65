// Scenario loading for the onboard sensors. Each table ([sensors.air_data], [sensors.groundspeed],
// [sensors.heading_reference], [sensors.absolute_altitude]) has the keys
//   enabled (bool, default false), rate_hz (>= 0, default 0), model ("perfect" | "error"),
//   bias_sigma, noise_sigma (SI units), scale_sigma_pct (percent): each a number or an array with
//   one entry per channel (air data: u, v, w, baro_z, alpha, beta; groundspeed: north, east, down;
//   heading: track; absolute altitude: z). Bad input throws ConfigError naming the key.
#pragma once
#include <toml++/toml.h>

#include <string_view>

#include "avfed/models/onboard_sensors.hpp"

namespace avfed::models::sensors {

AirDataConfig LoadAirDataConfig(const toml::table& t, std::string_view path);
GroundspeedConfig LoadGroundspeedConfig(const toml::table& t, std::string_view path);
HeadingConfig LoadHeadingConfig(const toml::table& t, std::string_view path);
AbsoluteAltitudeConfig LoadAbsoluteAltitudeConfig(const toml::table& t, std::string_view path);

// The whole [sensors] section: optional sub-tables air_data, groundspeed, heading_reference,
// absolute_altitude; other keys throw.
struct OnboardSensorsConfig {
  AirDataConfig air_data;
  GroundspeedConfig groundspeed;
  HeadingConfig heading_reference;
  AbsoluteAltitudeConfig absolute_altitude;
};
OnboardSensorsConfig LoadOnboardSensorsSection(const toml::table& t, std::string_view path);

}  // namespace avfed::models::sensors
