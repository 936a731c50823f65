// The fault matrix (docs/time-protocol.md, "Failure handling"), each case on Cyclone, Fast DDS and
// mixed: a killed federate or master, a stopped or spinning federate (the step watchdog), a killed
// recorder, a malformed Join from a stranger, and (in network namespaces this test creates) a
// degraded network, a short and a long partition; and (once, on Cyclone) a federate process that
// will not exit after the run. Every time limit here is the one the fault
// handling promises; the measured figures are printed.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <regex>
#include <thread>

#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/transport.hpp"
#include "avfed/mcap/tools.hpp"
#include "federation_support.hpp"

using namespace avfed;
using namespace avfed::testing;

namespace {

// What every failure must take at most: from the fault to the run's report and to the exit of
// every process of the run.
constexpr double kDetectLimitS = 1.5;

// A trial during which this test process itself could not run for this long was stalled by the
// host (a shared VM descheduled, a neighbour's burst), not by the run: it is repeated, not counted.
constexpr double kHostStallS = 0.25;

// Wakes every 5 ms and keeps the longest gap between two wake-ups: how long the host kept the
// test's own processes off the CPU.
class HostStallWatch {
 public:
  HostStallWatch() : ticker_([this] { Tick(); }) {}
  ~HostStallWatch() {
    stop_ = true;
    ticker_.join();
  }
  void Reset() { max_gap_ns_ = 0; }
  double MaxGapS() const { return static_cast<double>(max_gap_ns_.load()) * 1e-9; }
  // True (and says so) when the trial since Reset() is not to be counted.
  bool Stalled(const std::string& trial) const {
    if (MaxGapS() <= kHostStallS) return false;
    std::printf("[ faults ] %s not counted: the test's own 5 ms ticker was held off the CPU for %.3f s\n",
                trial.c_str(), MaxGapS());
    return true;
  }

 private:
  void Tick() {
    auto last = std::chrono::steady_clock::now();
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      const auto now = std::chrono::steady_clock::now();
      const auto gap = std::chrono::duration_cast<std::chrono::nanoseconds>(now - last).count();
      if (gap > max_gap_ns_) max_gap_ns_ = gap;
      last = now;
    }
  }
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> max_gap_ns_{0};
  std::thread ticker_;
};

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Two test federates (oscillator 40 Hz, damper 20 Hz, closing a loop), paced to the wall clock
// for ten minutes: start-up is short, and there is time to break something.
std::string TwoFederates(const std::string& name, const std::string& damper_config = "damping = 0.2",
                         const std::string& damper_extra = "", const std::string& duration = "600") {
  return WriteTemp(name, "[run]\nname = \"faults\"\nduration = " + duration +
                             "\nseed = 7\nlookahead = 0.25\n\n"
                             "[federates.oscillator]\nkind = \"oscillator\"\nrate = 40\n\n"
                             "[federates.damper]\nkind = \"damper\"\nrate = 20\n" +
                             damper_extra + "config = { " + damper_config + " }\n");
}

// Starts `avfed run` (debug log: the master says when the run starts) and waits until the run is
// under way.
std::unique_ptr<BackgroundProcess> StartRun(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {Bin("avfed"), "--log-level", "debug", "run"};
  argv.insert(argv.end(), args.begin(), args.end());
  auto run = std::make_unique<BackgroundProcess>(argv);
  EXPECT_TRUE(run->WaitForOutput("every federate is ready: the run starts", 60)) << run->Output();
  return run;
}

struct Spread {
  std::vector<double> v;
  void Add(double x) { v.push_back(x); }
  std::string Describe() const {
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    char buf[128];
    std::snprintf(buf, sizeof buf, "min %.3f  median %.3f  max %.3f s (n %zu)", s.front(), s[s.size() / 2], s.back(),
                  s.size());
    return buf;
  }
};

bool AllGone(const std::string& run_id, double timeout_s) {
  for (int i = 0; i < timeout_s * 200; ++i) {
    if (ProcessesMatching("--run-id " + run_id).empty()) return true;
    usleep(5000);
  }
  return false;
}

}  // namespace

class Faults : public ::testing::TestWithParam<std::string> {};

// Ten runs, each with its damper killed at another phase of the run: the master reports it (by
// name and instant) and every process of the run is gone within 1.5 s, every time.
TEST_P(Faults, KilledFederateEndsTheRunWithinTheLimitTenTimesInTen) {
  const std::string s = TwoFederates("killed-" + GetParam() + ".toml");
  Spread reported, exited;
  HostStallWatch watch;
  int not_counted = 0;
  for (int rep = 0; rep < 10;) {
    const std::string run_id = NextRunId(), domain = std::to_string(NextDomain());
    auto run = StartRun({s, "--dds", GetParam(), "--realtime", "1", "--run-id", run_id, "--domain", domain});
    usleep(static_cast<useconds_t>(100000 + rep * 23000));  // another phase of the heartbeats each time
    const auto victims = ProcessesMatching("--name damper --run-id " + run_id);
    ASSERT_EQ(victims.size(), 1u) << run->Output();
    watch.Reset();
    const double killed_at = Now();
    kill(victims.front(), SIGKILL);
    ASSERT_TRUE(run->WaitForOutput("run failed:", 10)) << run->Output();
    const double report_s = Now() - killed_at;
    const auto r = run->Wait(20);
    ASSERT_TRUE(AllGone(run_id, 5));
    const double exit_s = Now() - killed_at;
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("run failed: federate 'damper' stopped responding"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("last completed instant"), std::string::npos) << r.output;
    ExpectNothingLeft(run_id);
    if (watch.Stalled("repetition " + std::to_string(rep) + " (every process gone after " +
                      std::to_string(exit_s).substr(0, 5) + " s)")) {
      ASSERT_LT(++not_counted, 5) << "the host stalled in five repetitions: too noisy to time anything";
      continue;
    }
    reported.Add(report_s);
    exited.Add(exit_s);
    EXPECT_LT(exit_s, kDetectLimitS) << "repetition " << rep << "\n" << r.output;
    ++rep;
  }
  std::printf("[ faults ] killed %s federate: reported %s; every process gone %s; %d repetition(s) not counted\n",
              GetParam().c_str(), reported.Describe().c_str(), exited.Describe().c_str(), not_counted);
}

// The master killed: every federate notices (no master beat for liveness_timeout) and exits.
TEST_P(Faults, KilledMasterEndsEveryFederateWithinTheLimit) {
  HostStallWatch watch;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const std::string run_id = NextRunId(), domain = std::to_string(NextDomain());
    const std::string s = TwoFederates("killed-master-" + GetParam() + ".toml");
    BackgroundProcess feds({Bin("avfed"), "run", s, "--dds", GetParam(), "--no-master", "--run-id", run_id,
                            "--domain", domain, "--realtime", "1"});
    auto master = StartRun({s, "--master-only", "--realtime", "1", "--run-id", run_id, "--domain", domain});
    usleep(300000);
    ASSERT_EQ(ProcessesMatching("--name oscillator --run-id " + run_id).size(), 1u);
    watch.Reset();
    const double killed_at = Now();
    kill(master->pid(), SIGKILL);
    ASSERT_TRUE(AllGone(run_id, 10)) << feds.Output();
    const double exited = Now() - killed_at;
    const auto r = feds.Wait(5);
    std::printf("[ faults ] killed master (%s federates): every federate gone after %.3f s\n", GetParam().c_str(),
                exited);
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("avfed federate 'oscillator': error: lost the master"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("avfed federate 'damper': error: lost the master"), std::string::npos) << r.output;
    master->Wait(1);
    ExpectNothingLeft(run_id);
    if (attempt < 3 && watch.Stalled("attempt " + std::to_string(attempt))) continue;
    EXPECT_LT(exited, kDetectLimitS) << r.output;
    break;
  }
}

// A federate stopped whole (SIGSTOP: its DDS threads stop too) stops sending heartbeats; SIGCONT
// after the abort does not bring the run back.
TEST_P(Faults, StoppedFederateIsReportedWithinTheLimit) {
  HostStallWatch watch;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const std::string run_id = NextRunId(), domain = std::to_string(NextDomain());
    const std::string s = TwoFederates("stopped-" + GetParam() + ".toml");
    auto run = StartRun({s, "--dds", GetParam(), "--realtime", "1", "--run-id", run_id, "--domain", domain});
    usleep(300000);
    const auto victims = ProcessesMatching("--name damper --run-id " + run_id);
    ASSERT_EQ(victims.size(), 1u);
    watch.Reset();
    const double stopped_at = Now();
    kill(victims.front(), SIGSTOP);
    ASSERT_TRUE(run->WaitForOutput("run failed:", 10)) << run->Output();
    const double reported = Now() - stopped_at;
    kill(victims.front(), SIGCONT);
    const auto r = run->Wait(20);
    std::printf("[ faults ] stopped %s federate: reported after %.3f s\n", GetParam().c_str(), reported);
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("run failed: federate 'damper' stopped responding"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("last completed instant"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("run digest:"), std::string::npos) << r.output;
    ExpectNothingLeft(run_id);
    if (attempt < 3 && watch.Stalled("attempt " + std::to_string(attempt))) continue;
    EXPECT_LT(reported, kDetectLimitS) << r.output;
    break;
  }
}

// A step that spins on the CPU while the federate's middleware and heartbeat threads run on: the
// step watchdog ends the run (default budget 1 s), naming the federate and the instant, and the
// spinning process ends itself.
TEST_P(Faults, SpinningStepIsEndedByTheStepWatchdog) {
  HostStallWatch watch;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const std::string run_id = NextRunId(), domain = std::to_string(NextDomain());
    const std::string trigger = "/tmp/avfed-" + std::to_string(getpid()) + "-spin-" + GetParam();
    std::filesystem::remove(trigger);
    const std::string s =
        TwoFederates("spin-" + GetParam() + ".toml", "damping = 0.2, spin_when_exists = \"" + trigger + "\"");
    auto run = StartRun({s, "--dds", GetParam(), "--realtime", "1", "--run-id", run_id, "--domain", domain});
    usleep(300000);
    watch.Reset();
    const double spun_at = Now();
    std::ofstream(trigger) << "spin\n";  // the damper's next step (within 50 ms) spins for ever
    ASSERT_TRUE(run->WaitForOutput("run failed:", 10)) << run->Output();
    const double reported = Now() - spun_at;
    const auto r = run->Wait(20);
    ASSERT_TRUE(AllGone(run_id, 5));
    const double exited = Now() - spun_at;
    std::filesystem::remove(trigger);
    std::printf("[ faults ] spinning %s federate: reported after %.3f s, every process gone after %.3f s\n",
                GetParam().c_str(), reported, exited);
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_TRUE(std::regex_search(r.output,
                                  std::regex("run failed: federate 'damper' failed after instant [0-9]+: step "
                                             "watchdog: federate 'damper' has computed instant [0-9]+ "
                                             "\\(logical time [0-9.]+ s\\) for 1[0-9]{3} ms, over its step "
                                             "budget of 1000 ms")))
        << r.output;
    ExpectNothingLeft(run_id);
    if (attempt < 3 && watch.Stalled("attempt " + std::to_string(attempt))) continue;
    EXPECT_LT(reported, kDetectLimitS) << r.output;
    EXPECT_LT(exited, kDetectLimitS + 0.5) << r.output;
    break;
  }
}

// A federate that declares a longer budget may take it: a 1.3 s step under a 3 s budget completes
// with the in-process executive's digest (which runs the same long step).
TEST_P(Faults, DeclaredStepBudgetAllowsALongStep) {
  const std::string s =
      TwoFederates("budget.toml", "damping = 0.2, spin_at_s = 0.5, spin_ms = 1300", "step_budget_ms = 3000\n", "1");
  static const ProcessResult reference = Avfed({"run", s, "--executive", "inprocess"});
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const std::string run_id = NextRunId();
  const auto r = Avfed({"run", s, "--dds", GetParam(), "--run-id", run_id, "--domain", std::to_string(NextDomain())});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(reference.output)) << r.output;
  ExpectNothingLeft(run_id);
}

// A recorder killed with SIGKILL mid-run: the file reads to its last complete chunk, at most one
// chunk (chunk_seconds = 1 s of logical time) of what the recorder had taken is lost, and
// `avfed mcap info` says the file was cut short (exit 3).
TEST_P(Faults, KilledRecorderLosesAtMostOneChunk) {
  const std::string f = "/tmp/avfed-" + std::to_string(getpid()) + "-killed-" + GetParam() + ".mcap";
  std::filesystem::remove(f);
  const std::string run_id = NextRunId(), domain = std::to_string(NextDomain());
  const std::string s = TwoFederates("record-" + GetParam() + ".toml");
  auto run = StartRun({s, "--record", f, "--dds", GetParam(), "--realtime", "1", "--run-id", run_id, "--domain", domain});
  // Two complete chunks on disk (read while being written), then the kill.
  bool two_chunks = false;
  for (int i = 0; i < 300 && !two_chunks; ++i) {
    usleep(50000);
    try {
      two_chunks = std::filesystem::exists(f) && mcap::InfoFile(f).chunk_count >= 2;
    } catch (const std::exception&) {
    }
  }
  ASSERT_TRUE(two_chunks) << "fewer than two chunks within 15 s\n" << run->Output();
  usleep(600000);  // into the next chunk
  const auto victims = ProcessesMatching("--name recorder --run-id " + run_id);
  ASSERT_EQ(victims.size(), 1u);
  kill(victims.front(), SIGKILL);
  ASSERT_TRUE(run->WaitForOutput("run failed:", 10)) << run->Output();
  const auto r = run->Wait(20);
  EXPECT_NE(r.exit_code, 0) << r.output;
  ExpectNothingLeft(run_id);
  // What the recorder had completed (from the master's report; the base tick is 1/40 s) against
  // the last message on disk.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("federate 'recorder' stopped responding \\(no heartbeat for "
                                                        "[0-9.]+ s; last completed instant ([0-9]+)")))
      << r.output;
  const double completed_s = std::stod(m[1]) / 40.0;
  const auto info = Avfed({"mcap", "info", f});
  EXPECT_EQ(info.exit_code, 3) << info.output;
  EXPECT_NE(info.output.find("CUT SHORT"), std::string::npos) << info.output;
  const mcap::InfoReport report = mcap::InfoFile(f);
  EXPECT_TRUE(report.cut_short);
  EXPECT_FALSE(report.corrupt) << report.error;
  const double on_disk_s = static_cast<double>(report.message_end_time) * 1e-9;
  std::printf("[ faults ] killed %s recorder: completed %.3f s, on disk up to %.3f s in %llu chunks (lost %.3f s)\n",
              GetParam().c_str(), completed_s, on_disk_s, static_cast<unsigned long long>(report.chunk_count),
              completed_s - on_disk_s);
  EXPECT_LE(completed_s - on_disk_s, 1.0 + 0.025) << "more than one 1 s chunk lost";
  // The readable part is whole: recovered into a file that passes the strict check.
  const std::string fixed = f + ".fixed.mcap";
  EXPECT_EQ(Avfed({"mcap", "recover", f, "-o", fixed}).exit_code, 3);
  const auto check = Avfed({"mcap", "check", fixed});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  std::filesystem::remove(f);
  std::filesystem::remove(fixed);
  std::filesystem::remove(f + ".scenario.toml");
}

// A stranger on the run's partition sends a Join with a count beyond its array, or with an
// enumerator its enum does not have: the master ends the run with an error naming the sender
// (name, pid, host) and the field, and does not crash. (The protocol's enums pass both vendors'
// decoders raw and are checked by the master: RawEnumOpsOf.) Against an ASan build of avfed:
// AVFED_BIN_DIR.
TEST_P(Faults, MalformedJoinFromAStrangerIsAnErrorNamingIt) {
  const std::string s = TwoFederates("stranger-" + GetParam() + ".toml");
  const std::string master_vendor = GetParam() == "mixed" ? "cyclone" : GetParam();
  auto stranger_join = [](const std::string& run_id, const std::string& vendor) {
    msg::Join j{};
    j.run_id.assign(run_id);
    j.federate.assign("intruder");
    j.role.assign("none");
    j.vendor.assign(vendor);
    j.host.assign("rogue-host");
    j.pid = 4242;
    j.protocol_version = fedkit::protocol::kVersion;
    j.rate_numerator = 1;
    j.rate_denominator = 1;
    return j;
  };
  for (const std::string what : {"port_count", "enum"}) {
    // The stranger speaks Fast DDS when mixed (against a Cyclone master).
    const std::string vendor = GetParam() == "mixed" ? "fastdds" : GetParam();
    const std::string run_id = NextRunId();
    const int domain = NextDomain();
    BackgroundProcess master({Bin("avfed"), "run", s, "--master-only", "--dds", master_vendor, "--run-id", run_id,
                              "--domain", std::to_string(domain)});
    fedkit::ParticipantConfig pc;
    pc.vendor = vendor;
    pc.domain = domain;
    pc.partition = fedkit::protocol::Partition(run_id);
    pc.name = "stranger";
    auto transport = fedkit::MakeTransport(pc);
    auto join =
        transport->CreateWriter(fedkit::protocol::kJoinTopic, RawEnumOpsOf<msg::Join>(), fedkit::protocol::Durable());
    for (int i = 0; i < 500 && join->MatchedReaders() == 0; ++i) usleep(20000);
    ASSERT_GT(join->MatchedReaders(), 0) << "the master's join reader never matched\n" << master.Output();
    msg::Join j = stranger_join(run_id, vendor);
    std::string expect;
    if (what == "port_count") {
      j.port_count = 1000;
      expect = "malformed Join from federate 'intruder' (pid 4242 on rogue-host): port_count 1000 is outside 0..32";
    } else {
      j.port_count = j.port_total = 1;
      j.ports[0].topic.assign("force");
      j.ports[0].type_name.assign("avfed::msg::test::Force");
      j.ports[0].direction = static_cast<msg::PortDirection>(7);
      expect = "malformed Join from federate 'intruder' (pid 4242 on rogue-host): 'ports[0].direction' holds 7, "
               "not a value of its enum";
    }
    join->Write(&j);
    const auto r = master.Wait(20);
    EXPECT_EQ(r.exit_code, 1) << what << ": " << r.output;  // an error, not a signal
    EXPECT_NE(r.output.find("run failed: " + expect), std::string::npos) << what << ": " << r.output;
    EXPECT_EQ(r.output.find("AddressSanitizer"), std::string::npos) << r.output;
    join.reset();
    transport.reset();
    ExpectNothingLeft(run_id);
  }
}

// Three hosts in network namespaces made by netns_run.sh (bridge, own addresses, unicast peers;
// deleted afterwards, also on failure): the multi-rate federation, paced to the wall clock, with a
// liveness timeout long enough for a lossy link's repairs, host a's launcher running the master.
std::string NetnsScenario(const std::string& name, const std::string& duration, const std::string& liveness_s) {
  return MultirateWith(name, {{"duration = 5 ", "duration = " + duration + " "},
                              {"lookahead = 0\\.25", "lookahead = 0.25\nliveness_timeout = " + liveness_s},
                              {"\\[federates\\.oscillator\\]",
                               "[network]\npeers = [\"10.231.0.1\", \"10.231.0.2\", \"10.231.0.3\"]\n\n"
                               "[federates.oscillator]"}});
}

ProcessResult RunPacedOnThreeHosts(const std::string& scenario, const std::string& vendor, const std::string& loss,
                                   const std::string& delay_us, const std::map<std::string, std::string>& env) {
  auto e = env;
  e["RUN_ARGS"] = "--realtime 1";
  return RunOnThreeHosts(scenario, vendor, loss, delay_us, e);
}

// 10 % loss on arrival and 50 ms delay plus up to 10 ms of jitter on departure (packets sent less
// than 10 ms apart reorder), on every host, and host b cut off for 2 s in the middle of the run:
// retransmission repairs everything, and the digest is the in-process one. Repairs on such a link
// take seconds (Fast DDS fell more than 3 s behind): liveness_timeout = 5 s.
TEST_P(Faults, LossyReorderingNetworkAndAShortPartitionGiveTheInProcessDigest) {
  if (!CanMakeNamespaces()) GTEST_SKIP() << "needs root and ip netns";
  const std::string s = NetnsScenario("netns-short-" + GetParam() + ".toml", "6", "5");
  const auto reference = Avfed({"run", s, "--executive", "inprocess"});
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const auto r = RunPacedOnThreeHosts(s, GetParam(), "0.10", "50000",
                                 {{"JITTER_US", "10000"}, {"PARTITION_AT", "4"}, {"PARTITION_S", "2"}});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(reference.output)) << r.output;
  EXPECT_NE(r.output.find("host b reconnected after 2 s"), std::string::npos) << r.output;
  // The jitter did reorder: every host's delay queue counts packets released out of order.
  std::smatch m;
  std::string rest = r.output;
  int reordering_hosts = 0;
  while (std::regex_search(rest, m, std::regex("nfq_delay: ([0-9]+) packets, ([0-9]+) released out of arrival order"))) {
    if (std::stoll(m[2]) > 0) ++reordering_hosts;
    rest = m.suffix();
  }
  EXPECT_EQ(reordering_hosts, 3) << r.output;
  ExpectOwnNamespacesGone(r.output);
}

// Host b cut off for good (clean links otherwise, liveness_timeout = 3 s): the master ends the run
// after liveness_timeout naming b's federates,
// every host's processes end, and the recording (on host a) holds nothing stamped after the last
// grant, the bound on what any federate may compute.
TEST_P(Faults, LongPartitionEndsTheRunNamingTheLostFederates) {
  if (!CanMakeNamespaces()) GTEST_SKIP() << "needs root and ip netns";
  const std::string s = NetnsScenario("netns-long-" + GetParam() + ".toml", "60", "3");
  const std::string f = "/tmp/avfed-" + std::to_string(getpid()) + "-partition-" + GetParam() + ".mcap";
  // The recording scenario (the scenario plus its recorder), written once and read by every host.
  std::filesystem::remove(f);
  const auto derive = Avfed({"run", s, "--record", f, "--executive", "inprocess"});
  ASSERT_EQ(derive.exit_code, 0) << derive.output;
  std::filesystem::remove(f);
  const auto r = RunPacedOnThreeHosts(f + ".scenario.toml", GetParam(), "0", "0",
                                 {{"PARTITION_AT", "4"}, {"PARTITION_S", "-1"}, {"ONLY_A", "oscillator,damper,recorder"}});
  EXPECT_NE(r.exit_code, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("run failed: federate '(sampler|noise|mixer)' stopped "
                                                        "responding \\(no heartbeat for [0-9.]+ s; last completed "
                                                        "instant -?[0-9]+, run frontier -?[0-9]+, granted to instant "
                                                        "([0-9]+)\\)(.*)")))
      << r.output;
  const std::string also = m[3];
  for (const std::string other : {"sampler", "noise", "mixer"})
    if (other != m[1].str()) {
      EXPECT_NE(also.find("'" + other + "'"), std::string::npos) << other << "\n" << r.output;
    }
  EXPECT_EQ(also.find("'oscillator'"), std::string::npos) << r.output;
  // Host b's federates lost the master; everything ended.
  EXPECT_NE(r.output.find("lost the master"), std::string::npos) << r.output;
  const double granted_s = std::stod(m[2]) / 40.0;  // base tick 1/40 s
  const mcap::InfoReport report = mcap::InfoFile(f);
  EXPECT_FALSE(report.corrupt) << report.error;
  EXPECT_GT(report.message_count, 0u);
  const double last_s = static_cast<double>(report.message_end_time) * 1e-9;
  std::printf("[ faults ] long partition (%s): run ended at the grant of %.3f s; recording up to %.3f s\n",
              GetParam().c_str(), granted_s, last_s);
  EXPECT_LE(last_s, granted_s) << r.output;
  ExpectOwnNamespacesGone(r.output);
  std::filesystem::remove(f);
  std::filesystem::remove(f + ".scenario.toml");
}

INSTANTIATE_TEST_SUITE_P(Vendors, Faults, ::testing::Values("cyclone", "fastdds", "mixed"));

TEST(StepBudget, BadValuesAreScenarioErrorsNamingTheKey) {
  for (const std::string bad : {"0", "-5", "1e12", "\"long\""}) {
    const std::string s = TwoFederates("bad-budget.toml", "damping = 0.2", "step_budget_ms = " + bad + "\n");
    const auto r = Avfed({"schedule", s});
    EXPECT_NE(r.exit_code, 0) << bad << ": " << r.output;
    EXPECT_NE(r.output.find(s), std::string::npos) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("federates.damper.step_budget_ms"), std::string::npos) << bad << ": " << r.output;
  }
}

// A federate process that will not exit after the run (here its core sleeps a minute in its
// destructor, after the federate's last report) is killed by the launcher once its 10 s exit
// timeout has passed. Before that the launcher says what each of the process's threads was doing:
// name, state and kernel wait, and the threads' stacks when gdb is installed. The run's results
// stand (summary and digest printed); the exit status says that a process failed.
TEST(ExitTimeout, AFederateThatWillNotExitIsDescribedThenKilled) {
  const std::string s = TwoFederates("hang-at-exit.toml", "damping = 0.2, hang_at_exit_s = 60", "", "1");
  // The same run without the hang (which changes no value) in-process: its digest.
  const ProcessResult reference =
      Avfed({"run", TwoFederates("no-hang-at-exit.toml", "damping = 0.2", "", "1"), "--executive", "inprocess"});
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const std::string run_id = NextRunId();
  const double start = Now();
  const auto r = Avfed({"run", s, "--run-id", run_id, "--domain", std::to_string(NextDomain())});
  const double took = Now() - start;
  std::printf("[ faults ] a federate that would not exit: the run ended after %.1f s\n", took);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(reference.output)) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("federate 'damper' \\(pid [0-9]+\\) did not exit within 10 s; "
                                                     "its threads \\(id, name, state, kernel wait\\):\n")))
      << r.output;
  // The main thread sleeps: "TID NAME S" (and, where the kernel shows it, "in <function>").
  EXPECT_TRUE(std::regex_search(r.output, std::regex("\n[^\n]*warning: +[0-9]+ [^ \n]+ S( in [^ \n]+)?\n"))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("federate 'damper' \\(pid [0-9]+\\) was killed by signal 9")))
      << r.output;
  if (system("command -v gdb > /dev/null 2>&1") == 0) {
    // gdb names the frame the main thread sleeps in: the core's destructor.
    EXPECT_NE(r.output.find("its threads' stacks (gdb):"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("~Damper"), std::string::npos) << r.output;
  }
  EXPECT_LT(took, 45) << r.output;  // 10 s of exit timeout, gdb's 20 s at most, and the run
  ExpectNothingLeft(run_id);
}
