// Nonlinear quasi-static tandem-rotor helicopter model (the offline model behind the STABDER
// table; docs/ch47b-data.md section 6.1). Two rotors, each with its own hub position, forward shaft tilt and
// rotation sense; numerical blade-element loads over radius and azimuth; rigid articulated blades
// whose coning and first-harmonic flapping are solved to equilibrium (harmonic balance of the exact
// rigid-blade flap equation, so hinge offset stiffness and p, q gyroscopic terms come out of the
// kinematics); uniform momentum inflow (Glauert) with an empirical vortex-ring correction and
// forward-to-aft interference; fuselage drag, Munk moments and aft-pylon fin; tandem mixing.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "avfed/fedkit/scenario.hpp"

namespace avfed::stabder {

struct RotorGeometry {
  Eigen::Vector3d hub_body_m;  // relative to the CG, body axes
  double shaft_tilt_forward_rad = 0;
  double rotation_sense = 1;  // +1 counter-clockwise seen from above, -1 clockwise
};

struct TandemParameters {
  // Vehicle
  double mass_kg = 0, ixx = 0, iyy = 0, izz = 0, ixz = 0, gravity = 0, air_density = 0, speed_of_sound = 0;
  // Rotor (both identical)
  double radius = 0, blades = 0, chord = 0, omega = 0, lift_slope = 0, zero_lift_angle = 0, cd0 = 0, cd2 = 0;
  double drag_divergence_mach = 0, drag_rise_factor = 0, twist = 0, root_cutout = 0, tip_loss = 0;
  double hinge_offset = 0, blade_mass = 0, induced_power_factor = 0;
  int azimuth_stations = 24;
  std::array<RotorGeometry, 2> rotors;  // 0 forward, 1 aft
  // Interference
  double hover_mutual_factor = 0, wake_full_factor = 0, wake_width = 0;
  // Fuselage
  double drag_area_x = 0, drag_area_y = 0, drag_area_z = 0, pitch_munk_volume = 0, pitch_moment_volume = 0;
  double yaw_munk_volume = 0, fin_area = 0, fin_lift_slope = 0, fin_x = 0, fin_z = 0;
  // Controls (stick metres -> blade radians)
  double collective_pitch_at_mid = 0, collective_gearing = 0, dcp_gearing = 0, lateral_gearing = 0;
  double directional_gearing = 0;
  // Longitudinal cyclic trim: forward disc tilt per rotor, piecewise linear in forward airspeed
  // (body x air velocity, as a pitot-driven schedule), held constant outside the breakpoints.
  std::vector<double> lct_airspeeds_mps;
  std::array<std::vector<double>, 2> lct_tilt;
  double LongitudinalCyclicTrim(int rotor, double forward_airspeed) const;

  // From the parameter file (models/helicopter/data/ch47b.toml); errors name file, line and key.
  static TandemParameters FromFile(const avfed::fedkit::Config& parameter_file);
};

// Stick positions, metres from mid travel. Positive: forward stick, up collective, right stick, right pedal.
struct Sticks {
  double longitudinal = 0, collective = 0, lateral = 0, directional = 0;
  double& operator[](int i) { return i == 0 ? longitudinal : i == 1 ? collective : i == 2 ? lateral : directional; }
  double operator[](int i) const {
    return i == 0 ? longitudinal : i == 1 ? collective : i == 2 ? lateral : directional;
  }
};

// Rotor equilibrium unknowns per rotor: coning, cosine and sine flapping (rad), induced inflow ratio.
struct RotorStates {
  std::array<std::array<double, 4>, 2> x{{{0.05, 0, 0, 0.05}, {0.05, 0, 0, 0.05}}};
};

struct RotorReport {
  double thrust_n = 0, power_w = 0, induced_velocity_mps = 0, interference_ratio = 0;
  double coning = 0, flap_cos = 0, flap_sin = 0, advance_ratio = 0, vrs_factor = 1;
  bool in_vortex_ring = false;
};

struct Loads {
  Eigen::Vector3d force_body_n = Eigen::Vector3d::Zero();    // aerodynamic, no gravity
  Eigen::Vector3d moment_body_nm = Eigen::Vector3d::Zero();  // about the CG
  std::array<RotorReport, 2> rotor;
  double flap_inflow_residual = 0;  // of the inner solve, max abs
  int inner_iterations = 0;
};

class TandemModel {
 public:
  explicit TandemModel(TandemParameters p);
  const TandemParameters& Parameters() const { return p_; }

  // Aerodynamic loads for the air-relative body velocity (m/s) and body rates (rad/s) at these
  // sticks. `guess` warm-starts the rotor equilibrium and receives the converged states.
  Loads Evaluate(const Eigen::Vector3d& air_velocity_body, const Eigen::Vector3d& rates_body, const Sticks& sticks,
                 RotorStates& guess) const;

 private:
  struct RotorInput;
  // Blade-element pass of one rotor in its own counter-clockwise shaft frame.
  void RotorPass(const RotorInput& in, const std::array<double, 4>& x, Eigen::Vector3d& force, Eigen::Vector3d& moment,
                 std::array<double, 3>& flap_residual) const;
  void Residual(const std::array<RotorInput, 2>& in, const RotorStates& s, std::array<double, 8>& r,
                Loads* loads) const;

  TandemParameters p_;
  std::array<double, 10> radial_nodes_{}, radial_weights_{}, radial_lift_{};
  std::array<double, 3> mass_nodes_{}, mass_weights_{};
  std::array<Eigen::Matrix3d, 2> body_to_shaft_;
  double flap_inertia_ = 0, mass_per_length_ = 0, disc_area_ = 0;
};

}  // namespace avfed::stabder
