// Shared memory between the federates of one host (docs/deploy.md): Cyclone through iceoryx
// (`avfed run` starts this host's RouDi unless one answers, and the last run that used it stops
// it), Fast DDS through its own transport. The digest is the same with it on and off; samples do go
// through iceoryx; a writer far ahead of a slow reader loses nothing through the bounded queues;
// RouDi is never left behind, one avfed did not start is used and left alone, one left by a killed
// run is replaced and the new one stopped; without iox-roudi a Cyclone run says how to go on; federates
// compute in iceoryx's callbacks, not in Cyclone's receive threads'.
#include <algorithm>
#include <csignal>
#include <filesystem>
#include <functional>

#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

std::string Golden() { return ReadFile(Source("tests/data/golden/multirate.digest")).substr(0, 16); }

bool RoudiRunning() { return !ProcessesMatching("iox-roudi").empty(); }

bool WaitUntil(const std::function<bool()>& done, double timeout_s) {
  for (int i = 0; i < timeout_s * 50; ++i) {
    if (done()) return true;
    usleep(20000);
  }
  return done();
}

ProcessResult RunMultirate(const std::string& scenario, const std::string& dds, std::vector<std::string> extra = {},
                           const std::map<std::string, std::string>& env = {}) {
  const std::string run_id = NextRunId();
  std::vector<std::string> args = {"run", scenario, "--dds", dds, "--run-id", run_id, "--domain",
                                   std::to_string(NextDomain())};
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = Avfed(args, 120, env);
  ExpectNothingLeft(run_id);
  return r;
}

class SharedMemory : public ::testing::Test {
 protected:
  void SetUp() override {
    // These tests own the host's RouDi: none may run when they start (CTest runs them alone).
    ASSERT_FALSE(RoudiRunning()) << "an iox-roudi is running: these tests need the host's RouDi to themselves";
  }
  void TearDown() override {
    EXPECT_TRUE(WaitUntil([] { return !RoudiRunning(); }, 10)) << "RouDi left running";
  }
};

}  // namespace

TEST_F(SharedMemory, OnAndOffGiveTheSameDigest) {
  for (const char* dds : {"cyclone", "fastdds", "mixed"})
    for (const bool off : {false, true}) {
      SCOPED_TRACE(std::string(dds) + (off ? " --no-shm" : " shared memory"));
      const auto r = RunMultirate(Source("tests/data/multirate.toml"), dds,
                                  off ? std::vector<std::string>{"--no-shm"} : std::vector<std::string>{});
      EXPECT_EQ(r.exit_code, 0) << r.output;
      EXPECT_EQ(RunDigestOf(r.output), Golden()) << r.output;
      EXPECT_FALSE(RoudiRunning()) << "the run left its RouDi behind";
    }
}

// Cyclone's own trace (category shm) names every endpoint it gives an iceoryx port: the data
// topics have one with shared memory on, and nothing does with --no-shm.
TEST_F(SharedMemory, CycloneDataGoesThroughIceoryx) {
  const std::string dir = "/tmp/avfed-" + std::to_string(getpid()) + "-shm-trace";
  for (const bool off : {false, true}) {
    SCOPED_TRACE(off ? "--no-shm" : "shared memory");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string uri = "<CycloneDDS><Domain id=\"any\"><Tracing><Category>shm</Category><OutputFile>" + dir +
                            "/cdds-${CYCLONEDDS_PID}.log</OutputFile></Tracing></Domain></CycloneDDS>";
    const auto r = RunMultirate(Source("tests/data/multirate.toml"), "cyclone",
                                off ? std::vector<std::string>{"--no-shm"} : std::vector<std::string>{},
                                {{"CYCLONEDDS_URI", uri}});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), Golden());
    std::string traces;
    for (const auto& e : std::filesystem::directory_iterator(dir)) traces += ReadFile(e.path().string());
    for (const char* topic : {"oscillator", "force", "sample", "noise", "measurement", "statistics", "energy"})
      EXPECT_EQ(traces.find(std::string("Writer's topic name will be DDS:Cyclone:") + topic) != std::string::npos, !off)
          << topic;
    EXPECT_EQ(traces.find("Reader's topic name will be DDS:Cyclone:oscillator") != std::string::npos, !off);
  }
  std::filesystem::remove_all(dir);
}

// Instants computed in middleware callbacks and instants in all, over the federates of a run
// with `--log-level debug` (each says at the end how many of its instants a callback computed).
struct CallbackShare {
  long in_callbacks = 0, instants = 0, federates = 0;
};
CallbackShare CallbackShareOf(const std::string& output) {
  const std::regex line("federate '([a-z_]+)': (\\d+) of (\\d+) instants computed in middleware callbacks");
  CallbackShare c;
  for (std::sregex_iterator m(output.begin(), output.end(), line), end; m != end; ++m, ++c.federates) {
    c.in_callbacks += std::stol((*m)[2]);
    c.instants += std::stol((*m)[3]);
  }
  return c;
}

// Runs `scenario` at debug level on `dds`, checks it ends well with the golden digest, and
// returns its callback share.
CallbackShare CallbackShareOfRun(const std::string& scenario, const std::string& dds, bool no_shm) {
  const std::string run_id = NextRunId();
  std::vector<std::string> args = {"--log-level", "debug", "run", scenario, "--dds", dds,
                                   "--run-id", run_id, "--domain", std::to_string(NextDomain())};
  if (no_shm) args.push_back("--no-shm");
  const auto r = Avfed(args, 120);
  ExpectNothingLeft(run_id);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden());
  const CallbackShare share = CallbackShareOf(r.output);
  EXPECT_GE(share.federates, 5) << r.output;
  return share;
}

// `callback_stepping = "auto"` (the default): a Cyclone federate computes in the callback of
// iceoryx's listener thread, which handles no acknowledgments; over UDP a callback would run on
// Cyclone's receive thread, so it wakes the federate's own thread instead; `false` never computes
// in a callback.
TEST_F(SharedMemory, CycloneComputesInSharedMemoryCallbacksOnly) {
  const std::string never = MultirateWith("never_in_callbacks.toml", {{"lookahead = 0\\.25", "lookahead = 0.25\ncallback_stepping = false"}});
  struct Case {
    std::string scenario;
    bool no_shm;
    bool expect_callbacks;
  };
  for (const Case& c : {Case{Source("tests/data/multirate.toml"), false, true},
                        Case{Source("tests/data/multirate.toml"), true, false}, Case{never, false, false}}) {
    SCOPED_TRACE(c.scenario + (c.no_shm ? " --no-shm" : ""));
    const CallbackShare share = CallbackShareOfRun(c.scenario, "cyclone", c.no_shm);
    if (c.expect_callbacks)
      EXPECT_GT(share.in_callbacks, share.instants / 2);
    else
      EXPECT_EQ(share.in_callbacks, 0);
  }
}

// Fast DDS delivers data, acknowledgments and the clock protocol's beats on the same receive
// threads: a federate computing a long step there (within its declared step budget) would hold
// its own process's control traffic, and the run would fail its liveness checks. Under "auto" its
// federates therefore compute on their own threads, with shared memory and without.
TEST_F(SharedMemory, FastddsComputesOnItsOwnThreadsUnderAuto) {
  for (const bool no_shm : {false, true}) {
    SCOPED_TRACE(no_shm ? "--no-shm" : "shared memory");
    EXPECT_EQ(CallbackShareOfRun(Source("tests/data/multirate.toml"), "fastdds", no_shm).in_callbacks, 0);
  }
}

// iceoryx's queues hold at most 256 samples and drop the oldest: a writer uses them only if the
// grants bound its lead to that (protocol::SamplesAheadBound). Here a 200 Hz producer nobody
// waits for and a sink that sleeps 20 ms per step: the producer runs the sink lag the fastest rate
// allows (protocol::SinkLagSeconds: 1.019 s, 204 samples) ahead, within its bound of 256, and the
// sink still reads every sample it needs.
TEST_F(SharedMemory, AWriterFarAheadOfASlowReaderLosesNothing) {
  const std::string s = MultirateWith(
      "shm_slow_sink.toml",
      {{"\\[federates\\.spare_noise\\]",
        "[federates.fast_noise]\nkind = \"noise\"\nrate = 200\nconfig = { topic = \"fast\", sigma = 0.1 }\n\n"
        "[federates.slow_sink]\nkind = \"stats\"\nrate = 10\n"
        "config = { input = \"fast\", output = \"slow_statistics\", step_delay_ms = 20 }\n\n[federates.spare_noise]"}});
  const auto reference = Avfed({"run", s, "--executive", "inprocess"});
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const auto r = RunMultirate(s, "cyclone");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(reference.output)) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("sink lag: at most (\\d+) of (\\d+) windows"))) << r.output;
  EXPECT_GE(std::stol(m[1]), 3) << "the producer should have run ahead of the slow sink";
}

TEST_F(SharedMemory, ARoudiAvfedDidNotStartIsUsedAndLeftRunning) {
  BackgroundProcess roudi({"/usr/bin/iox-roudi", "-l", "warning"});
  ASSERT_TRUE(roudi.WaitForOutput("RouDi is ready for clients", 10)) << roudi.Output();
  const auto r = RunMultirate(Source("tests/data/multirate.toml"), "cyclone");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden());
  EXPECT_EQ(kill(roudi.pid(), 0), 0) << "avfed stopped a RouDi it did not start";
  kill(roudi.pid(), SIGTERM);
  roudi.Wait(10);
}

// A run killed outright (SIGKILL: no destructor runs) leaves the RouDi it started; the next run
// uses it and, being the last user, stops it.
// A RouDi left by a killed run may still be removing that run's dead clients, and then answers
// no registration for tens of seconds: the next run replaces it rather than using it.
TEST_F(SharedMemory, ARoudiLeftByAKilledRunIsReplacedAndTheNewOneStopped) {
  const std::string run_id = NextRunId();
  const std::string s = MultirateWith("shm_long.toml", {{"duration = 5 ", "duration = 600 "}});
  BackgroundProcess run({Bin("avfed"), "run", s, "--dds", "cyclone", "--realtime", "1", "--run-id", run_id,
                         "--domain", std::to_string(NextDomain())});
  ASSERT_TRUE(WaitUntil([&] { return !ProcessesMatching("--name oscillator --run-id " + run_id).empty(); }, 20));
  ASSERT_TRUE(RoudiRunning());
  kill(run.pid(), SIGKILL);
  run.Wait(10);
  ExpectNothingLeft(run_id);  // the federates end by themselves: their master is gone
  const std::vector<int> left = ProcessesMatching("iox-roudi");
  ASSERT_EQ(left.size(), 1u) << "a killed run cannot stop its RouDi";
  // While the next run's federates run, the RouDi they use is a new one (a used RouDi would live
  // until that run's end; ProcessesMatching skips zombies, as which a stopped RouDi may linger).
  const std::string next_id = NextRunId();
  BackgroundProcess next({Bin("avfed"), "run", Source("tests/data/multirate.toml"), "--dds", "cyclone", "--realtime",
                          "1", "--run-id", next_id, "--domain", std::to_string(NextDomain())});
  ASSERT_TRUE(WaitUntil([&] { return !ProcessesMatching("--name oscillator --run-id " + next_id).empty(); }, 20))
      << next.Output();
  const std::vector<int> serving = ProcessesMatching("iox-roudi");
  EXPECT_EQ(serving.size(), 1u);
  EXPECT_EQ(std::find(serving.begin(), serving.end(), left[0]), serving.end())
      << "the RouDi left by the killed run was used, not replaced";
  const auto r = next.Wait(60);
  ExpectNothingLeft(next_id);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden()) << r.output;
}

TEST_F(SharedMemory, WithoutIoxRoudiACycloneRunSaysHowToGoOn) {
  const std::map<std::string, std::string> no_iceoryx = {{"PATH", "/nonexistent"}};
  const auto r = RunMultirate(Source("tests/data/multirate.toml"), "cyclone", {}, no_iceoryx);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_LT(r.seconds, 5.0);
  EXPECT_NE(r.output.find("iox-roudi is not on PATH"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--no-shm"), std::string::npos) << r.output;
  const auto udp = RunMultirate(Source("tests/data/multirate.toml"), "cyclone", {"--no-shm"}, no_iceoryx);
  EXPECT_EQ(udp.exit_code, 0) << udp.output;
  EXPECT_EQ(RunDigestOf(udp.output), Golden());
}

// Two runs at once on one host: one RouDi serves both (each run has its own iceoryx service, so
// their samples never mix), the run that ends first leaves it to the other, and the last stops it.
TEST_F(SharedMemory, ConcurrentRunsShareOneRoudiAndTheLastStopsIt) {
  // The longer run is paced (100 s of logical time at 20x: 5 s of wall time on any machine; in
  // batch a fast host finished 200 s before the shorter run had started). Pacing leaves the digest
  // as in batch (overrun "continue").
  const std::string s = MultirateWith("shm_longer.toml", {{"duration = 5 ", "duration = 100 "}});
  const auto reference = Avfed({"run", s, "--executive", "inprocess"});
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const std::string run_id = NextRunId();
  const std::string domain = std::to_string(NextDomain());
  BackgroundProcess longer(
      {Bin("avfed"), "run", s, "--dds", "cyclone", "--realtime", "20", "--run-id", run_id, "--domain", domain});
  ASSERT_TRUE(WaitUntil([&] { return !ProcessesMatching("--name oscillator --run-id " + run_id).empty(); }, 20));
  // Same domain, same topics: only the run (partition, iceoryx service) differs.
  const std::string short_id = NextRunId();
  const auto shorter =
      Avfed({"run", Source("tests/data/multirate.toml"), "--dds", "cyclone", "--run-id", short_id, "--domain", domain});
  EXPECT_EQ(shorter.exit_code, 0) << shorter.output;
  EXPECT_EQ(RunDigestOf(shorter.output), Golden()) << shorter.output;
  ExpectNothingLeft(short_id);
  const bool longer_still_running = !ProcessesMatching("--run-id " + run_id).empty();
  if (longer_still_running) {
    EXPECT_TRUE(RoudiRunning()) << "the first run to end stopped the RouDi of the other";
  }
  const auto r = longer.Wait(120);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(reference.output)) << r.output;
  EXPECT_TRUE(longer_still_running) << "the longer run ended before the shorter one: lengthen it";
  ExpectNothingLeft(run_id);
}
