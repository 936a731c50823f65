// Inertial measuring unit: four modules with three measurements each (NASA TM X-3491,
// "Inertial Measuring Unit (IMU) Modules"). Perfect model: output = input.
// Error model: y = S x + bias + noise with E = sigma N (memo eq. (1)); gyros (attitude and rate)
// also have S = 0.01 sigma_S N + 1 (memo eq. (2)). All sigma default to zero => bit-identical to
// the perfect model. The error scheme is avfed/models/sensor_errors.hpp.
//
// Each module is one ImuModule with its Kind; the wrapper fills ImuInputs from the helicopter:
//   kAttitude:      {pitch theta, roll phi, heading psi} rad, body relative to local level
//   kRateGyro:      {p, q, r} rad/s, body rates relative to inertial space (omega_ib^b)
//   kLinearAccel:   {fx, fy, fz} m/s^2, specific force along body x, y, z (down)
//   kAngularAccel:  {p_dot, q_dot, r_dot} rad/s^2, body angular acceleration (off by default)
#pragma once
#include <array>
#include <string_view>

#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::imu {

enum class Kind { kAttitude, kRateGyro, kLinearAccel, kAngularAccel };

// Scenario table name of each module: "attitude", "rate_gyro", "linear_accelerometer",
// "angular_accelerometer".
std::string_view TableName(Kind k);

struct ImuConfig {
  Kind kind = Kind::kRateGyro;
  bool enabled = true;           // angular accelerometers default to false (memo: frequency 0)
  double rate_hz = 0.0;          // for the wrapper; 0 = the scenario's default rate
  ChannelErrorConfig<3> errors;  // scale_sigma_pct only for kAttitude and kRateGyro
};

// Defaults of a module: perfect, enabled except the angular accelerometers (memo: frequency 0).
ImuConfig DefaultImuConfig(Kind k);

struct ImuInputs {
  std::array<double, 3> truth{};  // see the table above
};

struct ImuOutput {
  std::array<double, 3> measured{};
};

using ImuState = ChannelErrorState<3>;

class ImuModule {
 public:
  ImuModule(const ImuConfig& cfg, const RandomContext& rc);
  const ImuConfig& config() const { return cfg_; }
  // Biases and scale factors drawn once, before the run.
  ImuState InitialState() const { return errors_.InitialState(); }
  // time_s and dt_s are unused by this memoryless model (kept for the common model shape).
  ImuOutput Step(const ImuInputs& in, double time_s, double dt_s, ImuState& s) const;

 private:
  ImuConfig cfg_;
  ChannelErrors<3> errors_;
};

// Convenience: the perfect signals of all four modules, as the helicopter publishes them.
struct ImuTruth {
  std::array<double, 3> euler_rad{};             // pitch, roll, heading
  std::array<double, 3> body_rate_rad_s{};       // p, q, r (inertial)
  std::array<double, 3> specific_force_mps2{};   // x, y, z (down) body
  std::array<double, 3> angular_accel_rad_s2{};  // p_dot, q_dot, r_dot
};
ImuInputs InputsFor(Kind k, const ImuTruth& t);

}  // namespace avfed::models::imu
