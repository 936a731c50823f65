// The in-process executive and the test federates against closed-form answers.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/testfeds/oscillator_step.hpp"

using namespace avfed;

TEST(OscillatorStep, MatchesTheClosedFormSolution) {
  const testfeds::OscillatorStep step{2.0, 1.0};
  double x = 1.0, v = 0.5;
  const double h = 0.025;
  for (int k = 1; k <= 400; ++k) {
    step.Advance(x, v, 0.0, h);
    const double t = k * h;
    ASSERT_NEAR(x, 1.0 * std::cos(2 * t) + 0.5 / 2 * std::sin(2 * t), 1e-12) << k;
    ASSERT_NEAR(v, -2.0 * std::sin(2 * t) + 0.5 * std::cos(2 * t), 1e-12) << k;
  }
  // A held force moves the equilibrium to f / (m omega^2): starting there, nothing moves.
  x = 3.0 / 4.0, v = 0;
  step.Advance(x, v, 3.0, 1.7);
  EXPECT_NEAR(x, 0.75, 1e-15);
  EXPECT_NEAR(v, 0.0, 1e-15);
}

TEST(InProcess, EveryFederatePublishesOncePerOwnInstant) {
  const auto sc = fedkit::LoadScenario(std::string(AVFED_SOURCE) + "/tests/data/multirate.toml");
  const auto s = fedkit::RunInProcess(sc, fedkit::Registry::Global());
  ASSERT_TRUE(s.ok);
  // 5 s at 40, 20, 10, 8, 5 and 1 per second, both ends included.
  std::map<std::string, std::uint64_t> expected{{"oscillator", 201}, {"damper", 101}, {"sampler", 51}, {"noise", 41},
                                                {"mixer", 51},       {"energy", 26},  {"stats", 6}};
  ASSERT_EQ(s.digests.size(), expected.size());
  for (std::size_t i = 0; i < s.digests.size(); ++i)
    EXPECT_EQ(s.samples[i], expected[s.digests[i].first]) << s.digests[i].first;
  EXPECT_EQ(s.frames, fedkit::CountFrames({1, 2, 4, 5, 8, 40}, 200));
  EXPECT_EQ(s.frames, 201u);
}

TEST(InProcess, RunDigestDependsOnEveryFederateAndTheOrder) {
  const std::vector<std::pair<std::string, std::uint64_t>> a{{"x", 1}, {"y", 2}};
  const std::vector<std::pair<std::string, std::uint64_t>> b{{"y", 2}, {"x", 1}};
  const std::vector<std::pair<std::string, std::uint64_t>> c{{"x", 1}, {"y", 3}};
  EXPECT_NE(fedkit::RunDigest(a), fedkit::RunDigest(b));
  EXPECT_NE(fedkit::RunDigest(a), fedkit::RunDigest(c));
  EXPECT_EQ(fedkit::RunDigest(a), fedkit::RunDigest(a));
}

TEST(CountFrames, CountsInstantsWhereAnythingRuns) {
  EXPECT_EQ(fedkit::CountFrames({2, 3}, 12), 9u);  // 0 2 3 4 6 8 9 10 12
  EXPECT_EQ(fedkit::CountFrames({5}, 4), 1u);
}

TEST(TypeRegistry, EverySampleTypeOfTheBuildIsRegisteredOnce) {
  // The avionics types come with the avionics plugin: loading it registers them.
  fedkit::LoadDefaultPlugins();
  std::set<std::string> names;
  for (const TypeOps* t : AllTypes()) EXPECT_TRUE(names.insert(t->name).second) << t->name;
  for (const char* n :
       {"avfed::Join", "avfed::Control", "avfed::Progress", "avfed::test::Vector12", "avfed::ImuBodyRate"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_EQ(names.count("avfed::Stamp"), 0u) << "Stamp has no header of its own: not a sample type";
  const TypeOps* v = FindType("avfed::test::Vector12");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->hash, TypeTraits<msg::test::Vector12>::kHash);
  EXPECT_EQ(FindType("avfed::Nope"), nullptr);
}

namespace {
// Checks what StepInfo tells a core: tick * instant is the instant's exact time.
struct TickProbe : fedkit::Core {
  explicit TickProbe(fedkit::Context& ctx) : out(ctx.Out<msg::test::Scalar>("probe")) {}
  void Step(const fedkit::StepInfo& s) override {
    ++steps;
    if (s.tick.num <= 0 || s.tick.den <= 0) bad = true;
    if (std::abs(static_cast<double>(s.instant) * s.tick.ToDouble() - s.time_s) > 1e-12) bad = true;
    out.Write({});
  }
  fedkit::Output<msg::test::Scalar> out;
  static inline int steps = 0;
  static inline bool bad = false;
};
}  // namespace

TEST(InProcess, StepInfoCarriesTheBaseTick) {
  const auto sc = fedkit::ParseScenario(
      "[run]\nduration = 1\n[federates.a]\nkind = \"probe\"\nrate = 3\n"
      "[federates.b]\nkind = \"noise\"\nrate = 4\n",
      "tick.toml");
  fedkit::Registry& r = fedkit::Registry::Global();  // the test kinds are linked into this test
  r.Add<TickProbe>("probe");
  ASSERT_TRUE(fedkit::RunInProcess(sc, r).ok);
  EXPECT_EQ(TickProbe::steps, 4);  // 0, 1/3, 2/3, 1 s
  EXPECT_FALSE(TickProbe::bad);
}
