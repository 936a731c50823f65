#include "avfed/models/imu.hpp"

namespace avfed::models::imu {

std::string_view TableName(Kind k) {
  switch (k) {
    case Kind::kAttitude:
      return "attitude";
    case Kind::kRateGyro:
      return "rate_gyro";
    case Kind::kLinearAccel:
      return "linear_accelerometer";
    case Kind::kAngularAccel:
      return "angular_accelerometer";
  }
  return "?";
}

ImuConfig DefaultImuConfig(Kind k) {
  ImuConfig c;
  c.kind = k;
  c.enabled = k != Kind::kAngularAccel;
  return c;
}

namespace {
std::array<std::string_view, 3> ChannelNames(Kind k) {
  switch (k) {
    case Kind::kAttitude:
      return {"pitch", "roll", "heading"};
    case Kind::kRateGyro:
      return {"p", "q", "r"};
    case Kind::kLinearAccel:
      return {"fx", "fy", "fz"};
    case Kind::kAngularAccel:
      return {"p_dot", "q_dot", "r_dot"};
  }
  return {"0", "1", "2"};
}
}  // namespace

ImuModule::ImuModule(const ImuConfig& cfg, const RandomContext& rc)
    : cfg_(cfg),
      errors_(cfg.errors, rc, std::string("imu.") + std::string(TableName(cfg.kind)), ChannelNames(cfg.kind),
              {false, false, cfg.kind == Kind::kAttitude}) {}

ImuOutput ImuModule::Step(const ImuInputs& in, double /*time_s*/, double /*dt_s*/, ImuState& s) const {
  return ImuOutput{errors_.Apply(in.truth, s)};
}

ImuInputs InputsFor(Kind k, const ImuTruth& t) {
  switch (k) {
    case Kind::kAttitude:
      return {t.euler_rad};
    case Kind::kRateGyro:
      return {t.body_rate_rad_s};
    case Kind::kLinearAccel:
      return {t.specific_force_mps2};
    case Kind::kAngularAccel:
      return {t.angular_accel_rad_s2};
  }
  return {};
}

}  // namespace avfed::models::imu
