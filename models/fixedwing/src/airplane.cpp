#include "avfed/models/fixedwing/airplane.hpp"

#include <algorithm>
#include <cmath>

namespace avfed::models::fixedwing {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kRho0 = 1.225;       // ISA sea-level density (eq. 82a rho_0)
constexpr double kMinAirspeed = 1.0;  // m/s: nondimensional rates are taken at least at this speed
constexpr double kNoStall = 1e9;      // stall angle without a stall_angle table: never reached

const std::array<TableInfo, kTableCount>& TableInfos() {
  static const std::array<TableInfo, kTableCount> infos = [] {
    std::array<TableInfo, kTableCount> out{};
    AeroData dummy;
    int i = 0;
    ForEachTable(dummy, [&](const TableInfo& info, auto&) { out[i++] = info; });
    return out;
  }();
  return infos;
}

Matrix3d BodyToNed(double phi, double theta, double psi) {
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Matrix3d c;
  c << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp, ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,
      -st, sf * ct, cf * ct;
  return c;
}

// Gagg-Ferrar power lapse of a normally aspirated piston engine with density ratio sigma (the
// simplification the report allows for eqs. 57-73: brake power for the throttle and altitude).
double PowerLapse(double sigma) { return std::max(0.0, 1.132 * sigma - 0.132); }

// Height of the c.g. above the main-wheel contact for a pitch attitude, wings level.
double CgHeightOverWheels(const GearConfig& g, double theta) {
  return -g.main_x_m * std::sin(theta) + g.main_z_m * std::cos(theta);
}

}  // namespace

struct AirplaneModel::Evaluation {
  double altitude = 0, wheel_height = 0;
  Atmosphere atm;
  Vector3d air_body = Vector3d::Zero();
  double V = 0, Vn = 1, alpha = 0, beta = 0, alpha_rate = 0, qbar = 0, mach = 0;
  std::array<double, kMaxEngines> thrust{}, tc{};
  double thrust_total = 0, tc_sum = 0, tc_left = 0, tc_right = 0;
  std::array<double, kVariableCount> x{};
  double lift_curve = 0;  // C_L of the normal lift curve (before the stall term)
  double CL = 0, CD = 0, CY = 0, Cl = 0, Cm = 0, Cn = 0;
  double stall_angle = kNoStall;
  Vector3d force_body = Vector3d::Zero();   // aerodynamic + thrust + ground, without gravity
  Vector3d moment_body = Vector3d::Zero();  // about the c.g.
  Vector3d accel_body = Vector3d::Zero(), angular_accel = Vector3d::Zero();
  double normal = 0, friction = 0, ground_accel = 0;
  double H_E = 0, H_R = 0, H_AL = 0, H_AR = 0;
  StateVector xdot = StateVector::Zero();
};

void Config::Validate() const {
  auto positive = [&](double v, const char* field) {
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument(name + ": " + field + " must be positive");
  };
  positive(mass_kg, "mass_kg");
  positive(wing_area_m2, "wing_area_m2");
  positive(span_m, "span_m");
  positive(chord_m, "chord_m");
  positive(ixx, "ixx");
  positive(iyy, "iyy");
  positive(izz, "izz");
  positive(gravity_mps2, "gravity_mps2");
  if (engines.size() > static_cast<std::size_t>(kMaxEngines))
    throw std::invalid_argument(name + ": at most " + std::to_string(kMaxEngines) +
                                " engines (the report's T1 ... T4)");
  for (std::size_t i = 0; i < engines.size(); ++i) {
    const auto& e = engines[i];
    const std::string en = name + ": engine " + std::to_string(i + 1);
    if (!(e.max_power_w >= 0)) throw std::invalid_argument(en + " max_power_w must not be negative");
    if (!(e.propeller_rps > 0)) throw std::invalid_argument(en + " propeller_rps must be positive");
    if (!(e.propeller_diameter_m > 0)) throw std::invalid_argument(en + " propeller_diameter_m must be positive");
    if (!e.thrust_per_power.Present()) throw TableError(en + ": thrust_per_power table is missing");
    e.thrust_per_power.Validate(en + ".thrust_per_power");
  }
  if (!(gear.pitch_max_rad >= gear.pitch_min_rad))
    throw std::invalid_argument(name + ": gear pitch_max below pitch_min");
  ForEachTable(aero, [&](const TableInfo& info, const auto& t) {
    if (t.Present()) t.Validate(name + ": table " + std::string(info.name));
  });
  if (!aero.lift_basic.Present() || !aero.drag_basic.Present() || !aero.pitch_basic.Present())
    throw TableError(name + ": the tables lift_basic (f1), drag_basic (f5) and pitch_basic (f12) are required");
}

AirplaneModel::AirplaneModel(Config config) : cfg_(std::move(config)) { cfg_.Validate(); }

std::string AirplaneModel::ClampCounterName(int index) {
  if (index < kTableCount) return std::string(TableInfos()[index].name);
  return "engine" + std::to_string(index - kTableCount + 1) + ".thrust_per_power";
}

std::string AirplaneModel::ClampSummary(const ClampCounts& counts) {
  std::string out;
  for (int i = 0; i < static_cast<int>(counts.size()); ++i) {
    if (counts[i] == 0) continue;
    if (!out.empty()) out += ", ";
    out += ClampCounterName(i) + " " + std::to_string(counts[i]);
  }
  return out;
}

StateVector AirplaneModel::Pack(const State& s) {
  StateVector x;
  x << s.velocity_body, s.rates_body, s.roll, s.pitch, s.yaw, s.position_ned;
  return x;
}

void AirplaneModel::Unpack(const StateVector& x, State& s) {
  s.velocity_body = x.segment<3>(0);
  s.rates_body = x.segment<3>(3);
  s.roll = x(6);
  s.pitch = x(7);
  s.yaw = x(8);
  s.position_ned = x.segment<3>(9);
}

void AirplaneModel::Evaluate(const State& s, const Inputs& in, bool with_hinges, Evaluation& e,
                             ClampCounts* counts) const {
  const AeroData& a = cfg_.aero;
  const Constants& k = a.k;
  const ManualSettings& M = cfg_.manual;
  const double m = cfg_.mass_kg, S = cfg_.wing_area_m2, b = cfg_.span_m, c = cfg_.chord_m, g = cfg_.gravity_mps2;
  const Matrix3d Cnb = BodyToNed(s.roll, s.pitch, s.yaw);
  const Matrix3d Cbn = Cnb.transpose();

  e.altitude = -s.position_ned.z();
  e.wheel_height = e.altitude - CgHeightOverWheels(cfg_.gear, s.pitch);
  e.atm = StandardAtmosphere(cfg_.field_elevation_m + e.altitude);
  // Eqs. 7-9: relative wind. On the ground the relative wind stays in the plane of symmetry (4.312 a).
  e.air_body = s.velocity_body - Cbn * in.wind_ned;
  if (s.on_ground) e.air_body.y() = 0;
  e.V = e.air_body.norm();
  e.Vn = std::max(e.V, kMinAirspeed);
  e.alpha = std::atan2(e.air_body.z(), e.air_body.x());
  e.beta = e.V > 1e-9 ? std::asin(std::clamp(e.air_body.y() / e.V, -1.0, 1.0)) : 0.0;
  e.qbar = 0.5 * e.atm.density * e.V * e.V;
  e.mach = e.V / e.atm.speed_of_sound;  // eq. 80
  const double qS = e.qbar * S;

  // Engines (eqs. 57-79 simplified): brake power for the throttle and the density; a constant-speed
  // propeller turns it into thrust through C_T / C_P at the advance ratio J = V / (n D).
  const double sigma = e.atm.density / kRho0;
  e.thrust_total = 0;
  e.tc_sum = e.tc_left = e.tc_right = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kMaxEngines); ++i) {
    e.thrust[i] = 0;
    e.tc[i] = 0;
    if (i >= cfg_.engines.size()) continue;
    const EngineConfig& en = cfg_.engines[i];
    const double nD = en.propeller_rps * en.propeller_diameter_m;
    const double power = en.max_power_w * std::clamp(in.throttle[i], 0.0, 1.0) * PowerLapse(sigma);
    bool clamped = false;
    const double ratio = en.thrust_per_power.Lookup({std::max(e.air_body.x(), 0.0) / nD}, clamped);
    if (clamped && counts) ++(*counts)[kTableCount + i];
    e.thrust[i] = power / nD * ratio;
    e.thrust_total += e.thrust[i];
    // Eqs. 84-89, limited to the data's range (4.311: T'c goes to infinity at zero speed).
    e.tc[i] = qS > 1e-9 ? std::min(e.thrust[i] / qS, k.thrust_coefficient_max)
                        : (e.thrust[i] > 0 ? k.thrust_coefficient_max : 0);
    e.tc_sum += e.tc[i];
    if (en.lateral_position_m < 0)
      e.tc_left += e.tc[i];
    else if (en.lateral_position_m > 0)
      e.tc_right += e.tc[i];
    else {
      e.tc_left += e.tc[i] / 2;
      e.tc_right += e.tc[i] / 2;
    }
  }
  e.tc_sum = std::min(e.tc_sum, k.thrust_coefficient_max);

  auto& x = e.x;
  auto set = [&](Variable v, double value) { x[static_cast<int>(v)] = value; };
  set(Variable::kAlpha, e.alpha);
  set(Variable::kBeta, e.beta);
  set(Variable::kFlap, in.flap);
  set(Variable::kElevator, in.elevator);
  set(Variable::kRudder, in.rudder);
  set(Variable::kAileronLeft, in.aileron_left);
  set(Variable::kAileronRight, in.aileron_right);
  set(Variable::kElevatorTab, in.elevator_tab);
  set(Variable::kRudderTab, in.rudder_tab);
  set(Variable::kAileronLeftTab, in.aileron_left_tab);
  set(Variable::kAileronRightTab, in.aileron_right_tab);
  set(Variable::kThrustCoefficient, e.tc_sum);
  set(Variable::kThrustCoefficientLeft, e.tc_left);
  set(Variable::kThrustCoefficientRight, e.tc_right);
  set(Variable::kThrustCoefficientDifference, e.tc_left - e.tc_right);
  set(Variable::kMach, e.mach);
  // Eq. 29: the ground-effect term is zero from h = b up, so the variable stops there.
  set(Variable::kHeightOverSpan, std::clamp(e.wheel_height / b, 0.0, 1.0));

  // One lookup: coordinates from the table's axis list, absent tables give `absent`.
  auto look = [&](const auto& table, TableIndex id, double absent = 0.0) -> double {
    if (!table.Present()) return absent;
    const TableInfo& info = TableInfos()[static_cast<int>(id)];
    constexpr std::size_t n = std::decay_t<decltype(table)>::kDimensions;
    std::array<double, n> coords;
    for (std::size_t d = 0; d < n; ++d) coords[d] = x[static_cast<int>(info.axes[d])];
    bool clamped = false;
    const double v = table.Lookup(coords, clamped);
    if (clamped && counts) ++(*counts)[static_cast<int>(id)];
    return v;
  };
#define LOOK(member, ...) look(a.member, TableIndex::member __VA_OPT__(, ) __VA_ARGS__)

  const double al = e.alpha, be = e.beta;
  double tc_side = 0, tc_rudder_side = 0, tc_pitch = 0, tc_roll = 0, tc_yaw_damping = 0;
  for (std::size_t i = 0; i < cfg_.engines.size(); ++i) {
    const EngineConfig& en = cfg_.engines[i];
    tc_side += en.side_force * e.tc[i];
    tc_rudder_side += en.rudder_side_force * e.tc[i];
    tc_pitch += en.pitching_moment * e.tc[i];
    tc_roll += (en.rolling_moment + en.rolling_moment_sideslip * be) * e.tc[i];
    tc_yaw_damping += en.yaw_damping * e.tc[i];
  }

  // Eq. 26 lift, and the stall term (4.4): while stalled C_L is held at the dropped value.
  e.lift_curve = LOOK(lift_basic) * LOOK(lift_sideslip_factor, 1.0) +
                 LOOK(lift_elevator) * (1 + k.lift_elevator_thrust * e.tc_sum) + LOOK(lift_mach) + M[1];
  e.stall_angle = a.stall_angle.Present() ? LOOK(stall_angle) : kNoStall;
  e.CL = s.stalled ? std::min(e.lift_curve, s.stall_lift_coefficient) : e.lift_curve;
  const bool stall_increments = s.stalled && s.stall_increment_left_s > 0;
  // Eq. 27 drag (+ gear).
  e.CD = LOOK(drag_basic) + LOOK(drag_sideslip) + LOOK(drag_rudder) + LOOK(drag_elevator) + LOOK(drag_mach) +
         k.drag_gear * in.gear;
  // Eq. 28 side force.
  e.CY = LOOK(side_sideslip) + tc_side + k.side_sideslip_alpha * be * al + k.side_sideslip_flap * be * in.flap +
         LOOK(side_rudder) * (1 + tc_rudder_side) + M[3] + M[4] * be + M[5] * in.rudder;
  // Eq. 29 pitching moment (about the reference point), with ground effect f17(h) alpha.
  e.Cm = LOOK(pitch_basic) + LOOK(pitch_thrust_asymmetry) + tc_pitch + LOOK(pitch_sideslip) + LOOK(pitch_rudder) +
         k.pitch_elevator_tab * in.elevator_tab + k.pitch_gear * in.gear + LOOK(pitch_mach) +
         LOOK(pitch_ground_effect) * al + M[6] + M[7] * al + M[8] * in.elevator +
         (stall_increments ? cfg_.stall.pitch_increment : 0.0);
  // Eq. 30 yawing moment.
  e.Cn = LOOK(yaw_sideslip) + LOOK(yaw_rudder) + LOOK(yaw_thrust_asymmetry) + LOOK(yaw_aileron_left) +
         LOOK(yaw_aileron_right) + k.yaw_rudder_tab * in.rudder_tab + M[9] + M[10] * be + M[11] * in.rudder +
         (stall_increments ? s.stall_yaw_sign * cfg_.stall.yaw_increment : 0.0);
  // Eq. 31 rolling moment: aileron power reduced by wing twist (1 - V/V_d)^K27.1 and in the stall (4.4 item 3).
  double aileron_factor = 1;
  if (k.aileron_divergence_speed > 0)
    aileron_factor = std::pow(std::max(0.0, 1 - e.V / k.aileron_divergence_speed), k.aileron_reversal_exponent);
  if (s.stalled) aileron_factor *= cfg_.stall.aileron_effectiveness;
  e.Cl = LOOK(roll_sideslip) + (LOOK(roll_aileron_left) + LOOK(roll_aileron_right)) * aileron_factor +
         LOOK(roll_rudder) + tc_roll + k.roll_aileron_left_tab * in.aileron_left_tab +
         k.roll_aileron_right_tab * in.aileron_right_tab + M[12] + M[13] * be + M[14] * in.rudder;
  // Eqs. 32-37: rotary derivatives, defined per (qc/V), (pb/V), (rb/V) as in the report.
  const double Cmq = LOOK(pitch_damping), Cmad = LOOK(pitch_alpha_rate);
  const double Cnr = LOOK(yaw_damping) + tc_yaw_damping + k.yaw_damping_thrust * e.tc_sum;
  const double Cnp = LOOK(yaw_roll_rate), Clp = LOOK(roll_damping), Clr = LOOK(roll_yaw_rate);
  // Eqs. 38-39: tail moments, of which R_M and R_N are lost to structural deflection (eqs. 19-20).
  const auto& tp = k.tail_pitch;
  const auto& ty = k.tail_yaw;
  const double Cmt = tp[0] + tp[1] * in.flap + tp[2] * in.elevator + (tp[3] + tp[4] * e.tc_sum) * al;
  const double Cnt = (ty[0] + ty[1] * e.tc_sum) * be + (ty[2] + ty[3] * e.tc_sum) * in.rudder;

  const Vector3d w = s.rates_body;
  const double p = w.x(), q = w.y(), r = w.z();

  // Eqs. 13-18: wind-axis forces composed along the body axes, plus thrust along OX.
  const double ca = std::cos(al), sa = std::sin(al), cb = std::cos(be), sb = std::sin(be);
  const double lift = e.CL * qS, drag = e.CD * qS, side = e.CY * qS;
  Vector3d f_aero(-drag * ca * cb - side * ca * sb + lift * sa, -drag * sb + side * cb,
                  -drag * sa * cb - side * sa * sb - lift * ca);
  Vector3d force = f_aero + Vector3d(e.thrust_total, 0, 0);
  const Vector3d gravity_body = Cbn * Vector3d(0, 0, m * g);

  // Static moments about the reference point, then moved to the c.g. (Fig. 3: -d x F), with the
  // unsymmetrical thrust (eq. 20) and the propellers' gyroscopic moments (eqs. 19-20).
  Vector3d moment_static(qS * b * e.Cl, qS * c * (e.Cm - k.structural_pitch_reduction * Cmt),
                         qS * b * (e.Cn - k.structural_yaw_reduction * Cnt));
  moment_static -= cfg_.cg_from_reference_m.cross(f_aero);
  double h_prop = 0;
  for (std::size_t i = 0; i < cfg_.engines.size(); ++i) {
    moment_static.z() -= cfg_.engines[i].lateral_position_m * e.thrust[i];
    h_prop += cfg_.engines[i].propeller_angular_momentum;
  }
  moment_static += Vector3d(0, -r * h_prop, q * h_prop);

  const double Ix = cfg_.ixx, Iy = cfg_.iyy, Iz = cfg_.izz;
  StateVector& xd = e.xdot;
  if (!s.on_ground) {
    e.normal = e.friction = e.ground_accel = 0;
    e.force_body = force;
    // Eqs. 4-6.
    const Vector3d v = s.velocity_body;
    e.accel_body = (force + gravity_body) / m - w.cross(v);
  } else {
    // 4.312: no roll, no side force, no sideslip at the wheels, weight on the two main wheels.
    const Vector3d f_ned = Cnb * (force + gravity_body);
    e.normal = std::max(0.0, f_ned.z());
    const double mu = cfg_.gear.rolling_friction + cfg_.gear.brake_friction * 0.5 * (in.brake_left + in.brake_right);
    const Vector3d heading(std::cos(s.yaw), std::sin(s.yaw), 0);
    const double along = f_ned.dot(heading);
    const double ground_speed = s.velocity_body.x() * std::cos(s.pitch) + s.velocity_body.z() * std::sin(s.pitch);
    const double friction_limit = mu * e.normal;
    if (ground_speed > 0.01)
      e.friction = friction_limit;
    else
      e.friction = std::clamp(along, -friction_limit, friction_limit);  // at rest: static friction holds it
    e.ground_accel = (along - e.friction) / m;
    // Ground reaction and friction act at the main wheels: their moment about the c.g. (eq. 19
    // "ground reaction"), and differential braking yaws (eq. 20 "ground braking", tread G'/4).
    const Vector3d reaction_body = Cbn * Vector3d(-e.friction * heading.x(), -e.friction * heading.y(), -e.normal);
    const Vector3d wheel(cfg_.gear.main_x_m, 0, cfg_.gear.main_z_m);
    moment_static += wheel.cross(reaction_body);
    moment_static.z() += cfg_.gear.brake_friction * (in.brake_right - in.brake_left) * e.normal * cfg_.gear.tread_m / 4;
    moment_static.z() -= cfg_.gear.ground_yaw_damping * r;
    e.force_body = force + reaction_body;
    const double ct = std::cos(s.pitch), st = std::sin(s.pitch);
    e.accel_body =
        Vector3d(e.ground_accel * ct - ground_speed * st * q, 0, e.ground_accel * st + ground_speed * ct * q);
  }

  // Rate of change of angle of attack (for C_m alpha-dot, eq. 33) from the rate of change of the
  // air-relative velocity: a steady wind, fixed in earth axes, turns in body axes as the body rotates.
  const Vector3d air_accel = e.accel_body + w.cross(Cbn * in.wind_ned);
  const double uw2 = e.air_body.x() * e.air_body.x() + e.air_body.z() * e.air_body.z();
  e.alpha_rate = uw2 > 1e-6 ? (e.air_body.x() * air_accel.z() - e.air_body.z() * air_accel.x()) / uw2 : 0.0;

  // Eqs. 19-21: rotary terms.
  Vector3d moment = moment_static;
  moment.x() += qS * b * (Clp * p * b / e.Vn + Clr * r * b / e.Vn);
  moment.y() += qS * c * (Cmq * q * c / e.Vn + Cmad * e.alpha_rate * c / e.Vn);
  moment.z() += qS * b * (Cnr * r * b / e.Vn + Cnp * p * b / e.Vn);
  e.moment_body = moment;

  // Eqs. 1-3 (principal axes).
  e.angular_accel = Vector3d(moment.x() / Ix + (Iy - Iz) / Ix * q * r, moment.y() / Iy + (Iz - Ix) / Iy * r * p,
                             moment.z() / Iz + (Ix - Iy) / Iz * p * q);
  const double sf = std::sin(s.roll), cf = std::cos(s.roll), ct = std::cos(s.pitch), tt = std::tan(s.pitch);
  if (!s.on_ground) {
    xd.segment<3>(0) = e.accel_body;
    xd.segment<3>(3) = e.angular_accel;
    xd(6) = p + q * sf * tt + r * cf * tt;  // eq. 11
    xd(7) = q * cf - r * sf;                // eq. 10
    xd(8) = (q * sf + r * cf) / ct;         // eq. 12
    xd.segment<3>(9) = Cnb * s.velocity_body;
  } else {
    double qd = e.angular_accel.y();
    // The nose- or tail-wheel stop: no rotation into it.
    if ((s.pitch <= cfg_.gear.pitch_min_rad && q <= 0 && qd < 0) ||
        (s.pitch >= cfg_.gear.pitch_max_rad && q >= 0 && qd > 0))
      qd = 0;
    e.angular_accel = Vector3d(0, qd, e.angular_accel.z());
    xd.segment<3>(0) = e.accel_body;
    xd.segment<3>(3) = e.angular_accel;
    xd(6) = 0;
    xd(7) = q;
    xd(8) = r;
    const double ground_speed = s.velocity_body.x() * ct + s.velocity_body.z() * std::sin(s.pitch);
    xd(9) = ground_speed * std::cos(s.yaw);
    xd(10) = ground_speed * std::sin(s.yaw);
    xd(11) = -(-cfg_.gear.main_x_m * ct - cfg_.gear.main_z_m * std::sin(s.pitch)) * q;
  }

  if (with_hinges) {
    // Eqs. 22-25 and 40-48: hinge-moment coefficients times the surface's S c (the report's
    // hinge-moment "modulus"), times rho V^2 / 2.
    const double qc = q * c / e.Vn, ac = e.alpha_rate * c / e.Vn, rb = r * b / e.Vn, pb = p * b / e.Vn;
    const double che = LOOK(elevator_hinge) + LOOK(elevator_tab_hinge) + M[15] * al + M[16] * in.elevator;
    e.H_E = (che + LOOK(elevator_hinge_pitch_rate) * qc + LOOK(elevator_hinge_alpha_rate) * ac) * e.qbar *
            cfg_.feel.elevator_area_chord_m3;
    const double chr = LOOK(rudder_hinge) + LOOK(rudder_tab_hinge) * LOOK(rudder_tab_sideslip_factor, 1.0) +
                       LOOK(rudder_hinge_sideslip) + M[17] * be + M[18] * in.rudder;
    e.H_R = (chr + LOOK(rudder_hinge_yaw_rate) * rb) * e.qbar * cfg_.feel.rudder_area_chord_m3;
    const double chal = LOOK(aileron_left_hinge) + LOOK(aileron_left_hinge_sideslip) + LOOK(aileron_left_hinge_alpha) +
                        LOOK(aileron_left_tab_hinge) + M[19] * al + M[20] * in.aileron_left;
    const double char_ = LOOK(aileron_right_hinge) + LOOK(aileron_right_hinge_sideslip) +
                         LOOK(aileron_right_hinge_alpha) + LOOK(aileron_right_tab_hinge) + M[21] * al +
                         M[22] * in.aileron_right;
    e.H_AL = (chal + k.aileron_left_hinge_roll_rate * pb) * e.qbar * cfg_.feel.aileron_area_chord_m3;
    e.H_AR = (char_ + k.aileron_right_hinge_roll_rate * pb) * e.qbar * cfg_.feel.aileron_area_chord_m3;
  }
#undef LOOK
}

StateVector AirplaneModel::Derivative(const State& s, const Inputs& in) const {
  Evaluation e;
  Evaluate(s, in, false, e, nullptr);
  return e.xdot;
}

void AirplaneModel::ProjectGround(State& s) const {
  const GearConfig& g = cfg_.gear;
  s.roll = 0;
  s.rates_body.x() = 0;
  if (s.pitch <= g.pitch_min_rad) {
    s.pitch = g.pitch_min_rad;
    s.rates_body.y() = std::max(0.0, s.rates_body.y());
  }
  if (s.pitch >= g.pitch_max_rad) {
    s.pitch = g.pitch_max_rad;
    s.rates_body.y() = std::min(0.0, s.rates_body.y());
  }
  const double ct = std::cos(s.pitch), st = std::sin(s.pitch);
  const double ground_speed = std::max(0.0, s.velocity_body.x() * ct + s.velocity_body.z() * st);
  s.velocity_body = Vector3d(ground_speed * ct, 0, ground_speed * st);
  s.position_ned.z() = -CgHeightOverWheels(g, s.pitch);
}

void AirplaneModel::ApplyEvents(const Inputs& in, State& s) const {
  Evaluation e;
  if (s.on_ground) {
    ProjectGround(s);
    Evaluate(s, in, false, e, nullptr);
    // 4.312: the ground terms cut out when the wheels no longer carry weight.
    if (e.normal <= 0) s.on_ground = false;
  } else {
    const double wheel_height = -s.position_ned.z() - CgHeightOverWheels(cfg_.gear, s.pitch);
    if (wheel_height <= 0) {
      // Touchdown: the gear's own dynamics are not represented; the vertical motion stops.
      const Vector3d v_ned = BodyToNed(s.roll, s.pitch, s.yaw) * s.velocity_body;
      s.last_touchdown_sink_rate = v_ned.z();
      s.on_ground = true;
      s.rates_body.x() = 0;
      const double ground_speed = v_ned.x() * std::cos(s.yaw) + v_ned.y() * std::sin(s.yaw);
      s.pitch = std::clamp(s.pitch, cfg_.gear.pitch_min_rad, cfg_.gear.pitch_max_rad);
      s.velocity_body = Vector3d(ground_speed * std::cos(s.pitch), 0, ground_speed * std::sin(s.pitch));
      ProjectGround(s);
    }
  }
}

bool AirplaneModel::UpdateStall(const Evaluation& e, State& s) const {
  // Stall (4.4): entry at the stall angle, C_L dropped and held; recovery once alpha has come
  // back down far enough that the normal lift curve is at or below the held value.
  if (!s.stalled && e.alpha >= e.stall_angle && !s.on_ground) {
    s.stalled = true;
    s.stall_lift_coefficient = e.lift_curve - cfg_.stall.lift_drop;
    s.stall_increment_left_s = cfg_.stall.increment_duration_s;
    s.stall_yaw_sign = e.beta >= 0 ? 1 : -1;
    ++s.stalls;
    return true;
  }
  if (s.stalled && (s.on_ground || (e.alpha < e.stall_angle && e.lift_curve <= s.stall_lift_coefficient))) {
    s.stalled = false;
    s.stall_increment_left_s = 0;
    return true;
  }
  return false;
}

Outputs AirplaneModel::Step(const Inputs& in, double dt, State& s) const {
  const StateVector x0 = Pack(s);
  State stage = s;
  auto f = [&](const StateVector& x) {
    Unpack(x, stage);
    return Derivative(stage, in);
  };
  const StateVector k1 = f(x0);
  const StateVector k2 = f(x0 + 0.5 * dt * k1);
  const StateVector k3 = f(x0 + 0.5 * dt * k2);
  const StateVector k4 = f(x0 + dt * k3);
  const StateVector x1 = x0 + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  Unpack(x1, s);
  s.yaw = std::remainder(s.yaw, 2 * M_PI);
  // The stall's C_m and C_n increments last a fixed time (4.4 item 4); a new stall restarts them.
  if (s.stall_increment_left_s > 0) s.stall_increment_left_s = std::max(0.0, s.stall_increment_left_s - dt);
  ApplyEvents(in, s);
  s.time_s += dt;
  ++s.steps;
  static const char* names[12] = {"u", "v", "w", "p", "q", "r", "roll", "pitch", "yaw", "north", "east", "down"};
  const StateVector xs = Pack(s);
  for (int i = 0; i < 12; ++i)
    if (!std::isfinite(xs(i))) throw NonFiniteStateError(names[i], s.time_s);
  // Out-of-range lookups are counted once per step, at the instant the outputs describe. The
  // lift curve and stall angle do not depend on the stall state, so one evaluation decides the
  // stall; a change of state is evaluated again for the outputs.
  const ClampCounts before = s.clamped;
  Evaluation e;
  Evaluate(s, in, true, e, &s.clamped);
  if (UpdateStall(e, s)) Evaluate(s, in, true, e, nullptr);
  Outputs o = MakeOutputs(s, in, e);
  for (std::size_t i = 0; i < s.clamped.size(); ++i) o.clamped_lookups += s.clamped[i] - before[i];
  return o;
}

Outputs AirplaneModel::Observe(const State& s, const Inputs& in) const {
  Evaluation e;
  Evaluate(s, in, true, e, nullptr);
  return MakeOutputs(s, in, e);
}

Outputs AirplaneModel::MakeOutputs(const State& s, const Inputs&, const Evaluation& e) const {
  Outputs o;
  const double g = cfg_.gravity_mps2;
  o.time_s = s.time_s;
  o.on_ground = s.on_ground;
  o.position_ned = s.position_ned;
  o.altitude_m = e.altitude;
  o.wheel_height_m = e.wheel_height;
  const Matrix3d Cnb = BodyToNed(s.roll, s.pitch, s.yaw);
  o.velocity_body = s.velocity_body;
  o.velocity_ned = Cnb * s.velocity_body;
  o.rates_body = s.rates_body;
  o.roll = s.roll;
  o.pitch = s.pitch;
  o.yaw = s.yaw;
  o.euler_rates = Vector3d(e.xdot(6), e.xdot(7), e.xdot(8));
  o.acceleration_body = e.accel_body;
  o.angular_accel_body = e.angular_accel;
  o.specific_force_body = e.force_body / cfg_.mass_kg;
  o.load_factor = -o.specific_force_body.z() / g;
  o.true_airspeed = e.V;
  o.density = e.atm.density;
  o.indicated_airspeed = e.V * std::sqrt(e.atm.density / kRho0);  // eq. 82b
  o.mach = e.mach;
  o.alpha = e.alpha;
  o.beta = e.beta;
  o.alpha_rate = e.alpha_rate;
  o.dynamic_pressure = e.qbar;
  o.rate_of_climb = -o.velocity_ned.z();                                             // eq. 50
  o.ball_angle = std::atan2(o.specific_force_body.y(), -o.specific_force_body.z());  // eq. 55
  o.lift_coefficient = e.CL;
  o.drag_coefficient = e.CD;
  o.side_force_coefficient = e.CY;
  o.rolling_moment_coefficient = e.Cl;
  o.pitching_moment_coefficient = e.Cm;
  o.yawing_moment_coefficient = e.Cn;
  o.thrust_coefficient = e.tc_sum;
  o.thrust_n = e.thrust;
  o.thrust_total_n = e.thrust_total;
  o.stalled = s.stalled;
  o.stall_angle = e.stall_angle;
  const double margin = cfg_.stall.warning_margin_rad;
  const double onset = e.stall_angle - margin;
  o.buffet = s.stalled
                 ? 1.0
                 : (margin > 0 ? std::clamp((e.alpha - onset) / margin, 0.0, 1.0) : (e.alpha >= onset ? 1.0 : 0.0));
  o.stall_warning = !s.on_ground && (s.stalled || e.alpha >= onset);
  if (s.on_ground) o.buffet = 0;
  o.elevator_hinge_moment = e.H_E;
  o.rudder_hinge_moment = e.H_R;
  o.aileron_left_hinge_moment = e.H_AL;
  o.aileron_right_hinge_moment = e.H_AR;
  o.column_force_n = -e.H_E * cfg_.feel.elevator_gearing;
  o.pedal_force_n = -e.H_R * cfg_.feel.rudder_gearing;
  o.wheel_force_n = -(e.H_AL + e.H_AR) * cfg_.feel.aileron_gearing;
  o.normal_force_n = e.normal;
  o.friction_force_n = e.friction;
  return o;
}

State AirplaneModel::OnGround(double heading, const Inputs&) const {
  State s;
  s.on_ground = true;
  s.yaw = heading;
  // At rest the weight on the main wheels pitches the airplane onto the stop that carries it:
  // wheels ahead of the c.g. (tail-wheel airplane) -> nose up onto the tail wheel.
  s.pitch = cfg_.gear.main_x_m > 0 ? cfg_.gear.pitch_max_rad : cfg_.gear.pitch_min_rad;
  ProjectGround(s);
  return s;
}

TrimResult AirplaneModel::Trim(const TrimRequest& rq) const {
  // Unknowns: alpha, beta, elevator, roll command, rudder, throttle (or gamma), turn rate.
  constexpr int n = 7;
  using Vec = Eigen::Matrix<double, n, 1>;
  const bool turning = rq.bank_rad != 0;
  const double V = rq.airspeed_mps;
  auto build = [&](const Vec& z, State& s, Inputs& in) {
    in = Inputs{};
    in.flap = rq.flap;
    in.gear = rq.gear;
    in.elevator = z(2);
    in.SetAileron(z(3));
    in.rudder = z(4);
    const double gamma = rq.solve_throttle ? rq.flight_path_rad : z(5);
    in.SetThrottle(rq.solve_throttle ? z(5) : rq.throttle);
    const double al = z(0), be = z(1), phi = rq.bank_rad, turn = z(6);
    // Pitch for the flight path with bank and sideslip (Stevens & Lewis, rate-of-climb constraint).
    const double ca = std::cos(al) * std::cos(be);
    const double cb = std::sin(phi) * std::sin(be) + std::cos(phi) * std::sin(al) * std::cos(be);
    const double sg = std::sin(gamma);
    const double theta =
        std::atan((ca * cb + sg * std::sqrt(std::max(0.0, ca * ca - sg * sg + cb * cb))) / (ca * ca - sg * sg));
    s = State{};
    s.roll = phi;
    s.pitch = theta;
    s.yaw = rq.heading_rad;
    s.position_ned = Vector3d(0, 0, -rq.altitude_m);
    s.velocity_body = Vector3d(V * std::cos(al) * std::cos(be), V * std::sin(be), V * std::sin(al) * std::cos(be));
    s.rates_body = Vector3d(-turn * std::sin(theta), turn * std::cos(theta) * std::sin(phi),
                            turn * std::cos(theta) * std::cos(phi));
  };
  auto residual = [&](const Vec& z) {
    State s;
    Inputs in;
    build(z, s, in);
    Evaluation e;
    Evaluate(s, in, false, e, nullptr);
    Vec r;
    r.head<6>() = e.xdot.head<6>();
    r(6) = turning ? e.force_body.y() / cfg_.mass_kg : z(6);
    return r;
  };
  Vec z;
  z << 0.05, 0, 0, 0, 0, rq.solve_throttle ? 0.5 : -0.05, 0;
  TrimResult result;
  double norm = residual(z).cwiseAbs().maxCoeff();
  for (int it = 0; it < 100 && norm > 1e-10; ++it) {
    const Vec r0 = residual(z);
    Eigen::Matrix<double, n, n> J;
    for (int j = 0; j < n; ++j) {
      const double h = 1e-6;
      Vec zp = z, zm = z;
      zp(j) += h;
      zm(j) -= h;
      J.col(j) = (residual(zp) - residual(zm)) / (2 * h);
    }
    Vec dz = J.colPivHouseholderQr().solve(-r0);
    // Damped Newton: limit the angle steps to 0.1 rad and back off while the residual grows.
    const double scale = std::min(1.0, 0.1 / std::max(1e-12, dz.head<5>().cwiseAbs().maxCoeff()));
    dz *= scale;
    double lambda = 1;
    Vec next = z + dz;
    double next_norm = residual(next).cwiseAbs().maxCoeff();
    while (next_norm > norm && lambda > 1e-3) {
      lambda /= 2;
      next = z + lambda * dz;
      next_norm = residual(next).cwiseAbs().maxCoeff();
    }
    z = next;
    norm = next_norm;
    result.iterations = it + 1;
  }
  if (!(norm < 1e-6))
    throw std::runtime_error(cfg_.name + ": trim at " + std::to_string(V) + " m/s did not converge (residual " +
                             std::to_string(norm) + ")");
  build(z, result.state, result.inputs);
  result.residual = norm;
  result.flight_path_rad = rq.solve_throttle ? rq.flight_path_rad : z(5);
  if (rq.solve_throttle && (z(5) < 0 || z(5) > 1))
    throw std::runtime_error(cfg_.name + ": trim at " + std::to_string(V) + " m/s needs throttle " +
                             std::to_string(z(5)) + " (outside 0..1)");
  return result;
}

}  // namespace avfed::models::fixedwing
