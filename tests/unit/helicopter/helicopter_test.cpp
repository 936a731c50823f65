// Run-time CH-47B model against closed forms: actuators and second-order sections, kinematics on
// the spherical Earth (free fall, great circle, constant-rate turn), attitude conventions,
// trimmed flight, STABDER operating-point logic, initialization (memo eqs. 26-27), bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "avfed/models/helicopter/helicopter.hpp"
#include "avfed/models/helicopter/params.hpp"

namespace mh = avfed::models::helicopter;
using Eigen::Vector3d;

namespace {
constexpr double kDeg = M_PI / 180, kKnot = 1852.0 / 3600.0;

std::string SourceDir() {
  const char* s = std::getenv("AVFED_SOURCE_DIR");
  return s ? s : AVFED_TEST_SOURCE_DIR;
}
const mh::HelicopterModel& Model() {
  static const mh::HelicopterModel m = mh::HelicopterModel::Load(SourceDir() + "/models/helicopter/data/ch47b.toml",
                                                                 SourceDir() + "/models/helicopter/data/stabder_table.toml");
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
    if (section == 0) c.boost_natural_frequency = 1e5, c.boost_damping = 0.7;
    else c.flapping_natural_frequency = 1e5, c.flapping_damping = 0.7;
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
  const double l = l0 + std::atan2(std::sin(track) * std::sin(delta) * std::cos(L0), std::cos(delta) - std::sin(L0) * std::sin(L));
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
  EXPECT_LT((mh::BodyToNed(0, 0.1, 0) * Vector3d::UnitX()).z(), 0);   // nose up: nose above the horizon
  EXPECT_GT((mh::BodyToNed(0.1, 0, 0) * Vector3d::UnitY()).z(), 0);   // right roll: right side down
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
  auto cfg = mh::HelicopterConfig::FromParameters(mh::ParameterFile::Load(SourceDir() + "/models/helicopter/data/ch47b.toml"));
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
    std::printf("hold %3.0f kt 60 s with attitude loop: max |dV| %.3g m/s, attitude %.3g rad, altitude %.3g m, op updates %lld\n",
                kt, worst_v, worst_att, s.kin.altitude_down - s0.kin.altitude_down, static_cast<long long>(s.operating_point_updates));
    EXPECT_LT(worst_v, 0.5) << kt;
    EXPECT_LT(worst_att, 0.01) << kt;
    EXPECT_LT(std::abs(s.kin.altitude_down - s0.kin.altitude_down), 10.0) << kt;
  }
}
