// The core property: the run digest of the multi-rate test federation is identical in-process,
// over Cyclone DDS, over Fast DDS, with both vendors mixed on the wire, and whatever the start
// order and timing of the processes.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

std::string Golden() {
  std::string g = ReadFile(Source("tests/data/golden/multirate.digest"));
  return g.substr(0, 16);
}

std::string FederatedDigest(const std::vector<std::string>& extra) {
  const std::string run_id = NextRunId();
  std::vector<std::string> args = {"run",      Source("tests/data/multirate.toml"), "--run-id", run_id,
                                   "--domain", std::to_string(NextDomain())};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = Avfed(args, 120);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("frames per second: "), std::string::npos) << r.output;
  ExpectNothingLeft(run_id);
  return RunDigestOf(r.output);
}

}  // namespace

TEST(Determinism, InProcessDigestMatchesTheGoldenFile) {
  const auto r = Avfed({"run", Source("tests/data/multirate.toml"), "--executive", "inprocess"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden()) << "the reference changed: update tests/data/golden/ deliberately\n"
                                             << r.output;
}

TEST(Determinism, CycloneEqualsInProcess) { EXPECT_EQ(FederatedDigest({"--dds", "cyclone"}), Golden()); }
TEST(Determinism, FastddsEqualsInProcess) { EXPECT_EQ(FederatedDigest({"--dds", "fastdds"}), Golden()); }
TEST(Determinism, MixedVendorsEqualInProcess) { EXPECT_EQ(FederatedDigest({"--dds", "mixed"}), Golden()); }

TEST(Determinism, ShuffledStartOrderAndRandomStartDelays) {
  for (int seed : {3, 11}) {
    SCOPED_TRACE("shuffle seed " + std::to_string(seed));
    EXPECT_EQ(FederatedDigest({"--dds", seed == 3 ? "cyclone" : "mixed", "--shuffle", "--shuffle-seed",
                               std::to_string(seed), "--max-start-delay", "0.4"}),
              Golden());
  }
}

TEST(Determinism, OnePerInstantGrantsGiveTheSameDigest) {
  // Lookahead of one tick: the master holds time back at every instant (the pacing seam).
  const std::string s = MultirateWith("lockstep.toml", {{"lookahead = 0\\.25", "lookahead = 0.025"}});
  const std::string run_id = NextRunId();
  const auto r = Avfed({"run", s, "--run-id", run_id, "--domain", std::to_string(NextDomain())});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden());
  ExpectNothingLeft(run_id);
}

TEST(Determinism, TheSeedChangesTheNoiseReproducibly) {
  const auto a = Avfed({"run", Source("tests/data/multirate.toml"), "--executive", "inprocess", "--seed", "7"});
  const auto b = Avfed({"run", Source("tests/data/multirate.toml"), "--executive", "inprocess", "--seed", "7"});
  ASSERT_EQ(a.exit_code, 0);
  EXPECT_EQ(RunDigestOf(a.output), RunDigestOf(b.output));
  EXPECT_NE(RunDigestOf(a.output), Golden());
  EXPECT_EQ(FederatedDigest({"--seed", "7"}), RunDigestOf(a.output));
}

TEST(Determinism, TwoConcurrentRunsInOneDomainDoNotMix) {
  // Same scenario, same domain, at the same time: only the run ids (DDS partitions) differ.
  const std::string domain = std::to_string(NextDomain());
  const std::string a = NextRunId(), b = NextRunId();
  BackgroundProcess first(
      {Bin("avfed"), "run", Source("tests/data/multirate.toml"), "--run-id", a, "--domain", domain});
  BackgroundProcess second(
      {Bin("avfed"), "run", Source("tests/data/multirate.toml"), "--run-id", b, "--domain", domain, "--dds", "mixed"});
  const auto ra = first.Wait(120);
  const auto rb = second.Wait(120);
  EXPECT_EQ(ra.exit_code, 0) << ra.output;
  EXPECT_EQ(rb.exit_code, 0) << rb.output;
  EXPECT_EQ(RunDigestOf(ra.output), Golden());
  EXPECT_EQ(RunDigestOf(rb.output), Golden());
  ExpectNothingLeft(a);
  ExpectNothingLeft(b);
}

// stats (1 Hz) reads sampler's `measurement` (10 Hz, every 4 ticks of 1/40 s) over 5 s: its
// reads name the instants = 0 (same instant) and = 36 (the previous instant's sample) mod 40 of
// 0..200, 6 + 5 of them, and the copy carries those and the opening sample alone: 12 samples
// instead of the full stream's 52.
TEST(Determinism, ASlowReaderTakesOnlyTheSamplesItNamesFromADecimatedCopy) {
  for (const char* dds : {"cyclone", "fastdds", "mixed"}) {
    SCOPED_TRACE(dds);
    const std::string run_id = NextRunId();
    const auto r = Avfed({"run", Source("tests/data/multirate.toml"), "--dds", dds, "--run-id", run_id, "--domain",
                          std::to_string(NextDomain()), "--verbose"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), Golden());
    EXPECT_NE(r.output.find("federate 'stats': input 'measurement' took 12 samples from its decimated copy "
                            "'measurement/every40'"),
              std::string::npos)
        << r.output;
    // sampler (every 4 ticks) reads oscillator's copy; damper, at twice its period, the full stream.
    EXPECT_NE(r.output.find("federate 'sampler': input 'oscillator' took"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("federate 'damper': input 'oscillator' took"), std::string::npos) << r.output;
    ExpectNothingLeft(run_id);
  }
}

TEST(Determinism, ComputingInTheReceiveCallbackGivesTheSameDigest) {
  const std::string s =
      MultirateWith("callback.toml", {{"lookahead = 0\\.25", "lookahead = 0.25\ncallback_stepping = true"}});
  for (const char* dds : {"cyclone", "fastdds", "mixed"}) {
    SCOPED_TRACE(dds);
    const std::string run_id = NextRunId();
    const auto r = Avfed({"run", s, "--dds", dds, "--run-id", run_id, "--domain", std::to_string(NextDomain())});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), Golden());
    ExpectNothingLeft(run_id);
  }
}

TEST(Determinism, ASlowSinkLagsWithinItsBoundAndChangesNothing) {
  // A federate nobody reads (like the recorder) does not hold the others back: with one-tick
  // windows and a sink that sleeps 20 ms per step, the others run ahead up to the bound, then wait
  // for it (10 s of logical time, longer than the bound); the digest stays that of the in-process
  // reference.
  const std::string s = MultirateWith(
      "slow_sink.toml", {{"lookahead = 0\\.25", "lookahead = 0.025"},
                         {"duration = 5 ", "duration = 10 "},
                         {"\\[federates\\.spare_noise\\]",
                          "[federates.slow_sink]\nkind = \"stats\"\nrate = 10\n"
                          "config = { output = \"slow_statistics\", step_delay_ms = 20 }\n\n[federates.spare_noise]"}});
  const auto reference = Avfed({"run", s, "--executive", "inprocess"});
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  for (const char* dds : {"cyclone", "fastdds"}) {
    SCOPED_TRACE(dds);
    const std::string run_id = NextRunId();
    const auto r = Avfed({"run", s, "--dds", dds, "--run-id", run_id, "--domain", std::to_string(NextDomain())});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(reference.output));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m,
                                  std::regex("sink lag: at most (\\d+) of (\\d+) windows; the others waited ([0-9.]+) s "
                                             "for a sink")))
        << r.output;
    const long lag = std::stol(m[1]), limit = std::stol(m[2]);
    // protocol::SinkLagSeconds of the fastest rate (40 Hz) at lookahead 0.025: 6.323 s, as far as
    // a 40 Hz writer's samples ahead fit iceoryx's 256-sample queues = 253 one-tick windows.
    EXPECT_EQ(limit, 253);
    EXPECT_GT(lag, 8) << "the others should have run ahead of the slow sink";
    EXPECT_LE(lag, limit);
    EXPECT_GT(std::stod(m[3]), 0.1) << "the others should have waited for the slow sink at its limit";
    ExpectNothingLeft(run_id);
  }
}

// multirate.toml plus a sink that sleeps 20 ms per step at 10 Hz: a batch run of it lasts about a
// second of wall time, long enough to look at its processes.
static std::string MultirateWithSlowSink(const std::string& name) {
  return MultirateWith(name, {{"\\[federates\\.spare_noise\\]",
                               "[federates.slow_sink]\nkind = \"stats\"\nrate = 10\n"
                               "config = { output = \"slow_statistics\", step_delay_ms = 20 }\n\n[federates.spare_noise]"}});
}

// Scheduling policy of every thread of each of the run's federate processes (field 41 of
// /proc/<pid>/task/<tid>/stat: 0 normal, 3 SCHED_BATCH), by federate, read once each has created
// its participant (Cyclone's "recvUC" thread exists).
static std::map<int, std::set<int>> FederatePolicies(const std::string& run_id, int launcher, double timeout_s) {
  std::map<int, std::set<int>> policies;
  const auto start = std::chrono::steady_clock::now();
  std::set<int> pending;
  do {
    for (int pid : ProcessesMatching("--run-id " + run_id))
      if (pid != launcher && !policies.count(pid)) pending.insert(pid);
    for (auto it = pending.begin(); it != pending.end();) {
      std::set<int> seen;
      bool has_participant = false;
      std::error_code ec;
      for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(*it) + "/task", ec)) {
        const std::string stat = ReadFile(task.path().string() + "/stat");
        if (stat.empty()) continue;
        has_participant = has_participant || stat.find("(recvUC)") != std::string::npos;
        std::istringstream rest(stat.substr(stat.rfind(')') + 2));
        std::string field;
        for (int k = 3; k <= 41 && rest >> field; ++k) {
        }
        seen.insert(std::stoi(field));
      }
      if (has_participant) {
        policies[*it] = seen;
        it = pending.erase(it);
      } else if (ec || seen.empty()) {
        it = pending.erase(it);  // gone before it had a participant (or no federate at all)
      } else {
        ++it;
      }
    }
    if (policies.size() >= 9) break;  // multirate's seven, the sink, the recorder
    usleep(10000);
  } while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(timeout_s));
  return policies;
}

// A batch run is a chain of hand-overs where throughput counts, not one wake-up's latency: every
// thread of every federate, observers included, runs SCHED_BATCH, so a reader woken by a
// producer's first sample never preempts it before its other samples are out. A paced run keeps
// normal scheduling, where the latency of each wake-up is an overrun or not.
TEST(Scheduling, FederatesAndObserversRunSchedBatchInBatchRunsAndNormallyWhenPaced) {
  const std::string s = MultirateWithSlowSink("sched.toml");
  const auto reference = Avfed({"run", s, "--executive", "inprocess"});
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  for (const bool paced : {false, true}) {
    SCOPED_TRACE(paced ? "paced" : "batch");
    const std::string run_id = NextRunId();
    const std::string recording = std::filesystem::temp_directory_path() /
                                  ("avfed-sched-" + std::to_string(getpid()) + (paced ? "-paced" : "-batch") + ".mcap");
    std::vector<std::string> args = {Bin("avfed"), "run",    s, "--dds", "cyclone", "--run-id", run_id, "--domain",
                                     std::to_string(NextDomain()), "--record", recording};
    if (paced) args.insert(args.end(), {"--realtime", "5"});
    BackgroundProcess run(args);
    const auto policies = FederatePolicies(run_id, run.pid(), 30);
    const auto recorder = ProcessesMatching("--name recorder --run-id " + run_id);
    const auto r = run.Wait(60);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(reference.output));
    ASSERT_EQ(recorder.size(), 1u);
    EXPECT_EQ(policies.size(), 9u) << "every federate process seen, the slow sink and the recorder included";
    EXPECT_TRUE(policies.count(recorder.front())) << "the recorder";
    for (const auto& [pid, seen] : policies) EXPECT_EQ(seen, std::set<int>{paced ? 0 : 3}) << "process " << pid;
    ExpectNothingLeft(run_id);
    std::filesystem::remove(recording);
  }
}

// The kernel's present PM QoS target for CPU wake-up latency, in microseconds (reading
// /dev/cpu_dma_latency gives the aggregate of every request); -1 if it cannot be read.
static std::int32_t CpuLatencyTargetUs() {
  const int fd = open("/dev/cpu_dma_latency", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  std::int32_t us = -1;
  if (read(fd, &us, sizeof us) != static_cast<ssize_t>(sizeof us)) us = -1;
  close(fd);
  return us;
}

// `avfed run` asks for zero CPU wake-up latency (idle CPUs poll instead of halting) while a batch
// run lasts, and withdraws it when the run ends; not when paced by default, not with
// `--idle-poll never`; `--idle-poll always` also when paced. The summary says which.
TEST(Scheduling, IdleCpusPollWhileABatchRunLastsAndOnlyThen) {
  if (access("/dev/cpu_dma_latency", W_OK) != 0) GTEST_SKIP() << "needs write access to /dev/cpu_dma_latency (root)";
  const std::int32_t before = CpuLatencyTargetUs();
  ASSERT_GT(before, 0) << "another process of this host already asks for zero wake-up latency";
  const std::string s = MultirateWithSlowSink("idle_poll.toml");
  struct Case {
    std::vector<std::string> extra;
    bool polls;
  };
  for (const Case& c : {Case{{}, true}, Case{{"--idle-poll", "never"}, false}, Case{{"--realtime", "5"}, false},
                        Case{{"--realtime", "5", "--idle-poll", "always"}, true}}) {
    std::string label;
    for (const auto& a : c.extra) label += a + " ";
    SCOPED_TRACE(label.empty() ? "batch, default" : label);
    const std::string run_id = NextRunId();
    std::vector<std::string> args = {Bin("avfed"), "run", s, "--run-id", run_id, "--domain", std::to_string(NextDomain())};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    BackgroundProcess run(args);
    std::int32_t lowest = before;
    const auto start = std::chrono::steady_clock::now();
    while (run.Output().find("run digest:") == std::string::npos &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(30)) {
      lowest = std::min(lowest, CpuLatencyTargetUs());
      usleep(5000);
    }
    const auto r = run.Wait(60);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(lowest == 0, c.polls) << "lowest target seen " << lowest << " us";
    EXPECT_EQ(r.output.find("cpu idle: polling while the run lasts") != std::string::npos, c.polls) << r.output;
    EXPECT_EQ(CpuLatencyTargetUs(), before) << "the request outlived the run";
    ExpectNothingLeft(run_id);
  }
}

// A run writes nothing into the directory it is started from, so it also runs from one it may not
// write (a service's read-only root, a shared checkout): Cyclone with any tracing verbosity opens
// its trace file, by default ./cyclonedds.log, in every process, and fails to create its domain if
// it cannot.
TEST(Determinism, ARunLeavesItsWorkingDirectoryAsItFoundIt) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("avfed-cwd-" + std::to_string(getpid()));
  for (const char* dds : {"cyclone", "fastdds", "mixed"}) {
    SCOPED_TRACE(dds);
    const std::filesystem::path cwd = dir / dds;  // empty, one per run
    std::filesystem::create_directories(cwd);
    const std::string run_id = NextRunId();
    const std::string command = "cd '" + cwd.string() + "' && exec '" + Bin("avfed") + "' run '" +
                                Source("tests/data/multirate.toml") + "' --dds " + dds + " --run-id " + run_id +
                                " --domain " + std::to_string(NextDomain());
    const auto r = RunProcess({"/bin/sh", "-c", command}, 120);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), Golden()) << r.output;
    ExpectNothingLeft(run_id);
    for (const auto& entry : std::filesystem::directory_iterator(cwd))
      ADD_FAILURE() << "the run left " << entry.path() << " in its working directory";
  }
  std::filesystem::remove_all(dir);
}

// The user's CYCLONEDDS_URI is layered over avfed's settings: a tracing file it asks for is
// written by every Cyclone process, and the run is unchanged.
TEST(Determinism, UserCycloneConfigurationIsHonoured) {
  const std::string trace = WriteTemp("cyclone-trace.log", "");
  std::remove(trace.c_str());
  const std::string uri = "<CycloneDDS><Domain id=\"any\"><Tracing><Verbosity>config</Verbosity><OutputFile>" + trace +
                          "</OutputFile></Tracing></Domain></CycloneDDS>";
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  const std::string digest = FederatedDigest({"--dds", "cyclone"});
  ::unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(digest, Golden());
  const std::string text = ReadFile(trace);
  EXPECT_NE(text.find("Tracing/OutputFile"), std::string::npos) << text.substr(0, 2000);
  // avfed's own settings still hold where the user's leave them alone: loopback peers only.
  EXPECT_NE(text.find("127.0.0.1"), std::string::npos) << text.substr(0, 2000);
}

namespace {

// `ss -uamp` now: every UDP socket with its owner and its socket memory (rb = receive buffer).
std::string UdpSockets() {
  std::string out;
  if (FILE* p = ::popen("ss -uamp 2>/dev/null", "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

}  // namespace

// A user's Fast DDS XML profile file (FASTRTPS_DEFAULT_PROFILES_FILE) is the base of every Fast DDS
// participant: the receive socket buffer its default profile asks for is what the kernel gives the
// federates' sockets (it doubles the request: 77777 -> rb155554, far from any default), and the run
// is unchanged (avfed's loopback transports and peers still hold).
TEST(Determinism, UserFastddsProfileIsHonoured) {
  const std::string profile = WriteTemp("fastdds-profile.xml", R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="avfed_test" is_default_profile="true">
    <rtps><listenSocketBufferSize>77777</listenSocketBufferSize></rtps>
  </participant>
</profiles>
)");
  const std::string run_id = NextRunId();
  // Paced at real time so that the sockets live long enough to be looked at.
  BackgroundProcess run({Bin("avfed"), "run", Source("tests/data/multirate.toml"), "--dds", "fastdds", "--run-id",
                         run_id, "--domain", std::to_string(NextDomain()), "--realtime", "1"},
                        {{"FASTRTPS_DEFAULT_PROFILES_FILE", profile}});
  bool seen = false;
  for (int i = 0; i < 100 && !seen; ++i) {
    seen = UdpSockets().find("rb155554") != std::string::npos;
    if (!seen) usleep(50000);
  }
  const auto r = run.Wait(60);
  EXPECT_TRUE(seen) << "no socket with the profile's receive buffer";
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Golden());
  ExpectNothingLeft(run_id);
}

// A profile file that does not exist is an error naming the variable and the file, not a silent
// fall back to the defaults.
TEST(Determinism, MissingFastddsProfileIsAnError) {
  const std::string run_id = NextRunId();
  const auto r = Avfed({"run", Source("tests/data/multirate.toml"), "--dds", "fastdds", "--run-id", run_id, "--domain",
                        std::to_string(NextDomain())},
                       60, {{"FASTRTPS_DEFAULT_PROFILES_FILE", "/nonexistent/avfed-profile.xml"}});
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("FASTRTPS_DEFAULT_PROFILES_FILE=/nonexistent/avfed-profile.xml: no such file"),
            std::string::npos)
      << r.output;
  EXPECT_LT(r.seconds, 5.0) << r.output;
  ExpectNothingLeft(run_id);
}
