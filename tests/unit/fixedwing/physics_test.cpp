// Physics of the R-64 airplane against independent truths, for both data sets: trim balance,
// short-period and phugoid modes against the classical approximations, the coordinated turn, the
// take-off ground roll, the stall, and energy in a glide.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <complex>
#include <string>
#include <vector>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/model_config/fixedwing_config.hpp"
#include "avfed/models/fixedwing/airplane.hpp"

namespace fw = avfed::models::fixedwing;
namespace mc = avfed::model_config;

namespace {

const std::string kData = std::string(AVFED_TEST_SOURCE_DIR) + "/models/fixedwing/data/";
constexpr double kDeg = M_PI / 180;

struct Case {
  const char* file;
  std::vector<double> trim_speeds;  // m/s
  double turn_speed, rotate_speed;
};

const Case kCases[] = {
    {"c172_class.toml", {33, 45, 60}, 50, 24},
    {"dc3_class.toml", {45, 65, 85}, 70, 32},
};

class FixedwingPhysics : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override { model_ = std::make_unique<fw::AirplaneModel>(mc::LoadAirplaneFile(kData + GetParam().file)); }
  const fw::AirplaneModel& model() const { return *model_; }
  double g() const { return model().config().gravity_mps2; }
  double weight() const { return model().config().mass_kg * g(); }
  std::unique_ptr<fw::AirplaneModel> model_;
};

// Numerical Jacobian of the 12 state derivatives.
Eigen::Matrix<double, 12, 12> Linearize(const fw::AirplaneModel& m, const fw::State& s0, const fw::Inputs& in) {
  Eigen::Matrix<double, 12, 12> A;
  const fw::StateVector x0 = fw::AirplaneModel::Pack(s0);
  for (int j = 0; j < 12; ++j) {
    const double h = j < 3 ? 1e-3 : 1e-5;
    fw::State sp = s0, sm = s0;
    fw::StateVector xp = x0, xm = x0;
    xp(j) += h;
    xm(j) -= h;
    fw::AirplaneModel::Unpack(xp, sp);
    fw::AirplaneModel::Unpack(xm, sm);
    A.col(j) = (m.Derivative(sp, in) - m.Derivative(sm, in)) / (2 * h);
  }
  return A;
}

// The 4x4 block of A on these states: the decoupled longitudinal (u, w, q, theta) or lateral
// (v, p, r, phi) linearization.
constexpr int kLongitudinal[4] = {0, 2, 4, 7};
constexpr int kLateral[4] = {1, 3, 5, 6};
Eigen::Matrix4d Block(const Eigen::Matrix<double, 12, 12>& A, const int (&states)[4]) {
  Eigen::Matrix4d block;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) block(i, j) = A(states[i], states[j]);
  return block;
}

struct Mode {
  double frequency = 0, damping = 0;  // undamped natural frequency (rad/s), damping ratio
};
Mode FromRoot(std::complex<double> l) { return {std::abs(l), -l.real() / std::abs(l)}; }

double CgHeightOverWheelsAtRest(const fw::State& parked) { return -parked.position_ned.z(); }

}  // namespace

TEST_P(FixedwingPhysics, TrimBalancesForcesAndMomentsAtSeveralSpeeds) {
  for (double V : GetParam().trim_speeds) {
    SCOPED_TRACE("V = " + std::to_string(V));
    const fw::TrimResult t = model().Trim({.airspeed_mps = V, .altitude_m = 1000});
    const fw::Outputs y = model().Observe(t.state, t.inputs);
    // Independent of the solver: wind-axis lift and drag with the thrust along OX (eqs. 13-18) must
    // hold the weight and cancel, and the moment coefficients vanish about the c.g.
    const double qS = y.dynamic_pressure * model().config().wing_area_m2;
    const double a = y.alpha;
    EXPECT_NEAR(y.lift_coefficient * qS + y.thrust_total_n * std::sin(a), weight(), 1e-6 * weight());
    EXPECT_NEAR(y.thrust_total_n * std::cos(a), y.drag_coefficient * qS, 1e-6 * weight());
    const double rotary_free = y.pitching_moment_coefficient;  // q = 0, alpha-dot = 0 in steady level flight
    EXPECT_NEAR(rotary_free, 0, 1e-7);
    EXPECT_NEAR(y.rolling_moment_coefficient, 0, 1e-8);
    EXPECT_NEAR(y.yawing_moment_coefficient, 0, 1e-7);
    EXPECT_GT(t.inputs.throttle[0], 0);
    EXPECT_LT(t.inputs.throttle[0], 1);
    // Held for 20 s, the trimmed airplane stays trimmed (integration and trim agree).
    fw::State s = t.state;
    fw::Outputs last;
    for (int k = 0; k < 1000; ++k) last = model().Step(t.inputs, 0.02, s);
    EXPECT_NEAR(last.true_airspeed, V, 0.05);
    EXPECT_NEAR(last.altitude_m, 1000, 0.5);
    EXPECT_EQ(last.clamped_lookups, 0);
  }
}

TEST_P(FixedwingPhysics, ShortPeriodAndPhugoidMatchTheClassicalApproximations) {
  const double V = GetParam().trim_speeds[1];
  const fw::TrimResult t = model().Trim({.airspeed_mps = V, .altitude_m = 1000});
  const fw::Outputs y = model().Observe(t.state, t.inputs);
  const auto A = Linearize(model(), t.state, t.inputs);
  const Eigen::Matrix4d Alon = Block(A, kLongitudinal);
  const Eigen::Vector4cd roots = Alon.eigenvalues();
  std::vector<std::complex<double>> upper;
  for (int i = 0; i < 4; ++i)
    if (roots(i).imag() > 0) upper.push_back(roots(i));
  ASSERT_EQ(upper.size(), 2u) << "expected two oscillatory longitudinal modes: " << roots.transpose();
  if (std::abs(upper[0]) < std::abs(upper[1])) std::swap(upper[0], upper[1]);
  const Mode sp = FromRoot(upper[0]), ph = FromRoot(upper[1]);

  // Classical approximations from the airplane's coefficients at the trim (Etkin & Reid; Nelson):
  const fw::Config& c = model().config();
  const double qbar = y.dynamic_pressure, S = c.wing_area_m2, cbar = c.chord_m, m = c.mass_kg, Iy = c.iyy;
  // Lift-curve and moment slopes: central differences of the data tables along alpha.
  auto with_alpha = [&](double da) {
    fw::State s = t.state;
    const double al = y.alpha + da;
    s.velocity_body = Eigen::Vector3d(V * std::cos(al), 0, V * std::sin(al));
    return model().Observe(s, t.inputs);
  };
  const double h = 1e-4;
  const auto yp = with_alpha(h), ym = with_alpha(-h);
  const double CLa = (yp.lift_coefficient - ym.lift_coefficient) / (2 * h);
  const double Cma = (yp.pitching_moment_coefficient - ym.pitching_moment_coefficient) / (2 * h);
  // Rotary derivatives straight from the tables (R-64 convention: per qc/V).
  bool clamped = false;
  const double tc = y.thrust_coefficient;
  const double Cmq = c.aero.pitch_damping.Lookup({tc}, clamped);
  const double Cmad = c.aero.pitch_alpha_rate.Lookup({tc}, clamped);
  const double Za = -(CLa + y.drag_coefficient) * qbar * S / m;  // m/s^2 per rad
  const double Ma = Cma * qbar * S * cbar / Iy;
  const double Mq = Cmq * qbar * S * cbar * cbar / (Iy * V);
  const double Mad = Cmad * qbar * S * cbar * cbar / (Iy * V);
  const double w_sp = std::sqrt(Za * Mq / V - Ma);
  const double z_sp = -(Mq + Mad + Za / V) / (2 * w_sp);
  // Phugoid: the classical two-state approximation with the short period quasi-static (McRuer,
  // Ashkenas & Graham 1973, ch. 5). In wind axes, with X = (T cos a - D)/m, Z = (L + T sin a)/m and
  // the static pitching moment M as functions of airspeed V and alpha, and pitch damping M_q:
  //   0 = M_V V' + M_a a' + M_q gamma',  V gamma' = Z_V V' + Z_a a',  V' = X_V V' + X_a a' - g gamma
  // give s^2 - X'' s + g Z'_V / U = 0 with U = V + Z_a M_q / M_a, Z'_V = Z_V - Z_a M_V / M_a,
  // X'' = X_V - X_a M_V / M_a - X_a M_q Z'_V / (M_a U). It keeps the power effects on the
  // coefficients (T'c ~ 1/V^3 at constant power). With Z_V = 2 g / V, X_V = -2 D / (m V) and
  // M_V = M_q = 0 it is Lanchester's omega = sqrt(2) g / V, zeta = 1 / (sqrt(2) L/D).
  auto wind_forces = [&](double dV, double da, double& X, double& Z, double& Mst) {
    fw::State s = t.state;
    const double al = y.alpha + da, Vp = V + dV;
    s.velocity_body = Eigen::Vector3d(Vp * std::cos(al), 0, Vp * std::sin(al));
    const fw::Outputs o = model().Observe(s, t.inputs);
    const double qS = o.dynamic_pressure * S;
    X = (o.thrust_total_n * std::cos(al) - o.drag_coefficient * qS) / m;
    Z = (o.lift_coefficient * qS + o.thrust_total_n * std::sin(al)) / m;
    Mst = o.pitching_moment_coefficient * qS * cbar / Iy;
  };
  double Xp, Zp, Mp, Xm, Zm, Mm, Xap, Zap, Map, Xam, Zam, Mam;
  const double dV = 1e-3 * V;
  wind_forces(dV, 0, Xp, Zp, Mp);
  wind_forces(-dV, 0, Xm, Zm, Mm);
  wind_forces(0, h, Xap, Zap, Map);
  wind_forces(0, -h, Xam, Zam, Mam);
  const double XV = (Xp - Xm) / (2 * dV), ZV = (Zp - Zm) / (2 * dV), MV = (Mp - Mm) / (2 * dV);
  const double Xa = (Xap - Xam) / (2 * h), Za2 = (Zap - Zam) / (2 * h), Ma2 = (Map - Mam) / (2 * h);
  const double U = V + Za2 * Mq / Ma2;
  const double ZVe = ZV - Za2 * MV / Ma2;
  const double XVe = XV - Xa * MV / Ma2 - Xa * Mq * ZVe / (Ma2 * U);
  const double w_ph = std::sqrt(g() * ZVe / U);
  const double z_ph = -XVe / (2 * w_ph);
  const double w_lanchester = std::sqrt(2.0) * g() / V;
  (void)clamped;
  // Phugoid damping: the classical approximate factorization of the longitudinal quartic
  // s^4 + a3 s^3 + a2 s^2 + a1 s + a0 (Etkin & Reid; Nelson sec. 4.4): s^2 + (a1 a2 - a0 a3) / a2^2 s + a0 / a2.
  // (The quasi-static two-state damping above misses the short period's share; it is printed only.)
  // The quartic's coefficients by Faddeev-LeVerrier from the linearized matrix.
  double a[5];
  a[4] = 1;
  Eigen::Matrix4d Mk = Eigen::Matrix4d::Identity();
  for (int k = 1; k <= 4; ++k) {
    const Eigen::Matrix4d AM = Alon * Mk;
    a[4 - k] = -AM.trace() / k;
    Mk = AM + a[4 - k] * Eigen::Matrix4d::Identity();
  }
  const double w_factor = std::sqrt(a[0] / a[2]);
  const double z_factor = (a[1] * a[2] - a[0] * a[3]) / (a[2] * a[2]) / (2 * w_factor);
  std::printf(
      "%s at %.0f m/s: short period %.3f rad/s zeta %.3f (classical %.3f, %.3f); phugoid %.4f rad/s zeta %.4f "
      "(quasi-static %.4f, %.4f; factorized %.4f, %.4f; Lanchester %.4f)\n",
      GetParam().file, V, sp.frequency, sp.damping, w_sp, z_sp, ph.frequency, ph.damping, w_ph, z_ph, w_factor,
      z_factor, w_lanchester);
  EXPECT_NEAR(sp.frequency, w_sp, 0.10 * w_sp);
  EXPECT_NEAR(sp.damping, z_sp, 0.10 * z_sp);
  EXPECT_NEAR(ph.frequency, w_ph, 0.10 * w_ph);
  EXPECT_NEAR(ph.frequency, w_factor, 0.10 * w_factor);
  EXPECT_NEAR(ph.damping, z_factor, 0.10 * z_factor);
  // The two modes are well separated, as the approximations assume.
  EXPECT_GT(sp.frequency, 8 * ph.frequency);
}

TEST_P(FixedwingPhysics, CoordinatedTurnHasLoadFactorOneOverCosBankAndTheBallCentred) {
  const double V = GetParam().turn_speed, bank = 30 * kDeg;
  const fw::TrimResult t = model().Trim({.airspeed_mps = V, .altitude_m = 1000, .bank_rad = bank});
  fw::State s = t.state;
  fw::Outputs y;
  double heading_change = 0, prev_yaw = s.yaw;
  const double dt = 0.02, T = 10;
  for (int k = 0; k < static_cast<int>(T / dt); ++k) {
    y = model().Step(t.inputs, dt, s);
    heading_change += std::remainder(s.yaw - prev_yaw, 2 * M_PI);
    prev_yaw = s.yaw;
  }
  // Steady level turn: net acceleration horizontal and centripetal, so |specific force| = g / cos(bank)
  // and the turn rate is g tan(bank) / V (coordinated, no sideslip acceleration).
  EXPECT_NEAR(y.load_factor, 1 / std::cos(bank), 0.01);
  EXPECT_NEAR(heading_change / T, g() * std::tan(bank) / V, 0.02 * g() * std::tan(bank) / V);
  EXPECT_NEAR(y.ball_angle, 0, 0.5 * kDeg);  // eq. 55
  EXPECT_NEAR(y.roll, bank, 1 * kDeg);
  EXPECT_NEAR(y.altitude_m, 1000, 3);
}

TEST_P(FixedwingPhysics, TakeOffGroundRollMatchesTheClosedFormEstimate) {
  fw::Inputs in;
  in.SetThrottle(1);
  in.gear = 1;
  fw::State s = model().OnGround(0, in);
  const double VR = GetParam().rotate_speed, dt = 0.01;
  fw::Outputs y = model().Observe(s, in);
  // At rest the main wheels carry the weight less the thrust's vertical component (4.312 e).
  EXPECT_NEAR(y.normal_force_n, weight() - y.thrust_total_n * std::sin(s.pitch), 1e-6 * weight());
  fw::State at_07;
  bool have_07 = false;
  int steps = 0;
  while (y.true_airspeed < VR) {
    y = model().Step(in, dt, s);
    ASSERT_TRUE(s.on_ground) << "lifted off at " << y.true_airspeed << " m/s";
    if (!have_07 && y.true_airspeed >= 0.7 * VR) {
      at_07 = s;
      have_07 = true;
    }
    ASSERT_LT(++steps, 10000);
  }
  const double distance = s.position_ned.x();
  // Closed form (Raymer 17.8; Anderson 6.7): S = W V^2 / (2 g F) with the accelerating force
  // F = T - D - mu (W - L) taken at 0.7 V_R, for the same thrust, drag and friction.
  // The state at 0.7 V_R gives exactly that speed's thrust and coefficients.
  at_07.velocity_body *= 0.7 * VR / model().Observe(at_07, in).true_airspeed;
  const fw::Outputs f = model().Observe(at_07, in);
  const double qS = f.dynamic_pressure * model().config().wing_area_m2;
  const double L = f.lift_coefficient * qS, D = f.drag_coefficient * qS;
  const double ca = std::cos(f.alpha), sa = std::sin(f.alpha);
  const double mu = model().config().gear.rolling_friction;
  const double T = f.thrust_total_n;
  const double F = T * ca - D - mu * (weight() - L - T * sa);
  const double estimate = weight() * VR * VR / (2 * g() * F);
  std::printf("%s: ground roll to %.0f m/s: %.1f m (closed form %.1f m)\n", GetParam().file, VR, distance, estimate);
  EXPECT_NEAR(distance, estimate, 0.05 * estimate);
  EXPECT_NEAR(s.position_ned.y(), 0, 0.01);  // no side force, no sideslip (4.312 c, d)
  EXPECT_EQ(s.roll, 0);

  // Differential braking (eq. 20 ground braking): the right brake yaws the nose right.
  {
    fw::State turning = s;
    fw::Inputs right = in;
    right.SetThrottle(0);
    right.brake_right = 1;
    for (int k = 0; k < 50; ++k) model().Step(right, dt, turning);
    EXPECT_GT(turning.rates_body.z(), 0);
    EXPECT_GT(turning.yaw, 0);
    EXPECT_TRUE(turning.on_ground);
  }
  // Brakes: full brakes from V_R stop the airplane; the stopping distance bounds the decelerating force.
  fw::Inputs stop = in;
  stop.SetThrottle(0);
  stop.brake_left = stop.brake_right = 1;
  const double x0 = s.position_ned.x();
  for (int k = 0; k < 20000 && y.true_airspeed > 0.05; ++k) y = model().Step(stop, dt, s);
  const double mu_full = mu + model().config().gear.brake_friction;
  EXPECT_LT(y.true_airspeed, 0.1);
  EXPECT_LT(s.position_ned.x() - x0,
            VR * VR / (2 * g() * mu_full * 0.5));  // at least half the weight on the wheels on average
  EXPECT_GT(s.position_ned.x() - x0, VR * VR / (2 * g() * (mu_full + 0.2)));
}

TEST_P(FixedwingPhysics, StallWarningComesBeforeMaximumLiftAndTheStallIsRecovered) {
  const double Vs = std::sqrt(2 * weight() / (1.225 * model().config().wing_area_m2 * 1.5));
  fw::TrimResult t = model().Trim({.airspeed_mps = 1.4 * Vs, .altitude_m = 1500});
  fw::State s = t.state;
  fw::Inputs in = t.inputs;
  const double dt = 0.02;
  double warning_alpha = NAN, warning_cl = NAN, max_cl_before_stall = 0, stall_alpha = NAN;
  bool stalled = false, recovered = false;
  double max_rate = 0, min_speed = 1e9;
  for (int k = 0; k < 6000; ++k) {
    const double time = k * dt;
    if (!stalled)
      in.elevator = t.inputs.elevator - 0.5 * kDeg * time;  // a slow pull
    else if (s.stalled)
      in.elevator = t.inputs.elevator + 3 * kDeg;  // stick forward
    const fw::Outputs y = model().Step(in, dt, s);
    for (int i = 0; i < 12; ++i) ASSERT_TRUE(std::isfinite(fw::AirplaneModel::Pack(s)(i)));
    max_rate = std::max(max_rate, y.rates_body.cwiseAbs().maxCoeff());
    min_speed = std::min(min_speed, y.true_airspeed);
    if (std::getenv("FWDEBUG") && k % 50 == 0)
      std::printf("t %.1f V %.1f a %.2f de %.2f CL %.3f st %d warn %d q %.3f h %.0f\n", time, y.true_airspeed,
                  y.alpha / kDeg, in.elevator / kDeg, y.lift_coefficient, y.stalled, y.stall_warning, y.rates_body.y(),
                  y.altitude_m);
    if (!stalled && y.stall_warning && std::isnan(warning_alpha)) {
      warning_alpha = y.alpha;
      warning_cl = y.lift_coefficient;
    }
    if (!stalled && !y.stalled) max_cl_before_stall = std::max(max_cl_before_stall, y.lift_coefficient);
    if (!stalled && y.stalled) {
      stalled = true;
      stall_alpha = y.alpha;
      EXPECT_EQ(y.buffet, 1.0);
    }
    if (stalled && !y.stalled) {
      recovered = true;
      EXPECT_LT(y.lift_coefficient, max_cl_before_stall);
      break;
    }
  }
  ASSERT_FALSE(std::isnan(warning_alpha)) << "no stall warning";
  ASSERT_TRUE(stalled);
  EXPECT_TRUE(recovered);
  EXPECT_LT(warning_alpha, stall_alpha - 1 * kDeg);
  EXPECT_LT(warning_cl, max_cl_before_stall - 0.02);
  EXPECT_EQ(s.stalls, 1);
  EXPECT_LT(max_rate, 2.0);  // no blow-up
  EXPECT_GT(min_speed, 0.5 * Vs);
  // After the recovery the airplane flies normally again: 30 s more with the trim controls.
  for (int k = 0; k < 1500; ++k) model().Step(t.inputs, dt, s);
  EXPECT_FALSE(s.stalled);
  EXPECT_GT(s.position_ned.z(), -3000);
}

TEST_P(FixedwingPhysics, GlideTurnsPotentialIntoKineticEnergyLessTheDragWork) {
  const fw::TrimResult t = model().Trim(
      {.airspeed_mps = GetParam().trim_speeds[1], .altitude_m = 2000, .solve_throttle = false, .throttle = 0});
  EXPECT_LT(t.flight_path_rad, 0);
  fw::State s = t.state;
  s.pitch -= 5 * kDeg;  // nose down: a phugoid exchanges height and speed
  s.velocity_body = Eigen::AngleAxisd(-5 * kDeg, Eigen::Vector3d::UnitY()) * s.velocity_body;
  const double m = model().config().mass_kg, dt = 0.01;
  auto energy = [&](const fw::Outputs& o) { return 0.5 * m * o.velocity_body.squaredNorm() + m * g() * o.altitude_m; };
  fw::Outputs y = model().Observe(s, t.inputs);
  const double e0 = energy(y), h0 = y.altitude_m, v0 = y.true_airspeed;
  double work = 0, power_prev = y.specific_force_body.dot(y.velocity_body) * m, vmax = v0;
  for (int k = 0; k < 3000; ++k) {
    y = model().Step(t.inputs, dt, s);
    const double power = y.specific_force_body.dot(y.velocity_body) * m;  // aerodynamic force . velocity
    work += 0.5 * (power + power_prev) * dt;
    power_prev = power;
    vmax = std::max(vmax, y.true_airspeed);
  }
  EXPECT_GT(vmax, v0 + 1);           // height was traded for speed
  EXPECT_LT(y.altitude_m, h0 - 50);  // and lost to drag
  EXPECT_LT(work, 0);
  EXPECT_NEAR(energy(y) - e0, work, 2e-3 * std::abs(work));
}

TEST_P(FixedwingPhysics, RollSubsidenceMatchesTheOneDegreeOfFreedomApproximation) {
  const double V = GetParam().trim_speeds[1];
  const fw::TrimResult t = model().Trim({.airspeed_mps = V, .altitude_m = 1000});
  const fw::Outputs y = model().Observe(t.state, t.inputs);
  const auto A = Linearize(model(), t.state, t.inputs);
  const Eigen::Vector4cd roots = Block(A, kLateral).eigenvalues();
  double roll_root = 0;
  for (int i = 0; i < 4; ++i)
    if (std::abs(roots(i).imag()) < 1e-9 && roots(i).real() < roll_root) roll_root = roots(i).real();
  // Roll subsidence ~ L_p = C_lp (b / V) qbar S b / I_x (eq. 36 convention, per pb/V).
  bool clamped = false;
  const fw::Config& c = model().config();
  const double Clp = c.aero.roll_damping.Lookup({y.alpha, t.inputs.flap}, clamped);
  const double Lp = Clp * c.span_m / V * y.dynamic_pressure * c.wing_area_m2 * c.span_m / c.ixx;
  std::printf("%s: roll mode %.3f 1/s (L_p %.3f)\n", GetParam().file, roll_root, Lp);
  EXPECT_NEAR(roll_root, Lp, 0.10 * std::abs(Lp));
}

TEST_P(FixedwingPhysics, HingeMomentsScaleWithDynamicPressureAndResistDeflection) {
  const fw::TrimResult t = model().Trim({.airspeed_mps = GetParam().trim_speeds[1], .altitude_m = 1000});
  fw::Inputs in = t.inputs;
  in.SetThrottle(0);  // no slipstream term: the hinge coefficients depend on alpha and deflections only
  in.rudder = 5 * kDeg;
  in.SetAileron(5 * kDeg);
  fw::State s = t.state;
  const fw::Outputs y1 = model().Observe(s, in);
  s.velocity_body *= std::sqrt(2.0);  // same alpha and beta, twice the dynamic pressure
  const fw::Outputs y2 = model().Observe(s, in);
  // Eqs. 22-25: H = K_H rho V^2 / 2 at the same coefficients (rates are zero in straight flight).
  EXPECT_NEAR(y2.elevator_hinge_moment, 2 * y1.elevator_hinge_moment, 1e-9 * std::abs(y1.elevator_hinge_moment) + 1e-9);
  EXPECT_NEAR(y2.rudder_hinge_moment, 2 * y1.rudder_hinge_moment, 1e-9 * std::abs(y1.rudder_hinge_moment));
  EXPECT_NEAR(y2.wheel_force_n, 2 * y1.wheel_force_n, 1e-9 * std::abs(y1.wheel_force_n));
  // Restoring surfaces: holding a deflection takes a force toward it.
  EXPECT_GT(y1.pedal_force_n, 0);
  EXPECT_GT(y1.wheel_force_n, 0);
  fw::Inputs more = in;
  more.elevator += 2 * kDeg;
  EXPECT_GT(model().Observe(t.state, more).column_force_n, model().Observe(t.state, in).column_force_n);
  // A roll rate adds aileron-hinge damping only through K43/K44 (zero in these data): no change.
  fw::State rolling = t.state;
  rolling.rates_body.x() = 0.2;
  EXPECT_NEAR(model().Observe(rolling, in).wheel_force_n, y1.wheel_force_n, 1e-9 * std::abs(y1.wheel_force_n));
}

TEST_P(FixedwingPhysics, EngineFailureYawsTowardTheDeadEngine) {
  if (model().config().engines.size() < 2) GTEST_SKIP() << "single engine";
  const fw::TrimResult t = model().Trim({.airspeed_mps = GetParam().trim_speeds[1], .altitude_m = 1000});
  fw::Inputs failed = t.inputs;
  failed.throttle[0] = 0;  // left engine (y < 0)
  const fw::Outputs before = model().Observe(t.state, t.inputs);
  const fw::Outputs after = model().Observe(t.state, failed);
  const double y_right = model().config().engines[1].lateral_position_m;
  ASSERT_GT(y_right, 0);
  // Eq. 20 unsymmetrical thrust: the live right engine's thrust times its arm yaws the nose left;
  // the slipstream terms (f19.1) add about a tenth in these data.
  const double dN = (after.angular_accel_body.z() - before.angular_accel_body.z()) * model().config().izz;
  EXPECT_LT(dN, -0.9 * y_right * after.thrust_n[1]);
  EXPECT_GT(dN, -1.3 * y_right * after.thrust_n[1]);
  fw::State s = t.state;
  for (int k = 0; k < 100; ++k) model().Step(failed, 0.02, s);
  EXPECT_LT(s.rates_body.z(), 0);
  EXPECT_LT(std::remainder(s.yaw - t.state.yaw, 2 * M_PI), 0);
}

TEST_P(FixedwingPhysics, LandingTouchesDownAndBrakesToAStop) {
  const fw::Config& c = model().config();
  const double flap = c.aero.lift_basic.axes[1].back();
  const double Vs = std::sqrt(2 * weight() / (1.225 * c.wing_area_m2 * 1.9));
  const fw::TrimResult t =
      model().Trim({.airspeed_mps = 1.3 * Vs, .altitude_m = 30, .flight_path_rad = -3 * kDeg, .flap = flap, .gear = 1});
  fw::State s = t.state;
  fw::Inputs in = t.inputs;
  fw::Outputs y;
  const double dt = 0.01;
  int k = 0;
  double last_airborne_pitch = s.pitch;
  for (; k < 20000 && !s.on_ground; ++k) {
    last_airborne_pitch = s.pitch;
    y = model().Step(in, dt, s);
  }
  ASSERT_TRUE(s.on_ground) << "no touchdown";
  // Hands off, no flare: eq. 29's ground effect (more stability near the ground, f17(h) alpha)
  // pitches the nose down as the wheels near the runway, so the airplane arrives at the approach's
  // sink rate or a little above it, nose lower than on the approach.
  const double approach_sink = 1.3 * Vs * std::sin(3 * kDeg);
  EXPECT_GT(s.last_touchdown_sink_rate, 0.8 * approach_sink);
  EXPECT_LT(s.last_touchdown_sink_rate, 1.5 * approach_sink);
  EXPECT_LT(last_airborne_pitch, t.state.pitch - 0.5 * kDeg);
  EXPECT_EQ(s.roll, 0);
  in.SetThrottle(0);
  in.brake_left = in.brake_right = 1;
  in.elevator = 0;
  for (; k < 40000 && y.true_airspeed > 0.05; ++k) {
    y = model().Step(in, dt, s);
    ASSERT_TRUE(s.on_ground) << "bounced at " << y.true_airspeed << " m/s";
  }
  EXPECT_LT(y.true_airspeed, 0.1);
  EXPECT_GE(s.pitch, c.gear.pitch_min_rad);
  EXPECT_LE(s.pitch, c.gear.pitch_max_rad);
  EXPECT_FALSE(y.stall_warning);  // no buffet on the ground
}

TEST_P(FixedwingPhysics, RunsAreBitForBitRepeatable) {
  const fw::TrimResult t =
      model().Trim({.airspeed_mps = GetParam().trim_speeds[0], .altitude_m = 500, .bank_rad = 20 * kDeg});
  auto run = [&] {
    fw::State s = t.state;
    fw::Inputs in = t.inputs;
    for (int k = 0; k < 2000; ++k) {
      in.elevator = t.inputs.elevator - 0.002 * (k % 400);
      model().Step(in, 1.0 / 32, s);
    }
    return fw::AirplaneModel::Pack(s);
  };
  const fw::StateVector a = run(), b = run();
  for (int i = 0; i < 12; ++i) EXPECT_EQ(a(i), b(i));
}

TEST_P(FixedwingPhysics, SteadyWindOnlyCarriesTheAirplaneAlong) {
  // Galilean invariance: in a uniform steady wind the motion relative to the air is the same as in
  // calm air, and the track is displaced by the wind times the time.
  const fw::TrimResult t =
      model().Trim({.airspeed_mps = GetParam().trim_speeds[1], .altitude_m = 1500, .bank_rad = 15 * kDeg});
  const Eigen::Vector3d wind(8, -5, 0);
  fw::State calm = t.state, windy = t.state;
  {  // ground velocity = air velocity + wind, in body axes
    const double cf = std::cos(t.state.roll), sf = std::sin(t.state.roll), ct = std::cos(t.state.pitch),
                 st = std::sin(t.state.pitch);
    const double cp = std::cos(t.state.yaw), sp = std::sin(t.state.yaw);
    Eigen::Matrix3d Cnb;
    Cnb << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp, ct * sp, sf * st * sp + cf * cp,
        cf * st * sp - sf * cp, -st, sf * ct, cf * ct;
    windy.velocity_body = t.state.velocity_body + Cnb.transpose() * wind;
  }
  fw::Inputs in_windy = t.inputs;
  in_windy.wind_ned = wind;
  fw::Outputs yc, yw;
  const double dt = 0.02;
  const int n = 1000;
  for (int k = 0; k < n; ++k) {
    fw::Inputs in = t.inputs;
    in.elevator += 0.5 * kDeg * std::sin(0.5 * k * dt);
    fw::Inputs inw = in;
    inw.wind_ned = wind;
    yc = model().Step(in, dt, calm);
    yw = model().Step(inw, dt, windy);
  }
  EXPECT_NEAR(yw.true_airspeed, yc.true_airspeed, 1e-6);
  EXPECT_NEAR(yw.alpha, yc.alpha, 1e-8);
  EXPECT_NEAR(yw.beta, yc.beta, 1e-8);
  EXPECT_NEAR(windy.roll, calm.roll, 1e-8);
  const Eigen::Vector3d drift = windy.position_ned - calm.position_ned;
  EXPECT_NEAR((drift - wind * n * dt).norm(), 0, 1e-4);
}

TEST_P(FixedwingPhysics, TakesOffAndClimbsOutWithTheClimbElevator) {
  const fw::Config& c = model().config();
  const double Vs = std::sqrt(2 * weight() / (1.225 * c.wing_area_m2 * 1.5));
  // The steady full-power climb at 1.3 V_s: its elevator is what the pilot holds after rotation.
  const fw::TrimResult climb =
      model().Trim({.airspeed_mps = 1.3 * Vs, .altitude_m = 100, .gear = 1, .solve_throttle = false, .throttle = 1});
  ASSERT_GT(climb.flight_path_rad, 0);
  fw::Inputs in;
  in.SetThrottle(1);
  fw::State s = model().OnGround(0, in);
  fw::Outputs y = model().Observe(s, in);
  const double dt = 0.01;
  double liftoff_distance = -1, max_alpha = 0;
  const double obstacle = 15 + CgHeightOverWheelsAtRest(s);  // 50 ft under the wheels
  for (int k = 0; k < 12000 && y.altitude_m < obstacle; ++k) {
    // Rotate at 1.1 V_s with 5 deg more up-elevator than the climb needs, then hold the climb's.
    if (s.on_ground && y.true_airspeed > 1.1 * Vs) in.elevator = climb.inputs.elevator - 5 * kDeg;
    if (!s.on_ground) in.elevator = climb.inputs.elevator;
    y = model().Step(in, dt, s);
    if (!s.on_ground && liftoff_distance < 0) liftoff_distance = s.position_ned.x();
    if (!s.on_ground) max_alpha = std::max(max_alpha, y.alpha);
    ASSERT_FALSE(s.stalled);
  }
  ASSERT_GT(liftoff_distance, 0) << "no lift-off";
  EXPECT_GE(y.altitude_m, obstacle);
  std::printf("%s: lift-off after %.0f m, 15 m at %.0f m\n", GetParam().file, liftoff_distance, s.position_ned.x());
  EXPECT_LT(s.position_ned.x(), 3 * liftoff_distance);
  EXPECT_GT(y.rate_of_climb, 0);
  EXPECT_LT(max_alpha, y.stall_angle);
}

TEST_P(FixedwingPhysics, DutchRollMatchesTheClassicalApproximation) {
  const double V = GetParam().trim_speeds[1];
  const fw::TrimResult t = model().Trim({.airspeed_mps = V, .altitude_m = 1000});
  const fw::Outputs y = model().Observe(t.state, t.inputs);
  const auto A = Linearize(model(), t.state, t.inputs);
  const Eigen::Vector4cd roots = Block(A, kLateral).eigenvalues();
  std::complex<double> dr = 0;
  for (int i = 0; i < 4; ++i)
    if (roots(i).imag() > 1e-6) dr = roots(i);
  ASSERT_NE(dr.imag(), 0) << roots.transpose();
  const Mode mode = FromRoot(dr);
  // Sideslip and yaw-rate derivatives from the tables (slopes along beta, R-64 rb/V convention);
  // Nelson's three-degree-of-freedom (v, r) approximation:
  //   omega^2 = N_beta + (Y_beta N_r - N_beta Y_r) / V, Y_r = 0 here (R-64 has no side force due to r).
  const fw::Config& c = model().config();
  auto with_beta = [&](double b) {
    fw::State s = t.state;
    s.velocity_body =
        Eigen::Vector3d(V * std::cos(y.alpha) * std::cos(b), V * std::sin(b), V * std::sin(y.alpha) * std::cos(b));
    return model().Observe(s, t.inputs);
  };
  const double h = 1e-4;
  const auto yp = with_beta(h), ym = with_beta(-h);
  const double qS = y.dynamic_pressure * c.wing_area_m2;
  const double Cnb = (yp.yawing_moment_coefficient - ym.yawing_moment_coefficient) / (2 * h);
  const double CYb = (yp.side_force_coefficient - ym.side_force_coefficient) / (2 * h);
  bool clamped = false;
  const double Cnr = c.aero.yaw_damping.Lookup({y.alpha, t.inputs.flap}, clamped);
  const double Nb = Cnb * qS * c.span_m / c.izz, Yb = CYb * qS / c.mass_kg;
  const double Nr = Cnr * qS * c.span_m * c.span_m / (c.izz * V);
  const double w_dr = std::sqrt(Nb + Yb * Nr / V);
  const double z_dr = -(Yb + V * Nr) / (2 * w_dr * V);
  std::printf("%s: Dutch roll %.3f rad/s zeta %.3f (approximation %.3f, %.3f)\n", GetParam().file, mode.frequency,
              mode.damping, w_dr, z_dr);
  // The approximation leaves out the roll coupling (8-9 % on the frequency with these data).
  EXPECT_NEAR(mode.frequency, w_dr, 0.10 * w_dr);
  EXPECT_NEAR(mode.damping, z_dr, 0.10 * z_dr);
}

INSTANTIATE_TEST_SUITE_P(BothAirplanes, FixedwingPhysics, ::testing::ValuesIn(kCases), [](const auto& info) {
  const std::string f = info.param.file;
  return f.substr(0, f.find('_'));
});
