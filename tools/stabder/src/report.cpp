#include "avfed/stabder/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "avfed/models/helicopter/stabder_table.hpp"

namespace avfed::stabder {

namespace mh = avfed::models::helicopter;

Eigen::Matrix<double, 8, 8> OpenLoopMatrix(const TandemParameters& p, const TablePoint& tp, bool coupled) {
  const auto& D = tp.derivatives;
  const double g = p.gravity, th = tp.trim.pitch, ph = tp.trim.roll;
  const double U0 = tp.trim.air_velocity_body.x(), W0 = tp.trim.air_velocity_body.z();
  const double gam = p.ixx * p.izz - p.ixz * p.ixz;
  const double I1 = p.ixx * p.izz / gam, I2 = I1 * p.ixz / p.izz, I3 = I1 * p.ixz / p.ixx;  // memo eq. 21
  // State order: u w q theta v p r phi; derivative columns u v w p q r.
  const int col_of[8] = {0, 2, 4, -1, 1, 3, 5, -1};
  Eigen::Matrix<double, 6, 8> F = Eigen::Matrix<double, 6, 8>::Zero();  // aero rows X Y Z L M N
  for (int s = 0; s < 8; ++s)
    if (col_of[s] >= 0) F.col(s) = D.col(col_of[s]);
  if (!coupled) {
    // Uncoupled: longitudinal rows X Z M see only u w q; lateral rows Y L N only v p r.
    for (int s = 0; s < 8; ++s) {
      const bool lon_state = s < 4;
      for (int r : {0, 2, 4})
        if (!lon_state) F(r, s) = 0;
      for (int r : {1, 3, 5})
        if (lon_state) F(r, s) = 0;
    }
  }
  Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
  // u' = X - q W0 + r V0 - g sin(theta) ; w' = Z + q U0 - p V0 + g cos(theta) cos(phi)  (V0 = 0)
  A.row(0) = F.row(0);
  A(0, 2) += -W0;
  A(0, 3) += -g * std::cos(th);
  A.row(1) = F.row(2);
  A(1, 2) += U0;
  A(1, 3) += -g * std::sin(th) * std::cos(ph);
  A(1, 7) += -g * std::cos(th) * std::sin(ph);
  A.row(2) = F.row(4);
  A(3, 2) = std::cos(ph);
  A(3, 6) = -std::sin(ph);
  // v' = Y + p W0 - r U0 + g cos(theta) sin(phi)
  A.row(4) = F.row(1);
  A(4, 5) += W0;
  A(4, 6) += -U0;
  A(4, 7) += g * std::cos(th) * std::cos(ph);
  A(4, 3) += -g * std::sin(th) * std::sin(ph);
  A.row(5) = I1 * F.row(3) + I3 * F.row(5);
  A.row(6) = I2 * F.row(3) + I1 * F.row(5);
  A(7, 5) = 1;
  A(7, 2) = std::sin(ph) * std::tan(th);
  A(7, 6) = std::cos(ph) * std::tan(th);
  return A;
}

std::string Summarize(const TandemModel& m, const Table& t) {
  const auto& p = m.Parameters();
  std::ostringstream os;
  char buf[256];
  double worst_f = 0, worst_m = 0, worst_step = 0;
  int unconverged = 0, vrs = 0, step_fail = 0;
  for (const auto& tp : t.points) {
    worst_f = std::max(worst_f, tp.trim.residual_force_n.cwiseAbs().maxCoeff());
    worst_m = std::max(worst_m, tp.trim.residual_moment_nm.cwiseAbs().maxCoeff());
    if (!tp.trim.converged) ++unconverged;
    if (tp.vortex_ring) ++vrs;
    if (!tp.vortex_ring) worst_step = std::max(worst_step, tp.step_halving_change);
    if (!tp.vortex_ring && tp.step_halving_change > 0.01) ++step_fail;
  }
  std::snprintf(buf, sizeof buf,
                "A1 trims: %zu points, %d not converged; max residual force %.3g N (tol 2.22 N), moment %.3g N m (tol "
                "6.78 N m)\n",
                t.points.size(), unconverged, worst_f, worst_m);
  os << buf;
  std::snprintf(
      buf, sizeof buf,
      "A2 step halving: max relative change %.3g outside the vortex ring (%d points flagged VRS, %d over 1 %%)\n",
      worst_step, vrs, step_fail);
  os << buf;
  // A4 fit residuals.
  std::vector<double> xs;
  for (double v : t.airspeeds_kt) xs.push_back(v / 100);
  os << "A4 cubic-fit residuals (max |fit - raw| / item range over the grid), items over 5 %:";
  int over = 0;
  double worst_fit = 0, sum_fit = 0;
  for (int i = 0; i < mh::kItemCount; ++i) {
    double lo = 1e300, hi = -1e300, worst = 0;
    for (const auto& tp : t.points) {
      lo = std::min(lo, ItemValue(tp, i));
      hi = std::max(hi, ItemValue(tp, i));
    }
    const double range = std::max(hi - lo, 1e-12);
    for (std::size_t d = 0; d < t.descent_rates_mps.size(); ++d) {
      std::vector<double> y;
      for (std::size_t v = 0; v < t.airspeeds_kt.size(); ++v) y.push_back(ItemValue(t.At(d, v), i));
      const auto c = mh::FitCubic(xs, y);
      for (std::size_t v = 0; v < y.size(); ++v)
        worst = std::max(worst, std::abs(mh::EvalCubic(c, xs[v]) - y[v]) / range);
    }
    worst_fit = std::max(worst_fit, worst);
    sum_fit += worst;
    if (worst > 0.05) {
      std::snprintf(buf, sizeof buf, " %s(%.1f%%)", mh::ItemName(i).c_str(), 100 * worst);
      os << buf;
      ++over;
    }
  }
  std::snprintf(buf, sizeof buf, "\n    %d of %d items over 5 %%; worst %.1f %%, mean of item maxima %.1f %%\n", over,
                mh::kItemCount, 100 * worst_fit, 100 * sum_fit / mh::kItemCount);
  os << buf;
  // Eigenvalues at hover and cruise, level flight.
  auto col = [&](double kt) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < t.airspeeds_kt.size(); ++i)
      if (std::abs(t.airspeeds_kt[i] - kt) < std::abs(t.airspeeds_kt[k] - kt)) k = i;
    return k;
  };
  std::size_t d0 = 0;
  for (std::size_t i = 0; i < t.descent_rates_mps.size(); ++i)
    if (std::abs(t.descent_rates_mps[i]) < std::abs(t.descent_rates_mps[d0])) d0 = i;
  for (double kt : {0.0, 60.0, 120.0}) {
    const auto& tp = t.At(d0, col(kt));
    for (bool coupled : {false, true}) {
      Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>> es(OpenLoopMatrix(p, tp, coupled));
      std::snprintf(buf, sizeof buf, "eigenvalues %s at %.0f kt level (trim pitch %.2f deg, roll %.2f deg):",
                    coupled ? "coupled  " : "uncoupled", kt, tp.trim.pitch * 180 / M_PI, tp.trim.roll * 180 / M_PI);
      os << buf;
      for (int k = 0; k < 8; ++k) {
        const auto e = es.eigenvalues()(k);
        if (e.imag() < -1e-12) continue;
        std::snprintf(buf, sizeof buf, " %.4g%s", e.real(), e.imag() > 1e-12 ? "" : "");
        os << buf;
        if (e.imag() > 1e-12) {
          std::snprintf(buf, sizeof buf, "+-%.4gi", e.imag());
          os << buf;
        }
      }
      os << "\n";
    }
  }
  std::snprintf(buf, sizeof buf, "generation time %.2f s\n", t.generation_seconds);
  os << buf;
  return os.str();
}

}  // namespace avfed::stabder
