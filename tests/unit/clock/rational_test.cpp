#include <gtest/gtest.h>

#include "avfed/clock/rational.hpp"
#include "avfed/clock/ticks.hpp"

using avfed::clock::DeclaredRate;
using avfed::clock::Rational;
using avfed::clock::TickBase;

TEST(Rational, ParsesDecimalTextExactly) {
  EXPECT_EQ(Rational::Parse("0.1"), (Rational{1, 10}));
  EXPECT_EQ(Rational::Parse("32"), (Rational{32, 1}));
  EXPECT_EQ(Rational::Parse("2.5e1"), (Rational{25, 1}));
  EXPECT_EQ(Rational::Parse("1/3"), (Rational{1, 3}));
  EXPECT_EQ(Rational::Parse("-0.25"), (Rational{-1, 4}));
  EXPECT_THROW(Rational::Parse("abc"), std::invalid_argument);
  EXPECT_THROW(Rational::Parse("1/0"), std::invalid_argument);
}

TEST(Rational, RecoversShortFractionsFromDoubles) {
  EXPECT_EQ(Rational::FromDouble(0.1), (Rational{1, 10}));
  EXPECT_EQ(Rational::FromDouble(32.0), (Rational{32, 1}));
  EXPECT_EQ(Rational::FromDouble(1.0 / 3.0), (Rational{1, 3}));
  EXPECT_THROW(Rational::FromDouble(3.14159265358979), std::invalid_argument);
}

TEST(TickBase, EveryRateGetsAnExactIntegerPeriod) {
  const auto base = TickBase::Choose({{"heli", {32, 1}}, {"nav", {10, 1}}, {"print", {1, 10}}}, {20, 1});
  EXPECT_EQ(base.tick(), (Rational{1, 160}));  // gcd(1/32, 1/10, 10) s
  EXPECT_EQ(base.PeriodTicks({32, 1}), 5);
  EXPECT_EQ(base.PeriodTicks({10, 1}), 16);
  EXPECT_EQ(base.PeriodTicks({1, 10}), 1600);
  EXPECT_EQ(base.TicksFor({20, 1}), 3200);
  EXPECT_DOUBLE_EQ(base.Seconds(3200), 20.0);
  EXPECT_EQ(base.Nanoseconds(1), 6'250'000);
}

TEST(TickBase, ThirdsAndOffRates) {
  const auto base = TickBase::Choose({{"a", {1, 3}}, {"b", {2, 1}}, {"off", {0, 1}}}, {60, 1});
  EXPECT_EQ(base.tick(), (Rational{1, 2}));
  EXPECT_EQ(base.PeriodTicks({1, 3}), 6);
  EXPECT_EQ(base.PeriodTicks({0, 1}), 0);
}

TEST(TickBase, UnrepresentableRateNamesTheFederate) {
  try {
    TickBase::Choose({{"heli", {32, 1}}, {"weird", {999'999'937, 1}}}, {20, 1});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'weird'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TickBase::Choose({{"neg", {-1, 1}}}, {1, 1}), std::invalid_argument);
}
