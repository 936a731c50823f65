// Bad input never hangs: each case ends with a non-zero exit and a message naming the file,
// key or federate (and the logical instant where there is one).
#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

std::string Short(const std::string& name, std::vector<std::pair<std::string, std::string>> edits = {}) {
  edits.push_back({"lookahead = 0\\.25", "lookahead = 0.25\njoin_timeout = 4\nstep_timeout = 5"});
  return MultirateWith(name, edits);
}

void ExpectFailure(const ProcessResult& r, const std::vector<std::string>& needles, double max_seconds) {
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_FALSE(r.timed_out) << r.output;
  EXPECT_LT(r.seconds, max_seconds) << r.output;
  for (const auto& n : needles)
    EXPECT_NE(r.output.find(n), std::string::npos) << "missing '" << n << "' in:\n" << r.output;
}

}  // namespace

TEST(BadInput, MissingFederateTimesOutNamingIt) {
  const auto s = Short("missing.toml");
  const std::string run_id = NextRunId();
  // Only the oscillator is started here; the others would run on another host and never come.
  const auto r =
      Avfed({"run", s, "--only", "oscillator", "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 60);
  ExpectFailure(r, {"did not join", "'damper'", "'stats'"}, 20);
  const auto from = r.output.find("run failed:");
  const auto line = r.output.substr(from, r.output.find('\n', from) - from);  // the master's line only
  EXPECT_EQ(line.find("'oscillator'"), std::string::npos) << "the oscillator did join:\n" << r.output;
  ExpectNothingLeft(run_id);
}

TEST(BadInput, DuplicateFederateIsRejected) {
  const auto s = Short("duplicate.toml");
  const std::string run_id = NextRunId();
  const std::string domain = std::to_string(NextDomain());
  BackgroundProcess extra(
      {Bin("avfed"), "federate", "--scenario", s, "--name", "damper", "--run-id", run_id, "--domain", domain});
  usleep(300000);
  const auto r = Avfed({"run", s, "--run-id", run_id, "--domain", domain}, 60);
  ExpectFailure(r, {"joined twice", "'damper'"}, 20);
  extra.Wait(10);
  ExpectNothingLeft(run_id);
}

TEST(BadInput, UnknownFederateIsRejected) {
  const auto s = Short("unknown.toml");
  const auto intruder =
      Short("intruder.toml",
            {{"\\[federates\\.stats\\]",
              "[federates.intruder]\nkind = \"stats\"\nrate = 1\nconfig = { output = \"x\" }\n\n[federates.stats]"}});
  const std::string run_id = NextRunId();
  const std::string domain = std::to_string(NextDomain());
  BackgroundProcess extra(
      {Bin("avfed"), "federate", "--scenario", intruder, "--name", "intruder", "--run-id", run_id, "--domain", domain});
  usleep(300000);
  const auto r = Avfed({"run", s, "--run-id", run_id, "--domain", domain}, 60);
  ExpectFailure(r, {"unknown federate 'intruder'"}, 20);
  const auto e = extra.Wait(10);
  EXPECT_NE(e.exit_code, 0);
  EXPECT_NE(e.output.find("refused"), std::string::npos) << e.output;
  ExpectNothingLeft(run_id);
}

TEST(BadInput, TypeHashMismatchNamesTopicTypeAndBothHashes) {
  // The damper runs in the test-only program avfed-test-federate, whose transport wrapper makes its
  // Join claim another hash for that port (as if built from another version of the IDL).
  const auto s =
      Short("typehash.toml", {{"kind = \"damper\"", "kind = \"damper\"\nprogram = \"avfed-test-federate\""}});
  const std::string run_id = NextRunId();
  const auto r = Avfed({"run", s, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 60,
                       {{"AVFED_FAULT_TYPE_HASH", "damper:force"}});
  ExpectFailure(r, {"type mismatch on topic 'force'", "avfed::test::Force", "'damper'", "'oscillator'"}, 20);
  ExpectNothingLeft(run_id);
}

TEST(BadInput, SameInstantCycleIsRejectedBeforeTheRun) {
  const auto s = Short("cycle.toml", {{"\\[federates\\.stats\\]", R"([federates.loop_a]
kind = "stats"
rate = 2
config = { input = "loop_b_out", output = "loop_a_out" }

[federates.loop_b]
kind = "stats"
rate = 2
config = { input = "loop_a_out", output = "loop_b_out" }

[federates.stats])"}});
  for (const char* exec : {"inprocess", "federated"}) {
    SCOPED_TRACE(exec);
    const std::string run_id = NextRunId();
    const auto r =
        Avfed({"run", s, "--executive", exec, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 60);
    ExpectFailure(r, {"same-instant cycle", "'loop_a'", "'loop_b'"}, 20);
    EXPECT_EQ(r.output.find("run digest:"), std::string::npos) << r.output;
    ExpectNothingLeft(run_id);
  }
}

TEST(BadInput, UnrepresentableRateNamesTheFederate) {
  const auto s = Short("rate.toml", {{"rate = 8\n", "rate = 999999937\n"}});
  const auto r = Avfed({"run", s, "--domain", std::to_string(NextDomain())}, 30);
  ExpectFailure(r, {"federate 'noise'", "999999937", "base tick"}, 5);
}

TEST(BadInput, MalformedScenariosNameFileLineAndKey) {
  const auto syntax = WriteTemp("syntax.toml", "[run]\nduration = 5\n[federates.a\nkind = 'x'\n");
  auto r = Avfed({"run", syntax, "--executive", "inprocess"}, 10);
  ExpectFailure(r, {syntax + ":3:"}, 5);

  const auto typo = Short("typo.toml", {{"duration = 5", "durration = 5"}});
  r = Avfed({"run", typo, "--executive", "inprocess"}, 10);
  ExpectFailure(r, {typo + ":", "key 'run.duration'", "required"}, 5);

  const auto extra = Short("extra.toml", {{"seed = 20261212", "seed = 20261212\nsed = 3"}});
  r = Avfed({"run", extra}, 10);
  ExpectFailure(r, {"key 'run.sed'", "not a known setting"}, 5);

  const auto badcfg = Short("badcfg.toml", {{"damping = 0\\.2", "dampign = 0.2"}});
  r = Avfed({"run", badcfg, "--executive", "inprocess"}, 10);
  ExpectFailure(r, {"key 'federates.damper.config.dampign'"}, 5);

  const auto kind = Short("kind.toml", {{"kind = \"mixer\"", "kind = \"blender\""}});
  r = Avfed({"run", kind, "--executive", "inprocess"}, 10);
  ExpectFailure(r, {"federate 'mixer'", "unknown kind 'blender'"}, 5);

  r = Avfed({"run", "/nonexistent/scenario.toml"}, 10);
  ExpectFailure(r, {"/nonexistent/scenario.toml", "cannot open"}, 5);
}

TEST(BadInput, AFederateWithBadConfigStopsTheFederatedRun) {
  const auto s = Short("negsigma.toml", {{"sigma = 0\\.05", "sigma = -1.0"}});
  const std::string run_id = NextRunId();
  const auto r = Avfed({"run", s, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 60);
  ExpectFailure(r, {"federates.noise.config.sigma", "must not be negative"}, 20);
  ExpectNothingLeft(run_id);
}
