#include "avfed/models/estimator.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "avfed/models/navaid_geometry.hpp"

namespace avfed::models::estimator {
namespace {

using navaid::GeoPoint;
using Row15 = Eigen::Matrix<double, 1, kNx>;

struct RateMap {
  double r;
  Eigen::Matrix3d a, b;
};
// r = A dv + B dp at the navigator's indicated point (navigator.hpp derivation).
RateMap Rates(const navigator::NavigatorConfig& nav, const navigator::NavigatorOutput& at) {
  RateMap m;
  m.r = nav.earth_radius_m - at.z_m;
  const double cl = std::cos(at.lat_rad), sl = std::sin(at.lat_rad);
  m.a = Eigen::Vector3d(1.0 / m.r, 1.0 / (m.r * cl), 1.0).asDiagonal();
  m.b.setZero();
  m.b(0, 2) = at.v_north_mps / (m.r * m.r);
  m.b(1, 0) = at.v_east_mps * sl / (m.r * cl * cl);
  m.b(1, 2) = at.v_east_mps / (m.r * m.r * cl);
  return m;
}

bool SevenState(const KalmanConfig& k) { return k.navigator.model == navigator::NavModel::kSevenState; }

double Quadrature(double a, double b) { return std::sqrt(a * a + b * b); }

}  // namespace

Eigen::Matrix<double, 9, 9> ToMetric(const navigator::NavigatorConfig& nav, const navigator::NavigatorOutput& at) {
  const RateMap m = Rates(nav, at);
  const Eigen::Matrix3d ai = m.a.inverse();
  const double cl = std::cos(at.lat_rad);
  Eigen::Matrix<double, 9, 9> j = Eigen::Matrix<double, 9, 9>::Zero();
  j(0, 3) = m.r;
  j(1, 4) = m.r * cl;
  j(2, 5) = 1.0;
  j.block<3, 3>(3, 6) = ai;
  j.block<3, 3>(3, 3) = -ai * m.b;
  j.block<3, 3>(6, 0) = Eigen::Matrix3d::Identity();
  return j;
}

void Correct(const navigator::NavigatorConfig& nav, const navigator::NavigatorOutput& in, const Vector15& x,
             EstimatorOutput& out) {
  const RateMap m = Rates(nav, in);
  const Eigen::Vector3d dp = x.segment<3>(3), r = x.segment<3>(6);
  const Eigen::Vector3d dv = m.a.inverse() * (r - m.b * dp);
  out.lat_rad = in.lat_rad - dp(0);
  out.lon_rad = in.lon_rad - dp(1);
  out.z_m = in.z_m - dp(2);
  out.velocity_ned_mps = {in.v_north_mps - dv(0), in.v_east_mps - dv(1), in.v_down_mps - dv(2)};
  out.tilt_ned_rad = {in.tilt_north_rad - x(0), in.tilt_east_rad - x(1), in.tilt_down_rad - x(2)};
}

void Validate(const EstimatorConfig& c, std::string_view path) {
  const KalmanConfig& k = c.kalman;
  const std::string kp = std::string(path) + ".kalman";
  if (!(c.rate_hz >= 0.0)) ConfigFail(path, "rate_hz", "must be >= 0");
  if (c.model != EstimatorModel::kKalman) return;
  if (k.navigator.model == navigator::NavModel::kPerfect && k.dme.empty() && k.mls.empty() &&
      k.range_difference.empty())
    ConfigFail(kp, "navaids", "the Kalman filter needs a navigator error model or at least one navaid");
  for (double v : {k.position_sigma_m, k.velocity_sigma_mps, k.accel_noise_psd, k.gyro_noise_psd, k.accel_bias_walk_psd,
                   k.gyro_scale_walk_psd})
    if (!(v >= 0.0)) ConfigFail(kp, "position_sigma_m", "sigmas and PSDs must be >= 0");
  if (!(k.gate_nis > 0.0)) ConfigFail(kp, "gate_nis", "must be > 0");
}

Estimator::Estimator(const EstimatorConfig& c) : c_(c) {
  Validate(c_);
  const KalmanConfig& k = c_.kalman;
  auto pick = [](double given, double derived) { return given > 0.0 ? given : std::max(derived, 1e-9); };
  double dme = 0.0, az = 0.0, el = 0.0, rd = 0.0;
  for (const auto& d : k.dme)
    for (const auto& st : d.stations) dme = std::max(dme, Quadrature(st.bias_sigma_m, st.noise_sigma_m));
  for (const auto& m : k.mls) {
    az = std::max(az, Quadrature(m.azimuth_bias_sigma_rad, m.azimuth_noise_sigma_rad));
    el = std::max(el, Quadrature(m.elevation_bias_sigma_rad, m.elevation_noise_sigma_rad));
  }
  for (const auto& r : k.range_difference) rd = std::max(rd, Quadrature(r.noise_sigma_m, r.correlated_sigma_m));
  dme_sigma_ = pick(k.dme_sigma_m, dme > 0.0 ? dme : 1.0);
  mls_az_sigma_ = pick(k.mls_azimuth_sigma_rad, az > 0.0 ? az : 1e-4);
  mls_el_sigma_ = pick(k.mls_elevation_sigma_rad, el > 0.0 ? el : 1e-4);
  rd_sigma_ = pick(k.rd_sigma_m, rd > 0.0 ? rd : 1.0);
}

EstimatorState Estimator::InitialState() const {
  EstimatorState s;
  const KalmanConfig& k = c_.kalman;
  s.dme_last.assign(k.dme.size(), {});
  for (auto& a : s.dme_last) a.fill(-1.0);
  s.mls_last.assign(k.mls.size(), -1.0);
  s.rd_last.assign(k.range_difference.size(), {-1.0, -1.0});
  return s;
}

EstimatorOutput Estimator::Step(const EstimatorInputs& in, double time_s, double dt_s, EstimatorState& s) const {
  EstimatorOutput o;
  o.model = c_.model;
  o.wind_ned_mps = in.wind_ned_mps;
  ++s.step;
  if (c_.model == EstimatorModel::kPerfect) {
    o.lat_rad = in.truth.lat_rad;
    o.lon_rad = in.truth.lon_rad;
    o.z_m = in.truth.z_m;
    o.velocity_ned_mps = in.truth.velocity_ned_mps;
    return o;
  }
  const navigator::NavigatorOutput& nav = in.navigator;
  auto air_data_wind = [&](EstimatorOutput& out) {
    if (c_.wind != WindSource::kAirData || !in.air_velocity_body) return;
    const Eigen::Vector3d air_n = in.c_b_n * *in.air_velocity_body;
    out.wind_ned_mps = {out.velocity_ned_mps[0] - air_n.x(), out.velocity_ned_mps[1] - air_n.y(),
                        out.velocity_ned_mps[2] - air_n.z()};
  };
  if (c_.model == EstimatorModel::kPassThrough) {
    Correct(c_.kalman.navigator, nav, Vector15::Zero(), o);
    air_data_wind(o);
    return o;
  }

  const KalmanConfig& k = c_.kalman;
  const bool seven = SevenState(k);
  const bool perfect_nav = k.navigator.model == navigator::NavModel::kPerfect;
  if (!s.started) {
    s.started = true;
    s.x.setZero();
    Vector15 sd = Vector15::Zero();
    if (!perfect_nav) {
      const double r = k.navigator.earth_radius_m - nav.z_m, cl = std::cos(nav.lat_rad);
      for (int i = 0; i < 3; ++i) sd(i) = k.tilt_sigma_rad[i];
      sd(3) = k.position_sigma_m / r;
      sd(4) = k.position_sigma_m / (r * cl);
      sd(5) = k.position_sigma_m;
      sd(6) = k.velocity_sigma_mps / r;
      sd(7) = k.velocity_sigma_mps / (r * cl);
      sd(8) = k.velocity_sigma_mps;
      for (int i = 0; i < 3; ++i) {
        sd(9 + i) = k.accel_bias_sigma_mps2[i];
        sd(12 + i) = k.gyro_scale_sigma[i];
      }
      if (seven) sd(5) = sd(8) = 0.0;
    }
    s.p = sd.cwiseAbs2().asDiagonal();
  } else if (dt_s > 0.0 && !perfect_nav) {
    // Prediction over dt with the signals of this call (zero-order hold, as the navigator).
    navigator::NavigatorInputs ni;
    ni.lat_rad = nav.lat_rad;
    ni.lon_rad = nav.lon_rad;
    ni.z_m = nav.z_m;
    ni.v_north_mps = nav.v_north_mps;
    ni.v_east_mps = nav.v_east_mps;
    ni.v_down_mps = nav.v_down_mps;
    ni.c_b_n = in.c_b_n;
    // The IMU signals corrected by the current bias and scale-factor estimates: F contains
    // f^n x eps, so an uncorrected bias would leave a (bias x tilt) term out of the model.
    const Eigen::Vector3d f_corr = in.specific_force_b - s.x.segment<3>(9);
    const Eigen::Vector3d w_corr = in.rates_b.cwiseQuotient((Eigen::Vector3d::Ones() + s.x.segment<3>(12)));
    ni.specific_force_b = f_corr;
    const navigator::ErrorModelMatrices em = navigator::NineStateMatrices(k.navigator, ni);
    Matrix15 f = Matrix15::Zero();
    f.block<9, 9>(0, 0) = em.F;
    f.block<9, 3>(0, 9) = em.G.block<9, 3>(0, 3) * in.c_b_n;
    f.block<9, 3>(0, 12) = em.G.block<9, 3>(0, 0) * in.c_b_n * w_corr.asDiagonal();
    Eigen::Matrix<double, 6, 6> qn = Eigen::Matrix<double, 6, 6>::Zero();
    qn.block<3, 3>(0, 0) = k.gyro_noise_psd * Eigen::Matrix3d::Identity();  // rotation-invariant
    qn.block<3, 3>(3, 3) = k.accel_noise_psd * Eigen::Matrix3d::Identity();
    Matrix15 qc = Matrix15::Zero();
    qc.block<9, 9>(0, 0) = em.G * qn * em.G.transpose();
    for (int i = 0; i < 3; ++i) {
      qc(9 + i, 9 + i) = k.accel_bias_walk_psd;
      qc(12 + i, 12 + i) = k.gyro_scale_walk_psd;
    }
    if (seven) {
      for (int idx : {5, 8}) {
        f.row(idx).setZero();
        f.col(idx).setZero();
        qc.row(idx).setZero();
        qc.col(idx).setZero();
      }
    }
    const Matrix15 phi = (f * dt_s).exp();
    const Matrix15 qd = 0.5 * (phi * qc * phi.transpose() + qc) * dt_s;
    s.x = phi * s.x;
    s.p = phi * s.p * phi.transpose() + qd;
    s.p = 0.5 * (s.p + s.p.transpose());
  }

  // Position estimate and the scalar updates.
  auto position = [&](const Vector15& x) {
    return GeoPoint{nav.lat_rad - x(3), nav.lon_rad - x(4), -(nav.z_m - x(5))};
  };
  const GeoPoint desired{in.desired_lat_rad, in.desired_lon_rad, -in.desired_z_m};
  auto update = [&](const std::function<double(const GeoPoint&)>& h, double z, double sigma, bool nominal_given,
                    double z_nominal, bool angle) {
    const GeoPoint p = position(s.x);
    const bool use_nominal = nominal_given && k.linearize == Linearization::kNominal;
    const GeoPoint at = use_nominal ? desired : p;
    // dh/d(lat, lon, z_down) by central differences (steps ~0.6 m).
    constexpr double kDa = 1e-7, kDz = 0.5;
    Eigen::Vector3d grad;
    for (int i = 0; i < 3; ++i) {
      GeoPoint a = at, b = at;
      if (i == 0) {
        a.lat_rad += kDa;
        b.lat_rad -= kDa;
      }
      if (i == 1) {
        a.lon_rad += kDa;
        b.lon_rad -= kDa;
      }
      if (i == 2) {
        a.height_m -= kDz;
        b.height_m += kDz;
      }  // +z down
      double dh = h(a) - h(b);
      if (angle) dh = std::remainder(dh, 2.0 * 3.14159265358979323846);
      grad(i) = dh / (2.0 * (i == 2 ? kDz : kDa));
    }
    double predicted;
    if (use_nominal) {
      const Eigen::Vector3d d(p.lat_rad - desired.lat_rad, p.lon_rad - desired.lon_rad,
                              -(p.height_m - desired.height_m));
      predicted = z_nominal + grad.dot(d);
    } else {
      predicted = h(p);
    }
    double y = z - predicted;
    if (angle) y = std::remainder(y, 2.0 * 3.14159265358979323846);
    Row15 hrow = Row15::Zero();
    hrow.segment<3>(3) = -grad.transpose();  // true position = nav - dp
    if (seven) hrow(5) = 0.0;
    const double sv = (hrow * s.p * hrow.transpose())(0, 0) + sigma * sigma;
    const double nis = y * y / sv;
    if (nis > k.gate_nis) {
      ++o.measurements_rejected;
      return;
    }
    const Vector15 gain = s.p * hrow.transpose() / sv;
    s.x += gain * y;
    const Matrix15 ikh = Matrix15::Identity() - gain * hrow;
    s.p = ikh * s.p * ikh.transpose() + gain * (sigma * sigma) * gain.transpose();  // Joseph form
    s.p = 0.5 * (s.p + s.p.transpose());
    ++o.measurements_used;
    o.nis_sum += nis;
  };

  for (std::size_t m = 0; m < k.dme.size() && m < in.dme.size(); ++m) {
    if (!in.dme[m]) continue;
    const navaid::DmeConfig& dc = k.dme[m];
    for (const navaid::DmeChannel& ch : in.dme[m]->channels) {
      if (!ch.valid || ch.station_index < 0 || static_cast<std::size_t>(ch.station_index) >= dc.stations.size())
        continue;
      double& last = s.dme_last[m][static_cast<std::size_t>(ch.station_index)];
      if (!(ch.last_valid_time_s > last)) continue;
      last = ch.last_valid_time_s;
      const GeoPoint st = dc.stations[static_cast<std::size_t>(ch.station_index)].estimated;
      const double re = dc.earth_radius_m;
      update([&](const GeoPoint& a) { return navaid::SlantRange(st, a, re); }, ch.range_m, dme_sigma_,
             dc.model == navaid::NavaidModel::kWithNominal, ch.nominal_range_m, false);
    }
  }
  for (std::size_t m = 0; m < k.mls.size() && m < in.mls.size(); ++m) {
    if (!in.mls[m] || !in.mls[m]->valid) continue;
    const navaid::MlsOutput& mo = *in.mls[m];
    if (!(mo.last_valid_time_s > s.mls_last[m])) continue;
    s.mls_last[m] = mo.last_valid_time_s;
    const navaid::MlsConfig& mc = k.mls[m];
    const bool nominal = mc.model == navaid::NavaidModel::kWithNominal;
    update(
        [&](const GeoPoint& a) {
          return navaid::MlsAngles(mc.station, mc.station.estimated_azimuth_antenna, a, mc.earth_radius_m).azimuth_rad;
        },
        mo.azimuth_rad, mls_az_sigma_, nominal, mo.nominal_azimuth_rad, true);
    update(
        [&](const GeoPoint& a) {
          return navaid::MlsAngles(mc.station, mc.station.estimated_azimuth_antenna, a, mc.earth_radius_m)
              .elevation_rad;
        },
        mo.elevation_rad, mls_el_sigma_, nominal, mo.nominal_elevation_rad, true);
  }
  for (std::size_t m = 0; m < k.range_difference.size() && m < in.range_difference.size(); ++m) {
    if (!in.range_difference[m]) continue;
    const navaid::RangeDifferenceOutput& ro = *in.range_difference[m];
    const navaid::RangeDifferenceConfig& rc = k.range_difference[m];
    for (std::size_t i = 0; i < 2; ++i) {
      if (!ro.valid[i] || !(ro.last_valid_time_s[i] > s.rd_last[m][i])) continue;
      if (rc.cycle_s > 0.0 && !ro.updated[i]) continue;
      s.rd_last[m][i] = ro.last_valid_time_s[i];
      const GeoPoint ms = rc.master.estimated, sl = rc.slaves[i].estimated;
      const double re = rc.earth_radius_m;
      update(
          [&](const GeoPoint& a) {
            return navaid::GreatCircleDistance(ms, a, re) - navaid::GreatCircleDistance(sl, a, re);
          },
          ro.delta_range_m[i], rd_sigma_, rc.model == navaid::NavaidModel::kWithNominal, ro.nominal_delta_range_m[i],
          false);
    }
  }
  (void)time_s;

  Correct(k.navigator, nav, s.x, o);
  air_data_wind(o);
  o.error_estimate = s.x;
  o.covariance = s.p;
  const Eigen::Matrix<double, 9, 9> j = ToMetric(k.navigator, nav);
  const Eigen::Matrix<double, 9, 9> pm = j * s.p.block<9, 9>(0, 0) * j.transpose();
  // Output order: position N E D, velocity N E D, tilt N E D, accel bias, gyro scale factor.
  for (int i = 0; i < 9; ++i) o.covariance_diagonal[static_cast<std::size_t>(i)] = pm(i, i);
  for (int i = 9; i < kNx; ++i) o.covariance_diagonal[static_cast<std::size_t>(i)] = s.p(i, i);
  return o;
}

}  // namespace avfed::models::estimator
