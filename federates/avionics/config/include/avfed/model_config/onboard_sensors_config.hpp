// The onboard sensors' config. Each table (a federate's config, or [sensors.air_data],
// [sensors.groundspeed], [sensors.heading_reference], [sensors.absolute_altitude] of a section):
//   enabled (bool, default false), rate_hz (>= 0, default 0), model ("perfect" | "error"),
//   bias_sigma, noise_sigma (SI units), scale_sigma_pct (percent): each a number or an array with
//   one entry per channel (air data: u, v, w, baro_z, alpha, beta; groundspeed: north, east, down;
//   heading: track; absolute altitude: z). Bad input is an error naming the key.
#pragma once
#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/onboard_sensors.hpp"

namespace avfed::model_config {

models::sensors::AirDataConfig ReadAirDataConfig(const fedkit::Config& c);
models::sensors::GroundspeedConfig ReadGroundspeedConfig(const fedkit::Config& c);
models::sensors::HeadingConfig ReadHeadingConfig(const fedkit::Config& c);
models::sensors::AbsoluteAltitudeConfig ReadAbsoluteAltitudeConfig(const fedkit::Config& c);

// A whole [sensors] section: optional sub-tables air_data, groundspeed, heading_reference,
// absolute_altitude.
struct OnboardSensorsConfig {
  models::sensors::AirDataConfig air_data;
  models::sensors::GroundspeedConfig groundspeed;
  models::sensors::HeadingConfig heading_reference;
  models::sensors::AbsoluteAltitudeConfig absolute_altitude;
};
OnboardSensorsConfig ReadOnboardSensorsSection(const fedkit::Config& c);

}  // namespace avfed::model_config
