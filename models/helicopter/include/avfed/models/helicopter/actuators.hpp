// Actuator and rotor section (NASA TM X-3491 fig. 3), one channel per stick: gain ->
// electrohydraulic actuator (position and rate limits) -> upper boost actuators (2nd order) ->
// rotor flapping (2nd order) -> 1/gain = equivalent total stick. The two second-order sections
// are discretized exactly (zero-order hold on the actuator position) at the frame interval.
#pragma once
#include <Eigen/Dense>
#include <array>

namespace avfed::models::helicopter {

struct ActuatorConfig {
  std::array<double, 4> gain{1, 1, 1, 1};                          // actuator metres per stick metre, dB dC dS dR
  double position_limit_m = 0.0508;                                // memo: +-5.08 cm (ref. 6)
  double rate_limit_mps = 0.0762;                                  // memo: 7.62 cm/s (ref. 6)
  double boost_damping = 0.55, boost_natural_frequency = 50;       // upper boost (memo, ref. 6)
  double flapping_damping = 0.6, flapping_natural_frequency = 24;  // rotor flapping (memo)
};

struct ActuatorChannelState {
  double actuator_m = 0;             // electrohydraulic actuator position
  double boost = 0, boost_rate = 0;  // upper boost output and its rate (actuator metres)
  double flap = 0, flap_rate = 0;    // rotor flapping output and its rate (actuator metres)
};

// Exact discrete-time transition of the boost + flapping cascade over one interval dt.
struct ActuatorDiscretization {
  double dt = 0;
  Eigen::Matrix4d phi = Eigen::Matrix4d::Identity();
  Eigen::Vector4d gamma = Eigen::Vector4d::Zero();
  static ActuatorDiscretization Make(const ActuatorConfig& c, double dt);
};

// Steady state of a channel holding this equivalent stick position (all rates zero).
ActuatorChannelState SteadyChannel(const ActuatorConfig& c, int channel, double stick_m);

// One frame: returns the equivalent total stick (metres of stick) at the end of the interval.
double StepChannel(const ActuatorConfig& c, const ActuatorDiscretization& d, int channel, double stick_command_m,
                   ActuatorChannelState& s);

// Analytic unit-step response of x'' + 2 zeta wn x' + wn^2 x = wn^2 u from rest (underdamped).
double SecondOrderStep(double zeta, double wn, double t);

}  // namespace avfed::models::helicopter
