// Run-time CH-47B model against closed forms: actuators and second-order sections, kinematics on
// the spherical Earth (free fall, great circle, constant-rate turn), attitude conventions,
// trimmed flight, STABDER operating-point logic, initialization (memo eqs. 26-27), bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "avfed/models/helicopter/helicopter.hpp"
#include "avfed/model_config/common.hpp"
#include "avfed/model_config/helicopter_config.hpp"
#include "config_text.hpp"

namespace mh = avfed::models::helicopter;
namespace mc = avfed::model_config;
using Eigen::Vector3d;

namespace {
constexpr double kDeg = M_PI / 180, kKnot = 1852.0 / 3600.0;

std::string SourceDir() {
  const char* s = std::getenv("AVFED_SOURCE_DIR");
  return s ? s : AVFED_TEST_SOURCE_DIR;
}
const mh::HelicopterModel& Model() {
  static const mh::HelicopterModel m = mc::LoadHelicopterModel(
      SourceDir() + "/models/helicopter/data/ch47b.toml", SourceDir() + "/models/helicopter/data/stabder_table.toml");
  return m;
}
mh::InitialConditions Start(double speed, double track = 0, double climb = 0) {
  mh::InitialConditions ic;
  ic.latitude = 40.64 * kDeg;
  ic.longitude = -74.067 * kDeg;
  ic.altitude_down = -426.7;
  ic.groundspeed = speed;
  ic.ground_track = track;
  ic.altitude_rate_up = climb;
  return ic;
}
}  // namespace

TEST(Actuators, SecondOrderSectionsMatchTheirAnalyticStepResponses) {
  const double dt = 1.0 / 32;
  for (int section = 0; section < 2; ++section) {
    mh::ActuatorConfig c;
    // Isolate one section by making the other one very fast.
    if (section == 0)
      c.boost_natural_frequency = 1e5, c.boost_damping = 0.7;
    else
      c.flapping_natural_frequency = 1e5, c.flapping_damping = 0.7;
    const auto d = mh::ActuatorDiscretization::Make(c, dt);
    mh::ActuatorChannelState s;
    const double step = 0.001;  // small enough that the rate limit does not act within a frame
    for (int k = 1; k <= 64; ++k) {
      const double y = mh::StepChannel(c, d, 1, step, s);
      const double truth = section == 0 ? mh::SecondOrderStep(0.6, 24, k * dt) : mh::SecondOrderStep(0.55, 50, k * dt);
      EXPECT_NEAR(y / step, truth, 2e-3) << "section " << section << " frame " << k;
    }
  }
}

TEST(Actuators, CascadeIsExactAgainstFineIntegration) {
  mh::ActuatorConfig c;
  const double dt = 1.0 / 32;
  const auto d = mh::ActuatorDiscretization::Make(c, dt);
  mh::ActuatorChannelState s;
  double x[4] = {0, 0, 0, 0};
  const double u = 0.002;
  for (int k = 1; k <= 32; ++k) {
    mh::StepChannel(c, d, 0, u, s);
    const int n = 2000;
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {  // RK4 of the 4-state cascade
      auto f = [&](const double* y, double* dy) {
        dy[0] = y[1];
        dy[1] = 2500 * (u - y[0]) - 2 * 0.55 * 50 * y[1];
        dy[2] = y[3];
        dy[3] = 576 * (y[0] - y[2]) - 2 * 0.6 * 24 * y[3];
      };
      double k1[4], k2[4], k3[4], k4[4], t[4];
      f(x, k1);
      for (int j = 0; j < 4; ++j) t[j] = x[j] + h / 2 * k1[j];
      f(t, k2);
      for (int j = 0; j < 4; ++j) t[j] = x[j] + h / 2 * k2[j];
      f(t, k3);
      for (int j = 0; j < 4; ++j) t[j] = x[j] + h * k3[j];
      f(t, k4);
      for (int j = 0; j < 4; ++j) x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    EXPECT_NEAR(s.boost, x[0], 1e-12);
    EXPECT_NEAR(s.flap, x[2], 1e-12);
  }
}

TEST(Actuators, PositionAndRateLimitsAreEnforced) {
  mh::ActuatorConfig c;
  c.gain = {0.4, 0.4, 0.4, 0.4};
  const double dt = 1.0 / 32;
  const auto d = mh::ActuatorDiscretization::Make(c, dt);
  mh::ActuatorChannelState s;
  double prev = 0;
  for (int k = 0; k < 200; ++k) {
    mh::StepChannel(c, d, 2, 1.0, s);  // 1 m of stick: far beyond the travel
    EXPECT_LE(s.actuator_m - prev, 0.0762 * dt + 1e-15);
    EXPECT_LE(s.actuator_m, 0.0508);
    prev = s.actuator_m;
  }
  EXPECT_DOUBLE_EQ(s.actuator_m, 0.0508);
  EXPECT_NEAR(s.flap / c.gain[2], 0.0508 / 0.4, 1e-9);  // equivalent stick = 1/gain x actuator
  // 0.0508 m at 0.0762 m/s takes 2/3 s: 21.33 frames.
  mh::ActuatorChannelState r;
  int frames = 0;
  while (r.actuator_m < 0.0508 && frames < 100) {
    mh::StepChannel(c, d, 2, 1.0, r);
    ++frames;
  }
  EXPECT_EQ(frames, 22);
}

TEST(Kinematics, FreeFallTowardsTheCentreOfTheEarth) {
  mh::EarthModel e;
  mh::KinematicState s;
  s.latitude = 40 * kDeg;
  s.longitude = -74 * kDeg;
  s.altitude_down = -1000;
  const auto none = [](const mh::KinematicState&, Vector3d& f, Vector3d& w) {
    f.setZero();
    w.setZero();
  };
  const double dt = 1.0 / 32;
  for (int k = 0; k < 320; ++k) s = mh::IntegrateRk4(s, dt, none, e);
  const double t = 10;
  EXPECT_NEAR(s.altitude_down, -1000 + 0.5 * e.gravity_mps2 * t * t, 1e-9);
  EXPECT_NEAR(s.velocity_ned.z(), e.gravity_mps2 * t, 1e-10);
  EXPECT_DOUBLE_EQ(s.latitude, 40 * kDeg);
  EXPECT_DOUBLE_EQ(s.longitude, -74 * kDeg);
  EXPECT_NEAR(s.velocity_ned.head<2>().norm(), 0, 1e-15);
}

TEST(Kinematics, BallisticFlightConservesEnergyOnTheSphere) {
  // With zero specific force the transport term is normal to V: 0.5 V^2 + g h is invariant.
  mh::EarthModel e;
  mh::KinematicState s;
  s.latitude = 60 * kDeg;
  s.altitude_down = -2000;
  s.velocity_ned = {30, 40, -10};
  const auto none = [](const mh::KinematicState&, Vector3d& f, Vector3d& w) {
    f.setZero();
    w.setZero();
  };
  auto energy = [&](const mh::KinematicState& x) {
    return 0.5 * x.velocity_ned.squaredNorm() - e.gravity_mps2 * x.altitude_down;
  };
  const double e0 = energy(s);
  for (int k = 0; k < 32 * 15; ++k) s = mh::IntegrateRk4(s, 1.0 / 32, none, e);
  EXPECT_NEAR(energy(s), e0, 1e-9 * e0);
  EXPECT_GT(s.velocity_ned.z(), 0);  // falling after 15 s
}

TEST(Kinematics, GreatCircleAtConstantGroundspeed) {
  mh::EarthModel e;
  const double V = 50, track = 60 * kDeg, L0 = 40.64 * kDeg, l0 = -74.067 * kDeg, Z = -500;
  mh::KinematicState s;
  s.latitude = L0;
  s.longitude = l0;
  s.altitude_down = Z;
  s.yaw = track;
  s.velocity_ned = {V * std::cos(track), V * std::sin(track), 0};
  const double RH = e.radius_m - Z;
  // Body level along the path: it turns with the great-circle plane at V / RH (pitch-down rate),
  // and the specific force carries the weight less the centripetal term.
  s.rates_body = {0, -V / RH, 0};
  const auto forces = [&](const mh::KinematicState&, Vector3d& f, Vector3d& w) {
    f = {0, 0, -(e.gravity_mps2 - V * V / RH)};
    w.setZero();
  };
  const double dt = 1.0 / 32, T = 600;
  for (int k = 0; k < static_cast<int>(T * 32); ++k) s = mh::IntegrateRk4(s, dt, forces, e);
  const double delta = V * T / RH;
  const double L = std::asin(std::sin(L0) * std::cos(delta) + std::cos(L0) * std::sin(delta) * std::cos(track));
  const double l =
      l0 + std::atan2(std::sin(track) * std::sin(delta) * std::cos(L0), std::cos(delta) - std::sin(L0) * std::sin(L));
  EXPECT_NEAR((s.latitude - L) * RH, 0, 0.01);
  EXPECT_NEAR((s.longitude - l) * RH * std::cos(L), 0, 0.01);
  EXPECT_NEAR(s.altitude_down, Z, 1e-4);
  EXPECT_NEAR(s.velocity_ned.norm(), V, 1e-6);
  EXPECT_NEAR(s.pitch, 0, 1e-9);
  EXPECT_NEAR(s.roll, 0, 1e-9);
}

TEST(Kinematics, ConstantRateCoordinatedTurn) {
  for (double radius : {6378163.1, 1e11}) {  // the memo's Earth, and a nearly flat one
    mh::EarthModel e;
    e.radius_m = radius;
    const double V = 50, omega = 0.1, bank = std::atan(V * omega / e.gravity_mps2);
    mh::KinematicState s;
    s.latitude = 40 * kDeg;
    s.altitude_down = -300;
    s.roll = bank;
    s.velocity_ned = {V, 0, 0};
    s.rates_body = {0, omega * std::sin(bank), omega * std::cos(bank)};
    const auto forces = [&](const mh::KinematicState&, Vector3d& f, Vector3d& w) {
      f = {0, 0, -e.gravity_mps2 / std::cos(bank)};
      w.setZero();
    };
    const double dt = 1.0 / 32;
    for (int k = 0; k < 32 * 60; ++k) s = mh::IntegrateRk4(s, dt, forces, e);
    const double t = 60, RH = e.radius_m + 300;
    const double north = (s.latitude - 40 * kDeg) * RH, east = s.longitude * RH * std::cos(40 * kDeg);
    // On the memo's Earth the local-level frame turns at V / R under a constant inertial rate, which
    // tilts the turn by ~5e-4 rad over the minute: metres, not a closed form; flat: millimetres.
    const double tol = radius > 1e8 ? 1e-3 : 2.0;
    EXPECT_NEAR(north, V / omega * std::sin(omega * t), tol) << radius;
    EXPECT_NEAR(east, V / omega * (1 - std::cos(omega * t)), tol) << radius;
    EXPECT_NEAR(std::remainder(s.yaw - omega * t, 2 * M_PI), 0, radius > 1e8 ? 1e-6 : 1e-3);
    EXPECT_NEAR(s.altitude_down, -300, radius > 1e8 ? 1e-3 : 0.5);
  }
}

TEST(Kinematics, EulerAnglesAndDirectionCosinesFollowTheConventions) {
  const Eigen::Matrix3d C = mh::BodyToNed(0.3, -0.2, 2.0);
  EXPECT_NEAR((C * C.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-15);
  EXPECT_NEAR(C.determinant(), 1, 1e-15);
  EXPECT_LT((mh::BodyToNed(0, 0.1, 0) * Vector3d::UnitX()).z(), 0);                // nose up: nose above the horizon
  EXPECT_GT((mh::BodyToNed(0.1, 0, 0) * Vector3d::UnitY()).z(), 0);                // right roll: right side down
  EXPECT_NEAR((mh::BodyToNed(0, 0, M_PI / 2) * Vector3d::UnitX()).y(), 1, 1e-15);  // yaw 90: nose east
  // A pure body roll rate rolls right and changes nothing else (no transport at rest).
  mh::KinematicState s;
  s.rates_body = {0.1, 0, 0};
  const auto d = mh::KinematicRates(s, Vector3d(0, 0, -9.80665), Vector3d::Zero(), mh::EarthModel{});
  EXPECT_DOUBLE_EQ(d.roll, 0.1);
  EXPECT_DOUBLE_EQ(d.pitch, 0);
  EXPECT_DOUBLE_EQ(d.yaw, 0);
  EXPECT_NEAR(d.velocity_ned.norm(), 0, 1e-15);
}

TEST(Helicopter, TrimmedFlightHoldsItsStateFor60Seconds) {
  // Hover, open loop, on the memo's Earth: the initialization is an exact equilibrium.
  const auto& m = Model();
  const double dt = 1.0 / 32;
  {
    mh::HelicopterState s = m.Initialize(Start(0, 30 * kDeg), Vector3d::Zero(), 0);
    const auto s0 = s;
    mh::HelicopterInputs in;  // sticks not valid: the actuators hold trim
    for (int k = 0; k < 32 * 60; ++k) m.Step(in, k * dt, dt, s);
    EXPECT_LT((s.kin.velocity_ned - s0.kin.velocity_ned).norm(), 1e-8);
    EXPECT_LT(std::abs(s.kin.pitch - s0.kin.pitch), 1e-9);
    EXPECT_LT(std::abs(s.kin.altitude_down - s0.kin.altitude_down), 1e-6);
  }
  // Forward flight: the bare CH-47B airframe is open-loop unstable (pitch divergence +0.35 1/s at
  // 60 kt, +0.83 1/s at 120 kt), so rounding alone grows by e^21..e^50 in 60 s. Open loop we check
  // the equilibrium itself (flat Earth, 5 s); over 60 s on the memo's Earth a weak attitude and
  // rate loop (as the memo's control computer provides) must hold the state.
  auto cfg = mc::ReadHelicopterParameterFile(SourceDir() + "/models/helicopter/data/ch47b.toml");
  cfg.earth.radius_m = 1e12;
  const mh::HelicopterModel flat(cfg, m.Table());
  for (double kt : {60.0, 120.0}) {
    mh::HelicopterState s = flat.Initialize(Start(kt * kKnot, 30 * kDeg), Vector3d::Zero(), 0);
    const auto s0 = s;
    mh::HelicopterInputs in;
    for (int k = 0; k < 32 * 5; ++k) flat.Step(in, k * dt, dt, s);
    EXPECT_LT((s.kin.velocity_ned - s0.kin.velocity_ned).norm(), 1e-6) << kt;
    EXPECT_LT(std::abs(s.kin.pitch - s0.kin.pitch), 1e-7) << kt;
  }
  for (double kt : {60.0, 120.0}) {
    mh::HelicopterState s = m.Initialize(Start(kt * kKnot, 30 * kDeg), Vector3d::Zero(), 0);
    const auto s0 = s;
    double worst_v = 0, worst_att = 0;
    for (int k = 0; k < 32 * 60; ++k) {
      mh::HelicopterInputs in;
      in.stick_valid = true;
      const auto& op = s.op;
      const auto& w = s.kin.rates_body;
      in.stick_m = {op.sticks[0] + 0.1 * (s.kin.pitch - op.pitch) + 0.05 * w.y(), op.sticks[1],
                    op.sticks[2] - 0.1 * (s.kin.roll - op.roll) - 0.05 * w.x(), op.sticks[3] - 0.1 * w.z()};
      in.commanded_airspeed_mps = kt * kKnot;
      in.commanded_descent_rate_mps = 0;
      m.Step(in, k * dt, dt, s);
      worst_v = std::max(worst_v, (s.kin.velocity_ned - s0.kin.velocity_ned).norm());
      worst_att = std::max({worst_att, std::abs(s.kin.pitch - s0.kin.pitch), std::abs(s.kin.roll - s0.kin.roll)});
    }
    std::printf(
        "hold %3.0f kt 60 s with attitude loop: max |dV| %.3g m/s, attitude %.3g rad, altitude %.3g m, op updates "
        "%lld\n",
        kt, worst_v, worst_att, s.kin.altitude_down - s0.kin.altitude_down,
        static_cast<long long>(s.operating_point_updates));
    EXPECT_LT(worst_v, 0.5) << kt;
    EXPECT_LT(worst_att, 0.01) << kt;
    EXPECT_LT(std::abs(s.kin.altitude_down - s0.kin.altitude_down), 10.0) << kt;
  }
}

TEST(Helicopter, StepIndependenceAtHalfTheFrameInterval) {
  // A small longitudinal doublet at 60 kt: 32 Hz and 64 Hz runs agree.
  const auto& m = Model();
  auto run = [&](int rate) {
    mh::HelicopterState s = m.Initialize(Start(60 * kKnot), Vector3d::Zero(), 0);
    const double dt = 1.0 / rate;
    for (int k = 0; k < rate * 3; ++k) {
      mh::HelicopterInputs in;
      in.stick_valid = true;
      for (int c = 0; c < 4; ++c) in.stick_m[c] = s.op.sticks[c];
      const double t = k * dt;
      in.stick_m[0] += t < 0.5 ? 0.00635 : t < 1.0 ? -0.00635 : 0.0;
      m.Step(in, t, dt, s);
    }
    return s.kin;
  };
  const auto a = run(32), b = run(64);
  std::printf("step independence: q %.6f vs %.6f, pitch %.6f vs %.6f\n", a.rates_body.y(), b.rates_body.y(), a.pitch,
              b.pitch);
  EXPECT_NEAR(a.pitch, b.pitch, 0.03 * std::abs(b.pitch - 0.0548) + 1e-4);
  EXPECT_NEAR(a.rates_body.y(), b.rates_body.y(), 0.05 * std::abs(b.rates_body.y()) + 1e-4);
  EXPECT_NEAR((a.velocity_ned - b.velocity_ned).norm(), 0, 0.01);
}

TEST(Helicopter, OperatingPointFollowsTheMemoLimitsAndRecomputesOnlyOnChange) {
  const auto& m = Model();
  mh::HelicopterState s = m.Initialize(Start(40 * kKnot), Vector3d::Zero(), 0);
  EXPECT_EQ(s.operating_point_updates, 1);
  const double dt = 1.0 / 32;
  mh::HelicopterInputs in;
  in.commanded_airspeed_mps = 100 * kKnot;  // far above the actual 40 kt
  in.commanded_descent_rate_mps = -5;       // climb command, far from level
  m.Step(in, 0, dt, s);                     // not yet due: t < 1 s
  EXPECT_EQ(s.operating_point_updates, 1);
  for (int k = 1; k < 32; ++k) m.Step(in, k * dt, dt, s);  // state at t = 1 s
  EXPECT_EQ(s.operating_point_updates, 1);
  double va, da;
  mh::HelicopterModel::ActualAirData(s.kin, Vector3d::Zero(), va, da);
  m.Step(in, 32 * dt, dt, s);  // due at t = 1 s
  EXPECT_EQ(s.operating_point_updates, 2);
  EXPECT_NEAR(s.op.airspeed_mps, va + 9.6 * kKnot, 1e-3);  // actual + 9.6 kt (the memo's 16.2 ft/s)
  EXPECT_NEAR(s.op.descent_rate_mps, da - 1.5, 1e-9);
  // A command within the window is taken as is, and an unchanged one is not recomputed.
  mh::HelicopterState h = m.Initialize(Start(0), Vector3d::Zero(), 0);
  mh::HelicopterInputs hold;
  hold.commanded_airspeed_mps = 2.0;
  hold.commanded_descent_rate_mps = 0.5;
  for (int k = 0; k < 32 * 5; ++k) m.Step(hold, k * dt, dt, h);
  EXPECT_DOUBLE_EQ(h.op.airspeed_mps, 2.0);
  EXPECT_DOUBLE_EQ(h.op.descent_rate_mps, 0.5);
  EXPECT_EQ(h.operating_point_updates, 2);  // changed once at t = 1 s, then unchanged
}

TEST(Helicopter, OperatingPointOutsideTheTableIsClampedAndFlagged) {
  const auto p = Model().Table().Evaluate(200 * kKnot, 15);
  EXPECT_TRUE(p.clamped);
  EXPECT_NEAR(p.airspeed_mps, 160 * kKnot, 1e-12);
  EXPECT_DOUBLE_EQ(p.descent_rate_mps, 10.16);
  EXPECT_FALSE(Model().Table().Evaluate(50 * kKnot, 1).clamped);
}

TEST(Helicopter, InitializationFromTheFirstWaypointFollowsMemoEquations26And27) {
  const auto& m = Model();
  mh::InitialConditions ic = Start(30.48, 90 * kDeg);
  ic.along_track_error = -30.48;
  ic.cross_track_error = 10;
  ic.altitude_error = 3.04;
  ic.groundspeed_error = 0.9144;
  ic.pitch_error = 0.01;
  ic.bank_error = -0.02;
  ic.heading_error = 0.03;
  // Wind from 180 deg (south) at 6.1 m/s: blows north; track east.
  const double W = 6.1, eta = M_PI;
  const Vector3d wind(-W * std::cos(eta), -W * std::sin(eta), 0);
  const auto s = m.Initialize(ic, wind, 0);
  const double vg = 30.48 + 0.9144, psi0 = 90 * kDeg;
  const double xa = std::sqrt(vg * vg + W * W + 2 * vg * W * std::cos(eta - psi0));  // eq. 26
  const double psiH = psi0 + std::asin(W * std::sin(eta - psi0) / xa);               // eq. 27
  EXPECT_NEAR(s.op.airspeed_mps, xa, 1e-9);
  double crab = 0;
  mh::ZeroSideslipAirVelocity(s.op.airspeed_mps, 0, s.op.pitch, s.op.roll, &crab);
  EXPECT_NEAR(s.kin.yaw, psiH + crab + 0.03, 1e-9);
  EXPECT_NEAR(s.kin.pitch, s.op.pitch + 0.01, 1e-15);
  EXPECT_NEAR(s.kin.roll, s.op.roll - 0.02, 1e-15);
  EXPECT_NEAR(s.kin.velocity_ned.y(), vg, 1e-12);
  EXPECT_NEAR(s.kin.velocity_ned.x(), 0, 1e-12);
  const double RH = 6378163.1 + 426.7 - 3.04;
  EXPECT_NEAR((s.kin.longitude - ic.longitude) * RH * std::cos(ic.latitude), -30.48, 1e-6);  // along track: east
  EXPECT_NEAR((s.kin.latitude - ic.latitude) * RH, -10, 1e-6);  // cross track: right of east = south
  EXPECT_DOUBLE_EQ(s.kin.altitude_down, -426.7 + 3.04);
  // Equivalent sticks start at the trims, and the first output is self-consistent.
  const auto o = m.Observe(s, mh::HelicopterInputs{.wind_ned = wind}, 0);
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(o.perturbation_stick_m[c], 0, 1e-15);
  EXPECT_NEAR(o.airspeed_body.norm(), xa, 1e-9);
}

TEST(Helicopter, UncoupledBlocksByDefaultAndCouplingOnRequest) {
  auto cfg = mc::ReadHelicopterParameterFile(SourceDir() + "/models/helicopter/data/ch47b.toml");
  for (bool coupled : {false, true}) {
    cfg.coupled = coupled;
    const mh::HelicopterModel m(cfg, Model().Table());
    const auto s = m.Initialize(Start(60 * kKnot), Vector3d::Zero(), 0);
    Vector3d f, w;
    m.Forces(s.kin, s, Vector3d::Zero(), {0, 0, 0.01, 0}, f, w);  // lateral stick only
    const auto s_ref = s;
    Vector3d f0, w0;
    m.Forces(s_ref.kin, s_ref, Vector3d::Zero(), {0, 0, 0, 0}, f0, w0);
    if (!coupled) {
      EXPECT_DOUBLE_EQ(f.x(), f0.x());  // no longitudinal force from a lateral input
      EXPECT_DOUBLE_EQ(f.z(), f0.z());
      EXPECT_DOUBLE_EQ(w.y(), w0.y());
    } else {
      EXPECT_NE(f.z(), f0.z());
    }
    EXPECT_GT(w.x(), w0.x());  // right stick rolls right
  }
}

TEST(Helicopter, NonFiniteStateStopsTheRunNamingTheState) {
  const auto& m = Model();
  auto s = m.Initialize(Start(20), Vector3d::Zero(), 0);
  s.kin.rates_body.y() = std::nan("");
  try {
    m.Step(mh::HelicopterInputs{}, 2.0, 1.0 / 32, s);
    FAIL() << "no exception";
  } catch (const mh::NonFiniteStateError& e) {
    EXPECT_NE(std::string(e.what()).find("'"), std::string::npos);
    EXPECT_NEAR(e.time_s, 2.0 + 1.0 / 32, 1e-12);
  }
}

TEST(Helicopter, MalformedParameterFileNamesTheKey) {
  using avfed::fedkit::ParseConfigText;
  using avfed::fedkit::ScenarioError;
  const auto f = ParseConfigText("[vehicle]\nixx = { value = 1.0, unit = \"kg m2\" }\n", "test.toml");
  EXPECT_DOUBLE_EQ(mc::ParameterNumber(f, "vehicle.ixx"), 1.0);
  try {
    mc::ReadHelicopterParameters(f);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.iyy"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.toml"), std::string::npos) << e.what();
  }
  try {
    mc::ParameterNumber(ParseConfigText("[vehicle]\nixx = { value = \"heavy\" }\n", "bad.toml"), "vehicle.ixx");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.ixx"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.toml:2:"), std::string::npos) << e.what();  // the value's line
  }
  EXPECT_THROW(ParseConfigText("[vehicle\n", "broken.toml"), ScenarioError);
  EXPECT_THROW(mc::ReadStabderTable(ParseConfigText("[header]\nairspeeds_kt = [1.0]\n", "t.toml")), ScenarioError);
}

TEST(Helicopter, ScenarioOptionsAndInitialConditionsLoadFromToml) {
  const std::string text =
      "[helicopter]\ncoupled = true\ntable_method = \"raw_linear\"\n"
      "[helicopter.initial]\nlatitude_deg = 40.64\nlongitude_deg = -74.067\naltitude_down_m = -426.7\n"
      "groundspeed_mps = 30.48\nalong_track_error_m = -30.48\naltitude_error_m = 3.04\ngroundspeed_error_mps = "
      "0.9144\n";
  mh::HelicopterConfig c;
  avfed::test::ReadChecked(text, "helicopter", [&](const avfed::fedkit::Config& h) {
    mc::ReadHelicopterOptions(h, c);
    return mc::ReadInitialConditions(h.Table("initial"));
  });
  EXPECT_TRUE(c.coupled);
  EXPECT_EQ(c.table_method, mh::TableMethod::kRawLinear);
  const auto ic = avfed::test::ReadChecked(text.substr(text.find("[helicopter.initial]")), "helicopter.initial",
                                           [](const avfed::fedkit::Config& i) { return mc::ReadInitialConditions(i); });
  EXPECT_NEAR(ic.latitude, 40.64 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(ic.along_track_error, -30.48);
  EXPECT_DOUBLE_EQ(ic.heading_error, 0);
  try {
    avfed::test::ReadChecked("[helicopter]\ntable_method = \"spline\"\n", "helicopter",
                             [&](const avfed::fedkit::Config& h) {
                               mc::ReadHelicopterOptions(h, c);
                               return 0;
                             });
    FAIL();
  } catch (const avfed::fedkit::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("helicopter.table_method"), std::string::npos);
  }
}

TEST(Helicopter, OutputsAreConsistentWithTheStateAndEachOther) {
  const auto& m = Model();
  auto s = m.Initialize(Start(40 * kKnot, 45 * kDeg), Vector3d(2, -1, 0), 0);
  mh::HelicopterInputs in;
  in.wind_ned = {2, -1, 0};
  in.stick_valid = true;
  in.stick_m = s.op.sticks;
  in.stick_m[2] += 0.005;  // some lateral stick to make the rates non-zero
  mh::HelicopterOutputs prev = m.Observe(s, in, 0);
  const double dt = 1.0 / 32;
  for (int k = 0; k < 16; ++k) {
    const auto o = m.Step(in, k * dt, dt, s);
    EXPECT_NEAR((o.body_to_ned * o.body_to_ned.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-14);
    EXPECT_NEAR((o.body_to_ned.transpose() * o.kin.velocity_ned - o.velocity_body).norm(), 0, 1e-12);
    EXPECT_NEAR((o.airspeed_body - o.body_to_ned.transpose() * (o.kin.velocity_ned - in.wind_ned)).norm(), 0, 1e-12);
    EXPECT_NEAR(std::tan(o.angle_of_attack), o.airspeed_body.z() / o.airspeed_body.x(), 1e-12);
    // Euler rates integrate to the Euler angles (trapezoid over a frame).
    EXPECT_NEAR(o.kin.roll - prev.kin.roll, 0.5 * dt * (o.euler_rates.x() + prev.euler_rates.x()), 2e-6);
    EXPECT_NEAR(o.kin.altitude_down - prev.kin.altitude_down,
                0.5 * dt * (o.kin.velocity_ned.z() + prev.kin.velocity_ned.z()), 1e-6);
    prev = o;
  }
  EXPECT_GT(s.kin.rates_body.x(), 0);  // right stick: rolling right
}

#include "avfed/models/winds/winds.hpp"

TEST(Helicopter, MemoExampleRunInitializesNearThePrintoutTrim) {
  // The memo's example run: waypoint 1, initial errors, wind model 2 shear; 20 s with a weak attitude loop.
  namespace mw = avfed::models::winds;
  const auto& m = Model();
  mw::WindConfig wc;
  wc.model = 2;
  wc.shear = {{0, 3.05, 180 * kDeg}, {304.8, 6.10, 235 * kDeg}};
  const mw::WindModel winds(wc);
  mw::WindState ws;
  mh::InitialConditions ic = Start(30.48, M_PI / 2);  // waypoint 2 lies due east
  ic.along_track_error = -30.48;
  ic.altitude_error = 3.040;
  ic.groundspeed_error = 0.9144;
  const double dt = 1.0 / 32;
  auto w0 = winds.Step({ic.altitude_down + ic.altitude_error, 31.39}, 0, dt, ws);
  auto s = m.Initialize(ic, w0.wind_ned, 0);
  std::printf(
      "memo example t = 0: airspeed %.2f ft/s, trim pitch %.3f deg, roll %.3f deg (printout 84.4 ft/s, 3.756, -0.33)\n",
      s.op.airspeed_mps / 0.3048, s.op.pitch / kDeg, s.op.roll / kDeg);
  EXPECT_NEAR(s.op.pitch / kDeg, 3.756, 1.5);
  for (int k = 0; k < 32 * 20; ++k) {
    const auto w =
        winds.Step({s.kin.altitude_down, std::hypot(s.kin.velocity_ned.x(), s.kin.velocity_ned.y())}, k + 1, dt, ws);
    mh::HelicopterInputs in;
    in.wind_ned = w.wind_ned;
    in.stick_valid = true;
    const auto& op = s.op;
    const auto& r = s.kin.rates_body;
    in.stick_m = {op.sticks[0] + 0.1 * (s.kin.pitch - op.pitch) + 0.05 * r.y(), op.sticks[1],
                  op.sticks[2] - 0.1 * (s.kin.roll - op.roll) - 0.05 * r.x(), op.sticks[3] - 0.1 * r.z()};
    const auto o = m.Step(in, k * dt, dt, s);
    ASSERT_TRUE(std::isfinite(o.kin.latitude));
  }
  EXPECT_NEAR(std::hypot(s.kin.velocity_ned.x(), s.kin.velocity_ned.y()), 31.39, 3.0);
}
