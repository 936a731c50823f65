#include "avfed/models/navigator.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::navigator {

namespace {
Eigen::Matrix3d Skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(),  //
      w.z(), 0, -w.x(),   //
      -w.y(), w.x(), 0;
  return m;
}

// A and B of r = A dv + B dp (see the header), and the radius R = Re - Z.
struct RateMap {
  double r;
  Eigen::Matrix3d a, b;
};
RateMap RatesFromVelocity(const NavigatorConfig& c, const NavigatorInputs& in) {
  RateMap m;
  m.r = c.earth_radius_m - in.z_m;
  const double cl = std::cos(in.lat_rad), sl = std::sin(in.lat_rad), r = m.r;
  m.a = Eigen::Vector3d(1.0 / r, 1.0 / (r * cl), 1.0).asDiagonal();
  m.b.setZero();
  m.b(0, 2) = in.v_north_mps / (r * r);
  m.b(1, 0) = in.v_east_mps * sl / (r * cl * cl);
  m.b(1, 2) = in.v_east_mps / (r * r * cl);
  return m;
}

// Exact zero-order-hold discretization (Van Loan 1978): [[Phi, Gamma], [0, I]] = expm([[F, G], [0, 0]] dt).
template <int N>
Eigen::Matrix<double, N, 1> Propagate(const Eigen::Matrix<double, N, N>& f, const Eigen::Matrix<double, N, 6>& g,
                                      const Eigen::Matrix<double, N, 1>& x, const Vector6& q, double dt) {
  Eigen::Matrix<double, N + 6, N + 6> m = Eigen::Matrix<double, N + 6, N + 6>::Zero();
  m.template topLeftCorner<N, N>() = f * dt;
  m.template topRightCorner<N, 6>() = g * dt;
  const Eigen::Matrix<double, N + 6, N + 6> e = m.exp();
  return e.template topLeftCorner<N, N>() * x + e.template topRightCorner<N, 6>() * q;
}

// Output = truth + error, exactly the truth when the error is exactly zero (bit-identical to the
// perfect model, also for signed zeros).
double Add(double truth, double err) { return err == 0.0 ? truth : truth + err; }

[[noreturn]] void Fail(std::string_view path, std::string_view key, const std::string& msg) {
  throw ConfigError(std::string(path) + "." + std::string(key) + ": " + msg);
}
}  // namespace

ErrorModelMatrices NineStateMatrices(const NavigatorConfig& c, const NavigatorInputs& in) {
  const RateMap rm = RatesFromVelocity(c, in);
  const double r = rm.r, cl = std::cos(in.lat_rad), sl = std::sin(in.lat_rad), tl = sl / cl;
  const double vn = in.v_north_mps, ve = in.v_east_mps, om = c.earth_rate_rad_s;
  const Eigen::Vector3d v(vn, ve, in.v_down_mps);
  const Eigen::Vector3d w_ie(om * cl, 0.0, -om * sl);
  const Eigen::Vector3d w_en(ve / r, -vn / r, -ve * tl / r);
  const Eigen::Vector3d f_n = in.c_b_n * in.specific_force_b;
  // Partial derivatives of w_ie and w_en with respect to dp = (dL, dl, dZ) and dv (R = Re - Z).
  Eigen::Matrix3d d_ie_p = Eigen::Matrix3d::Zero(), d_en_p = Eigen::Matrix3d::Zero(), d_en_v = Eigen::Matrix3d::Zero();
  d_ie_p.col(0) = Eigen::Vector3d(-om * sl, 0.0, -om * cl);
  d_en_p(2, 0) = -ve / (r * cl * cl);
  d_en_p.col(2) = Eigen::Vector3d(ve / (r * r), -vn / (r * r), -ve * tl / (r * r));
  d_en_v(1, 0) = -1.0 / r;
  d_en_v(0, 1) = 1.0 / r;
  d_en_v(2, 1) = -tl / r;
  const double g = c.gravity_mps2 * (c.earth_radius_m / r) * (c.earth_radius_m / r);

  // Velocity-error form, states y = [eps, dp, dv].
  Matrix9 fv = Matrix9::Zero();
  fv.block<3, 3>(0, 0) = -Skew(w_ie + w_en);
  fv.block<3, 3>(0, 3) = d_ie_p + d_en_p;
  fv.block<3, 3>(0, 6) = d_en_v;
  fv.block<3, 3>(3, 3) = rm.b;
  fv.block<3, 3>(3, 6) = rm.a;
  fv.block<3, 3>(6, 0) = Skew(f_n);
  fv.block<3, 3>(6, 3) = Skew(v) * (2.0 * d_ie_p + d_en_p);
  fv(8, 5) += 2.0 * g / r;
  fv.block<3, 3>(6, 6) = -Skew(2.0 * w_ie + w_en) + Skew(v) * d_en_v;
  Matrix96 gv = Matrix96::Zero();
  gv.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
  gv.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity();

  // Memo states x = T y: rate errors r = A dv + B dp replace dv.
  Matrix9 t = Matrix9::Identity(), ti = Matrix9::Identity();
  t.block<3, 3>(6, 3) = rm.b;
  t.block<3, 3>(6, 6) = rm.a;
  const Eigen::Matrix3d ai = Eigen::Vector3d(r, r * cl, 1.0).asDiagonal();
  ti.block<3, 3>(6, 3) = -ai * rm.b;
  ti.block<3, 3>(6, 6) = ai;
  return {t * fv * ti, t * gv};
}

void Validate(const NavigatorConfig& c, std::string_view path) {
  if (!(c.earth_radius_m > 0.0)) Fail(path, "earth_radius_m", "must be > 0");
  if (!(c.earth_rate_rad_s >= 0.0)) Fail(path, "earth_rate_rad_s", "must be >= 0");
  if (!(c.gravity_mps2 > 0.0)) Fail(path, "gravity_mps2", "must be > 0");
  if (c.model == NavModel::kSevenState && (c.initial_position_error[2] != 0.0 || c.initial_rate_error[2] != 0.0)) {
    Fail(path, "initial_position_error", "the seven-state model has no vertical channel: dZ and dZ' must be 0");
  }
}

Navigator::Navigator(const NavigatorConfig& c) : c_(c) { Validate(c_, "navigator"); }

NavigatorState Navigator::InitialState() const { return {}; }

NavigatorOutput Navigator::Step(const NavigatorInputs& in, double, double dt_s, NavigatorState& s) const {
  NavigatorOutput o;
  o.lat_rad = in.lat_rad;
  o.lon_rad = in.lon_rad;
  o.z_m = in.z_m;
  o.v_north_mps = in.v_north_mps;
  o.v_east_mps = in.v_east_mps;
  o.v_down_mps = in.v_down_mps;
  if (c_.model == NavModel::kPerfect) {
    ++s.step;
    return o;
  }
  if (s.step == 0) {
    for (int i = 0; i < 3; ++i) {
      s.dx(i) = c_.initial_tilt_rad[i];
      s.dx(3 + i) = c_.initial_position_error[i];
      s.dx(6 + i) = c_.initial_rate_error[i];
    }
  } else {
    const ErrorModelMatrices m = NineStateMatrices(c_, in);
    Vector6 q;
    q.head<3>() = in.c_b_n * in.gyro_error_b;
    q.tail<3>() = in.c_b_n * in.accel_error_b;
    if (c_.model == NavModel::kNineState) {
      s.dx = Propagate<9>(m.F, m.G, s.dx, q, dt_s);
    } else {
      // Seven states: tilts, dL, dl, dL', dl' (vertical channel removed).
      constexpr std::array<int, 7> k = {0, 1, 2, 3, 4, 6, 7};
      Eigen::Matrix<double, 7, 7> f;
      Eigen::Matrix<double, 7, 6> g;
      Eigen::Matrix<double, 7, 1> x;
      for (int i = 0; i < 7; ++i) {
        x(i) = s.dx(k[i]);
        g.row(i) = m.G.row(k[i]);
        for (int j = 0; j < 7; ++j) f(i, j) = m.F(k[i], k[j]);
      }
      x = Propagate<7>(f, g, x, q, dt_s);
      for (int i = 0; i < 7; ++i) s.dx(k[i]) = x(i);
    }
  }
  ++s.step;
  const Vector9& d = s.dx;
  o.error = d;
  const RateMap rm = RatesFromVelocity(c_, in);
  const double cl = std::cos(in.lat_rad);
  // dv = A^-1 (r - B dp); terms skipped when exactly zero so that zero errors stay exact.
  const double bl = d(6) == 0.0 && d(5) == 0.0 ? 0.0 : d(6) - rm.b(0, 2) * d(5);
  const double be = d(7) == 0.0 && d(3) == 0.0 && d(5) == 0.0 ? 0.0 : d(7) - rm.b(1, 0) * d(3) - rm.b(1, 2) * d(5);
  o.lat_rad = Add(in.lat_rad, d(3));
  o.lon_rad = Add(in.lon_rad, d(4));
  o.z_m = Add(in.z_m, d(5));
  o.v_north_mps = Add(in.v_north_mps, bl == 0.0 ? 0.0 : rm.r * bl);
  o.v_east_mps = Add(in.v_east_mps, be == 0.0 ? 0.0 : rm.r * cl * be);
  o.v_down_mps = Add(in.v_down_mps, d(8));
  o.tilt_north_rad = d(0);
  o.tilt_east_rad = d(1);
  o.tilt_down_rad = d(2);
  return o;
}

}  // namespace avfed::models::navigator
