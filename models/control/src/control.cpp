#include "avfed/models/control.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::control {
namespace {

enum { kU, kV, kW, kP, kQ, kR, kPhi, kTheta, kPsi };
enum { kX, kY, kZ, kL, kM, kN };

double WrapPi(double a) { return std::remainder(a, 2.0 * 3.14159265358979323846); }

}  // namespace

LinearModel Linearize(const helicopter::StabderPoint& p, const Inertia& in, bool coupled, double g) {
  helicopter::DerivativeMatrix d = p.derivatives;
  if (!coupled) {
    // Longitudinal rows X Z M take u w q, dB dC; lateral rows Y L N take v p r, dS dR (memo eq. 15).
    const bool lon_row[6] = {true, false, true, false, true, false};
    const bool lon_col[10] = {true, false, true, false, true, false, true, true, false, false};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 10; ++j)
        if (lon_row[i] != lon_col[j]) d(i, j) = 0.0;
  }
  const double i1 = in.ixx * in.izz / (in.ixx * in.izz - in.ixz * in.ixz);
  const double i2 = i1 * in.ixz / in.izz, i3 = i1 * in.ixz / in.ixx;
  LinearModel m;
  // Force and moment rows: states u v w p q r are the first six derivative columns.
  Eigen::Matrix<double, 6, 10> f = d;
  Eigen::Matrix<double, 6, 10> acc;
  acc.row(0) = f.row(kX);
  acc.row(1) = f.row(kY);
  acc.row(2) = f.row(kZ);
  acc.row(3) = i1 * f.row(kL) + i3 * f.row(kN);
  acc.row(4) = f.row(kM);
  acc.row(5) = i2 * f.row(kL) + i1 * f.row(kN);
  m.a.block<6, 6>(0, 0) = acc.block<6, 6>(0, 0);
  m.b.block<6, 4>(0, 0) = acc.block<6, 4>(0, 6);
  const double th = p.pitch, ph = p.roll;
  const double ct = std::cos(th), st = std::sin(th), cf = std::cos(ph), sf = std::sin(ph);
  const double u0 = p.air_velocity_body.x(), v0 = p.air_velocity_body.y(), w0 = p.air_velocity_body.z();
  // Gravity (perturbation of C_n^b g) and -omega x V0.
  m.a(kU, kTheta) += -g * ct;
  m.a(kV, kTheta) += -g * st * sf;
  m.a(kV, kPhi) += g * ct * cf;
  m.a(kW, kTheta) += -g * st * cf;
  m.a(kW, kPhi) += -g * ct * sf;
  m.a(kU, kQ) += -w0;
  m.a(kU, kR) += v0;
  m.a(kV, kP) += w0;
  m.a(kV, kR) += -u0;
  m.a(kW, kP) += -v0;
  m.a(kW, kQ) += u0;
  // Euler-angle kinematics (memo eq. 22 order, zero trim rates).
  m.a(kPhi, kP) = 1.0;
  m.a(kPhi, kQ) = std::tan(th) * sf;
  m.a(kPhi, kR) = std::tan(th) * cf;
  m.a(kTheta, kQ) = cf;
  m.a(kTheta, kR) = -sf;
  m.a(kPsi, kQ) = sf / ct;
  m.a(kPsi, kR) = cf / ct;
  return m;
}

void DiscreteDesignModel(const LinearModel& m, double dt, MatrixZ& ad, MatrixZ4& bd) {
  // Augmented continuous model: z = [x; integral of (u v w)]; zero-order hold via
  // expm([[A, B], [0, 0]] dt) (Van Loan, IEEE TAC 23(3), 1978).
  Eigen::Matrix<double, kNz + 4, kNz + 4> big = Eigen::Matrix<double, kNz + 4, kNz + 4>::Zero();
  big.block<9, 9>(0, 0) = m.a;
  big.block<3, 3>(9, 0) = Eigen::Matrix3d::Identity();
  big.block<9, 4>(0, kNz) = m.b;
  const Eigen::Matrix<double, kNz + 4, kNz + 4> e = (big * dt).exp();
  ad = e.block<kNz, kNz>(0, 0);
  bd = e.block<kNz, 4>(0, kNz);
}

Gain DiscreteLqr(const MatrixZ& a, const MatrixZ4& b, const MatrixZ& q, const Eigen::Matrix4d& r) {
  // Structured doubling algorithm for X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q.
  MatrixZ ak = a, gk = b * r.inverse() * b.transpose(), hk = q;
  const MatrixZ eye = MatrixZ::Identity();
  bool converged = false;
  for (int it = 0; it < 200; ++it) {
    const Eigen::PartialPivLU<MatrixZ> w(eye + gk * hk);
    const MatrixZ wa = w.solve(ak);
    const MatrixZ wg = w.solve(gk);
    const MatrixZ hn = hk + ak.transpose() * hk * wa;
    const MatrixZ gn = gk + ak * wg * ak.transpose();
    const MatrixZ an = ak * wa;
    const double change = (hn - hk).norm() / std::max(1.0, hn.norm());
    hk = 0.5 * (hn + hn.transpose());
    gk = 0.5 * (gn + gn.transpose());
    ak = an;
    if (change < 1e-13) {
      converged = true;
      break;
    }
  }
  if (!converged || !hk.allFinite()) throw std::runtime_error("control: discrete Riccati iteration did not converge");
  const Eigen::Matrix4d s = r + b.transpose() * hk * b;
  return s.ldlt().solve(b.transpose() * hk * a);
}

Gain DesignGain(const ControlConfig& c, const helicopter::StabderPoint& p) {
  const LinearModel m = Linearize(p, c.inertia, c.coupled);
  MatrixZ ad;
  MatrixZ4 bd;
  DiscreteDesignModel(m, 1.0 / c.rate_hz, ad, bd);
  Eigen::Matrix<double, kNz, 1> qd;
  for (int i = 0; i < 3; ++i) {
    qd(i) = 1.0 / (c.max_velocity_error_mps[i] * c.max_velocity_error_mps[i]);
    qd(3 + i) = 1.0 / (c.max_rate_radps[i] * c.max_rate_radps[i]);
    qd(6 + i) = 1.0 / (c.max_attitude_rad[i] * c.max_attitude_rad[i]);
    qd(9 + i) = 1.0 / (c.max_integral_m[i] * c.max_integral_m[i]);
  }
  Eigen::Vector4d rd;
  for (int i = 0; i < 4; ++i) rd(i) = 1.0 / (c.max_stick_m[i] * c.max_stick_m[i]);
  // Continuous weights applied per sample (Q dt, R dt keeps the design rate independent).
  const double dt = 1.0 / c.rate_hz;
  return DiscreteLqr(ad, bd, MatrixZ(qd.asDiagonal()) * dt, Eigen::Matrix4d(rd.asDiagonal()) * dt);
}

ControlComputer::ControlComputer(const ControlConfig& c) : c_(c), table_(c.table) {
  if (!table_) ConfigFail("control", "table", "the STABDER table is required");
  Design();
}

ControlComputer::ControlComputer(const ControlConfig& c, std::shared_ptr<const helicopter::StabderTable> table)
    : c_(c), table_(std::move(table)) {
  Design();
}

void ControlComputer::Design() {
  if (!(c_.rate_hz > 0.0)) ConfigFail("control", "rate_hz", "must be > 0 (the gains are designed at this rate)");
  for (int i = 0; i < 4; ++i) {
    if (!(c_.max_stick_m[i] > 0.0)) ConfigFail("control", "max_stick_m", "must be > 0");
    if (!(c_.stick_limit_m[i] > 0.0)) ConfigFail("control", "stick_limit_m", "must be > 0");
  }
  for (int i = 0; i < 3; ++i)
    if (!(c_.max_velocity_error_mps[i] > 0.0 && c_.max_rate_radps[i] > 0.0 && c_.max_attitude_rad[i] > 0.0 &&
          c_.max_integral_m[i] > 0.0))
      ConfigFail("control", "max_velocity_error_mps", "every Bryson weight must be > 0");
  constexpr double kKt = 1852.0 / 3600.0;
  for (double v : table_->AirspeedsKt()) schedule_.airspeeds_mps.push_back(v * kKt);
  schedule_.descent_rates_mps = table_->DescentRates();
  for (double d : schedule_.descent_rates_mps)
    for (double v : schedule_.airspeeds_mps) schedule_.gains.push_back(DesignGain(c_, table_->Evaluate(v, d)));
}

Gain ControlComputer::ScheduledGain(double airspeed_mps, double descent_rate_mps) const {
  const auto& xs = schedule_.airspeeds_mps;
  const auto& ys = schedule_.descent_rates_mps;
  auto bracket = [](const std::vector<double>& g, double x, std::size_t& i, double& f) {
    x = std::clamp(x, g.front(), g.back());
    i = 0;
    while (i + 2 < g.size() && x > g[i + 1]) ++i;
    f = (x - g[i]) / (g[i + 1] - g[i]);
  };
  std::size_t i = 0, j = 0;
  double fx = 0, fy = 0;
  bracket(xs, airspeed_mps, i, fx);
  bracket(ys, descent_rate_mps, j, fy);
  const std::size_t n = xs.size();
  const Gain& k00 = schedule_.gains[j * n + i];
  const Gain& k01 = schedule_.gains[j * n + i + 1];
  const Gain& k10 = schedule_.gains[(j + 1) * n + i];
  const Gain& k11 = schedule_.gains[(j + 1) * n + i + 1];
  return (1 - fy) * ((1 - fx) * k00 + fx * k01) + fy * ((1 - fx) * k10 + fx * k11);
}

SideslipTrim SideslipFeedForward(const LinearModel& m, double va) {
  // v' = Y_v va + Y_dS dS + Y_dR dR + g cos(th0) cos(ph0) phi = 0 (the gravity term is A(v, phi)),
  // p' = Lp_v va + Lp_dS dS + Lp_dR dR = 0, r' = Nr_v va + ... = 0 (the I1/I2/I3 rows of Linearize).
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  const int rows[3] = {kV, kP, kR};
  for (int i = 0; i < 3; ++i) {
    a(i, 0) = m.b(rows[i], 2);
    a(i, 1) = m.b(rows[i], 3);
    a(i, 2) = m.a(rows[i], kPhi);
    b(i) = -m.a(rows[i], kV) * va;
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
  if (!lu.isInvertible()) return {};
  const Eigen::Vector3d x = lu.solve(b);
  return {x(0), x(1), x(2)};
}

ControlOutput ControlComputer::Step(const ControlInputs& in, double /*time_s*/, double dt_s, ControlState& s) const {
  ControlOutput o;
  const helicopter::StabderPoint trim = table_->Evaluate(in.schedule_airspeed_mps, in.schedule_descent_rate_mps);
  const SideslipTrim ff = in.lateral_airspeed_mps == 0.0
                              ? SideslipTrim{}
                              : SideslipFeedForward(Linearize(trim, c_.inertia, c_.coupled), in.lateral_airspeed_mps);
  const std::array<double, 4> trim_stick = {trim.sticks[0], trim.sticks[1], trim.sticks[2] + ff.lateral_m,
                                            trim.sticks[3] + ff.directional_m};
  const Gain k = ScheduledGain(in.schedule_airspeed_mps, in.schedule_descent_rate_mps);
  Eigen::Matrix<double, kNz, 1> z;
  for (int i = 0; i < 3; ++i) z(i) = -in.velocity_error_body_mps[i];
  // Coordinated-turn body rates of the commanded track rate.
  const double cth = std::cos(in.pitch_rad);
  z(kP) = in.rates_radps[0];
  z(kQ) = in.rates_radps[1] - in.turn_rate_cmd_radps * std::sin(in.roll_rad) * cth;
  z(kR) = in.rates_radps[2] - in.turn_rate_cmd_radps * std::cos(in.roll_rad) * cth;
  z(kPhi) = WrapPi(in.roll_rad - (trim.roll + ff.roll_rad + in.bank_cmd_rad));
  z(kTheta) = WrapPi(in.pitch_rad - trim.pitch);
  z(kPsi) = WrapPi(in.yaw_rad - in.heading_cmd_rad);
  for (int i = 0; i < 3; ++i) z(9 + i) = s.integral_m[i];
  const Eigen::Vector4d d = -k * z;
  bool hold = false;
  for (int i = 0; i < 4; ++i) {
    o.trim_stick_m[i] = trim_stick[i];
    const double pilot = in.pilot.displacement_m[i];
    double stick = in.pilot.engaged[i] ? trim_stick[i] + pilot : trim_stick[i] + d(i) + pilot;
    const double lim = c_.stick_limit_m[i];
    if (std::fabs(stick) > lim) {
      stick = std::clamp(stick, -lim, lim);
      o.saturated[i] = true;
      hold = true;
    }
    if (in.pilot.engaged[i]) hold = true;
    o.stick_m[i] = stick;
    o.perturbation_m[i] = stick - trim_stick[i];
  }
  if (!hold) {
    for (int i = 0; i < 3; ++i)
      s.integral_m[i] = std::clamp(s.integral_m[i] + z(i) * dt_s, -c_.max_integral_abs_m, c_.max_integral_abs_m);
  }
  return o;
}

}  // namespace avfed::models::control
