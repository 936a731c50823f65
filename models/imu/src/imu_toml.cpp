#include "avfed/models/imu_toml.hpp"

#include "avfed/models/toml_config.hpp"

namespace avfed::models::imu {

ImuConfig LoadImuConfig(const toml::table& t, Kind kind, std::string_view path) {
  const bool gyro = kind == Kind::kAttitude || kind == Kind::kRateGyro;
  if (gyro) {
    cfg::RejectUnknownKeys(t, path, {"enabled", "rate_hz", "model", "bias_sigma", "noise_sigma", "scale_sigma_pct"});
  } else {
    if (t.contains("scale_sigma_pct")) {
      cfg::Fail(path, "scale_sigma_pct", "scale-factor errors apply to the attitude and rate gyros only (TM X-3491)");
    }
    cfg::RejectUnknownKeys(t, path, {"enabled", "rate_hz", "model", "bias_sigma", "noise_sigma"});
  }
  ImuConfig c;
  c.kind = kind;
  c.enabled = cfg::GetBool(t, path, "enabled", kind != Kind::kAngularAccel);
  c.rate_hz = cfg::GetNonNegative(t, path, "rate_hz", 0.0);
  c.errors = cfg::GetChannelErrors<3>(t, path, gyro);
  return c;
}

std::array<ImuConfig, 4> LoadImuSection(const toml::table& imu, std::string_view path) {
  cfg::RejectUnknownKeys(imu, path, {"attitude", "rate_gyro", "linear_accelerometer", "angular_accelerometer"});
  std::array<ImuConfig, 4> out;
  for (Kind k : {Kind::kAttitude, Kind::kRateGyro, Kind::kLinearAccel, Kind::kAngularAccel}) {
    const std::string_view name = TableName(k);
    out[static_cast<std::size_t>(k)] = LoadImuConfig(cfg::SubTable(imu, path, name), k, cfg::Join(path, name));
  }
  return out;
}

}  // namespace avfed::models::imu
