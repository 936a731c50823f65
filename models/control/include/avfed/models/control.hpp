// Control computer (NASA TM X-3491, "Control Computer"): the default velocity
// control law, its linear design model from the STABDER table, and pilot stick inputs.
//
// Design model (small perturbations about the STABDER trim at the operating point; body axes):
//   x = [u v w p q r phi theta psi] (perturbations; u v w ground = air velocity for a steady wind)
//   u' = X.x + X_d.d - g cos(th0) th                     - W0 q + V0 r
//   v' = Y.x + Y_d.d - g sin(th0) sin(ph0) th + g cos(th0) cos(ph0) ph + W0 p - U0 r
//   w' = Z.x + Z_d.d - g sin(th0) cos(ph0) th - g cos(th0) sin(ph0) ph - V0 p + U0 q
//   p' = I1 L' + I3 N',  q' = M',  r' = I2 L' + I1 N'    (memo eq. 21; L' = L/Ixx, N' = N/Izz rows)
//   ph' = p + tan(th0)(sin(ph0) q + cos(ph0) r), th' = cos(ph0) q - sin(ph0) r,
//   psi' = (sin(ph0) q + cos(ph0) r) / cos(th0)
// (Etkin & Reid, "Dynamics of Flight", 3rd ed., Wiley 1996, sec. 4.9 small-disturbance equations;
// Padfield, "Helicopter Flight Dynamics", 2nd ed., Blackwell 2007, sec. 4.3.) The derivative rows
// come from StabderTable::Evaluate (X/m ... N/Izz, columns u v w p q r dB dC dS dR); the coupling
// blocks are zeroed unless `coupled` (the helicopter's default is uncoupled, memo eq. 15).
//
// Law: linear-quadratic regulator with integral action (LQI) designed on that model, discretized
// at the controller's rate (zero-order hold, Van Loan), state z = [x; integral of (u v w) error],
// weights by Bryson's rule (Bryson & Ho, "Applied Optimal Control", 1975, sec. 5.4): Q =
// diag(1/e_max^2), R = diag(1/d_max^2); discrete Riccati equation solved by the structured doubling
// algorithm (Chu, Fan, Lin, Wang, "Structure-preserving algorithms for periodic discrete-time
// algebraic Riccati equations", Int. J. Control 77(8), 2004). Gains are computed on the
// STABDER grid (airspeeds x descent rates) and scheduled by bilinear interpolation on the
// commanded airspeed and descent rate.
//   stick = trim_stick(op) + d,  d = -K z,
//   x errors: u v w = -(velocity perturbation command, body), p q r - (0, q_ref, r_ref) with the
//   coordinated-turn rates of the commanded turn rate, phi - (trim roll + commanded bank),
//   theta - trim pitch, psi - commanded heading.
// Sideslip trim (feed-forward): with the nose held off the air velocity (heading mode "track" in a
// crosswind) the table's zero-sideslip trim no longer balances; the lateral steady state of the
// design model for the commanded sideslip velocity v_a (rows v' p' r' = 0, unknowns dS dR phi)
// gives the lateral cyclic, pedal and bank that hold the track by bank, d_ff and phi_ff:
//   stick = trim_stick(op) + d_ff + d,  phi error about trim roll + commanded bank + phi_ff.
// Pilot: an engaged channel outputs trim + pilot displacement; otherwise the displacement adds to
// the automatic command. Integrators hold while any channel is engaged or a stick is at its limit.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "avfed/models/helicopter/stabder_table.hpp"

namespace avfed::models::control {

using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Matrix94 = Eigen::Matrix<double, 9, 4>;
constexpr int kNz = 12;  // 9 perturbation states + 3 velocity-error integrators
using MatrixZ = Eigen::Matrix<double, kNz, kNz>;
using MatrixZ4 = Eigen::Matrix<double, kNz, 4>;
using Gain = Eigen::Matrix<double, 4, kNz>;

struct LinearModel {
  Matrix9 a = Matrix9::Zero();
  Matrix94 b = Matrix94::Zero();
};

struct Inertia {
  double ixx = 50385.9, iyy = 273535.6, izz = 257685.4, ixz = 19838.4;  // kg m^2 (memo printout)
};

// The design model at one STABDER point (see the header comment).
LinearModel Linearize(const helicopter::StabderPoint& p, const Inertia& in, bool coupled, double g = 9.80665);

struct ControlConfig {
  bool enabled = true;
  double rate_hz = 32.0;  // design sample rate (the federate's rate)
  // The STABDER table the gains are designed on (models/helicopter/data/stabder_table.toml).
  std::shared_ptr<const helicopter::StabderTable> table;
  Inertia inertia;
  bool coupled = false;
  // Bryson weights: largest acceptable error per state and stick displacement per channel.
  // Defaults tuned on the table so that every closed-loop mode has zeta >= 0.5 (models/LOOP.md).
  std::array<double, 3> max_velocity_error_mps{0.7, 0.7, 0.7};
  std::array<double, 3> max_rate_radps{0.05, 0.05, 0.025};  // r: yaw damping for the heading held off the wind
  std::array<double, 3> max_attitude_rad{0.2, 0.2, 0.05};  // phi, theta, psi
  std::array<double, 3> max_integral_m{2.0, 2.0, 2.0};
  std::array<double, 4> max_stick_m{0.02, 0.02, 0.02, 0.01};
  std::array<double, 4> stick_limit_m{0.127, 0.127, 0.127, 0.0762};  // full throw (ch47b.toml)
  double max_integral_abs_m = 30.0;                                  // integrator clamp (anti-windup)
};

// Gains at every grid point of the table.
struct GainSchedule {
  std::vector<double> airspeeds_mps, descent_rates_mps;
  std::vector<Gain> gains;  // [descent][airspeed]
};

// Discrete LQR gain for x+ = A x + B u, cost sum x'Qx + u'Ru (throws std::runtime_error if the
// doubling iteration does not converge).
Gain DiscreteLqr(const MatrixZ& a, const MatrixZ4& b, const MatrixZ& q, const Eigen::Matrix4d& r);
// Augmented, discretized design model at one point; the gain there.
void DiscreteDesignModel(const LinearModel& m, double dt, MatrixZ& ad, MatrixZ4& bd);
Gain DesignGain(const ControlConfig& c, const helicopter::StabderPoint& p);

struct PilotInput {
  std::array<double, 4> displacement_m{};  // from the trim stick
  std::array<bool, 4> engaged{};
};

struct ControlInputs {
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;  // measured attitude
  std::array<double, 3> rates_radps{};              // measured body rates p q r
  std::array<double, 3> velocity_error_body_mps{};  // guidance: commanded - estimated, body
  double bank_cmd_rad = 0, heading_cmd_rad = 0, turn_rate_cmd_radps = 0;
  double schedule_airspeed_mps = 0;      // commanded airspeed (guidance)
  double schedule_descent_rate_mps = 0;  // commanded descent rate, positive down
  double lateral_airspeed_mps = 0;       // commanded sideslip velocity (air, body y), positive right
  PilotInput pilot;
};

// The lateral steady state for sideslip velocity v_a (see the header comment): dS, dR (m), phi (rad).
struct SideslipTrim {
  double lateral_m = 0, directional_m = 0, roll_rad = 0;
};
SideslipTrim SideslipFeedForward(const LinearModel& m, double lateral_airspeed_mps);

struct ControlOutput {
  std::array<double, 4> stick_m{};  // total stick commands dB dC dS dR (StickCommand)
  std::array<double, 4> trim_stick_m{};
  std::array<double, 4> perturbation_m{};
  std::array<bool, 4> saturated{};
  bool valid = true;
};

struct ControlState {
  std::array<double, 3> integral_m{};
};

class ControlComputer {
 public:
  // Designs the gain schedule on c.table (throws ConfigError "control.<key>"); the second form
  // uses `table` instead of c.table.
  explicit ControlComputer(const ControlConfig& c);
  ControlComputer(const ControlConfig& c, std::shared_ptr<const helicopter::StabderTable> table);
  const ControlConfig& config() const { return c_; }
  const GainSchedule& schedule() const { return schedule_; }
  const helicopter::StabderTable& table() const { return *table_; }
  Gain ScheduledGain(double airspeed_mps, double descent_rate_mps) const;
  ControlState InitialState() const { return {}; }
  ControlOutput Step(const ControlInputs& in, double time_s, double dt_s, ControlState& s) const;

 private:
  void Design();
  ControlConfig c_;
  std::shared_ptr<const helicopter::StabderTable> table_;
  GainSchedule schedule_;
};

}  // namespace avfed::models::control
