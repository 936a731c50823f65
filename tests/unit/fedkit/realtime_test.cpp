// The real-time duration histogram: quantiles within its stated resolution of the exact ones,
// the exact maximum, constant memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "avfed/fedkit/realtime.hpp"

namespace avfed::fedkit {
namespace {

TEST(DurationHistogram, QuantilesWithinOneSixteenthOfTheExactOnes) {
  DurationHistogram h;
  std::vector<std::int64_t> v;
  std::uint64_t x = 88172645463325252ull;
  for (int i = 0; i < 100000; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;  // xorshift: spread over 1 ns .. ~17 s
    const std::int64_t ns = static_cast<std::int64_t>(x % (1ull << (1 + i % 34)));
    v.push_back(ns);
    h.Add(ns);
  }
  std::sort(v.begin(), v.end());
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999}) {
    const std::int64_t exact = v[static_cast<std::size_t>(q * static_cast<double>(v.size())) - 1];
    const std::int64_t got = h.Quantile(q);
    EXPECT_GE(got, exact) << q;
    EXPECT_LE(static_cast<double>(got), static_cast<double>(exact) * (1 + 1.0 / 16) + 1) << q;
  }
  EXPECT_EQ(h.max(), v.back());
  EXPECT_EQ(h.count(), v.size());
}

TEST(DurationHistogram, SmallValuesExactAndEmptyIsZero) {
  DurationHistogram h;
  EXPECT_EQ(h.Quantile(0.5), 0);
  for (int i = 0; i < 10; ++i) h.Add(i);
  EXPECT_EQ(h.Quantile(0.5), 4);
  EXPECT_EQ(h.Quantile(1.0), 9);
  h.Add(-5);  // a clock step backwards counts as 0
  EXPECT_EQ(h.count(), 11u);
}

TEST(SleepUntil, WakesAtOrAfterTheDueTime) {
  const std::int64_t due = MonotonicNs() + 2'000'000;
  SleepUntilNs(due);
  EXPECT_GE(MonotonicNs(), due);
}

}  // namespace
}  // namespace avfed::fedkit
