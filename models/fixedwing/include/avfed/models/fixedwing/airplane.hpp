// A table-driven fixed-wing airplane after Whirlwind Report R-64 (Revision 1, April 1946),
// Appendix A of MIT Project Whirlwind Summary Report No. 1:
//   eqs. 1-6    body-axis rigid-body equations (principal axes, inertia coefficients a, b, c),
//   eqs. 7-12   wind axes (V, alpha, sideslip) and Euler angles relating body and earth axes,
//   eqs. 13-18  wind-axis lift, drag and side force composed along the body axes, plus thrust,
//   eqs. 19-21  moments with rotary derivatives, c.g. offset, structural deflection, propeller
//               gyroscopic and unsymmetrical-thrust terms, ground reactions and braking,
//   eqs. 22-25, 40-48  hinge moments and the stick, wheel and pedal forces,
//   eqs. 26-39  coefficient functions (coefficients.hpp), 4.4 stall, 4.312 ground reactions,
//   eqs. 57-79  engines, simplified as the report allows (thrust for the commanded power),
//   eqs. 49-56, 80-90  instruments and miscellaneous (Mach, density, I.A.S., thrust coefficients).
// SI units throughout (m, kg, N, s, rad). Flat, non-rotating earth (the report's earth axes),
// standard atmosphere (Report 62 = the ICAO/ISA troposphere here).
//
// Usage:
//   AirplaneModel model(config);                       // config from the data reader
//   State s = model.Trim({.airspeed_mps = 60, .altitude_m = 1000}).state;
//   Outputs y = model.Observe(s, inputs);              // outputs for the state, no advance
//   y = model.Step(inputs, dt, s);                     // fixed-step RK4 from t to t + dt
#pragma once
#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "avfed/models/fixedwing/coefficients.hpp"

namespace avfed::models::fixedwing {

inline constexpr int kMaxEngines = 4;  // the report's four engines T1 ... T4

struct EngineConfig {
  double lateral_position_m = 0;  // y_1, y_2: + = right of the plane of symmetry
  double max_power_w = 0;         // brake power at full throttle, sea level
  double propeller_rps = 0;       // constant-speed propeller: n, rev/s
  double propeller_diameter_m = 0;
  // C_T / C_P as a function of J (eqs. 74-79 with PHP = BHP: T = BHP (C_T / C_P) / (n D)).
  Table1D thrust_per_power;
  double propeller_angular_momentum = 0;  // I_p Omega, kg m^2/s, + = clockwise seen from behind
  // Per-engine K constants: side force K8/K9, rudder side-force factor K12/K13, pitching moment
  // K15/K16, rolling moment K28 + K29 beta (... K34 + K35 beta), yaw damping K38.
  double side_force = 0, rudder_side_force = 0, pitching_moment = 0;
  double rolling_moment = 0, rolling_moment_sideslip = 0, yaw_damping = 0;
};

struct GearConfig {
  // Main-wheel contact point from the c.g. in body axes (report Fig. 4: H' - H, D' - D).
  double main_x_m = 0;             // + = ahead of the c.g.
  double main_z_m = 1;             // + = below the c.g.
  double tread_m = 3;              // G'
  double rolling_friction = 0.02;  // mu (control engineer's dial 13)
  double brake_friction = 0.3;     // K_a: added friction coefficient per unit brake pressure
  double pitch_min_rad = 0;        // nose- or tail-wheel stops on the ground (assumption e:
  double pitch_max_rad = 0.2;      // they carry no weight, they only bound the attitude)
  double ground_yaw_damping = 0;   // N m s of yaw per rad/s from the tyres (0 = none)
};

struct StallConfig {
  double lift_drop = 0.3;              // C_L drop-off at the stall (4.4 item 2)
  double aileron_effectiveness = 0.5;  // aileron rolling moment factor while stalled (item 3)
  double pitch_increment = -0.05;      // sudden C_m (item 4)
  double yaw_increment = 0.01;         // sudden C_n, sign taken from the sideslip at the stall
  double increment_duration_s = 1.0;   // how long the item-4 increments are applied
  double warning_margin_rad = 0.0698;  // buffet starts this far below the stall angle (4 deg)
};

// Cockpit-control gearing: surface rad per m of control travel at the hand or foot. Force =
// -sum(H gearing): positive when the pilot pushes toward positive deflection.
struct ControlFeelConfig {
  double elevator_area_chord_m3 = 0;  // S_e c_e: K_HE = C_h S_e c_e (the report's "modulus", ft^3)
  double rudder_area_chord_m3 = 0;
  double aileron_area_chord_m3 = 0;  // each aileron
  double elevator_gearing = 0, rudder_gearing = 0, aileron_gearing = 0;
};

struct Config {
  std::string name;
  double mass_kg = 0;
  double wing_area_m2 = 0, span_m = 0, chord_m = 0;               // s, b, c (mean aerodynamic chord)
  double ixx = 0, iyy = 0, izz = 0;                               // kg m^2 (a m b^2, b m b^2, c m b^2)
  Eigen::Vector3d cg_from_reference_m = Eigen::Vector3d::Zero();  // H, G, D of Fig. 3 (x fwd, y right, z down)
  double field_elevation_m = 0;
  double gravity_mps2 = 9.80665;
  std::vector<EngineConfig> engines;
  GearConfig gear;
  StallConfig stall;
  ControlFeelConfig feel;
  AeroData aero;
  ManualSettings manual{};
  // Throws std::invalid_argument naming the field for a config that cannot fly (mass <= 0, ...),
  // TableError for a bad table.
  void Validate() const;
};

// Pilot and engineer controls for one instant (held over a step).
struct Inputs {
  double elevator = 0, rudder = 0;             // rad, + = trailing edge down / left (nose-left yaw)
  double aileron_left = 0, aileron_right = 0;  // rad, + = right roll (left down, right up)
  double elevator_tab = 0, rudder_tab = 0, aileron_left_tab = 0, aileron_right_tab = 0;
  double flap = 0;                                     // rad
  double gear = 1;                                     // fraction down (L_G)
  std::array<double, kMaxEngines> throttle{};          // power fraction 0..1 per engine (0 = failed)
  double brake_left = 0, brake_right = 0;              // fraction of full pressure (BP_L, BP_R)
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();  // air-mass velocity, m/s

  // Roll command = the mean aileron deflection da (the usual derivative convention, C_l = C_lda da);
  // the report's total aileron angle dA = dA_L + dA_R is then 2 da.
  void SetAileron(double roll_command) { aileron_left = aileron_right = roll_command; }
  void SetThrottle(double fraction) { throttle.fill(fraction); }
};

using ClampCounts = std::array<std::int64_t, kTableCount + kMaxEngines>;

struct State {
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();  // u, v, w relative to the earth
  Eigen::Vector3d rates_body = Eigen::Vector3d::Zero();     // p, q, r
  double roll = 0, pitch = 0, yaw = 0;                      // phi, theta, psi
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();   // c.g.; down is relative to the field
  bool on_ground = false;  // 4.312: ground terms cut in; cut out above zero wheel height
  bool stalled = false;    // 4.4: C_L held at the dropped value until alpha decreases
  double stall_lift_coefficient = 0;
  double stall_increment_left_s = 0;
  double stall_yaw_sign = 1;
  double time_s = 0;
  std::int64_t steps = 0;
  std::int64_t stalls = 0;
  double last_touchdown_sink_rate = 0;
  ClampCounts clamped{};  // out-of-range lookups per table (counted once per step)
};

struct Outputs {
  double time_s = 0;
  bool on_ground = false;
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  double altitude_m = 0;      // c.g. above the field
  double wheel_height_m = 0;  // main-wheel contact above the field
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d rates_body = Eigen::Vector3d::Zero();
  double roll = 0, pitch = 0, yaw = 0;
  Eigen::Vector3d euler_rates = Eigen::Vector3d::Zero();        // eqs. 10-12
  Eigen::Vector3d acceleration_body = Eigen::Vector3d::Zero();  // du/dt, dv/dt, dw/dt
  Eigen::Vector3d angular_accel_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_body = Eigen::Vector3d::Zero();  // a_x, a_y, a_z (accelerometer)
  double load_factor = 0;                                         // -a_z / g
  double true_airspeed = 0, indicated_airspeed = 0, mach = 0;     // eqs. 7, 82b, 80
  double alpha = 0, beta = 0, alpha_rate = 0, density = 0, dynamic_pressure = 0;
  double rate_of_climb = 0;  // eq. 50
  double ball_angle = 0;     // eq. 55: atan(a_y / a_z)
  double lift_coefficient = 0, drag_coefficient = 0, side_force_coefficient = 0;
  double rolling_moment_coefficient = 0, pitching_moment_coefficient = 0, yawing_moment_coefficient = 0;
  double thrust_coefficient = 0;  // eq. 88
  std::array<double, kMaxEngines> thrust_n{};
  double thrust_total_n = 0;  // eq. 90
  bool stalled = false, stall_warning = false;
  double buffet = 0;  // stall-warning intensity 0..1 (4.4: control buffeting)
  double stall_angle = 0;
  double elevator_hinge_moment = 0, rudder_hinge_moment = 0;  // eqs. 22-25, N m
  double aileron_left_hinge_moment = 0, aileron_right_hinge_moment = 0;
  double column_force_n = 0, wheel_force_n = 0, pedal_force_n = 0;  // F_S, F_W, F_R
  double normal_force_n = 0, friction_force_n = 0;                  // ground reactions
  std::int64_t clamped_lookups = 0;                                 // tables clamped at this instant
};

// A state turned NaN or infinite: names the state and the time.
class NonFiniteStateError : public std::runtime_error {
 public:
  NonFiniteStateError(const std::string& state, double t)
      : std::runtime_error("airplane state '" + state + "' is not finite at t = " + std::to_string(t) + " s"),
        state_name(state),
        time_s(t) {}
  std::string state_name;
  double time_s;
};

// The 12 continuous states in one vector: u v w p q r phi theta psi north east down.
using StateVector = Eigen::Matrix<double, 12, 1>;

struct TrimRequest {
  double airspeed_mps = 0;
  double altitude_m = 1000;    // c.g. above the field
  double flight_path_rad = 0;  // gamma, + = climb
  double bank_rad = 0;         // coordinated (ball-centred) turn when non-zero
  double heading_rad = 0;
  double flap = 0, gear = 0;
  // Throttle free (false: the throttle below is held and the flight path is solved for).
  bool solve_throttle = true;
  double throttle = 0.5;
};

struct TrimResult {
  State state;
  Inputs inputs;
  double residual = 0;  // max |acceleration| component at the solution (m/s^2, rad/s^2)
  int iterations = 0;
  double flight_path_rad = 0;
};

class AirplaneModel {
 public:
  explicit AirplaneModel(Config config);

  // Advances s by dt (fourth-order Runge-Kutta, inputs held), then applies the discrete events
  // at t + dt (ground contact and lift-off, stall entry and recovery); returns the outputs there.
  // Throws NonFiniteStateError if a state turns NaN or infinite.
  Outputs Step(const Inputs& in, double dt, State& s) const;
  Outputs Observe(const State& s, const Inputs& in) const;
  // Time derivative of the 12 continuous states (air or ground equations by s.on_ground).
  StateVector Derivative(const State& s, const Inputs& in) const;
  static StateVector Pack(const State& s);
  static void Unpack(const StateVector& x, State& s);

  // Steady flight: solves alpha, beta, elevator, ailerons, rudder, throttle (or flight path) and
  // the turn rate so that the six accelerations vanish (and the ball is centred in a turn).
  // Throws std::runtime_error if Newton does not converge (residual named).
  TrimResult Trim(const TrimRequest& request) const;
  // Airplane at rest on the field at the pitch stop that carries it, heading given.
  State OnGround(double heading_rad, const Inputs& in) const;

  const Config& config() const { return cfg_; }
  // Names of the clamp counters (table names, then "engine<i>.thrust_per_power").
  static std::string ClampCounterName(int index);
  // "lift_basic 12, side_sideslip 3" for the non-zero counters ("" if none): the text of the
  // counted warning a wrapper prints.
  static std::string ClampSummary(const ClampCounts& counts);

 private:
  struct Evaluation;
  void Evaluate(const State& s, const Inputs& in, bool with_hinges, Evaluation& e, ClampCounts* counts) const;
  Outputs MakeOutputs(const State& s, const Inputs& in, const Evaluation& e) const;
  void ApplyEvents(const Inputs& in, State& s) const;     // ground contact and lift-off
  bool UpdateStall(const Evaluation& e, State& s) const;  // true if the stall state changed
  void ProjectGround(State& s) const;
  Config cfg_;
};

// Standard atmosphere (troposphere, and isothermal above 11 km): density, speed of sound.
struct Atmosphere {
  double density = 0, speed_of_sound = 0, pressure = 0, temperature = 0;
};
Atmosphere StandardAtmosphere(double altitude_m);

}  // namespace avfed::models::fixedwing
