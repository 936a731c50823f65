#include "avfed/models/onboard_sensors_toml.hpp"

#include "avfed/models/toml_config.hpp"

namespace avfed::models::sensors {

namespace {
template <std::size_t N>
SensorConfig<N> Load(const toml::table& t, std::string_view path) {
  cfg::RejectUnknownKeys(t, path, {"enabled", "rate_hz", "model", "bias_sigma", "noise_sigma", "scale_sigma_pct"});
  SensorConfig<N> c;
  c.enabled = cfg::GetBool(t, path, "enabled", false);
  c.rate_hz = cfg::GetNonNegative(t, path, "rate_hz", 0.0);
  c.errors = cfg::GetChannelErrors<N>(t, path, true);
  return c;
}
}  // namespace

AirDataConfig LoadAirDataConfig(const toml::table& t, std::string_view path) { return Load<6>(t, path); }
GroundspeedConfig LoadGroundspeedConfig(const toml::table& t, std::string_view path) { return Load<3>(t, path); }
HeadingConfig LoadHeadingConfig(const toml::table& t, std::string_view path) { return Load<1>(t, path); }
AbsoluteAltitudeConfig LoadAbsoluteAltitudeConfig(const toml::table& t, std::string_view path) {
  return Load<1>(t, path);
}

}  // namespace avfed::models::sensors
