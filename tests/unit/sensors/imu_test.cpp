// IMU models: perfect = input exactly, error statistics, bias per run and per seed, call-order
// independence, configuration errors.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "avfed/models/imu.hpp"
#include "avfed/model_config/imu_config.hpp"
#include "config_text.hpp"
#include "stats.hpp"

using namespace avfed::models;
using namespace avfed::models::imu;
using avfed::fedkit::ScenarioError;
using avfed::model_config::ReadImuConfig;
using avfed::model_config::ReadImuSection;
using avfed::test::ReadChecked;
using avfed::testing::MeanTol;
using avfed::testing::MomentsOf;
using avfed::testing::SigmaTol;

namespace {
std::array<double, 3> Signal(int k) {
  return {0.1 * std::sin(0.01 * k), -0.2 * std::cos(0.013 * k), 3.0 * std::sin(0.002 * k) - 0.0};
}
bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
}  // namespace

TEST(Imu, PerfectAndZeroSigmaErrorModelsReturnTheInputBitForBit) {
  const RandomContext rc{42, "imu"};
  for (Kind k : {Kind::kAttitude, Kind::kRateGyro, Kind::kLinearAccel, Kind::kAngularAccel}) {
    ImuConfig perfect;
    perfect.kind = k;
    perfect.errors.bias_sigma = {1, 1, 1};  // ignored by the perfect model
    ImuConfig zero;
    zero.kind = k;
    zero.errors.model = ErrorModel::kError;
    ImuModule a(perfect, rc), b(zero, rc);
    ImuState sa = a.InitialState(), sb = b.InitialState();
    for (int i = 0; i < 1000; ++i) {
      ImuInputs in{Signal(i)};
      if (i == 3) in.truth = {-0.0, 0.0, 7.0 * std::numbers::pi};  // signed zero, out-of-range angle
      const auto ya = a.Step(in, i / 32.0, 1 / 32.0, sa).measured;
      const auto yb = b.Step(in, i / 32.0, 1 / 32.0, sb).measured;
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(SameBits(ya[c], in.truth[c]));
        ASSERT_TRUE(SameBits(yb[c], in.truth[c]));
      }
    }
  }
}

TEST(Imu, RandomErrorMeanAndSigmaFrom1e5Samples) {
  ImuConfig c;
  c.kind = Kind::kLinearAccel;
  c.errors.model = ErrorModel::kError;
  c.errors.noise_sigma = {0.02, 0.05, 0.1};
  ImuModule m(c, {7, "imu_accel"});
  ImuState s = m.InitialState();
  const std::size_t n = 100000;
  std::array<std::vector<double>, 3> e;
  for (std::size_t i = 0; i < n; ++i) {
    const ImuInputs in{Signal(static_cast<int>(i))};
    const auto y = m.Step(in, 0, 0, s).measured;
    for (int k = 0; k < 3; ++k) e[k].push_back(y[k] - in.truth[k]);
  }
  for (int k = 0; k < 3; ++k) {
    const auto mo = MomentsOf(e[k]);
    const double sg = c.errors.noise_sigma[k];
    std::printf("accelerometer noise channel %d: mean %.3g, sigma %.5g (set %.5g), n = %zu\n", k, mo.mean, mo.sigma, sg,
                n);
    EXPECT_NEAR(mo.mean, 0.0, MeanTol(sg, n)) << k;
    EXPECT_NEAR(mo.sigma, sg, SigmaTol(sg, n)) << k;
  }
}

TEST(Imu, BiasAndScaleFactorStatisticsOver1e5Seeds) {
  ImuConfig c;
  c.kind = Kind::kRateGyro;
  c.errors.model = ErrorModel::kError;
  c.errors.bias_sigma = {0.001, 0.002, 0.003};
  c.errors.scale_sigma_pct = {2.0, 1.0, 0.5};
  const std::size_t n = 100000;
  std::array<std::vector<double>, 3> b, sc;
  for (std::size_t seed = 0; seed < n; ++seed) {
    ImuModule m(c, {seed, "imu_gyro"});
    ImuState s = m.InitialState();
    // Measure bias and scale through Step: y(0) = b, y(1) - y(0) = S.
    ImuState s0 = s;
    const auto y0 = m.Step({{0, 0, 0}}, 0, 0, s0).measured;
    const auto y1 = m.Step({{1, 1, 1}}, 0, 0, s).measured;
    for (int k = 0; k < 3; ++k) {
      b[k].push_back(y0[k]);
      sc[k].push_back(y1[k] - y0[k]);
    }
  }
  for (int k = 0; k < 3; ++k) {
    const auto mb = MomentsOf(b[k]);
    const auto ms = MomentsOf(sc[k]);
    const double sb = c.errors.bias_sigma[k], ss = 0.01 * c.errors.scale_sigma_pct[k];
    std::printf(
        "gyro channel %d over %zu seeds: bias mean %.3g sigma %.5g (set %.5g); scale mean %.6f sigma %.5g (set %.5g)\n",
        k, n, mb.mean, mb.sigma, sb, ms.mean, ms.sigma, ss);
    EXPECT_NEAR(mb.mean, 0.0, MeanTol(sb, n));
    EXPECT_NEAR(mb.sigma, sb, SigmaTol(sb, n));
    EXPECT_NEAR(ms.mean, 1.0, MeanTol(ss, n) + 1e-12);
    EXPECT_NEAR(ms.sigma, ss, SigmaTol(ss, n));
  }
}

TEST(Imu, BiasIsConstantOverARunAndDiffersPerSeed) {
  ImuConfig c;
  c.kind = Kind::kLinearAccel;
  c.errors.model = ErrorModel::kError;
  c.errors.bias_sigma = {0.003048, 0.003048, 0.003048};
  ImuModule m1(c, {1, "imu"}), m2(c, {2, "imu"});
  ImuState s1 = m1.InitialState(), s2 = m2.InitialState();
  const double b1 = m1.Step({{0, 0, 0}}, 0, 0, s1).measured[0];
  const double b2 = m2.Step({{0, 0, 0}}, 0, 0, s2).measured[0];
  EXPECT_NE(b1, 0.0);
  EXPECT_NE(b1, b2);
  for (int i = 1; i < 2000; ++i) {
    ImuInputs in{Signal(i)};
    EXPECT_EQ(m1.Step(in, i / 32.0, 1 / 32.0, s1).measured[0] - in.truth[0], b1 + in.truth[0] - in.truth[0]);
  }
}

TEST(Imu, OutputsDoNotDependOnCallOrderOrOtherFederates) {
  ImuConfig c;
  c.kind = Kind::kRateGyro;
  c.errors.model = ErrorModel::kError;
  c.errors.bias_sigma = {0.01, 0.01, 0.01};
  c.errors.noise_sigma = {0.01, 0.01, 0.01};
  c.errors.scale_sigma_pct = {2, 2, 2};
  ImuModule a(c, {5, "gyro_a"}), b(c, {5, "gyro_b"});
  // Run a alone, then interleaved with b (another federate started first).
  std::vector<double> alone;
  ImuState sa = a.InitialState();
  for (int i = 0; i < 100; ++i) alone.push_back(a.Step({Signal(i)}, i, 1, sa).measured[1]);
  ImuState sb = b.InitialState();
  for (int i = 0; i < 50; ++i) b.Step({Signal(i)}, i, 1, sb);
  ImuModule a2(c, {5, "gyro_a"});
  ImuState sa2 = a2.InitialState();
  for (int i = 0; i < 100; ++i) {
    b.Step({Signal(i)}, i, 1, sb);
    EXPECT_EQ(a2.Step({Signal(i)}, i, 1, sa2).measured[1], alone[i]);
  }
  // A copied State reproduces the continuation exactly.
  ImuState copy = sa2;
  EXPECT_EQ(a2.Step({Signal(7)}, 0, 1, copy).measured, a2.Step({Signal(7)}, 0, 1, sa2).measured);
}

TEST(Imu, AttitudeHeadingWrapsWhenAnErrorIsApplied) {
  ImuConfig c;
  c.kind = Kind::kAttitude;
  c.errors.model = ErrorModel::kError;
  c.errors.bias_sigma = {0, 0, 0.5};
  ImuModule m(c, {3, "att"});
  ImuState s = m.InitialState();
  for (int i = 0; i < 200; ++i) {
    const double psi = -std::numbers::pi + 2 * std::numbers::pi * i / 200.0 + 1e-9;
    const double y = m.Step({{0, 0, psi}}, 0, 0, s).measured[2];
    EXPECT_GT(y, -std::numbers::pi);
    EXPECT_LE(y, std::numbers::pi);
  }
}

TEST(Imu, TomlConfigAndBadInput) {
  const std::string t = R"(
    [imu.rate_gyro]
    model = "error"
    bias_sigma = [0.001, 0.002, 0.003]
    noise_sigma = 0.01
    scale_sigma_pct = 2
    rate_hz = 32
    [imu.bad_sigma]
    model = "error"
    noise_sigma = [0.1, -0.1, 0.1]
    [imu.bad_model]
    model = "kalman"
    [imu.accel_scale]
    scale_sigma_pct = 1
    [imu.typo]
    bias_sigm = 1
  )";
  auto read = [&](const std::string& table, Kind k) {
    return ReadChecked(t, "imu." + table, [&](const avfed::fedkit::Config& c) { return ReadImuConfig(c, k); });
  };
  const auto c = read("rate_gyro", Kind::kRateGyro);
  EXPECT_EQ(c.errors.model, ErrorModel::kError);
  EXPECT_EQ(c.errors.bias_sigma[2], 0.003);
  EXPECT_EQ(c.errors.noise_sigma[1], 0.01);
  EXPECT_EQ(c.errors.scale_sigma_pct[0], 2.0);
  EXPECT_EQ(c.rate_hz, 32.0);
  EXPECT_TRUE(c.enabled);
  EXPECT_FALSE(read("angular_accelerometer", Kind::kAngularAccel).enabled);
  auto expect_error = [&](const char* table, Kind k, const std::string& key) {
    try {
      read(table, k);
      ADD_FAILURE() << "no error for " << table;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("bad_sigma", Kind::kRateGyro, "imu.bad_sigma.noise_sigma");
  expect_error("bad_model", Kind::kRateGyro, "imu.bad_model.model");
  expect_error("accel_scale", Kind::kLinearAccel, "imu.accel_scale.scale_sigma_pct");
  expect_error("typo", Kind::kRateGyro, "imu.typo.bias_sigm");
}

TEST(Imu, SectionLoaderAndDefaults) {
  auto section = [](const std::string& text) { return ReadChecked(text, "imu", ReadImuSection); };
  const auto all = section(R"(
      [imu.rate_gyro]
      model = "error"
      scale_sigma_pct = 2
      [imu.linear_accelerometer]
      model = "error"
      bias_sigma = 0.003048)");
  EXPECT_EQ(all[0].kind, Kind::kAttitude);
  EXPECT_EQ(all[0].errors.model, ErrorModel::kPerfect);
  EXPECT_EQ(all[1].errors.scale_sigma_pct[2], 2.0);
  EXPECT_EQ(all[2].errors.bias_sigma[0], 0.003048);
  EXPECT_FALSE(all[3].enabled);
  EXPECT_FALSE(DefaultImuConfig(Kind::kAngularAccel).enabled);
  EXPECT_TRUE(DefaultImuConfig(Kind::kLinearAccel).enabled);
  try {
    section("[imu.rate_gyro]\nnoise_sigma = -1");
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.rate_gyro.noise_sigma"), std::string::npos) << e.what();
  }
  EXPECT_THROW(section("[imu.magnetometer]\nmodel = \"error\""), ScenarioError);
}
