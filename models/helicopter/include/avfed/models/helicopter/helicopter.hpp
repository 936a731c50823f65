// CH-47B helicopter module of NASA TM X-3491 (fig. 2): actuator and rotor section, airspeed
// perturbations (eq. 13), forces and moments from the STABDER derivatives (eqs. 14-15), the
// STABDER operating-point logic, 12-state kinematics on the spherical Earth (eqs. 18-25), the
// update outputs, and the initialization from the first waypoint (eqs. 26-27).
//
// Usage (one frame per instant, time given by the caller as seconds of an integer tick count):
//   HelicopterModel model(config, table);   // plain structs (read from the data files by
//                                           // federates/avionics/config: LoadHelicopterModel)
//   HelicopterState s = model.Initialize(ic, wind_ned_at_start, t0);
//   HelicopterOutputs y0 = model.Observe(s, inputs0, t0);          // output at t0
//   HelicopterOutputs y1 = model.Step(inputs0, t0, dt, s);         // advances to t0 + dt
#pragma once
#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "avfed/models/helicopter/actuators.hpp"
#include "avfed/models/helicopter/kinematics.hpp"
#include "avfed/models/helicopter/stabder_table.hpp"

namespace avfed::models::helicopter {

struct HelicopterConfig {
  double rate_hz = 32;                        // memo default iteration frequency
  double ixx = 0, iyy = 0, izz = 0, ixz = 0;  // kg m^2 (memo printout)
  EarthModel earth;
  ActuatorConfig actuators;
  double airspeed_window_mps = 9.6 * 1852.0 / 3600.0;  // 9.6 kt (memo STABDER)
  double descent_window_mps = 1.5;                     // memo STABDER
  double operating_point_period_s = 1;                 // memo STABDER
  bool coupled = false;                                // memo eq. 15: uncoupled blocks by default
  TableMethod table_method = TableMethod::kCubicFit;   // memo: cubic in airspeed
};

// First waypoint, its desired velocity, and the three sets of initial errors (memo "Helicopter
// initialization"). Angles in rad, distances in m, speeds in m/s.
struct InitialConditions {
  double latitude = 0, longitude = 0, altitude_down = 0;  // first waypoint (Z positive down)
  double groundspeed = 0, ground_track = 0;               // desired velocity at the first waypoint
  double altitude_rate_up = 0;                            // desired climb rate (positive up)
  // Set 1, referenced to the waypoint: along-track (along the track), cross-track (to the right),
  // altitude (added to Z, positive down).
  double along_track_error = 0, cross_track_error = 0, altitude_error = 0;
  // Set 2: groundspeed, ground track, altitude rate (positive up).
  double groundspeed_error = 0, ground_track_error = 0, altitude_rate_error = 0;
  // Set 3, body referenced: pitch, bank, heading.
  double pitch_error = 0, bank_error = 0, heading_error = 0;
};

struct HelicopterInputs {
  std::array<double, 4> stick_m{};  // total stick commands dB dC dS dR (m from mid travel)
  bool stick_valid = false;         // false: the actuators hold the current trim sticks
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();
  // Commanded airspeed and descent rate for the operating point; NaN = follow the actual values.
  double commanded_airspeed_mps = std::numeric_limits<double>::quiet_NaN();
  double commanded_descent_rate_mps = std::numeric_limits<double>::quiet_NaN();
};

struct HelicopterState {
  KinematicState kin;
  std::array<ActuatorChannelState, 4> actuators{};
  std::array<double, 4> equivalent_stick_m{};  // output of the rotor section at the last frame
  StabderPoint op;                             // current trims and derivatives
  double next_operating_point_time_s = 0;
  std::int64_t operating_point_updates = 0;
  std::int64_t frames = 0;
};

struct HelicopterOutputs {
  double time_s = 0;
  KinematicState kin;
  Eigen::Vector3d acceleration_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_accel_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d euler_rates = Eigen::Vector3d::Zero();  // roll, pitch, yaw rates
  Eigen::Matrix3d body_to_ned = Eigen::Matrix3d::Identity();
  Eigen::Vector3d airspeed_body = Eigen::Vector3d::Zero();
  double true_airspeed = 0, angle_of_attack = 0, sideslip = 0;
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();
  StabderPoint op;
  std::array<double, 4> equivalent_stick_m{}, perturbation_stick_m{};
  double groundspeed = 0, ground_track = 0, altitude_rate_up = 0;
  std::int64_t operating_point_updates = 0;
};

// A state turned NaN or infinite: names the state and the time.
class NonFiniteStateError : public std::runtime_error {
 public:
  NonFiniteStateError(const std::string& state, double t)
      : std::runtime_error("helicopter state '" + state + "' is not finite at t = " + std::to_string(t) + " s"),
        state_name(state),
        time_s(t) {}
  std::string state_name;
  double time_s;
};

class HelicopterModel {
 public:
  HelicopterModel(HelicopterConfig config, StabderTable table);

  HelicopterState Initialize(const InitialConditions& ic, const Eigen::Vector3d& wind_ned, double t0 = 0) const;
  // Advances the state from t to t + dt with the inputs held over the interval; output at t + dt.
  HelicopterOutputs Step(const HelicopterInputs& in, double t, double dt, HelicopterState& s) const;
  // Outputs for the current state (e.g. at t0), without advancing.
  HelicopterOutputs Observe(const HelicopterState& s, const HelicopterInputs& in, double t) const;

  // Perturbation specific force and angular acceleration (memo eqs. 13-14, 19-21) for a state.
  void Forces(const KinematicState& k, const HelicopterState& s, const Eigen::Vector3d& wind_ned,
              const std::array<double, 4>& perturbation_stick, Eigen::Vector3d& specific_force_body,
              Eigen::Vector3d& angular_accel_body) const;
  // Signed horizontal airspeed (negative = rearward) and descent rate relative to the air.
  static void ActualAirData(const KinematicState& k, const Eigen::Vector3d& wind_ned, double& airspeed,
                            double& descent);

  const HelicopterConfig& Config() const { return cfg_; }
  const StabderTable& Table() const { return table_; }

 private:
  void UpdateOperatingPoint(const HelicopterInputs& in, double t, HelicopterState& s) const;
  HelicopterConfig cfg_;
  StabderTable table_;
  ActuatorDiscretization disc_;
  double i1_ = 0, i2_ = 0, i3_ = 0;
};

}  // namespace avfed::models::helicopter
