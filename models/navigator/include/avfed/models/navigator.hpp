// Navigation computer (NASA TM X-3491, "Navigation Computer", eqs. (10)-(11)).
//
// Model 1 "perfect" (default): outputs = the helicopter's position, velocity, zero tilts.
// Model 3 "nine_state": local-level (north-pointing) INS error model  dx' = F dx + G q  with
//   dx = [eps_N, eps_E, eps_D, dL, dlambda, dZ, dL', dlambda', dZ']
//   (platform tilts rad; latitude, longitude errors rad, altitude error m (Z down); their rates),
//   q  = [C_b^n dw_ib^b ; C_b^n df^b]  gyro and accelerometer errors rotated body -> local level.
// Model 2 "seven_state": the same model without the vertical channel (dZ, dZ' removed and held
//   at zero: the channel is unstable without an external reference, as the memo notes).
//
// Derivation (phi-angle form, Britting, "Inertial Navigation Systems Analysis", Wiley 1971,
// ch. 11; Titterton & Weston, "Strapdown Inertial Navigation Technology", 2nd ed., IEE 2004,
// sec. 12.3.1, eqs. 12.5-12.26), with the computed platform frame p and C_n^p = I - [eps x]:
//   eps'  = -w_in x eps + dw_in - C_b^n dw_ib^b
//   dv'   =  f^n x eps + C_b^n df^b - (2 w_ie + w_en) x dv - (2 dw_ie + dw_en) x v + dg
//   w_ie  = W (cos L, 0, -sin L),  w_en = (vE/R, -vN/R, -vE tan L / R),  R = Re - Z
//   dg    = (0, 0, 2 g / R dZ)      (inverse-square gravity: the vertical-channel instability)
//   dL'   = dvN / R + vN dZ / R^2,  dl' = dvE / (R cos L) + vE sin L dL / (R cos^2 L)
//           + vE dZ / (R^2 cos L),  dZ' = dvD
// The memo's states use rate errors r = (dL', dl', dZ') = A dv + B dp instead of dv; F and G in
// the memo's states are T F_v T^-1 and T G_v with T = [[I,0,0],[0,I,0],[0,B,A]] (A, B evaluated
// at the current point). Without Earth rate and at rest the Schuler frequency is sqrt(g / R).
//
// Integration: the helicopter signals (and so F, G) and q are held constant over each step
// (zero-order hold); the step is then exact: x(t) = Phi x(t - dt) + Gamma q with
// [[Phi, Gamma], [0, I]] = expm([[F, G], [0, 0]] dt) (Van Loan, IEEE TAC 23(3), 1978), computed
// with Eigen's scaling-and-squaring Pade matrix exponential (unsupported/MatrixFunctions).
#pragma once
#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <string_view>

#include "avfed/models/sensor_errors.hpp"  // ConfigError

namespace avfed::models::navigator {

enum class NavModel { kPerfect = 1, kSevenState = 2, kNineState = 3 };

using Vector9 = Eigen::Matrix<double, 9, 1>;
using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Matrix96 = Eigen::Matrix<double, 9, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

struct NavigatorConfig {
  bool enabled = true;
  double rate_hz = 0.0;
  NavModel model = NavModel::kPerfect;
  double earth_radius_m = 6378163.1;
  // The helicopter flies over a non-rotating Earth, so the default is 0; set
  // 7.292115e-5 rad/s for a rotating-Earth INS error model.
  double earth_rate_rad_s = 0.0;
  double gravity_mps2 = 9.80665;  // g at the surface for dg = 2 g / R dZ
  // Nine initial errors (memo), default zero.
  std::array<double, 3> initial_tilt_rad{};        // eps_N, eps_E, eps_D
  std::array<double, 3> initial_position_error{};  // dL rad, dlambda rad, dZ m
  std::array<double, 3> initial_rate_error{};      // dL' rad/s, dlambda' rad/s, dZ' m/s
};

// Truth from the helicopter plus the IMU errors (measured - true, body axes). With perfect IMUs
// the wrapper leaves the errors at zero.
struct NavigatorInputs {
  double lat_rad = 0, lon_rad = 0, z_m = 0;                            // position, Z positive down
  double v_north_mps = 0, v_east_mps = 0, v_down_mps = 0;              // geographic-frame velocity
  Eigen::Matrix3d c_b_n = Eigen::Matrix3d::Identity();                 // direction cosines body -> local level
  Eigen::Vector3d specific_force_b = Eigen::Vector3d(0, 0, -9.80665);  // body specific force, m/s^2
  Eigen::Vector3d gyro_error_b = Eigen::Vector3d::Zero();              // rate-gyro error, rad/s
  Eigen::Vector3d accel_error_b = Eigen::Vector3d::Zero();             // accelerometer error, m/s^2
};

struct NavigatorOutput {
  double lat_rad = 0, lon_rad = 0, z_m = 0;
  double v_north_mps = 0, v_east_mps = 0, v_down_mps = 0;
  double tilt_north_rad = 0, tilt_east_rad = 0, tilt_down_rad = 0;
  Vector9 error = Vector9::Zero();  // the error state dx at this time (zero for perfect)
};

struct NavigatorState {
  std::uint64_t step = 0;
  Vector9 dx = Vector9::Zero();  // memo order; dZ, dZ' stay 0 for seven_state
};

// F and G of the nine-state model at one point of the trajectory (memo state order).
struct ErrorModelMatrices {
  Matrix9 F;
  Matrix96 G;
};
ErrorModelMatrices NineStateMatrices(const NavigatorConfig& c, const NavigatorInputs& in);

void Validate(const NavigatorConfig& c, std::string_view path);

class Navigator {
 public:
  explicit Navigator(const NavigatorConfig& c);  // validates (path "navigator")
  const NavigatorConfig& config() const { return c_; }
  NavigatorState InitialState() const;
  // The first call outputs the initial errors at time_s; each later call propagates the error
  // state over dt_s (the time since the previous call) with the signals of this call.
  // Zero errors leave every output bit-identical to the perfect model.
  NavigatorOutput Step(const NavigatorInputs& in, double time_s, double dt_s, NavigatorState& s) const;

 private:
  NavigatorConfig c_;
};

}  // namespace avfed::models::navigator
