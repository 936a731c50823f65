#include "avfed/models/helicopter/stabder_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace avfed::models::helicopter {

std::string ItemName(int item) {
  if (item < kTrimItemCount) return kTrimItemNames[item];
  const int k = item - kTrimItemCount;
  return std::string(kForceNames[k / kDerivativeCols]) + "_" + kVariableNames[k % kDerivativeCols];
}

std::string ItemUnit(int item) {
  static const char* trim_units[kTrimItemCount] = {"rad", "rad", "m", "m", "m", "m", "m/s", "m/s", "m/s"};
  if (item < kTrimItemCount) return trim_units[item];
  const int k = item - kTrimItemCount;
  const int row = k / kDerivativeCols, col = k % kDerivativeCols;
  const std::string num = row < 3 ? "m/s2" : "rad/s2";
  const std::string den = col < 3 ? "(m/s)" : col < 6 ? "(rad/s)" : "m";
  return num + " per " + den;
}

std::array<double, 4> FitCubic(const std::vector<double>& x, const std::vector<double>& y) {
  Eigen::MatrixXd A(x.size(), 4);
  Eigen::VectorXd b(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    A(i, 0) = 1;
    A(i, 1) = x[i];
    A(i, 2) = x[i] * x[i];
    A(i, 3) = x[i] * x[i] * x[i];
    b(i) = y[i];
  }
  const Eigen::Vector4d c = A.colPivHouseholderQr().solve(b);
  return {c(0), c(1), c(2), c(3)};
}

Eigen::Vector3d ZeroSideslipAirVelocity(double V, double hd, double th, double ph, double* crab) {
  double psi = 0;
  if (std::abs(V) > 1e-6) {
    // v_body = 0: a cos(psi) + b sin(psi) = c; take the root nearest zero.
    const double a = V * std::sin(ph) * std::sin(th), b = -V * std::cos(ph), c = -hd * std::sin(ph) * std::cos(th);
    const double R = std::hypot(a, b), d = std::atan2(b, a), ac = std::acos(std::clamp(c / R, -1.0, 1.0));
    const double p1 = std::remainder(d + ac, 2 * M_PI), p2 = std::remainder(d - ac, 2 * M_PI);
    psi = std::abs(p1) < std::abs(p2) ? p1 : p2;
  }
  if (crab) *crab = psi;
  const double cf = std::cos(ph), sf = std::sin(ph), ct = std::cos(th), st = std::sin(th), cp = std::cos(psi),
               sp = std::sin(psi);
  Eigen::Matrix3d Cnb;  // body -> NED, yaw-pitch-roll
  Cnb << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp, ct * sp, sf * st * sp + cf * cp,
      cf * st * sp - sf * cp, -st, sf * ct, cf * ct;
  return Cnb.transpose() * Eigen::Vector3d(V, 0, hd);
}

StabderTable::StabderTable(std::vector<double> airspeeds_kt, std::vector<double> descent_rates, std::vector<double> raw,
                           std::vector<double> fit, std::string parameter_hash)
    : airspeeds_kt_(std::move(airspeeds_kt)),
      descent_rates_(std::move(descent_rates)),
      raw_(std::move(raw)),
      fit_(std::move(fit)),
      parameter_hash_(std::move(parameter_hash)) {
  const std::size_t nv = airspeeds_kt_.size(), nd = descent_rates_.size();
  if (nv < 4 || nd < 2) throw std::invalid_argument("STABDER table: grid too small for a cubic fit");
  if (raw_.size() != kItemCount * nd * nv || fit_.size() != kItemCount * nd * 4)
    throw std::invalid_argument("STABDER table: raw or fit values do not match the grid");
}

double StabderTable::Raw(int item, std::size_t d, std::size_t v) const {
  return raw_[(item * descent_rates_.size() + d) * airspeeds_kt_.size() + v];
}
double StabderTable::Fit(int item, std::size_t d, int k) const {
  return fit_[(item * descent_rates_.size() + d) * 4 + k];
}

StabderPoint StabderTable::Evaluate(double airspeed_mps, double descent_rate_mps, TableMethod method) const {
  StabderPoint p;
  const double kt_per_mps = 3600.0 / 1852.0;
  double v_kt = airspeed_mps * kt_per_mps;
  double hd = descent_rate_mps;
  const double vmin = airspeeds_kt_.front(), vmax = airspeeds_kt_.back();
  const double dmin = descent_rates_.front(), dmax = descent_rates_.back();
  if (v_kt < vmin || v_kt > vmax || hd < dmin || hd > dmax) p.clamped = true;
  v_kt = std::clamp(v_kt, vmin, vmax);
  hd = std::clamp(hd, dmin, dmax);
  p.airspeed_mps = v_kt / kt_per_mps;
  p.descent_rate_mps = hd;
  // Bracketing descent-rate columns.
  std::size_t j = 0;
  while (j + 2 < descent_rates_.size() && hd > descent_rates_[j + 1]) ++j;
  const double f = (hd - descent_rates_[j]) / (descent_rates_[j + 1] - descent_rates_[j]);
  const double x = v_kt / 100.0;
  std::array<double, kItemCount> val;
  // Bracketing airspeeds, for the raw-linear method.
  std::size_t i = 0;
  while (i + 2 < airspeeds_kt_.size() && v_kt > airspeeds_kt_[i + 1]) ++i;
  const double g = (v_kt - airspeeds_kt_[i]) / (airspeeds_kt_[i + 1] - airspeeds_kt_[i]);
  for (int item = 0; item < kItemCount; ++item) {
    double y0, y1;
    if (method == TableMethod::kCubicFit) {
      std::array<double, 4> c0, c1;
      for (int k = 0; k < 4; ++k) {
        c0[k] = Fit(item, j, k);
        c1[k] = Fit(item, j + 1, k);
      }
      y0 = EvalCubic(c0, x);
      y1 = EvalCubic(c1, x);
    } else {
      y0 = Raw(item, j, i) + g * (Raw(item, j, i + 1) - Raw(item, j, i));
      y1 = Raw(item, j + 1, i) + g * (Raw(item, j + 1, i + 1) - Raw(item, j + 1, i));
    }
    val[item] = y0 + f * (y1 - y0);
  }
  p.pitch = val[0];
  p.roll = val[1];
  for (int k = 0; k < 4; ++k) p.sticks[k] = val[2 + k];
  p.air_velocity_body = {val[6], val[7], val[8]};
  for (int r = 0; r < kDerivativeRows; ++r)
    for (int c = 0; c < kDerivativeCols; ++c) p.derivatives(r, c) = val[kTrimItemCount + r * kDerivativeCols + c];
  return p;
}

}  // namespace avfed::models::helicopter
