// Estimator models 1-3. Model 3 (error-state Kalman filter aiding the seven-state navigator with
// DME and MLS) over Monte Carlo seeds with the memo example's sensor errors (rate-gyro scale
// factor 2 %, accelerometer bias 0.003048 m/s^2, north misalignment 1 urad) on a
// kinematic truth trajectory (straight, a 90 deg turn, straight), driving the sensor, navaid and
// navigator models of models/ exactly as the federate wrappers do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <tuple>
#include <vector>

#include "avfed/models/estimator.hpp"
#include "avfed/models/imu.hpp"
#include "avfed/models/navaid.hpp"
#include "avfed/models/navigator.hpp"
#include "avfed/base/random.hpp"
#include "avfed/model_config/estimator_config.hpp"
#include "config_text.hpp"

using namespace avfed::models;
using estimator::Estimator;
using estimator::EstimatorConfig;
using estimator::EstimatorModel;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0, kG = 9.80665, kRe = 6378163.1;
// IMU white noise added to the memo's errors (per sample at 10 Hz), so that the truth has the
// random forcing the filter's process model assumes.
constexpr double kAccelNoise = 0.002, kGyroNoise = 2e-6;
constexpr double kLat0 = 40.64 * kDeg, kLon0 = -74.067 * kDeg, kZ = -426.7, kV = 30.48;

// Kinematic truth: east for 200 s, a right turn at 1.5 deg/s to south (60 s), then south.
struct TruthPoint {
  double lat, lon, z, vn, ve, psi, psi_dot, phi;
};
std::vector<TruthPoint> Trajectory(double dt, double seconds) {
  std::vector<TruthPoint> out;
  double lat = kLat0, lon = kLon0;
  const long n = static_cast<long>(seconds / dt + 0.5);
  for (long k = 0; k <= n; ++k) {
    const double t = k * dt;
    const double rate = (t >= 200.0 && t < 260.0) ? 1.5 * kDeg : 0.0;
    const double psi = 90.0 * kDeg + 1.5 * kDeg * std::clamp(t - 200.0, 0.0, 60.0);
    TruthPoint p{lat, lon, kZ, kV * std::cos(psi), kV * std::sin(psi), psi, rate, std::atan(kV * rate / kG)};
    out.push_back(p);
    lat += p.vn * dt / (kRe - kZ);
    lon += p.ve * dt / ((kRe - kZ) * std::cos(lat));
  }
  return out;
}

Eigen::Matrix3d Cbn(double phi, double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

navaid::GeoPoint Geo(double lat_deg, double lon_deg, double h) { return {lat_deg * kDeg, lon_deg * kDeg, h}; }

navaid::DmeConfig DmeSet(double noise) {
  navaid::DmeConfig d;
  d.rate_hz = 1.0;
  for (auto [name, lat, lon] :
       {std::tuple{"JFK", 40.78, -74.00}, std::tuple{"SBJ", 40.58, -73.90}, std::tuple{"TEB", 40.50, -74.12}}) {
    navaid::DmeStation s;
    s.name = name;
    s.position = Geo(lat, lon, 5.0);
    s.estimated = s.position;
    s.noise_sigma_m = noise;
    d.stations.push_back(s);
  }
  return d;
}

navaid::MlsConfig MlsSet(double noise) {
  navaid::MlsConfig m;
  m.rate_hz = 5.0;
  // Azimuth antenna 4 km south of the end of the southbound leg, centerline north.
  m.station.azimuth_antenna = Geo(40.50, -74.00, 3.0);
  m.station.estimated_azimuth_antenna = m.station.azimuth_antenna;
  m.station.centerline_rad = 0.0;
  m.azimuth_noise_sigma_rad = noise;
  m.elevation_noise_sigma_rad = noise;
  return m;
}

navaid::RangeDifferenceConfig LoranSet() {
  navaid::RangeDifferenceConfig c;
  c.rate_hz = 1.0;
  c.model = navaid::NavaidModel::kWithNominal;
  c.master.position = Geo(41.25, -69.98, 0.0);  // Loran-C 9960 chain stations (approximate)
  c.slaves[0].position = Geo(46.81, -67.93, 0.0);
  c.slaves[1].position = Geo(41.25, -72.28, 0.0);
  c.master.estimated = c.master.position;
  c.slaves[0].estimated = c.slaves[0].position;
  c.slaves[1].estimated = c.slaves[1].position;
  c.noise_sigma_m = 15.0;
  return c;
}

struct RunResult {
  std::vector<double> nees;           // per estimator sample
  double nav_err2 = 0, est_err2 = 0;  // summed squared horizontal position errors (last half)
  long n = 0;
  double max_pos_err = 0, max_vel_err = 0;
  long used = 0;
  double nis = 0;
};

// aid: 0 = DME + MLS (model 1 navaids, linearized about the estimate); 1 = Loran range
// differences with nominal measurements (model 2) and the filter linearized about the nominal path.
RunResult Fly(std::uint64_t seed, double seconds, bool errors, double dme_noise, double mls_noise, bool use_mls = true,
              int aid = 0) {
  const double dt = 0.1;
  const auto traj = Trajectory(dt, seconds);
  imu::ImuConfig gyro = imu::DefaultImuConfig(imu::Kind::kRateGyro);
  imu::ImuConfig accel = imu::DefaultImuConfig(imu::Kind::kLinearAccel);
  if (errors) {
    gyro.errors.model = ErrorModel::kError;
    gyro.errors.scale_sigma_pct = {2, 2, 2};
    gyro.errors.noise_sigma = {kGyroNoise, kGyroNoise, kGyroNoise};
    accel.errors.model = ErrorModel::kError;
    accel.errors.bias_sigma = {0.003048, 0.003048, 0.003048};
    accel.errors.noise_sigma = {kAccelNoise, kAccelNoise, kAccelNoise};
  }
  const imu::ImuModule gm(gyro, {seed, "rate_gyro"}), am(accel, {seed, "linear_accelerometer"});
  auto gs = gm.InitialState();
  auto as = am.InitialState();
  navigator::NavigatorConfig nc;
  nc.model = navigator::NavModel::kSevenState;
  if (errors) {
    // Initial navigator errors drawn from the filter's initial covariance (a consistency test needs
    // truth distributed as P0): tilts sigma 1 urad (the memo's north misalignment as the scale),
    // position sigma 1 m, velocity sigma 0.01 m/s.
    const avfed::base::RandomStream rs(seed, "estimator_test", "initial");
    const double r = kRe - kZ, cl = std::cos(kLat0);
    nc.initial_tilt_rad = {1e-6 * rs.Gaussian(0), 1e-6 * rs.Gaussian(1), 1e-6 * rs.Gaussian(2)};
    nc.initial_position_error = {1.0 / r * rs.Gaussian(3), 1.0 / (r * cl) * rs.Gaussian(4), 0.0};
    nc.initial_rate_error = {0.01 / r * rs.Gaussian(5), 0.01 / (r * cl) * rs.Gaussian(6), 0.0};
  }
  const navigator::Navigator nav(nc);
  auto ns = nav.InitialState();
  const navaid::DmeModel dme(DmeSet(dme_noise), {seed, "dme"});
  auto ds = dme.InitialState();
  const navaid::MlsModel mls(MlsSet(mls_noise), {seed, "mls"});
  auto ms = mls.InitialState();

  EstimatorConfig ec;
  ec.model = EstimatorModel::kKalman;
  ec.kalman.navigator = nc;
  const navaid::RangeDifferenceModel loran(LoranSet(), {seed, "loran"});
  auto ls = loran.InitialState();
  if (aid == 0) {
    ec.kalman.dme = {DmeSet(dme_noise)};
    if (use_mls) ec.kalman.mls = {MlsSet(mls_noise)};
  } else {
    ec.kalman.range_difference = {LoranSet()};
    ec.kalman.linearize = estimator::Linearization::kNominal;
  }
  ec.kalman.tilt_sigma_rad = {1e-6, 1e-6, 1e-6};
  ec.kalman.position_sigma_m = 1.0;
  ec.kalman.velocity_sigma_mps = 0.01;
  // White IMU noise of the truth sampled at dt: PSD = sigma^2 dt (Brown & Hwang sec. 3.9). The
  // bias random walk covers the second-order (bias estimate error x tilt) term that the
  // linearized error model leaves out: ~1e-4 m/s^2 after the 2 % scale factor's 30 mrad heading
  // error in the 90 deg turn.
  ec.kalman.accel_noise_psd = kAccelNoise * kAccelNoise * dt;
  ec.kalman.gyro_noise_psd = kGyroNoise * kGyroNoise * dt;
  ec.kalman.accel_bias_walk_psd = 3e-11;
  const Estimator est(ec);
  auto es = est.InitialState();

  RunResult r;
  std::optional<navaid::DmeOutput> dme_out;
  std::optional<navaid::MlsOutput> mls_out;
  for (std::size_t k = 0; k < traj.size(); ++k) {
    const double t = static_cast<double>(k) * dt;  // time from the integer tick count
    const TruthPoint& p = traj[k];
    const Eigen::Matrix3d cbn = Cbn(p.phi, 0.0, p.psi);
    const Eigen::Vector3d w_b = cbn.transpose() * Eigen::Vector3d(0, 0, p.psi_dot);
    const Eigen::Vector3d a_n(-p.psi_dot * p.ve, p.psi_dot * p.vn, 0.0);
    const Eigen::Vector3d f_b = cbn.transpose() * (a_n - Eigen::Vector3d(0, 0, kG));
    const auto gout = gm.Step({{w_b.x(), w_b.y(), w_b.z()}}, t, dt, gs);
    const auto aout = am.Step({{f_b.x(), f_b.y(), f_b.z()}}, t, dt, as);
    const Eigen::Vector3d w_m(gout.measured[0], gout.measured[1], gout.measured[2]);
    const Eigen::Vector3d f_m(aout.measured[0], aout.measured[1], aout.measured[2]);
    navigator::NavigatorInputs ni;
    ni.lat_rad = p.lat;
    ni.lon_rad = p.lon;
    ni.z_m = p.z;
    ni.v_north_mps = p.vn;
    ni.v_east_mps = p.ve;
    ni.c_b_n = cbn;
    ni.specific_force_b = f_b;
    ni.gyro_error_b = w_m - w_b;
    ni.accel_error_b = f_m - f_b;
    const auto no = nav.Step(ni, t, k == 0 ? 0.0 : dt, ns);
    navaid::NavaidInputs na{p.lat, p.lon, p.z, p.lat, p.lon, p.z};
    if (k % 10 == 0) dme_out = dme.Step(na, t, 1.0, ds);
    if (k % 2 == 0) mls_out = mls.Step(na, t, 0.2, ms);
    std::optional<navaid::RangeDifferenceOutput> rd_out;
    if (aid == 1 && k % 10 == 0) rd_out = loran.Step(na, t, 1.0, ls);
    estimator::EstimatorInputs ei;
    ei.navigator = no;
    ei.c_b_n = cbn;
    ei.specific_force_b = f_m;
    ei.rates_b = w_m;
    if (aid == 0) {
      ei.dme = {dme_out};
      if (use_mls) ei.mls = {mls_out};
    } else {
      ei.range_difference = {rd_out};
      // Desired position: the nominal path (here the truth plus a 50 m offset, as guidance would
      // command a nearby nominal point).
      ei.desired_lat_rad = p.lat + 50.0 / kRe;
      ei.desired_lon_rad = p.lon;
      ei.desired_z_m = p.z;
    }
    const auto eo = est.Step(ei, t, k == 0 ? 0.0 : dt, es);
    r.used += eo.measurements_used;
    r.nis += eo.nis_sum;
    // NEES over the seven navigator states of the seven-state model (dZ, dZ' are held at zero).
    const int idx[7] = {0, 1, 2, 3, 4, 6, 7};
    Eigen::Matrix<double, 7, 1> e;
    Eigen::Matrix<double, 7, 7> pp;
    for (int i = 0; i < 7; ++i) {
      e(i) = no.error(idx[i]) - eo.error_estimate(idx[i]);
      for (int j = 0; j < 7; ++j) pp(i, j) = eo.covariance(idx[i], idx[j]);
    }
    const Eigen::Matrix<double, 7, 1> sd = pp.diagonal().cwiseSqrt();
    const Eigen::Matrix<double, 7, 1> en = e.cwiseQuotient(sd);
    const Eigen::Matrix<double, 7, 7> pn = sd.cwiseInverse().asDiagonal() * pp * sd.cwiseInverse().asDiagonal();
    r.nees.push_back(en.dot(pn.ldlt().solve(en)));
    if (std::getenv("AVFED_NEES_STATES") && k % 1000 == 0) {
      std::printf("t %5.0f e/sd:", t);
      for (int i = 0; i < 7; ++i) std::printf(" %8.2f", en(i));
      std::printf("  sd:");
      for (int i = 0; i < 7; ++i) std::printf(" %9.2e", sd(i));
      std::printf("\n");
    }
    const double cl = std::cos(p.lat);
    const double nav_n = (no.lat_rad - p.lat) * kRe, nav_e = (no.lon_rad - p.lon) * kRe * cl;
    const double est_n = (eo.lat_rad - p.lat) * kRe, est_e = (eo.lon_rad - p.lon) * kRe * cl;
    if (t >= seconds / 2) {
      r.nav_err2 += nav_n * nav_n + nav_e * nav_e;
      r.est_err2 += est_n * est_n + est_e * est_e;
      ++r.n;
    }
    r.max_pos_err = std::max(r.max_pos_err, std::hypot(est_n, est_e) + std::fabs(eo.z_m - p.z));
    r.max_vel_err =
        std::max(r.max_vel_err, std::fabs(eo.velocity_ned_mps[0] - p.vn) + std::fabs(eo.velocity_ned_mps[1] - p.ve) +
                                    std::fabs(eo.velocity_ned_mps[2]));
  }
  return r;
}

// Wilson-Hilferty approximation of the chi-square quantile (Johnson, Kotz & Balakrishnan,
// "Continuous Univariate Distributions", vol. 1, 2nd ed., 1994, eq. 18.24).
double ChiSquareQuantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3);
}
}  // namespace

TEST(Estimator, PerfectInputsEqualTruthForEveryModel) {
  // Model 3 with error-free IMU, navigator and navaids: every residual is zero.
  const RunResult r = Fly(7, 120.0, false, 0.0, 0.0);
  EXPECT_GT(r.used, 100);
  EXPECT_LT(r.max_pos_err, 1e-6);
  EXPECT_LT(r.max_vel_err, 1e-9);
  // Models 1 and 2.
  estimator::EstimatorInputs in;
  in.truth = {0.7, -1.3, -400.0, {10.0, 20.0, -1.0}};
  in.navigator.lat_rad = 0.7001;
  in.navigator.v_east_mps = 3.0;
  in.navigator.tilt_north_rad = 1e-6;
  in.wind_ned_mps = {1.0, 2.0, 0.0};
  EstimatorConfig c1;
  const Estimator e1(c1);
  auto s1 = e1.InitialState();
  const auto o1 = e1.Step(in, 0.0, 0.0, s1);
  EXPECT_EQ(o1.lat_rad, 0.7);
  EXPECT_EQ(o1.z_m, -400.0);
  EXPECT_EQ(o1.velocity_ned_mps[1], 20.0);
  EXPECT_EQ(o1.wind_ned_mps[1], 2.0);
  EstimatorConfig c2;
  c2.model = EstimatorModel::kPassThrough;
  const Estimator e2(c2);
  auto s2 = e2.InitialState();
  const auto o2 = e2.Step(in, 0.0, 0.0, s2);
  EXPECT_EQ(o2.lat_rad, 0.7001);
  EXPECT_EQ(o2.velocity_ned_mps[1], 3.0);
  EXPECT_EQ(o2.tilt_ned_rad[0], 1e-6);
  // Wind from the air data (wind triangle): ground velocity (0, 3, 0), heading east, body airspeed
  // (5, 0, 0) -> wind (0, -2, 0).
  EstimatorConfig c3 = c2;
  c3.wind = estimator::WindSource::kAirData;
  const Estimator e3(c3);
  auto s3 = e3.InitialState();
  in.c_b_n = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  in.air_velocity_body = Eigen::Vector3d(5.0, 0.0, 0.0);
  const auto o3 = e3.Step(in, 0.0, 0.0, s3);
  EXPECT_NEAR(o3.wind_ned_mps[0], 0.0, 1e-12);
  EXPECT_NEAR(o3.wind_ned_mps[1], -2.0, 1e-12);
}

TEST(Estimator, MonteCarloNeesConsistentAndBeatsTheNavigator) {
  constexpr int kRuns = 16;
  constexpr double kSeconds = 600.0;
  std::vector<double> mean;
  double nav2 = 0, est2 = 0, nis = 0;
  long n = 0, updates = 0;
  for (int run = 0; run < kRuns; ++run) {
    const RunResult r = Fly(1000 + static_cast<std::uint64_t>(run), kSeconds, true, 30.0, 3e-4);
    if (mean.empty()) mean.assign(r.nees.size(), 0.0);
    if (std::getenv("AVFED_NEES_TRACE"))
      std::printf("run %d NEES at 300 s %.2f, at the end %.2f\n", run, r.nees[3000], r.nees.back());
    for (std::size_t k = 0; k < r.nees.size(); ++k) mean[k] += r.nees[k] / kRuns;
    nav2 += r.nav_err2;
    nis += r.nis;
    updates += r.used;
    est2 += r.est_err2;
    n += r.n;
  }
  // Two-sided 95 % bounds of the run-averaged NEES (kRuns x 7 degrees of freedom).
  const double dof = 7.0 * kRuns;
  const double lo = ChiSquareQuantile(dof, -1.959964) / kRuns, hi = ChiSquareQuantile(dof, 1.959964) / kRuns;
  long inside = 0, count = 0;
  double avg = 0;
  for (std::size_t k = 10; k < mean.size(); ++k) {  // from the first DME fix on
    inside += (mean[k] >= lo && mean[k] <= hi);
    avg += mean[k];
    ++count;
  }
  avg /= static_cast<double>(count);
  if (std::getenv("AVFED_NEES_TRACE"))
    for (std::size_t k = 0; k < mean.size(); k += 100) std::printf("t %6.1f  mean NEES %.3f\n", k * 0.1, mean[k]);
  const double nav_rms = std::sqrt(nav2 / n), est_rms = std::sqrt(est2 / n);
  std::printf("NEES (7 dof, %d runs): time-average %.3f, 95%% bounds [%.3f, %.3f], %.1f%% of samples inside\n", kRuns,
              avg, lo, hi, 100.0 * inside / count);
  std::printf("horizontal position RMS over 300-600 s: navigator %.1f m, estimator %.2f m, factor %.1f\n", nav_rms,
              est_rms, nav_rms / est_rms);
  const double mean_nis = nis / static_cast<double>(updates);
  std::printf("NIS: mean %.3f over %ld scalar updates (expected 1)\n", mean_nis, updates);
  EXPECT_NEAR(mean_nis, 1.0, 0.1);
  EXPECT_GT(avg, lo);
  EXPECT_LT(avg, hi);
  EXPECT_GE(static_cast<double>(inside) / count, 0.90);
  EXPECT_GE(nav_rms / est_rms, 10.0);
}

TEST(Estimator, LoranWithNominalMeasurementsBeatsTheNavigator) {
  const RunResult r = Fly(77, 600.0, true, 30.0, 3e-4, false, 1);
  const double nav = std::sqrt(r.nav_err2 / r.n), est = std::sqrt(r.est_err2 / r.n);
  std::printf("Loran (nominal linearization): navigator %.1f m, estimator %.2f m, NIS mean %.3f\n", nav, est,
              r.nis / static_cast<double>(r.used));
  EXPECT_GT(r.used, 1000);
  EXPECT_GE(nav / est, 10.0);
}

TEST(Estimator, BadInputNamesTheKey) {
  auto expect_key = [](const std::string& text, const std::string& key) {
    try {
      (void)avfed::test::ReadChecked(text, "estimator", [](const avfed::fedkit::Config& c) {
        return avfed::model_config::ReadEstimatorConfig(c, {}, {});
      });
      ADD_FAILURE() << key;
    } catch (const avfed::fedkit::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_key("[estimator]\nmodel='particle'\n", "estimator.model");
  expect_key("[estimator]\nmodel='kalman'\n", "estimator.kalman");  // nothing to aid, nothing to fuse
  expect_key("[estimator]\nmodel='kalman'\n[estimator.kalman]\nlinearize='x'\n", "estimator.kalman.linearize");
  expect_key("[estimator]\nmodle='kalman'\n", "estimator.modle");
  expect_key("[estimator]\nwind='sonar'\n", "estimator.wind");
}
