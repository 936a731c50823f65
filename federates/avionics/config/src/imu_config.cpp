#include "avfed/model_config/imu_config.hpp"

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

using models::imu::Kind;

models::imu::ImuConfig ReadImuConfig(const fedkit::Config& c, Kind kind) {
  const bool gyro = kind == Kind::kAttitude || kind == Kind::kRateGyro;
  models::imu::ImuConfig out;
  out.kind = kind;
  out.enabled = c.Bool("enabled", kind != Kind::kAngularAccel);
  out.rate_hz = NonNegative(c, "rate_hz", 0.0);
  out.errors = ChannelErrors<3>(c, gyro, "scale-factor errors apply to the attitude and rate gyros only (TM X-3491)");
  return out;
}

std::array<models::imu::ImuConfig, 4> ReadImuSection(const fedkit::Config& imu) {
  std::array<models::imu::ImuConfig, 4> out;
  for (Kind k : {Kind::kAttitude, Kind::kRateGyro, Kind::kLinearAccel, Kind::kAngularAccel})
    out[static_cast<std::size_t>(k)] = ReadImuConfig(imu.Table(std::string(models::imu::TableName(k))), k);
  return out;
}

}  // namespace avfed::model_config
