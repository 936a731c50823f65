// Estimator (NASA TM X-3491, "Estimator"). Pure model: no DDS.
//
// Model 1 "perfect": position, velocity and wind from the truth (memo default).
// Model 2 "pass_through": the outputs of the selected error models fed back: position, velocity,
//   tilts of the navigation computer; wind from the wind input (there is no wind error model).
// Model 3 "kalman": an error-state (complementary) extended Kalman filter with the navigation
//   computer (INS) as the reference; the navigator is not reset, so the filter estimates its
//   total error and subtracts it.
//   State (15): x = [eps_N eps_E eps_D, dL dlambda dZ, dL' dlambda' dZ', b_a (3, body), s_g (3, body)]
//     = the navigator's nine error states in the memo's order (tilts rad; latitude, longitude
//     errors rad, altitude error m, Z down; their rates), accelerometer biases m/s^2 and rate-gyro
//     scale-factor errors (S - 1), each a random constant.
//   Process model: x9' = F x9 + G q (navigator::NineStateMatrices at the navigator's indicated
//     position/velocity, the measured attitude, and the specific force and rates corrected by the
//     current bias and scale-factor estimates; Britting 1971 ch. 11,
//     Titterton & Weston 2004 sec. 12.3), q = [C_b^n (diag(w_meas) s_g + n_g); C_b^n (b_a + n_a)];
//     n_g, n_a white (PSDs gyro_noise_psd, accel_noise_psd), biases and scale factors with an
//     optional random walk. Phi = expm(F dt) (Eigen MatrixFunctions), Qd by the trapezoid
//     0.5 (Phi Qc Phi' + Qc) dt (Brown & Hwang, "Introduction to Random Signals and Applied
//     Kalman Filtering", 4th ed., Wiley 2012, sec. 3.9). With the seven-state navigator the
//     vertical channel (dZ, dZ') is removed (held at zero, zero variance).
//   Measurement models (scalar, sequential updates, Joseph form; Brown & Hwang sec. 4.2, 7.1):
//     true position p = p_nav - dp;  residual y = z - h(p_hat),  H = -dh/dp (central differences)
//     DME  h = slant range from the station's estimated coordinates (navaid eq. 4),
//     MLS  h = conical azimuth and elevation from the estimated azimuth antenna (eqs. 5-6),
//     RD   h = rho_master - rho_slave_i, great-circle distances (eqs. 7-8); the correlated error
//          is not a state: it is added to the white variance (a documented approximation).
//     With navaid model 2 and linearize = "nominal", h(p_hat) = z_nominal + H_nom (p_hat - p_desired)
//     (the filter linearized about the nominal path, memo "External Navaids").
//   A measurement is used once (by its last_valid_time_s / updated flag); innovations with
//   NIS = y^2 / S above the gate are rejected.
//   Consistency: NIS per update is returned; the tests check NEES over Monte Carlo seeds.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "avfed/models/navaid.hpp"
#include "avfed/models/navigator.hpp"

namespace avfed::models::estimator {

constexpr int kNx = 15;
using Vector15 = Eigen::Matrix<double, kNx, 1>;
using Matrix15 = Eigen::Matrix<double, kNx, kNx>;

enum class EstimatorModel { kPerfect = 1, kPassThrough = 2, kKalman = 3 };
enum class Linearization { kEstimate, kNominal };
// Wind estimate: "input" = the wind input (the truth wind: there is no wind error model);
// "air_data" = estimated ground velocity - C_b^n (air-data body airspeed), the wind triangle
// (falls back to the input while no air-data sample is given). Not a filter state: no other
// measurement observes it.
enum class WindSource { kInput, kAirData };

struct KalmanConfig {
  // The navigator being aided: its model (seven_state removes the vertical channel), Earth radius,
  // rate and gravity (the same values as the navigator federate's).
  navigator::NavigatorConfig navigator;
  // Initial standard deviations.
  std::array<double, 3> tilt_sigma_rad{1e-5, 1e-5, 1e-5};
  double position_sigma_m = 10.0;  // north, east, down
  double velocity_sigma_mps = 0.1;
  std::array<double, 3> accel_bias_sigma_mps2{0.003048, 0.003048, 0.003048};
  std::array<double, 3> gyro_scale_sigma{0.02, 0.02, 0.02};
  // White-noise PSDs and random walks.
  double accel_noise_psd = 1e-6;       // (m/s^2)^2 / Hz
  double gyro_noise_psd = 1e-12;       // (rad/s)^2 / Hz
  double accel_bias_walk_psd = 1e-12;  // (m/s^2)^2 / s
  double gyro_scale_walk_psd = 1e-12;  // 1 / s
  // Measurement standard deviations (default: the navaid configs' bias and noise in quadrature).
  double dme_sigma_m = -1.0;
  double mls_azimuth_sigma_rad = -1.0, mls_elevation_sigma_rad = -1.0;
  double rd_sigma_m = -1.0;
  double gate_nis = 25.0;  // reject |y| > 5 sigma
  Linearization linearize = Linearization::kEstimate;
  // The navaids whose measurements are fused (station coordinates: their estimated coordinates).
  std::vector<navaid::DmeConfig> dme;
  std::vector<navaid::MlsConfig> mls;
  std::vector<navaid::RangeDifferenceConfig> range_difference;
};

struct EstimatorConfig {
  bool enabled = true;
  double rate_hz = 0.0;
  EstimatorModel model = EstimatorModel::kPerfect;
  WindSource wind = WindSource::kInput;  // models 2 and 3 (model 1: always the input)
  KalmanConfig kalman;
};

struct Truth {
  double lat_rad = 0, lon_rad = 0, z_m = 0;
  std::array<double, 3> velocity_ned_mps{};
};

struct EstimatorInputs {
  Truth truth;                                       // model 1 (helicopter output)
  navigator::NavigatorOutput navigator;              // models 2 and 3
  std::array<double, 3> wind_ned_mps{};              // wind estimate source (truth wind: no wind error model)
  std::optional<Eigen::Vector3d> air_velocity_body;  // air-data sensor u, v, w airspeed (wind = "air_data")
  // Model 3 process model: measured attitude (direction cosines body -> NED), specific force and
  // body rates (IMU outputs).
  Eigen::Matrix3d c_b_n = Eigen::Matrix3d::Identity();
  Eigen::Vector3d specific_force_b = Eigen::Vector3d(0, 0, -9.80665);
  Eigen::Vector3d rates_b = Eigen::Vector3d::Zero();
  // Navaid samples, one per configured navaid (same order as KalmanConfig::dme / mls /
  // range_difference); empty = no sample yet.
  std::vector<std::optional<navaid::DmeOutput>> dme;
  std::vector<std::optional<navaid::MlsOutput>> mls;
  std::vector<std::optional<navaid::RangeDifferenceOutput>> range_difference;
  // Desired (nominal) position from guidance, for linearize = "nominal".
  double desired_lat_rad = 0, desired_lon_rad = 0, desired_z_m = 0;
};

struct EstimatorOutput {
  EstimatorModel model = EstimatorModel::kPerfect;
  double lat_rad = 0, lon_rad = 0, z_m = 0;
  std::array<double, 3> velocity_ned_mps{};
  std::array<double, 3> wind_ned_mps{};
  std::array<double, 3> tilt_ned_rad{};
  // Model 3: the error estimate and its covariance in the filter's units, and the covariance
  // diagonal in output units (position N E D m^2, velocity (m/s)^2, tilt, bias, scale factor).
  Vector15 error_estimate = Vector15::Zero();
  Matrix15 covariance = Matrix15::Zero();
  std::array<double, kNx> covariance_diagonal{};
  int measurements_used = 0;
  int measurements_rejected = 0;
  double nis_sum = 0.0;  // sum of y^2 / S over this call's accepted updates
};

struct EstimatorState {
  bool started = false;
  std::uint64_t step = 0;
  Vector15 x = Vector15::Zero();
  Matrix15 p = Matrix15::Zero();
  std::vector<std::array<double, navaid::kDmeMaxStations>> dme_last;  // last used time per station
  std::vector<double> mls_last;
  std::vector<std::array<double, 2>> rd_last;
};

// Position/velocity/tilt of the navigator corrected by an error estimate (memo state order).
void Correct(const navigator::NavigatorConfig& nav, const navigator::NavigatorOutput& in, const Vector15& x,
             EstimatorOutput& out);
// Transformation of the first nine states to [dp_N dp_E dp_D (m), dv_N dv_E dv_D (m/s), eps (rad)].
Eigen::Matrix<double, 9, 9> ToMetric(const navigator::NavigatorConfig& nav, const navigator::NavigatorOutput& at);

void Validate(const EstimatorConfig& c, std::string_view path = "estimator");

class Estimator {
 public:
  explicit Estimator(const EstimatorConfig& c);  // validates
  const EstimatorConfig& config() const { return c_; }
  EstimatorState InitialState() const;
  EstimatorOutput Step(const EstimatorInputs& in, double time_s, double dt_s, EstimatorState& s) const;

 private:
  EstimatorConfig c_;
  double dme_sigma_, mls_az_sigma_, mls_el_sigma_, rd_sigma_;
};

}  // namespace avfed::models::estimator
