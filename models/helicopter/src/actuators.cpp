#include "avfed/models/helicopter/actuators.hpp"

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace avfed::models::helicopter {

ActuatorDiscretization ActuatorDiscretization::Make(const ActuatorConfig& c, double dt) {
  // States [boost, boost', flap, flap'], input: actuator position.
  const double wb = c.boost_natural_frequency, zb = c.boost_damping;
  const double wf = c.flapping_natural_frequency, zf = c.flapping_damping;
  Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
  M(0, 1) = 1;
  M(1, 0) = -wb * wb;
  M(1, 1) = -2 * zb * wb;
  M(1, 4) = wb * wb;
  M(2, 3) = 1;
  M(3, 2) = -wf * wf;
  M(3, 3) = -2 * zf * wf;
  M(3, 0) = wf * wf;
  const Eigen::Matrix<double, 5, 5> E = (M * dt).exp();
  ActuatorDiscretization d;
  d.dt = dt;
  d.phi = E.topLeftCorner<4, 4>();
  d.gamma = E.topRightCorner<4, 1>();
  return d;
}

ActuatorChannelState SteadyChannel(const ActuatorConfig& c, int channel, double stick_m) {
  const double a = std::clamp(c.gain[channel] * stick_m, -c.position_limit_m, c.position_limit_m);
  return {a, a, 0, a, 0};
}

double StepChannel(const ActuatorConfig& c, const ActuatorDiscretization& d, int channel, double cmd,
                   ActuatorChannelState& s) {
  const double target = std::clamp(c.gain[channel] * cmd, -c.position_limit_m, c.position_limit_m);
  const double max_move = c.rate_limit_mps * d.dt;
  s.actuator_m += std::clamp(target - s.actuator_m, -max_move, max_move);
  const Eigen::Vector4d x(s.boost, s.boost_rate, s.flap, s.flap_rate);
  const Eigen::Vector4d n = d.phi * x + d.gamma * s.actuator_m;
  s.boost = n(0);
  s.boost_rate = n(1);
  s.flap = n(2);
  s.flap_rate = n(3);
  return s.flap / c.gain[channel];
}

double SecondOrderStep(double zeta, double wn, double t) {
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  return 1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
}

}  // namespace avfed::models::helicopter
