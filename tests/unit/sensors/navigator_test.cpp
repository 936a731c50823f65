// Navigation computer: perfect model, Schuler period, closed-form responses to an accelerometer
// bias and a gyro drift, the vertical-channel divergence, seven- vs nine-state agreement, zero
// errors bit for bit, configuration errors.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "avfed/models/navigator.hpp"
#include "avfed/model_config/navigator_config.hpp"
#include "config_text.hpp"

using namespace avfed::models;
using namespace avfed::models::navigator;
using avfed::fedkit::ScenarioError;

namespace {
NavigatorConfig Read(const std::string& text) {
  return avfed::test::ReadChecked("[navigator]\n" + text, "navigator", avfed::model_config::ReadNavigatorConfig);
}
}  // namespace

namespace {
constexpr double kRe = 6378163.1, kG = 9.80665;
const double kWs = std::sqrt(kG / kRe);  // Schuler frequency
constexpr double kDeg = std::numbers::pi / 180.0;

NavigatorInputs AtRest(double lat_deg = 0.0, double heading_deg = 0.0) {
  NavigatorInputs in;
  in.lat_rad = lat_deg * kDeg;
  in.lon_rad = -74.0 * kDeg;
  in.z_m = 0.0;
  const double h = heading_deg * kDeg;
  in.c_b_n << std::cos(h), -std::sin(h), 0, std::sin(h), std::cos(h), 0, 0, 0, 1;
  in.specific_force_b = Eigen::Vector3d(0, 0, -kG);
  return in;
}
NavigatorConfig Cfg(NavModel m) {
  NavigatorConfig c;
  c.model = m;
  return c;
}
bool Same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
}  // namespace

TEST(Navigator, PerfectAndZeroErrorModelsReturnTheTruthBitForBit) {
  for (NavModel m : {NavModel::kPerfect, NavModel::kSevenState, NavModel::kNineState}) {
    NavigatorConfig c = Cfg(m);
    c.earth_rate_rad_s = 7.292115e-5;
    Navigator nav(c);
    auto s = nav.InitialState();
    for (int k = 0; k < 200; ++k) {
      NavigatorInputs in = AtRest(40.64 + 1e-5 * k, 30.0);
      in.lon_rad = -74.067 * kDeg + 2e-5 * k;
      in.z_m = -426.7 + 0.3 * k;
      in.v_north_mps = 20.0 + 0.01 * k;
      in.v_east_mps = k == 5 ? -0.0 : 15.0;
      in.v_down_mps = 1.5;
      const auto o = nav.Step(in, k / 32.0, 1 / 32.0, s);
      ASSERT_TRUE(Same(o.lat_rad, in.lat_rad) && Same(o.lon_rad, in.lon_rad) && Same(o.z_m, in.z_m));
      ASSERT_TRUE(Same(o.v_north_mps, in.v_north_mps) && Same(o.v_east_mps, in.v_east_mps) &&
                  Same(o.v_down_mps, in.v_down_mps));
      ASSERT_EQ(o.tilt_north_rad, 0.0);
      ASSERT_EQ(o.tilt_east_rad, 0.0);
      ASSERT_EQ(o.tilt_down_rad, 0.0);
    }
  }
}

TEST(Navigator, SchulerPeriodForAnInitialTilt) {
  for (NavModel m : {NavModel::kNineState, NavModel::kSevenState}) {
    NavigatorConfig c = Cfg(m);
    c.initial_tilt_rad = {1e-6, 0, 0};  // the memo's example: north misalignment 1 urad
    Navigator nav(c);
    auto s = nav.InitialState();
    const double dt = 1.0;
    std::vector<double> up_crossings;
    double prev = 0;
    double worst = 0;
    for (int k = 0; k <= 16000; ++k) {
      const double t = k * dt;
      const auto o = nav.Step(AtRest(), t, dt, s);
      const double e = o.tilt_north_rad;
      // Closed form: eps_N = eps0 cos(ws t), dv_E = -g eps0 sin(ws t) / ws, dl = -eps0 (1 - cos) (equator).
      worst = std::max(worst, std::abs(e - 1e-6 * std::cos(kWs * t)));
      if (k > 0 && prev < 0 && e >= 0) up_crossings.push_back(t - dt * e / (e - prev));
      prev = e;
      if (k == 3000) {
        EXPECT_NEAR(o.v_east_mps, -kG * 1e-6 * std::sin(kWs * t) / kWs, 1e-12);
        EXPECT_NEAR(o.lon_rad - AtRest().lon_rad, -1e-6 * (1 - std::cos(kWs * t)), 1e-15);
      }
    }
    ASSERT_GE(up_crossings.size(), 3u);
    const double period = (up_crossings.back() - up_crossings.front()) / static_cast<double>(up_crossings.size() - 1);
    std::printf("%s: Schuler period %.4f min (2 pi sqrt(R/g) = %.4f min); max |tilt - closed form| = %.2g rad\n",
                m == NavModel::kNineState ? "nine_state" : "seven_state", period / 60.0,
                2 * std::numbers::pi / kWs / 60.0, worst);
    EXPECT_NEAR(period / 60.0, 84.4, 0.844);
    EXPECT_LT(worst, 1e-12);
  }
}

TEST(Navigator, AccelerometerBiasMatchesTheClosedFormSolution) {
  const double b = 0.003048;  // the memo's example bias, m/s^2
  for (double heading : {0.0, 90.0}) {
    NavigatorConfig c = Cfg(NavModel::kNineState);
    Navigator nav(c);
    auto s = nav.InitialState();
    const double lat = 40.64;
    for (int k = 0; k <= 6000; ++k) {
      const double t = k * 1.0;
      NavigatorInputs in = AtRest(lat, heading);
      in.accel_error_b = Eigen::Vector3d(b, 0, 0);  // along body x: north, then east
      const auto o = nav.Step(in, t, 1.0, s);
      // Schuler loop forced by a constant bias: dv = (b / ws) sin(ws t), tilt = -+(b / g)(1 - cos),
      // position = (b / ws^2)(1 - cos(ws t)).
      const double pos = b / (kWs * kWs) * (1 - std::cos(kWs * t));
      const double vel = b / kWs * std::sin(kWs * t);
      if (heading == 0.0) {
        ASSERT_NEAR((o.lat_rad - in.lat_rad) * kRe, pos, 1e-6 * b / (kWs * kWs)) << t;
        ASSERT_NEAR(o.v_north_mps, vel, 1e-6 * b / kWs) << t;
        ASSERT_NEAR(o.tilt_east_rad, -(b / kG) * (1 - std::cos(kWs * t)), 1e-6 * b / kG) << t;
      } else {
        ASSERT_NEAR((o.lon_rad - in.lon_rad) * kRe * std::cos(lat * kDeg), pos, 1e-6 * b / (kWs * kWs)) << t;
        ASSERT_NEAR(o.v_east_mps, vel, 1e-6 * b / kWs) << t;
        ASSERT_NEAR(o.tilt_north_rad, (b / kG) * (1 - std::cos(kWs * t)), 1e-6 * b / kG) << t;
      }
    }
  }
  std::printf("Accelerometer bias %.6f m/s^2: peak position error 2 b / ws^2 = %.1f m\n", b, 2 * b / (kWs * kWs));
}

TEST(Navigator, GyroDriftMatchesTheClosedFormSolution) {
  const double d = 0.01 * kDeg / 3600.0;  // 0.01 deg/h east-axis drift
  NavigatorConfig c = Cfg(NavModel::kSevenState);
  Navigator nav(c);
  auto s = nav.InitialState();
  for (int k = 0; k <= 10000; ++k) {
    const double t = k * 1.0;
    NavigatorInputs in = AtRest(0.0, 0.0);
    in.gyro_error_b = Eigen::Vector3d(0, d, 0);
    const auto o = nav.Step(in, t, 1.0, s);
    // eps_E' = -dvN / R - d, dvN' = g eps_E:  eps_E = -(d / ws) sin(ws t),
    // dvN = -R d (1 - cos(ws t)), dL = -d (t - sin(ws t) / ws).
    ASSERT_NEAR(o.tilt_east_rad, -(d / kWs) * std::sin(kWs * t), 1e-6 * d / kWs) << t;
    ASSERT_NEAR(o.v_north_mps, -kRe * d * (1 - std::cos(kWs * t)), 1e-6 * kRe * d) << t;
    ASSERT_NEAR(o.lat_rad - in.lat_rad, -d * (t - std::sin(kWs * t) / kWs), 1e-6 * d * 10000) << t;
  }
}

TEST(Navigator, VerticalChannelDivergesAtSqrt2gOverR) {
  NavigatorConfig c = Cfg(NavModel::kNineState);
  c.initial_rate_error = {0, 0, 0.1};  // dZ' = 0.1 m/s
  Navigator nav(c);
  auto s = nav.InitialState();
  const double k2 = std::sqrt(2 * kG / kRe);
  for (int k = 0; k <= 2000; ++k) {
    const auto o = nav.Step(AtRest(), k * 1.0, 1.0, s);
    ASSERT_NEAR(o.z_m, 0.1 * std::sinh(k2 * k) / k2, 1e-9 * (1 + std::sinh(k2 * k) / k2)) << k;
  }
}

TEST(Navigator, SevenStateEqualsNineStateHorizontalStatesWithoutVerticalExcitation) {
  NavigatorConfig c7 = Cfg(NavModel::kSevenState), c9 = Cfg(NavModel::kNineState);
  for (auto* c : {&c7, &c9}) {
    c->initial_tilt_rad = {1e-6, -2e-6, 5e-6};
    c->initial_position_error = {1e-7, -1e-7, 0};
    c->initial_rate_error = {1e-9, 2e-9, 0};
  }
  Navigator n7(c7), n9(c9);
  auto s7 = n7.InitialState();
  auto s9 = n9.InitialState();
  double worst = 0;
  for (int k = 0; k <= 5000; ++k) {
    NavigatorInputs in = AtRest(40.64, 37.0);
    in.accel_error_b = Eigen::Vector3d(0.003048, -0.001, 0);
    in.gyro_error_b = Eigen::Vector3d(1e-7, 2e-7, -1e-7);
    const auto o7 = n7.Step(in, k * 0.5, 0.5, s7);
    const auto o9 = n9.Step(in, k * 0.5, 0.5, s9);
    ASSERT_EQ(o9.error(5), 0.0);
    for (int i : {0, 1, 2, 3, 4, 6, 7}) {
      const double scale = std::max(std::abs(o9.error(i)), 1e-12);
      worst = std::max(worst, std::abs(o7.error(i) - o9.error(i)) / scale);
    }
  }
  std::printf("seven_state vs nine_state horizontal states: max relative difference %.2g\n", worst);
  EXPECT_LT(worst, 1e-9);
}

TEST(Navigator, FAndGHaveTheSchulerStructure) {
  NavigatorConfig c = Cfg(NavModel::kNineState);
  const auto m = NineStateMatrices(c, AtRest());
  // eps_E' = -dL' (dvN / R = dL'), dL'' = g / R eps_E at rest (memo state order).
  EXPECT_NEAR(m.F(1, 6), -kRe / kRe, 1e-15);
  EXPECT_NEAR(m.F(6, 1), kG / kRe, 1e-18);
  EXPECT_NEAR(m.F(8, 5), 2 * kG / kRe, 1e-18);
  EXPECT_EQ(m.G(0, 0), -1.0);
  EXPECT_NEAR(m.G(6, 3), 1.0 / kRe, 1e-20);
}

TEST(Navigator, TomlConfigAndBadInput) {
  const auto c = Read(R"(
      model = "seven_state"
      rate_hz = 32
      initial_tilt_rad = [1e-6, 0, 0])");
  EXPECT_EQ(c.model, NavModel::kSevenState);
  EXPECT_EQ(c.initial_tilt_rad[0], 1e-6);
  auto expect_error = [](const char* text, const std::string& key) {
    try {
      Read(text);
      ADD_FAILURE() << key;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("model = \"kalman\"", "navigator.model");
  expect_error("earth_radius_m = -1", "navigator.earth_radius_m");
  expect_error("model = \"seven_state\"\ninitial_position_error = [0, 0, 3]", "navigator.initial_position_error");
  expect_error("initial_tilt = 1", "navigator.initial_tilt");
}

// Independent check of the derivation: F must equal the Jacobian of the nonlinear navigation
// equations (computed - true), by central differences, moving and on a rotating Earth.
TEST(Navigator, FEqualsTheJacobianOfTheNonlinearNavigationEquations) {
  NavigatorConfig c = Cfg(NavModel::kNineState);
  c.earth_rate_rad_s = 7.292115e-5;
  NavigatorInputs in = AtRest(40.64, 0.0);
  in.z_m = -400;
  in.v_north_mps = 30;
  in.v_east_mps = 20;
  in.v_down_mps = -2;
  in.specific_force_b = Eigen::Vector3d(0.3, -0.2, -9.79);
  const double om = c.earth_rate_rad_s, re = c.earth_radius_m;
  using V9 = Eigen::Matrix<double, 9, 1>;
  auto rates = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
    const double r = re - p.z();
    return Eigen::Vector3d(v.x() / r, v.y() / (r * std::cos(p.x())), v.z());
  };
  auto vdot = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& f) {
    const double r = re - p.z(), l = p.x();
    const Eigen::Vector3d w_ie(om * std::cos(l), 0, -om * std::sin(l));
    const Eigen::Vector3d w_en(v.y() / r, -v.x() / r, -v.y() * std::tan(l) / r);
    const double g = kG * (re / r) * (re / r);
    return Eigen::Vector3d(f - (2 * w_ie + w_en).cross(v) + Eigen::Vector3d(0, 0, g));
  };
  auto w_in = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
    const double r = re - p.z(), l = p.x();
    return Eigen::Vector3d(om * std::cos(l) + v.y() / r, -v.x() / r, -om * std::sin(l) - v.y() * std::tan(l) / r);
  };
  const Eigen::Vector3d p0(in.lat_rad, in.lon_rad, in.z_m), v0(in.v_north_mps, in.v_east_mps, in.v_down_mps);
  const Eigen::Vector3d f0 = in.specific_force_b;
  // y = [eps, dp, dv] -> d/dt y (nonlinear), and x(y) = [eps, dp, rate errors].
  auto ydot = [&](const V9& y) {
    const Eigen::Vector3d eps = y.segment<3>(0), p = p0 + y.segment<3>(3), v = v0 + y.segment<3>(6);
    const Eigen::Matrix3d rot =
        Eigen::AngleAxisd(-eps.norm(), eps.norm() > 0 ? eps.normalized() : Eigen::Vector3d::UnitX()).toRotationMatrix();
    V9 d;
    d.segment<3>(0) = w_in(p, v) - w_in(p0, v0) - w_in(p0, v0).cross(eps);
    d.segment<3>(3) = rates(p, v) - rates(p0, v0);
    d.segment<3>(6) = vdot(p, v, rot * f0) - vdot(p0, v0, f0);
    return d;
  };
  auto xofy = [&](const V9& y) {
    V9 x = y;
    x.segment<3>(6) = rates(p0 + y.segment<3>(3), v0 + y.segment<3>(6)) - rates(p0, v0);
    return x;
  };
  const V9 h = (V9() << 1e-5, 1e-5, 1e-5, 1e-6, 1e-6, 1.0, 1e-2, 1e-2, 1e-2).finished();
  Matrix9 jy, t;
  for (int j = 0; j < 9; ++j) {
    V9 e = V9::Zero();
    e(j) = h(j);
    jy.col(j) = (ydot(e) - ydot(-e)) / (2 * h(j));
    t.col(j) = (xofy(e) - xofy(-e)) / (2 * h(j));
  }
  const Matrix9 expected = t * jy * t.inverse();
  const Matrix9 f = NineStateMatrices(c, in).F;
  // Compare each entry in units of its row's largest term for the perturbation sizes h.
  double worst = 0;
  for (int i = 0; i < 9; ++i) {
    const double row = expected.row(i).cwiseAbs().cwiseProduct(h.transpose()).maxCoeff();
    for (int j = 0; j < 9; ++j) {
      const double scaled = std::abs(f(i, j) - expected(i, j)) * h(j) / row;
      worst = std::max(worst, scaled);
      EXPECT_LT(scaled, 1e-6) << "F(" << i << "," << j << ") = " << f(i, j) << " vs " << expected(i, j);
    }
  }
  std::printf("F vs numerical Jacobian of the nonlinear navigation equations: max scaled difference %.2g\n", worst);
}

TEST(Navigator, SchulerPeriodOnARotatingEarth) {
  // Seven states: on a rotating Earth the Coriolis term couples the unaided (divergent) vertical
  // channel of the nine-state model into the east velocity error within a few minutes.
  NavigatorConfig c = Cfg(NavModel::kSevenState);
  c.earth_rate_rad_s = 7.292115e-5;
  c.initial_tilt_rad = {0, 1e-6, 0};
  Navigator nav(c);
  auto s = nav.InitialState();
  std::vector<double> up;
  double prev = 0;
  for (int k = 0; k <= 8000; ++k) {
    const double t = 2.0 * k;
    const double e = nav.Step(AtRest(45.0), t, 2.0, s).tilt_east_rad;
    if (k > 0 && prev < 0 && e >= 0) up.push_back(t - 2.0 * e / (e - prev));
    prev = e;
  }
  ASSERT_GE(up.size(), 3u);
  const double period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  std::printf("rotating Earth, 45 deg N: Schuler period %.3f min\n", period / 60.0);
  EXPECT_NEAR(period / 60.0, 84.4, 0.844);
}
