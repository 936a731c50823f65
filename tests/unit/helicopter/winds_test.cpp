// Winds models 1-3 (NASA TM X-3491): equalities between the models, shear interpolation, and the
// statistics of the exponentially correlated winds and gusts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "avfed/model_config/winds_config.hpp"
#include "config_text.hpp"
#include "avfed/models/winds/winds.hpp"

namespace mw = avfed::models::winds;

namespace {
constexpr double kDeg = M_PI / 180;
bool BitEqual(const mw::WindSample& a, const mw::WindSample& b) {
  return std::memcmp(a.wind_ned.data(), b.wind_ned.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(&a.horizontal_speed_mps, &b.horizontal_speed_mps, sizeof(double)) == 0 &&
         std::memcmp(&a.direction_from_north_rad, &b.direction_from_north_rad, sizeof(double)) == 0 &&
         std::memcmp(&a.vertical_speed_mps, &b.vertical_speed_mps, sizeof(double)) == 0;
}
mw::WindConfig MemoShear(int model) {
  // The memo's example run: 0 m from 180 deg, 304.8 m from 235 deg (speeds 3.05, 6.10 m/s: the memo's are illegible in
  // our copy).
  mw::WindConfig c;
  c.model = model;
  c.shear = {{0, 3.05, 180 * kDeg}, {304.8, 6.10, 235 * kDeg}};
  return c;
}
}  // namespace

TEST(Winds, ModelTwoWithoutPointsEqualsModelOne) {
  mw::WindConfig one;
  mw::WindConfig two;
  two.model = 2;
  const mw::WindModel a(one), b(two);
  mw::WindState sa, sb;
  for (int k = 0; k < 100; ++k) {
    const mw::WindInputs in{-10.0 * k, 30};
    EXPECT_TRUE(BitEqual(a.Step(in, k, 1.0 / 32, sa), b.Step(in, k, 1.0 / 32, sb)));
  }
  EXPECT_EQ(a.Step({-100, 30}, 0, 1.0 / 32, sa).wind_ned, Eigen::Vector3d::Zero());
}

TEST(Winds, ModelThreeWithZeroSigmaEqualsModelTwoBitForBit) {
  const mw::WindModel two(MemoShear(2));
  mw::WindConfig c3 = MemoShear(3);
  c3.seed = 12345;
  const mw::WindModel three(c3);
  mw::WindState s2, s3;
  for (int k = 0; k < 2000; ++k) {
    const mw::WindInputs in{-0.2 * k, 25};
    ASSERT_TRUE(BitEqual(two.Step(in, k, 1.0 / 32, s2), three.Step(in, k, 1.0 / 32, s3))) << k;
  }
}

TEST(Winds, ModelThreeWithNoDataEqualsModelOne) {
  mw::WindConfig three;
  three.model = 3;
  const mw::WindModel a(mw::WindConfig{}), b(three);
  mw::WindState sa, sb;
  for (int k = 0; k < 50; ++k)
    EXPECT_TRUE(BitEqual(a.Step({-100, 20}, k, 1.0 / 32, sa), b.Step({-100, 20}, k, 1.0 / 32, sb)));
}

TEST(Winds, ShearIsInterpolatedLinearlyAndHeldOutside) {
  const mw::WindModel m(MemoShear(2));
  mw::WindState s;
  auto at = [&](double height) { return m.Step({-height, 20}, 0, 1.0 / 32, s); };
  EXPECT_DOUBLE_EQ(at(-50).horizontal_speed_mps, 3.05);
  EXPECT_DOUBLE_EQ(at(0).horizontal_speed_mps, 3.05);
  const auto mid = at(152.4);
  EXPECT_NEAR(mid.horizontal_speed_mps, (3.05 + 6.10) / 2, 1e-12);
  EXPECT_NEAR(mid.direction_from_north_rad, (180 + 235) / 2.0 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(at(1000).horizontal_speed_mps, 6.10);  // hold the top point above it
  EXPECT_DOUBLE_EQ(at(1000).direction_from_north_rad, 235 * kDeg);
  // Direction names where the wind comes from: from the south, the air moves north; no vertical wind.
  const auto low = at(0);
  EXPECT_NEAR(low.wind_ned.x(), 3.05, 1e-12);
  EXPECT_NEAR(low.wind_ned.y(), 0, 1e-12);
  EXPECT_EQ(low.wind_ned.z(), 0);
  // One point = constant wind.
  mw::WindConfig one = MemoShear(2);
  one.shear.resize(1);
  const mw::WindModel c(one);
  EXPECT_DOUBLE_EQ(c.Step({-500, 20}, 0, 1.0 / 32, s).horizontal_speed_mps, 3.05);
}

TEST(Winds, CorrelatedWindsHaveTheirSigmaAndCorrelationTime) {
  mw::WindConfig c;
  c.model = 3;
  c.seed = 7;
  c.horizontal_speed = {2.0, 300};  // tau = 300 / 30 = 10 s
  c.vertical_speed = {0.5, 150};    // tau = 5 s
  c.gust_sigma_horizontal = 0;
  const mw::WindModel m(c);
  mw::WindState s;
  const double dt = 1.0 / 32;
  const int n = 32 * 20000;  // 20000 s = 2000 tau
  const int lag = 32 * 10;   // one time constant of the speed channel
  std::vector<double> x(n), z(n);
  for (int k = 0; k < n; ++k) {
    const auto w = m.Step({-300, 30}, k, dt, s);
    x[k] = w.horizontal_speed_mps;
    z[k] = w.vertical_speed_mps;
  }
  auto stats = [&](const std::vector<double>& v, int l, double& var, double& rho) {
    double mean = 0;
    for (double e : v) mean += e;
    mean /= v.size();
    double c0 = 0, cl = 0;
    for (std::size_t k = 0; k < v.size(); ++k) c0 += (v[k] - mean) * (v[k] - mean);
    for (std::size_t k = 0; k + l < v.size(); ++k) cl += (v[k] - mean) * (v[k + l] - mean);
    var = c0 / v.size();
    rho = cl / c0;
  };
  double var, rho;
  stats(x, lag, var, rho);
  std::printf("correlated speed: sigma %.3f (2.0), rho(tau) %.3f (%.3f)\n", std::sqrt(var), rho, std::exp(-1.0));
  EXPECT_NEAR(std::sqrt(var), 2.0, 0.1);
  EXPECT_NEAR(rho, std::exp(-1.0), 0.05);
  stats(z, lag / 2, var, rho);
  std::printf("correlated vertical: sigma %.3f (0.5), rho(tau) %.3f\n", std::sqrt(var), rho);
  EXPECT_NEAR(std::sqrt(var), 0.5, 0.025);
  EXPECT_NEAR(rho, std::exp(-1.0), 0.05);
}

TEST(Winds, GustsAreWhiteWithTheirSigmaAndDrawsDependOnlyOnTheStep) {
  mw::WindConfig c = MemoShear(3);
  c.gust_sigma_horizontal = 1.5;
  c.gust_sigma_vertical = 0.7;
  c.seed = 99;
  const mw::WindModel m(c);
  mw::WindState s;
  const int n = 200000;
  double sh = 0, sh2 = 0, sv2 = 0, lag1 = 0, prev = 0;
  for (int k = 0; k < n; ++k) {
    const auto w = m.Step({-1000, 30}, k, 1.0 / 32, s);
    const double g = w.horizontal_speed_mps - 6.10;
    sh += g;
    sh2 += g * g;
    sv2 += w.vertical_speed_mps * w.vertical_speed_mps;
    lag1 += g * prev;
    prev = g;
  }
  EXPECT_NEAR(std::sqrt(sh2 / n), 1.5, 0.015);
  EXPECT_NEAR(std::sqrt(sv2 / n), 0.7, 0.007);
  EXPECT_NEAR(sh / n, 0, 0.015);
  EXPECT_NEAR(lag1 / sh2, 0, 0.01);
  // Same step index, same draw, whatever the call history.
  mw::WindState fresh;
  const auto again = m.Step({-1000, 30}, 12345, 1.0 / 32, fresh);
  mw::WindState other;
  m.Step({-1000, 30}, 3, 1.0 / 32, other);
  EXPECT_TRUE(BitEqual(again, m.Step({-1000, 30}, 12345, 1.0 / 32, other)));
}

TEST(Winds, ConfigurationErrorsNameTheProblem) {
  mw::WindConfig c = MemoShear(2);
  c.shear.push_back({400, 1, 0});
  c.shear.push_back({500, 1, 0});
  c.shear.push_back({600, 1, 0});
  EXPECT_THROW(mw::WindModel{c}, std::invalid_argument);  // 5 points
  auto read = [](const std::string& text) {
    return avfed::test::ReadChecked(text, "winds", [](const avfed::fedkit::Config& c) {
      return avfed::model_config::ReadWindConfig(c, 4, "winds");
    });
  };
  try {
    read(
        "[winds]\nmodel = 3\nshear_heights_m = [0.0, 100.0]\nshear_speeds_mps = [1.0]\nshear_directions_deg = [0.0, "
        "10.0]\n");
    FAIL();
  } catch (const avfed::fedkit::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("winds.shear"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read("[winds]\nmodel = 3\nsigma_speeed_mps = 1.5\n"), avfed::fedkit::ScenarioError);  // unknown key
  const auto cfg = read(
      "[winds]\nmodel = 3\nsigma_speed_mps = 1.5\nshear_heights_m = [0.0]\nshear_speeds_mps = "
      "[3.0]\nshear_directions_deg = [90.0]\n");
  EXPECT_EQ(cfg.model, 3);
  EXPECT_EQ(cfg.seed, 4u);
  EXPECT_DOUBLE_EQ(cfg.horizontal_speed.sigma, 1.5);
  EXPECT_NEAR(cfg.shear[0].direction_from_north_rad, M_PI / 2, 1e-15);
}
