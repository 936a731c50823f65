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

OnboardSensorsConfig LoadOnboardSensorsSection(const toml::table& t, std::string_view path) {
  cfg::RejectUnknownKeys(t, path, {"air_data", "groundspeed", "heading_reference", "absolute_altitude"});
  OnboardSensorsConfig c;
  c.air_data = LoadAirDataConfig(cfg::SubTable(t, path, "air_data"), cfg::Join(path, "air_data"));
  c.groundspeed = LoadGroundspeedConfig(cfg::SubTable(t, path, "groundspeed"), cfg::Join(path, "groundspeed"));
  c.heading_reference = LoadHeadingConfig(cfg::SubTable(t, path, "heading_reference"), cfg::Join(path, "heading_reference"));
  c.absolute_altitude =
      LoadAbsoluteAltitudeConfig(cfg::SubTable(t, path, "absolute_altitude"), cfg::Join(path, "absolute_altitude"));
  return c;
}

}  // namespace avfed::models::sensors
