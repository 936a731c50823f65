#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "avfed/base/random.hpp"

using avfed::base::InverseNormalCdf;
using avfed::base::Philox4x32;
using avfed::base::RandomStream;

TEST(Philox, KnownAnswerVectors) {
  // Random123 1.09 kat_vectors, philox4x32 with 10 rounds.
  EXPECT_EQ(Philox4x32({0, 0, 0, 0}, {0, 0}),
            (std::array<std::uint32_t, 4>{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}));
  EXPECT_EQ(Philox4x32({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff}),
            (std::array<std::uint32_t, 4>{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}));
  EXPECT_EQ(Philox4x32({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0}),
            (std::array<std::uint32_t, 4>{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
}

TEST(InverseNormalCdf, MatchesPublishedQuantiles) {
  EXPECT_DOUBLE_EQ(InverseNormalCdf(0.5), 0.0);
  EXPECT_NEAR(InverseNormalCdf(0.975), 1.959963984540054, 1e-15);
  EXPECT_NEAR(InverseNormalCdf(0.8413447460685429), 1.0, 1e-14);
  EXPECT_NEAR(InverseNormalCdf(1e-10), -6.361340902404056, 1e-12);
  EXPECT_NEAR(InverseNormalCdf(0.025), -InverseNormalCdf(0.975), 1e-15);
  EXPECT_THROW(InverseNormalCdf(0.0), std::domain_error);
}

TEST(RandomStream, ReproducibleAndIndependentOfCallOrder) {
  RandomStream a(42, "imu", "gyro_bias_x");
  RandomStream b(42, "imu", "gyro_bias_x");
  const double forward = a.Gaussian(7);
  for (int i = 100; i >= 0; --i) (void)b.Gaussian(i);  // other draws in another order
  EXPECT_EQ(b.Gaussian(7), forward);
  EXPECT_NE(RandomStream(43, "imu", "gyro_bias_x").Gaussian(7), forward);
  EXPECT_NE(RandomStream(42, "imu", "gyro_bias_y").Gaussian(7), forward);
  EXPECT_NE(RandomStream(42, "dme", "gyro_bias_x").Gaussian(7), forward);
}

TEST(RandomStream, UniformAndGaussianMoments) {
  RandomStream s(2026, "test", "moments");
  constexpr int n = 200000;
  double su = 0, sg = 0, sg2 = 0, sg3 = 0, sg4 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = s.Uniform(i);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double g = s.Gaussian(i + n);
    sg += g;
    sg2 += g * g;
    sg3 += g * g * g;
    sg4 += g * g * g * g;
    beyond2 += std::fabs(g) > 1.959963984540054;
  }
  // Tolerances: about 4.5 standard errors of each estimator for n = 2e5.
  EXPECT_NEAR(su / n, 0.5, 4.5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sg / n, 0.0, 4.5 / std::sqrt(n));
  EXPECT_NEAR(sg2 / n, 1.0, 4.5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sg3 / n, 0.0, 4.5 * std::sqrt(15.0 / n));
  EXPECT_NEAR(sg4 / n, 3.0, 4.5 * std::sqrt(96.0 / n));
  EXPECT_NEAR(beyond2 / double(n), 0.05, 4.5 * std::sqrt(0.05 * 0.95 / n));
}

TEST(RandomStream, NoRepeatsInALongStream) {
  RandomStream s(1, "test", "bits");
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 100000; ++i) ASSERT_TRUE(seen.insert(s.Bits(i)).second);
}
