// Kinematic equations of motion (NASA TM X-3491 eqs. 18-25): 12 states on a spherical,
// non-rotating Earth. Geographic (NED) velocity, body rates relative to inertial space,
// yaw-pitch-roll Euler angles, latitude, longitude and altitude z (positive down).
#pragma once
#include <Eigen/Dense>
#include <functional>

namespace avfed::models::helicopter {

struct KinematicState {
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  // V^n, m/s
  Eigen::Vector3d rates_body = Eigen::Vector3d::Zero();    // omega_ib in body axes (p, q, r), rad/s
  double roll = 0, pitch = 0, yaw = 0;                     // rad
  double latitude = 0, longitude = 0, altitude_down = 0;   // rad, rad, m (Z_H)
};

struct EarthModel {
  double radius_m = 6378163.1;  // memo: Re = 6378.1631 km (eq. 25 text)
  double gravity_mps2 = 9.80665;
};

// Body -> NED direction cosines for yaw-pitch-roll Euler angles.
Eigen::Matrix3d BodyToNed(double roll, double pitch, double yaw);
// Transport rate omega_en in NED for this position and velocity (memo eq. 18 Omega_en).
Eigen::Vector3d TransportRate(const KinematicState& s, const EarthModel& e);

// Time derivative of the 12 states for the body specific force and angular acceleration
// (memo eqs. 18, 20, 22-24): V' = C f + g - omega_en x V; omega' given; Euler rates from
// omega_nb = omega_ib - C^T omega_en; L' = V_N / R_H, lambda' = V_E / (R_H cos L), Z' = V_D.
KinematicState KinematicRates(const KinematicState& s, const Eigen::Vector3d& specific_force_body,
                              const Eigen::Vector3d& angular_accel_body, const EarthModel& e);

// Forces as a function of the state (evaluated at every RK4 stage).
using ForceFunction = std::function<void(const KinematicState&, Eigen::Vector3d& specific_force_body,
                                         Eigen::Vector3d& angular_accel_body)>;
// Classical fourth-order Runge-Kutta over dt.
KinematicState IntegrateRk4(const KinematicState& s, double dt, const ForceFunction& forces, const EarthModel& e);

}  // namespace avfed::models::helicopter
