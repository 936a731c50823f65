#include <gtest/gtest.h>

#include <set>

#include "avfed/clock/schedule.hpp"

using namespace avfed::clock;

namespace {
FederateDecl Fed(std::string name, Rational rate, std::vector<InputDecl> in, std::vector<std::string> out) {
  return {std::move(name), rate, std::move(in), std::move(out)};
}
std::string ErrorOf(std::vector<FederateDecl> d) {
  try {
    Schedule::Derive(std::move(d), {1, 1});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Schedule, MemoChainIsLayeredInDataFlowOrderWithFeedback) {
  // winds -> helicopter -> imu -> navigator -> guidance -> control -> (previous) helicopter
  auto s = Schedule::Derive(
      {Fed("control", {32, 1}, {{"nav", Timing::kSameInstant}}, {"sticks"}),
       Fed("helicopter", {32, 1}, {{"wind", Timing::kSameInstant}, {"sticks", Timing::kPreviousInstant}}, {"truth"}),
       Fed("winds", {32, 1}, {{"truth", Timing::kPreviousInstant}}, {"wind"}),
       Fed("imu", {32, 1}, {{"truth", Timing::kSameInstant}}, {"imu"}),
       Fed("navigator", {32, 1}, {{"imu", Timing::kSameInstant}}, {"nav"}),
       Fed("printer", {Rational{1, 10}}, {{"nav", Timing::kSameInstant}}, {}),
       Fed("off", {0, 1}, {{"nav", Timing::kSameInstant}}, {"unused"})},
      {20, 1});
  std::vector<std::string> order;
  for (const auto& f : s.federates()) order.push_back(f.name + ":" + std::to_string(f.layer));
  EXPECT_EQ(order,
            (std::vector<std::string>{"winds:0", "helicopter:1", "imu:2", "navigator:3", "control:4", "printer:4"}));
  EXPECT_EQ(s.layer_count(), 5);
  EXPECT_EQ(s.Find("off"), nullptr);
  const auto* heli = s.Find("helicopter");
  ASSERT_NE(heli, nullptr);
  EXPECT_EQ(heli->inputs[1].producer, s.Find("control")->index);
  EXPECT_EQ(heli->inputs[1].timing, Timing::kPreviousInstant);
}

TEST(Schedule, IndependentFederatesShareALayer) {
  auto s = Schedule::Derive({Fed("a", {10, 1}, {}, {"x"}), Fed("b", {20, 1}, {}, {"y"}),
                             Fed("c", {10, 1}, {{"x", Timing::kSameInstant}, {"y", Timing::kSameInstant}}, {})},
                            {1, 1});
  const auto due0 = s.Due(0);
  ASSERT_EQ(due0.size(), 2u);
  EXPECT_EQ(due0[0].size(), 2u);                 // a and b together
  const auto due1 = s.Due(s.Find("b")->period);  // only b is due at 1/20 s
  ASSERT_EQ(due1.size(), 1u);
  EXPECT_EQ(due1[0], (std::vector<int>{s.Find("b")->index}));
}

TEST(Schedule, SourceInstantIsTheLatestProducerSampleAtOrBefore) {
  EXPECT_EQ(Schedule::SourceInstant(10, 4, Timing::kSameInstant), 8);
  EXPECT_EQ(Schedule::SourceInstant(8, 4, Timing::kSameInstant), 8);
  EXPECT_EQ(Schedule::SourceInstant(8, 4, Timing::kPreviousInstant), 4);
  EXPECT_EQ(Schedule::SourceInstant(0, 4, Timing::kPreviousInstant), std::nullopt);
  EXPECT_EQ(Schedule::SourceInstant(3, 4, Timing::kSameInstant), 0);
  EXPECT_EQ(Schedule::SourceInstant(3, 0, Timing::kSameInstant), std::nullopt);
}

TEST(Schedule, SameInstantCycleIsRejectedNamingTheFederates) {
  const auto msg = ErrorOf(
      {Fed("a", {1, 1}, {{"z", Timing::kSameInstant}}, {"x"}), Fed("b", {1, 1}, {{"x", Timing::kSameInstant}}, {"y"}),
       Fed("c", {1, 1}, {{"y", Timing::kSameInstant}}, {"z"}), Fed("d", {1, 1}, {{"z", Timing::kSameInstant}}, {})});
  EXPECT_NE(msg.find("same-instant cycle"), std::string::npos) << msg;
  for (const char* n : {"'a'", "'b'", "'c'"}) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  EXPECT_EQ(msg.find("'d'"), std::string::npos) << msg;
  // The same loop with one feedback edge is fine.
  EXPECT_NO_THROW(Schedule::Derive(
      {Fed("a", {1, 1}, {{"z", Timing::kPreviousInstant}}, {"x"}),
       Fed("b", {1, 1}, {{"x", Timing::kSameInstant}}, {"y"}), Fed("c", {1, 1}, {{"y", Timing::kSameInstant}}, {"z"})},
      {1, 1}));
}

TEST(Schedule, ConfigurationErrors) {
  EXPECT_NE(ErrorOf({Fed("a", {1, 1}, {}, {"x"}), Fed("a", {1, 1}, {}, {"y"})}).find("declared twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf({Fed("a", {1, 1}, {}, {"x"}), Fed("b", {1, 1}, {}, {"x"})}).find("published by both"),
            std::string::npos);
  EXPECT_NE(ErrorOf({Fed("self", {1, 1}, {{"x", Timing::kSameInstant}}, {"x"})}).find("its own output"),
            std::string::npos);
  // An off producer leaves its consumers without a source, which is not an error.
  auto s = Schedule::Derive({Fed("p", {0, 1}, {}, {"x"}), Fed("c", {1, 1}, {{"x", Timing::kSameInstant}}, {})}, {1, 1});
  EXPECT_EQ(s.federates().at(0).inputs.at(0).producer, -1);
}

// Independent truth: a brute-force walk over every reader instant, with SourceInstant itself
// naming the samples a slower reader needs.
TEST(Schedule, ADecimatedCopyCarriesEverySampleASlowerReaderNamesAndFewOthers) {
  for (std::int64_t producer = 1; producer <= 7; ++producer)
    for (std::int64_t reader = 1; reader <= 40; ++reader) {
      if (!Schedule::Decimates(producer, reader)) {
        EXPECT_LE(reader, 2 * producer);
        continue;
      }
      const Instant horizon = 50 * reader;
      std::set<Instant> needed;
      for (Instant t = 0; t <= horizon; t += reader)
        for (Timing timing : {Timing::kSameInstant, Timing::kPreviousInstant})
          if (auto s = Schedule::SourceInstant(t, producer, timing)) needed.insert(*s);
      std::int64_t carried = 0;
      for (Instant s = 0; s + producer <= horizon; s += producer) {
        const bool c = Schedule::DecimatedStreamCarries(s, producer, reader);
        carried += c ? 1 : 0;
        EXPECT_EQ(c, needed.count(s) == 1) << "producer every " << producer << ", reader every " << reader
                                           << ", sample " << s;
      }
      // Two samples per reader period at most: fewer than the full stream's.
      EXPECT_LE(carried, 2 * (horizon / reader) + 2);
      EXPECT_LT(carried, horizon / producer);
    }
  EXPECT_TRUE(Schedule::DecimatedStreamCarries(-1, 1, 320));  // the opening sample
  // A reader period that is a multiple k > 2 of the producer's: the instants = 0 and = -P (mod kP).
  for (Instant s = 0; s < 2000; ++s)
    EXPECT_EQ(Schedule::DecimatedStreamCarries(s, 1, 320), s % 320 == 0 || (s + 1) % 320 == 0) << s;
}

TEST(Schedule, PrinterAndSlowReadersGetOneCopyPerTopicAndPeriod) {
  // The memo's printer at 0.1 Hz reads two 32 Hz topics; a cockpit at 32 Hz reads the same ones;
  // two 1 Hz monitors share one copy of "nav"; a recorder-like reader at 64 Hz reads everything.
  auto s = Schedule::Derive({Fed("imu", {32, 1}, {}, {"imu"}), Fed("navigator", {32, 1}, {{"imu", Timing::kSameInstant}}, {"nav"}),
                             Fed("printer", {Rational{1, 10}}, {{"imu", Timing::kSameInstant}, {"nav", Timing::kSameInstant}}, {}),
                             Fed("cockpit", {32, 1}, {{"imu", Timing::kSameInstant}, {"nav", Timing::kPreviousInstant}}, {}),
                             Fed("monitor_a", {1, 1}, {{"nav", Timing::kSameInstant}}, {}),
                             Fed("monitor_b", {1, 1}, {{"nav", Timing::kPreviousInstant}}, {}),
                             Fed("recorder", {64, 1}, {{"imu", Timing::kSameInstant}, {"nav", Timing::kSameInstant}}, {})},
                            {20, 1});
  const auto streams = s.DecimatedStreams();
  std::vector<std::string> got;
  for (const auto& d : streams)
    got.push_back(d.topic + "@" + std::to_string(d.reader_period / d.producer_period) + "x" + std::to_string(d.readers) +
                  " from " + s.federates()[d.producer].name);
  EXPECT_EQ(got, (std::vector<std::string>{"imu@320x1 from imu", "nav@32x2 from navigator", "nav@320x1 from navigator"}));
  EXPECT_NE(s.Describe().find("decimated copy of 'nav'"), std::string::npos);
}
