#include <gtest/gtest.h>

#include "avfed/fedkit/scenario.hpp"

using avfed::fedkit::ParseScenario;
using avfed::fedkit::ScenarioError;

namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "s.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"([run]
duration = 20
seed = 5
domain = 17

[federates.heli]
kind = "helicopter"
rate = 32
config = { gain = 2.5 }

[federates.printer]
kind = "printer"
rate = 0.1
)";

// kMinimal with `line` added to its [run] table.
std::string MinimalWithRunLine(const std::string& line) {
  std::string text = kMinimal;
  return text.replace(text.find("seed = 5"), 8, "seed = 5\n" + line);
}

}  // namespace

TEST(Scenario, ParsesRunNetworkAndFederates) {
  const auto s = ParseScenario(kMinimal, "s.toml");
  EXPECT_EQ(s.duration, (avfed::clock::Rational{20, 1}));
  EXPECT_EQ(s.seed, 5u);
  EXPECT_EQ(s.domain, 17);
  ASSERT_EQ(s.federates.size(), 2u);
  EXPECT_EQ(s.federates[0].name, "heli");
  EXPECT_EQ(s.federates[0].program, "");  // the launcher asks the registry which program hosts the kind
  EXPECT_EQ(s.federates[1].rate, (avfed::clock::Rational{1, 10}));  // 0.1 exactly
  EXPECT_DOUBLE_EQ(s.federates[0].config->Number("gain"), 2.5);
  EXPECT_TRUE(s.peers.empty());  // loopback by default
}

TEST(Scenario, CallbackSteppingIsAutoUnlessSaidOtherwise) {
  using avfed::fedkit::CallbackStepping;
  auto with = [](const std::string& line) {
    return ParseScenario(MinimalWithRunLine(line), "s.toml").callback_stepping;
  };
  EXPECT_EQ(ParseScenario(kMinimal, "s.toml").callback_stepping, CallbackStepping::kShared);
  EXPECT_EQ(with("callback_stepping = \"auto\""), CallbackStepping::kShared);
  EXPECT_EQ(with("callback_stepping = true"), CallbackStepping::kAlways);
  EXPECT_EQ(with("callback_stepping = false"), CallbackStepping::kNever);
  std::string bad = kMinimal;
  bad.replace(bad.find("seed = 5"), 8, "seed = 5\ncallback_stepping = \"sometimes\"");
  const std::string e = ErrorOf(bad);
  EXPECT_NE(e.find("s.toml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'run.callback_stepping'"), std::string::npos) << e;
  EXPECT_NE(e.find("must be true, false or \"auto\""), std::string::npos) << e;
  bad = kMinimal;
  EXPECT_NE(ErrorOf(bad.replace(bad.find("seed = 5"), 8, "seed = 5\ncallback_stepping = 1")).find("must be true or false"),
            std::string::npos);
}

TEST(Scenario, IdlePollIsBatchAlwaysOrNever) {
  using avfed::fedkit::IdlePoll;
  auto with = [](const std::string& line) { return ParseScenario(MinimalWithRunLine(line), "s.toml").idle_poll; };
  EXPECT_EQ(ParseScenario(kMinimal, "s.toml").idle_poll, IdlePoll::kBatch);
  EXPECT_EQ(with("idle_poll = \"batch\""), IdlePoll::kBatch);
  EXPECT_EQ(with("idle_poll = \"always\""), IdlePoll::kAlways);
  EXPECT_EQ(with("idle_poll = \"never\""), IdlePoll::kNever);
  const std::string e = ErrorOf(MinimalWithRunLine("idle_poll = \"often\""));
  EXPECT_NE(e.find("key 'run.idle_poll'"), std::string::npos) << e;
  EXPECT_NE(e.find("must be \"batch\", \"always\" or \"never\""), std::string::npos) << e;
}

TEST(Scenario, SyntaxErrorsNameFileLineAndColumn) {
  const auto e = ErrorOf("[run]\nduration = 20\n[federates.a\n");
  EXPECT_EQ(e.rfind("s.toml:3:", 0), 0u) << e;
}

TEST(Scenario, MissingAndMistypedKeysAreNamed) {
  EXPECT_NE(ErrorOf("[run]\nseed = 1\n[federates.a]\nkind='k'\nrate=1\n").find("key 'run.duration'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[run]\nduration = 'long'\n[federates.a]\nkind='k'\nrate=1\n").find("not an exact number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[run]\nduration = 1\n").find("key 'federates'"), std::string::npos);
  EXPECT_NE(ErrorOf("[run]\nduration = 1\n[federates.a]\nrate=1\n").find("key 'federates.a.kind'"), std::string::npos);
  EXPECT_NE(ErrorOf("[run]\nduration = 1\n[federates.a]\nkind='k'\nrate=-2\n").find("must not be negative"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[run]\nduration = 1\ndomain = 999\n[federates.a]\nkind='k'\nrate=1\n").find("key 'run.domain'"),
            std::string::npos);
}

TEST(Scenario, UnknownKeysAreRejectedWithTheirLine) {
  const auto e = ErrorOf("[run]\nduration = 1\nlookahaed = 2\n[federates.a]\nkind='k'\nrate=1\n");
  EXPECT_NE(e.find("s.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'run.lookahaed'"), std::string::npos) << e;
}

TEST(Scenario, RegressionInputsFromFuzzingGiveErrorsNotAborts) {
  // toml++ 3.3.0 misbehaves on these inputs in some builds: they must still give errors.
  for (const char* text : {"[[\n", "a = \xc3\xa9\n", "\xc3\xa9 = 1\n"}) {
    const auto e = ErrorOf(text);
    EXPECT_EQ(e.rfind("s.toml:", 0), 0u) << e;
  }
}

TEST(Config, TypedGettersAndUnknownKeys) {
  const auto s = ParseScenario(kMinimal, "s.toml");
  const auto& cfg = *s.federates[0].config;
  EXPECT_EQ(cfg.Number("missing", 7.0), 7.0);
  EXPECT_THROW(cfg.Integer("gain"), ScenarioError);  // 2.5 is not an integer
  EXPECT_NO_THROW(cfg.RejectUnknownKeys());
  const auto s2 = ParseScenario(
      std::string(kMinimal) + "\n[federates.x]\nkind='k'\nrate=1\nconfig={ sigma = 1, sigmma = 2 }\n", "s.toml");
  const auto& c2 = *s2.Find("x")->config;
  (void)c2.Number("sigma");
  try {
    c2.RejectUnknownKeys();
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'federates.x.config.sigmma'"), std::string::npos) << e.what();
  }
}

TEST(Config, StringArrays) {
  const auto s = ParseScenario(
      std::string(kMinimal) + "\n[federates.r]\nkind='k'\nrate=1\nconfig={ include = [\"a*\", \"b\"], bad = [1] }\n",
      "s.toml");
  const auto& c = *s.Find("r")->config;
  EXPECT_EQ(c.Strings("include"), (std::vector<std::string>{"a*", "b"}));
  EXPECT_EQ(c.Strings("exclude", std::vector<std::string>{}), std::vector<std::string>{});
  EXPECT_THROW(c.Strings("bad"), ScenarioError);
  EXPECT_THROW(c.Strings("missing"), ScenarioError);
}

TEST(Config, DataFileHelpers) {
  // The readers of model configs and data files (federates/avionics/config) rely on these.
  const auto c = avfed::fedkit::ParseConfigText(
      "[t]\nflags = [true, false]\nrows = [[1, 2.5], [3]]\nnum = 4\narr = [1, 2]\nsub = { a = 1 }\n"
      "bad_flags = [1]\nbad_rows = [1, 2]\nunread = 1\n",
      "d.toml");
  const auto t = c.Table("t");
  EXPECT_EQ(t.Keys(),
            (std::vector<std::string>{"arr", "bad_flags", "bad_rows", "flags", "num", "rows", "sub", "unread"}));
  EXPECT_TRUE(t.IsArray("arr"));
  EXPECT_FALSE(t.IsArray("num"));
  EXPECT_FALSE(t.IsArray("missing"));
  EXPECT_TRUE(t.IsTable("sub"));
  EXPECT_FALSE(t.IsTable("arr"));
  EXPECT_EQ(t.Bools("flags"), (std::vector<bool>{true, false}));
  EXPECT_EQ(t.NumberRows("rows"), (std::vector<std::vector<double>>{{1, 2.5}, {3}}));
  EXPECT_THROW(t.Bools("bad_flags"), ScenarioError);
  EXPECT_THROW(t.NumberRows("bad_rows"), ScenarioError);
  EXPECT_EQ(t.Location("num"), "d.toml:4:7");
  EXPECT_EQ(t.Where("num"), "d.toml:4:7: key 't.num'");
  // Keys(), IsArray and IsTable claim nothing: unread keys are still reported.
  (void)t.Number("num"), (void)t.Numbers("arr"), (void)t.Table("sub").Number("a");
  try {
    c.RejectUnknownKeys();
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("d.toml:9:10: key 't.unread'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(avfed::fedkit::ParseConfigText("[t\n", "broken.toml"), ScenarioError);
}

namespace {
const char* kHosts = R"([run]
duration = 1
master_host = "a"

[hosts.a]
address = "10.0.0.1"
[hosts.b]
address = "10.0.0.2"
dds = "fastdds"

[federates.heli]
kind = "helicopter"
rate = 32
host = "a"

[federates.printer]
kind = "printer"
rate = 0.1
host = "b"

[federates.off]
kind = "printer"
rate = 0
)";
}  // namespace

TEST(Scenario, HostsGivePlacementAddressesAndPeers) {
  const auto s = ParseScenario(kHosts, "s.toml");
  ASSERT_EQ(s.hosts.size(), 2u);
  EXPECT_EQ(s.master_host, "a");
  EXPECT_EQ(s.FindHost("b")->address, "10.0.0.2");
  EXPECT_EQ(s.FindHost("b")->dds, "fastdds");
  EXPECT_EQ(s.peers, (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
  EXPECT_EQ(s.Find("printer")->host, "b");
  EXPECT_EQ(s.hosts_file, "s.toml");
}

TEST(Scenario, BadHostsNameTheKey) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kHosts;
    t.replace(t.find(from), from.size(), to);
    return ErrorOf(t);
  };
  EXPECT_NE(with("host = \"b\"", "host = \"z\"").find("federates.printer.host': no host 'z'"), std::string::npos);
  EXPECT_NE(with("host = \"b\"\n", "").find("federates.printer.host': every federate needs a host"), std::string::npos);
  EXPECT_NE(with("master_host = \"a\"", "master_host = \"q\"").find("master_host"), std::string::npos);
  EXPECT_NE(with("dds = \"fastdds\"", "dds = \"opendds\"").find("hosts.b.dds"), std::string::npos);
  EXPECT_NE(with("address = \"10.0.0.1\"", "adress = \"10.0.0.1\"").find("hosts.a"), std::string::npos);
  EXPECT_NE(with("[hosts.a]", "[network]\npeers = [\"10.0.0.9\"]\n[hosts.a]").find("network.peers"), std::string::npos);
  // A federate that is off (rate 0) needs no host.
  EXPECT_EQ(with("[federates.off]", "[federates.off]"), "");
}

