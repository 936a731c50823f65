#include "avfed/models/helicopter/helicopter.hpp"

#include <algorithm>
#include <cmath>

namespace avfed::models::helicopter {

using Eigen::Matrix3d;
using Eigen::Vector3d;

HelicopterModel::HelicopterModel(HelicopterConfig config, StabderTable table)
    : cfg_(std::move(config)), table_(std::move(table)) {
  if (!(cfg_.rate_hz > 0)) throw std::invalid_argument("helicopter rate_hz must be positive");
  disc_ = ActuatorDiscretization::Make(cfg_.actuators, 1.0 / cfg_.rate_hz);
  // Memo eq. 21: inertia products for the body angular accelerations.
  i1_ = cfg_.ixx * cfg_.izz / (cfg_.ixx * cfg_.izz - cfg_.ixz * cfg_.ixz);
  i2_ = i1_ * cfg_.ixz / cfg_.izz;
  i3_ = i1_ * cfg_.ixz / cfg_.ixx;
}

void HelicopterModel::ActualAirData(const KinematicState& k, const Vector3d& wind, double& airspeed, double& descent) {
  const Vector3d air = k.velocity_ned - wind;
  const double h = std::hypot(air.x(), air.y());
  // Sign from the heading: rearward flight has the horizontal air velocity behind the nose.
  const double along = air.x() * std::cos(k.yaw) + air.y() * std::sin(k.yaw);
  airspeed = along < 0 ? -h : h;
  descent = air.z();
}

namespace {
StabderPoint Masked(StabderPoint p, bool coupled) {
  if (coupled) return p;
  // Memo eq. 15 uncoupled form: longitudinal rows X Z M see u w q dB dC, lateral rows Y L N see v p r dS dR.
  for (int r = 0; r < kDerivativeRows; ++r) {
    const bool lon_row = r == 0 || r == 2 || r == 4;
    for (int c = 0; c < kDerivativeCols; ++c) {
      const bool lon_col = c == 0 || c == 2 || c == 4 || c == 6 || c == 7;
      if (lon_row != lon_col) p.derivatives(r, c) = 0;
    }
  }
  return p;
}
}  // namespace

void HelicopterModel::UpdateOperatingPoint(const HelicopterInputs& in, double t, HelicopterState& s) const {
  double va, da;
  ActualAirData(s.kin, in.wind_ned, va, da);
  // Memo STABDER: the commanded value when within the window of the actual, else actual + window.
  auto pick = [](double actual, double cmd, double window) {
    if (std::isnan(cmd)) return actual;
    return std::clamp(cmd, actual - window, actual + window);
  };
  const double v_op = pick(va, in.commanded_airspeed_mps, cfg_.airspeed_window_mps);
  const double d_op = pick(da, in.commanded_descent_rate_mps, cfg_.descent_window_mps);
  const StabderPoint p = table_.Evaluate(v_op, d_op, cfg_.table_method);
  if (s.operating_point_updates == 0 || p.airspeed_mps != s.op.airspeed_mps ||
      p.descent_rate_mps != s.op.descent_rate_mps) {
    s.op = Masked(p, cfg_.coupled);
    // Airspeed trims from the operating point and trim attitude (zero-sideslip relation), so a
    // trimmed state has exactly zero perturbation airspeed.
    s.op.air_velocity_body = ZeroSideslipAirVelocity(s.op.airspeed_mps, s.op.descent_rate_mps, s.op.pitch, s.op.roll);
    ++s.operating_point_updates;
  }
  const double T = cfg_.operating_point_period_s;
  s.next_operating_point_time_s = (std::floor(t / T + 1e-9) + 1) * T;
}

void HelicopterModel::Forces(const KinematicState& k, const HelicopterState& s, const Vector3d& wind,
                             const std::array<double, 4>& dstick, Vector3d& f_b, Vector3d& wdot) const {
  const Matrix3d Cbn = BodyToNed(k.roll, k.pitch, k.yaw).transpose();
  const Vector3d d_air = Cbn * (k.velocity_ned - wind) - s.op.air_velocity_body;  // memo eq. 13
  Eigen::Matrix<double, kDerivativeCols, 1> x;
  x << d_air, k.rates_body, dstick[0], dstick[1], dstick[2], dstick[3];
  const Eigen::Matrix<double, kDerivativeRows, 1> a = s.op.derivatives * x;  // memo eq. 14
  const double g = cfg_.earth.gravity_mps2, th = s.op.pitch, ph = s.op.roll;
  // Memo eq. 19: perturbation accelerations plus the trim gravity terms.
  f_b = a.head<3>() + Vector3d(g * std::sin(th), -g * std::cos(th) * std::sin(ph), -g * std::cos(th) * std::cos(ph));
  wdot = {i1_ * a(3) + i3_ * a(5), a(4), i2_ * a(3) + i1_ * a(5)};  // memo eq. 20
}

HelicopterState HelicopterModel::Initialize(const InitialConditions& ic, const Vector3d& wind, double t0) const {
  HelicopterState s;
  const double Re = cfg_.earth.radius_m;
  auto& k = s.kin;
  // Set 1: position errors along and across the desired track, altitude error.
  k.altitude_down = ic.altitude_down + ic.altitude_error;
  const double RH = Re - k.altitude_down;
  const double north =
      ic.along_track_error * std::cos(ic.ground_track) - ic.cross_track_error * std::sin(ic.ground_track);
  const double east =
      ic.along_track_error * std::sin(ic.ground_track) + ic.cross_track_error * std::cos(ic.ground_track);
  k.latitude = ic.latitude + north / RH;
  k.longitude = ic.longitude + east / (RH * std::cos(ic.latitude));
  // Set 2: groundspeed, track and altitude rate errors.
  const double vg = ic.groundspeed + ic.groundspeed_error, track = ic.ground_track + ic.ground_track_error;
  k.velocity_ned = {vg * std::cos(track), vg * std::sin(track), -(ic.altitude_rate_up + ic.altitude_rate_error)};
  // Memo eqs. 26-27: airspeed and its heading from groundspeed and wind.
  const Vector3d air = k.velocity_ned - wind;
  const double xa = std::hypot(air.x(), air.y());
  const double air_track = xa > 1e-6 ? std::atan2(air.y(), air.x()) : track;
  // Trims from the table at that airspeed; then set 3 (attitude errors).
  s.op = Masked(table_.Evaluate(xa, air.z(), cfg_.table_method), cfg_.coupled);
  double crab = 0;
  s.op.air_velocity_body =
      ZeroSideslipAirVelocity(s.op.airspeed_mps, s.op.descent_rate_mps, s.op.pitch, s.op.roll, &crab);
  s.operating_point_updates = 1;
  k.pitch = s.op.pitch + ic.pitch_error;
  k.roll = s.op.roll + ic.bank_error;
  k.yaw = std::remainder(air_track + crab + ic.heading_error, 2 * M_PI);
  // Body rates relative to inertial space for zero Euler rates: omega_ib = C^T omega_en (eq. 23).
  k.rates_body = BodyToNed(k.roll, k.pitch, k.yaw).transpose() * TransportRate(k, cfg_.earth);
  for (int c = 0; c < 4; ++c) {
    s.actuators[c] = SteadyChannel(cfg_.actuators, c, s.op.sticks[c]);
    s.equivalent_stick_m[c] = s.actuators[c].flap / cfg_.actuators.gain[c];
  }
  const double T = cfg_.operating_point_period_s;
  s.next_operating_point_time_s = (std::floor(t0 / T + 1e-9) + 1) * T;
  return s;
}

HelicopterOutputs HelicopterModel::Step(const HelicopterInputs& in, double t, double dt, HelicopterState& s) const {
  if (t + 1e-9 >= s.next_operating_point_time_s) UpdateOperatingPoint(in, t, s);
  const ActuatorDiscretization d =
      std::abs(dt - disc_.dt) < 1e-12 ? disc_ : ActuatorDiscretization::Make(cfg_.actuators, dt);
  std::array<double, 4> dstick;
  for (int c = 0; c < 4; ++c) {
    const double cmd = in.stick_valid ? in.stick_m[c] : s.op.sticks[c];
    s.equivalent_stick_m[c] = StepChannel(cfg_.actuators, d, c, cmd, s.actuators[c]);
    dstick[c] = s.equivalent_stick_m[c] - s.op.sticks[c];
  }
  const auto forces = [&](const KinematicState& k, Vector3d& f, Vector3d& w) {
    Forces(k, s, in.wind_ned, dstick, f, w);
  };
  s.kin = IntegrateRk4(s.kin, dt, forces, cfg_.earth);
  ++s.frames;
  const KinematicState& k = s.kin;
  const double vals[12] = {k.velocity_ned.x(),
                           k.velocity_ned.y(),
                           k.velocity_ned.z(),
                           k.rates_body.x(),
                           k.rates_body.y(),
                           k.rates_body.z(),
                           k.roll,
                           k.pitch,
                           k.yaw,
                           k.latitude,
                           k.longitude,
                           k.altitude_down};
  static const char* names[12] = {
      "velocity_north", "velocity_east", "velocity_down", "p",        "q",         "r",
      "roll",           "pitch",         "yaw",           "latitude", "longitude", "altitude_down"};
  for (int i = 0; i < 12; ++i)
    if (!std::isfinite(vals[i])) throw NonFiniteStateError(names[i], t + dt);
  return Observe(s, in, t + dt);
}

HelicopterOutputs HelicopterModel::Observe(const HelicopterState& s, const HelicopterInputs& in, double t) const {
  HelicopterOutputs o;
  o.time_s = t;
  o.kin = s.kin;
  o.op = s.op;
  o.wind_ned = in.wind_ned;
  o.operating_point_updates = s.operating_point_updates;
  for (int c = 0; c < 4; ++c) {
    o.equivalent_stick_m[c] = s.equivalent_stick_m[c];
    o.perturbation_stick_m[c] = s.equivalent_stick_m[c] - s.op.sticks[c];
  }
  Forces(s.kin, s, in.wind_ned, o.perturbation_stick_m, o.specific_force_body, o.angular_accel_body);
  const KinematicState d = KinematicRates(s.kin, o.specific_force_body, o.angular_accel_body, cfg_.earth);
  o.acceleration_ned = d.velocity_ned;
  o.euler_rates = {d.roll, d.pitch, d.yaw};
  o.body_to_ned = BodyToNed(s.kin.roll, s.kin.pitch, s.kin.yaw);
  o.velocity_body = o.body_to_ned.transpose() * s.kin.velocity_ned;
  // Memo eq. 19 approximation: body acceleration relative to inertial space = specific force + gravity.
  o.acceleration_body = o.specific_force_body + o.body_to_ned.transpose() * Vector3d(0, 0, cfg_.earth.gravity_mps2);
  o.airspeed_body = o.body_to_ned.transpose() * (s.kin.velocity_ned - in.wind_ned);
  o.true_airspeed = o.airspeed_body.norm();
  o.angle_of_attack = std::atan2(o.airspeed_body.z(), o.airspeed_body.x());
  o.sideslip = o.true_airspeed > 1e-9 ? std::asin(std::clamp(o.airspeed_body.y() / o.true_airspeed, -1.0, 1.0)) : 0.0;
  o.groundspeed = std::hypot(s.kin.velocity_ned.x(), s.kin.velocity_ned.y());
  o.ground_track = std::atan2(s.kin.velocity_ned.y(), s.kin.velocity_ned.x());
  o.altitude_rate_up = -s.kin.velocity_ned.z();
  return o;
}

}  // namespace avfed::models::helicopter
