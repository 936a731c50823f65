#include "avfed/stabder/trim.hpp"

#include <chrono>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "avfed/models/helicopter/stabder_table.hpp"

namespace avfed::stabder {

using Eigen::Vector3d;
namespace mh = avfed::models::helicopter;

Vector3d GravityBody(double g, double pitch, double roll) {
  return g * Vector3d(-std::sin(pitch), std::sin(roll) * std::cos(pitch), std::cos(roll) * std::cos(pitch));
}

Vector3d TrimAirVelocity(const FlightCondition& fc, double th, double ph, double* heading) {
  return mh::ZeroSideslipAirVelocity(fc.airspeed_mps, fc.descent_rate_mps, th, ph, heading);
}

Eigen::Matrix<double, 6, 1> NormalizedLoads(const TandemModel& m, const Loads& l) {
  const auto& p = m.Parameters();
  Eigen::Matrix<double, 6, 1> a;
  a << l.force_body_n / p.mass_kg, l.moment_body_nm.x() / p.ixx, l.moment_body_nm.y() / p.iyy,
      l.moment_body_nm.z() / p.izz;
  return a;
}

namespace {
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct TrimEval {
  Vec6 residual;  // scaled: forces / (m g), moments / (m g R)
  Loads loads;
  Vector3d air;
  double heading = 0;
};

TrimEval EvalTrim(const TandemModel& m, const FlightCondition& fc, const Vec6& y, RotorStates& rotor) {
  const auto& p = m.Parameters();
  TrimEval e;
  e.air = TrimAirVelocity(fc, y(0), y(1), &e.heading);
  const Sticks s{y(2), y(3), y(4), y(5)};
  e.loads = m.Evaluate(e.air, Vector3d::Zero(), s, rotor);
  const Vector3d F = e.loads.force_body_n + p.mass_kg * GravityBody(p.gravity, y(0), y(1));
  const double W = p.mass_kg * p.gravity;
  e.residual << F / W, e.loads.moment_body_nm / (W * p.radius);
  return e;
}
}  // namespace

TrimResult Trim(const TandemModel& m, const FlightCondition& fc, const TrimResult* start) {
  const auto& p = m.Parameters();
  Vec6 y;
  RotorStates rotor;
  if (start) {
    y << start->pitch, start->roll, start->sticks.longitudinal, start->sticks.collective, start->sticks.lateral,
        start->sticks.directional;
    rotor = start->rotor;
  } else {
    y << 0.02, 0, 0, 0, 0, 0;
  }
  const double W = p.mass_kg * p.gravity;
  // A1 tolerances are 0.5 lb and 5 ft lb; we converge well below them.
  const double force_tol = 0.01 / W, moment_tol = 0.05 / (W * p.radius);
  TrimResult out;
  TrimEval e = EvalTrim(m, fc, y, rotor);
  auto done = [&](const Vec6& r) {
    return r.head<3>().cwiseAbs().maxCoeff() < force_tol && r.tail<3>().cwiseAbs().maxCoeff() < moment_tol;
  };
  int it = 0;
  for (; it < 40 && !done(e.residual); ++it) {
    Eigen::Matrix<double, 6, 6> J;
    for (int c = 0; c < 6; ++c) {
      const double h = 1e-5;
      Vec6 yp = y, ym = y;
      yp(c) += h;
      ym(c) -= h;
      RotorStates rp = rotor, rm = rotor;
      J.col(c) = (EvalTrim(m, fc, yp, rp).residual - EvalTrim(m, fc, ym, rm).residual) / (2 * h);
    }
    Vec6 dy = J.fullPivLu().solve(e.residual);
    // Keep steps physical: at most 0.1 rad of attitude and 2 cm of stick per iteration.
    const double lim = std::max(dy.head<2>().cwiseAbs().maxCoeff() / 0.1, dy.tail<4>().cwiseAbs().maxCoeff() / 0.02);
    if (lim > 1) dy /= lim;
    double step = 1;
    for (int ls = 0; ls < 12; ++ls) {
      RotorStates r2 = rotor;
      const Vec6 y2 = y - step * dy;
      TrimEval e2 = EvalTrim(m, fc, y2, r2);
      if (e2.residual.norm() < e.residual.norm() || ls == 11) {
        y = y2;
        rotor = r2;
        e = e2;
        break;
      }
      step *= 0.5;
    }
  }
  out.converged = done(e.residual);
  out.iterations = it;
  out.pitch = y(0);
  out.roll = y(1);
  out.heading = e.heading;
  out.sticks = {y(2), y(3), y(4), y(5)};
  out.air_velocity_body = e.air;
  out.residual_force_n = e.residual.head<3>() * W;
  out.residual_moment_nm = e.residual.tail<3>() * W * p.radius;
  out.rotor = rotor;
  out.loads = e.loads;
  return out;
}

DerivativeMatrix Linearize(const TandemModel& m, const TrimResult& trim, double step_scale) {
  DerivativeMatrix D;
  const double ft = 0.3048, inch = 0.0254;
  const double steps[kDerivativeColumns] = {ft,   ft,         ft,         0.01,       0.01,
                                            0.01, 0.1 * inch, 0.1 * inch, 0.1 * inch, 0.1 * inch};
  auto eval = [&](int col, double delta) {
    Vector3d v = trim.air_velocity_body, w = Vector3d::Zero();
    Sticks s = trim.sticks;
    if (col < 3)
      v(col) += delta;
    else if (col < 6)
      w(col - 3) += delta;
    else
      s[col - 6] += delta;
    RotorStates r = trim.rotor;  // same warm start for every evaluation: deterministic
    return NormalizedLoads(m, m.Evaluate(v, w, s, r));
  };
  for (int c = 0; c < kDerivativeColumns; ++c) {
    const double h = steps[c] * step_scale;
    D.col(c) = (-eval(c, 2 * h) + 8 * eval(c, h) - 8 * eval(c, -h) + eval(c, -2 * h)) / (12 * h);
  }
  return D;
}

Table BuildTable(const TandemModel& m, const std::vector<double>& vkt, const std::vector<double>& hd, bool step_check) {
  const auto t0 = std::chrono::steady_clock::now();
  Table t;
  t.airspeeds_kt = vkt;
  t.descent_rates_mps = hd;
  t.points.resize(vkt.size() * hd.size());
  // Continuation: level flight from the airspeed nearest hover outwards, then each airspeed
  // column outwards in descent rate from the rate nearest zero.
  auto nearest = [](const std::vector<double>& g) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (std::abs(g[i]) < std::abs(g[k])) k = i;
    return k;
  };
  const std::size_t v0 = nearest(vkt), d0 = nearest(hd);
  auto point = [&](std::size_t d, std::size_t v) -> TablePoint& { return t.points[d * vkt.size() + v]; };
  auto solve = [&](std::size_t d, std::size_t v, const TrimResult* start) {
    TablePoint& tp = point(d, v);
    tp.condition = {vkt[v] * kKnot, hd[d]};
    tp.trim = Trim(m, tp.condition, start);
  };
  solve(d0, v0, nullptr);
  for (std::size_t v = v0 + 1; v < vkt.size(); ++v) solve(d0, v, &point(d0, v - 1).trim);
  for (std::size_t v = v0; v-- > 0;) solve(d0, v, &point(d0, v + 1).trim);
  for (std::size_t v = 0; v < vkt.size(); ++v) {
    for (std::size_t d = d0 + 1; d < hd.size(); ++d) solve(d, v, &point(d - 1, v).trim);
    for (std::size_t d = d0; d-- > 0;) solve(d, v, &point(d + 1, v).trim);
  }
  for (auto& tp : t.points) {
    tp.derivatives = Linearize(m, tp.trim);
    tp.vortex_ring = tp.trim.loads.rotor[0].in_vortex_ring || tp.trim.loads.rotor[1].in_vortex_ring;
    if (step_check) {
      const DerivativeMatrix half = Linearize(m, tp.trim, 0.5);
      double worst = 0;
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < kDerivativeColumns; ++c) {
          const double a = tp.derivatives(r, c), b = half(r, c);
          const double diff = std::abs(a - b);
          // A2: 1 % relative, or 1e-4 absolute for small terms.
          worst = std::max(worst, diff <= 1e-4 ? 0.0 : diff / std::max(std::abs(a), 1e-12));
        }
      tp.step_halving_change = worst;
    }
  }
  t.generation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

namespace {
std::string HashHex(std::uint64_t h) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}
void Num(std::ostringstream& os, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  os << s;
}
void Row(std::ostringstream& os, const std::vector<double>& v) {
  os << "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) os << ", ";
    Num(os, v[i]);
  }
  os << "]";
}
}  // namespace

double ItemValue(const TablePoint& p, int item) {
  if (item < mh::kTrimItemCount) {
    switch (item) {
      case 0:
        return p.trim.pitch;
      case 1:
        return p.trim.roll;
      case 2:
      case 3:
      case 4:
      case 5:
        return p.trim.sticks[item - 2];
      default:
        return p.trim.air_velocity_body(item - 6);
    }
  }
  const int k = item - mh::kTrimItemCount;
  return p.derivatives(k / mh::kDerivativeCols, k % mh::kDerivativeCols);
}

std::string WriteTable(const Table& t) {
  std::ostringstream os;
  const std::size_t nv = t.airspeeds_kt.size(), nd = t.descent_rates_mps.size();
  os << "# STABDER table for the CH-47B helicopter model (NASA TM X-3491), generated by avfed-stabder.\n"
        "# Do not edit: regenerate with `avfed-stabder --write`; `avfed-stabder --check` verifies it.\n"
        "# Model: nonlinear quasi-static tandem-rotor model of tools/stabder (docs/ch47b-data.md section 6).\n"
        "# Units SI. Body axes at the CG: x forward, y right, z down; rates p q r right-handed.\n"
        "# Airspeed: horizontal airspeed, signed (negative = rearward flight), still air, grid in knots.\n"
        "# Descent rate: positive down, m/s. Trim: p = q = r = 0, zero sideslip (heading crabbed), wings\n"
        "#   near level; pitch/roll are yaw-pitch-roll Euler angles in rad.\n"
        "# Sticks: metres from mid travel, positive = forward longitudinal stick (dB), up collective (dC),\n"
        "#   right lateral stick (dS), right pedal (dR).\n"
        "# Derivatives: quasi-static (rotor flapping and inflow in equilibrium), five-point central\n"
        "#   differences; rows X/m Y/m Z/m [m/s2 per unit], L/Ixx M/Iyy N/Izz [rad/s2 per unit] (memo\n"
        "#   eq. 14 form, not primed: the kinematics applies I1, I2, I3 of memo eq. 21); columns u v w\n"
        "#   [per m/s], p q r [per rad/s], dB dC dS dR [per m]. Gravity terms are not in the derivatives.\n"
        "# raw.<item>: 9 rows (descent rates) x 11 columns (airspeeds).\n"
        "# fit.<item>: 9 rows of cubic coefficients c0..c3 in x = airspeed_kt / 100 (least squares).\n\n";
  os << "[header]\nformat = \"avfed-stabder-table-1\"\n";
  os << "parameter_file = \"" << t.parameter_file << "\"\n";
  os << "parameter_hash = \"fnv1a64:" << HashHex(t.parameter_hash) << "\"\n";
  os << "airspeeds_kt = ";
  Row(os, t.airspeeds_kt);
  os << "\ndescent_rates_mps = ";
  Row(os, t.descent_rates_mps);
  os << "\nfit_variable = \"airspeed_kt / 100\"\n";
  os << "check_tolerance = \"per item: 1e-6 x (item range over the grid) + 1e-9\"\n";
  os << "items = [";
  for (int i = 0; i < mh::kItemCount; ++i) os << (i ? ", " : "") << '"' << mh::ItemName(i) << '"';
  os << "]\nunits = [";
  for (int i = 0; i < mh::kItemCount; ++i) os << (i ? ", " : "") << '"' << mh::ItemUnit(i) << '"';
  os << "]\n\n[raw]\n";
  std::vector<double> xs;
  for (double v : t.airspeeds_kt) xs.push_back(v / 100);
  std::ostringstream fit;
  fit << "\n[fit]\n";
  for (int i = 0; i < mh::kItemCount; ++i) {
    os << mh::ItemName(i) << " = [\n";
    fit << mh::ItemName(i) << " = [\n";
    for (std::size_t d = 0; d < nd; ++d) {
      std::vector<double> row;
      for (std::size_t v = 0; v < nv; ++v) row.push_back(ItemValue(t.At(d, v), i));
      os << "  ";
      Row(os, row);
      os << ",\n";
      const auto c = mh::FitCubic(xs, row);
      fit << "  ";
      Row(fit, {c[0], c[1], c[2], c[3]});
      fit << ",\n";
    }
    os << "]\n";
    fit << "]\n";
  }
  os << fit.str();
  os << "\n[diagnostics]  # per grid point, rows = descent rates, columns = airspeeds\n";
  auto diag = [&](const char* name, auto fn) {
    os << name << " = [\n";
    for (std::size_t d = 0; d < nd; ++d) {
      std::vector<double> row;
      for (std::size_t v = 0; v < nv; ++v) row.push_back(fn(t.At(d, v)));
      os << "  ";
      Row(os, row);
      os << ",\n";
    }
    os << "]\n";
  };
  diag("converged", [](const TablePoint& p) { return p.trim.converged ? 1.0 : 0.0; });
  diag("residual_force_n", [](const TablePoint& p) { return p.trim.residual_force_n.cwiseAbs().maxCoeff(); });
  diag("residual_moment_nm", [](const TablePoint& p) { return p.trim.residual_moment_nm.cwiseAbs().maxCoeff(); });
  diag("step_halving_change", [](const TablePoint& p) { return p.step_halving_change; });
  diag("vortex_ring", [](const TablePoint& p) { return p.vortex_ring ? 1.0 : 0.0; });
  diag("power_kw",
       [](const TablePoint& p) { return (p.trim.loads.rotor[0].power_w + p.trim.loads.rotor[1].power_w) / 1000; });
  diag("thrust_forward_n", [](const TablePoint& p) { return p.trim.loads.rotor[0].thrust_n; });
  diag("thrust_aft_n", [](const TablePoint& p) { return p.trim.loads.rotor[1].thrust_n; });
  diag("interference_aft", [](const TablePoint& p) { return p.trim.loads.rotor[1].interference_ratio; });
  return os.str();
}

}  // namespace avfed::stabder
