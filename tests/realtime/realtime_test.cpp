// Short real-time runs (a few seconds each). Thresholds are tolerant: a loaded 2-core machine may
// wake late or overrun, so these check what must hold regardless (the digest under `continue`,
// the summary lines, the policies' effects and bounds on the time to stop).
#include <gtest/gtest.h>

#include <regex>

#include <time.h>

#include "../federation/federation_support.hpp"

namespace avfed::testing {
namespace {

std::string Line(const std::string& output, const std::string& start) {
  const auto at = output.find("\n" + start);
  if (at == std::string::npos) return "";
  return output.substr(at + 1, output.find('\n', at + 1) - at - 1);
}

double Millis(const std::string& line, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(line, m, std::regex(key + " ([0-9.]+) (us|ms)"))) return -1;
  return std::stod(m[1]) * (m[2] == "us" ? 1e-3 : 1.0);
}

// `avfed run SC --realtime 1` federated, in its own run id and domain.
ProcessResult RunAtScaleOne(const std::string& sc, const std::string& run_id, double timeout_s) {
  return Avfed({"run", sc, "--realtime", "1", "--run-id", run_id, "--domain", std::to_string(NextDomain())}, timeout_s);
}

long Overruns(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex("\noverruns: ([0-9]+)"))) return -1;
  return std::stol(m[1]);
}

TEST(Realtime, MultirateAtScaleOneGivesTheBatchDigestAndReportsLateness) {
  const std::string sc = MultirateWith("rt_multirate.toml", {{"duration = 5 ", "duration = 3 "}});
  const auto batch = Avfed({"run", sc, "--executive", "inprocess"});
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  const std::string run_id = NextRunId();
  const auto r =
      RunAtScaleOne(sc, run_id, 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // `continue` keeps every frame in order: the bytes are the batch run's even with overruns.
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(batch.output));
  const std::string lateness = Line(r.output, "release lateness:");
  ASSERT_FALSE(lateness.empty()) << r.output;
  // Ordered quantiles; the bound only catches a broken clock (a loaded 2-core machine has been
  // seen waking 130 ms late).
  EXPECT_GE(Millis(lateness, "p50"), 0) << lateness;
  EXPECT_LE(Millis(lateness, "p50"), Millis(lateness, "p99")) << lateness;
  EXPECT_LE(Millis(lateness, "p99"), Millis(lateness, "max")) << lateness;
  EXPECT_LT(Millis(lateness, "max"), 2000.0) << lateness;
  EXPECT_NE(lateness.find("releases"), std::string::npos);
  EXPECT_GE(Overruns(r.output), 0) << r.output;
  EXPECT_NE(r.output.find("step time oscillator"), std::string::npos) << r.output;
  // Paced: 3 s of logical time take at least 3 s of wall time.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("wall time: ([0-9.]+) s"))) << r.output;
  EXPECT_GE(std::stod(m[1]), 2.99);
  EXPECT_LT(std::stod(m[1]), 6.0);
  ExpectNothingLeft(run_id);
}

TEST(Realtime, MemoExampleAtScaleOneGivesTheBatchDigest) {
  std::string text = ReadFile(Source("scenarios/tmx3491-example.toml"));
  text = std::regex_replace(text, std::regex("\nduration = 20\n"), "\nduration = 4\n");
  const std::string sc = WriteTemp("rt_memo.toml", text);
  const auto batch = Avfed({"run", sc, "--executive", "inprocess"});
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  const std::string run_id = NextRunId();
  const auto r =
      RunAtScaleOne(sc, run_id, 180);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(batch.output));
  EXPECT_FALSE(Line(r.output, "release lateness:").empty()) << r.output;
  EXPECT_GE(Overruns(r.output), 0) << r.output;
  ExpectNothingLeft(run_id);
}

// A damper behind a hardware proxy whose equipment answers 80 ms late: at 20 Hz (50 ms frames)
// every frame overruns.
std::string SlowDamper(const std::string& name, const std::string& policy, int port) {
  return MultirateWith(
      name, {{"duration = 5 ", "duration = 2 "},
             {R"(\[federates\.damper\]\nkind = "damper"\nrate = 20\nconfig = \{ damping = 0\.2 \})",
              "[federates.damper]\nkind = \"hardware\"\nrate = 20\nconfig = { replaces = \"damper\", address = "
              "\"127.0.0.1:" +
                  std::to_string(port) +
                  "\", timeout_ms = 1000, model = { damping = 0.2 } }\n[realtime]\noverrun = \"" + policy + "\""}});
}

int Port() { return 30000 + static_cast<int>(getpid() % 9000); }

TEST(Realtime, AbortPolicyNamesTheFederateAndTheInstant) {
  const int port = Port();
  const std::string sc = SlowDamper("rt_abort.toml", "abort", port);
  BackgroundProcess emu({Bin("avfed-hwemu"), "--scenario", sc, "--name", "damper", "--udp",
                         "127.0.0.1:" + std::to_string(port), "--delay-ms", "80"});
  ASSERT_TRUE(emu.WaitForOutput("avfed-hwemu: damper on", 10)) << emu.Output();
  const std::string run_id = NextRunId();
  const auto r =
      RunAtScaleOne(sc, run_id, 120);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(
      std::regex_search(r.output, std::regex("federate '(damper|[a-z]+)' overran instant [0-9]+ \\(logical time")))
      << r.output;
  EXPECT_NE(r.output.find("(overrun policy abort)"), std::string::npos) << r.output;
  ExpectNothingLeft(run_id);
}

TEST(Realtime, SkipPolicyDropsOverdueFramesAndCountsThem) {
  const int port = Port() + 1;
  const std::string sc = SlowDamper("rt_skip.toml", "skip", port);
  BackgroundProcess emu({Bin("avfed-hwemu"), "--scenario", sc, "--name", "damper", "--udp",
                         "127.0.0.1:" + std::to_string(port), "--delay-ms", "80"});
  ASSERT_TRUE(emu.WaitForOutput("avfed-hwemu: damper on", 10)) << emu.Output();
  const std::string run_id = NextRunId();
  const auto r =
      RunAtScaleOne(sc, run_id, 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(Overruns(r.output), 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("damper [0-9]+ \\(skipped ([0-9]+)\\)"))) << r.output;
  EXPECT_GT(std::stol(m[1]), 0);
  // Skipping keeps the run near the wall clock: 2 s of logical time in well under the 41 x 80 ms
  // the equipment alone would take.
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("wall time: ([0-9.]+) s"))) << r.output;
  EXPECT_LT(std::stod(m[1]), 3.2);
  ExpectNothingLeft(run_id);
}

std::int64_t MonotonicNow() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return now.tv_sec * 1'000'000'000LL + now.tv_nsec;
}

TEST(Realtime, ProxyAbortOnAMissingReplyStopsWithinAFramePlusTheTimeout) {
  const int port = Port() + 2;
  const std::string sc = MultirateWith(
      "rt_proxy_abort.toml",
      {{R"(\[federates\.damper\]\nkind = "damper"\nrate = 20\nconfig = \{ damping = 0\.2 \})",
        "[federates.damper]\nkind = \"hardware\"\nrate = 20\nconfig = { replaces = \"damper\", address = \"127.0.0.1:" +
            std::to_string(port) + "\", timeout_ms = 40, on_fault = \"abort\", model = { damping = 0.2 } }"}});
  BackgroundProcess emu({Bin("avfed-hwemu"), "--scenario", sc, "--name", "damper", "--udp",
                         "127.0.0.1:" + std::to_string(port), "--silent-after", "1"});
  ASSERT_TRUE(emu.WaitForOutput("avfed-hwemu: damper on", 10)) << emu.Output();
  const std::string run_id = NextRunId();
  BackgroundProcess run({Bin("avfed"), "run", sc, "--realtime", "1", "--run-id", run_id, "--domain",
                         std::to_string(NextDomain())});
  const std::string error = "no reply for output 'force' at instant 40";
  ASSERT_TRUE(run.WaitForOutput(error, 60)) << run.Output();
  const std::int64_t reported_ns = MonotonicNow();  // within the 5 ms the output is polled at
  const auto r = run.Wait(30);
  const std::int64_t exited_ns = MonotonicNow();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("hardware proxy 'damper'"), std::string::npos) << r.output;
  // From the first request the device left unanswered (frame 20, logical 1 s): the error is
  // reported after the timeout (40 ms) and within one frame (50 ms) plus the timeout (a
  // tolerance for a loaded 2-core machine); then every process of the run ends.
  std::smatch m;
  const std::string emu_out = emu.Output();
  ASSERT_TRUE(std::regex_search(emu_out, m, std::regex("silent from frame 20 \\(instant 40\\) at monotonic ([0-9]+) ns")))
      << emu_out;
  const std::int64_t silent_ns = std::stoll(m[1]);
  const double report_ms = (reported_ns - silent_ns) / 1e6, exit_ms = (exited_ns - silent_ns) / 1e6;
  std::printf("abort: reported %.1f ms, run exited %.1f ms after the unanswered request (timeout 40 ms, frame 50 ms)\n",
              report_ms, exit_ms);
  EXPECT_GE(report_ms, 40.0);
  EXPECT_LE(report_ms, 50.0 + 40.0 + 60.0);
  EXPECT_LE(exit_ms, 1500.0);
  ExpectNothingLeft(run_id);
}

// SCHED_FIFO refused (the capability dropped): one warning line per process, and the run goes on.
TEST(Realtime, RefusedPriorityIsAWarningNotAFailure) {
  if (access("/usr/bin/setpriv", X_OK) != 0) GTEST_SKIP() << "no setpriv";
  std::string text = ReadFile(Source("bench/rt1khz.toml"));
  text =
      std::regex_replace(text, std::regex("\nduration = 10\n"), "\nduration = 1\n") + "\n[realtime]\npriority = 40\n";
  const std::string sc = WriteTemp("rt_prio.toml", text);
  const std::string run_id = NextRunId();
  const auto r =
      RunProcess({"/usr/bin/setpriv", "--inh-caps=-sys_nice", "--bounding-set=-sys_nice", Bin("avfed"), "run", sc,
                  "--realtime", "1", "--run-id", run_id, "--domain", std::to_string(NextDomain())},
                 60);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("avfed master: warning: SCHED_FIFO priority 40 refused"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("avfed federate 'noise': warning: SCHED_FIFO priority 40 refused"), std::string::npos)
      << r.output;
  EXPECT_FALSE(Line(r.output, "release lateness:").empty()) << r.output;
  ExpectNothingLeft(run_id);
}

// Faults in real time: with `substitute` the software damper stands in for each dropped reply, so
// the digest is the batch run's and the drops are all counted (a loaded machine may add late
// replies of its own: at least the injected ones, every one substituted).
TEST(Realtime, EmulatorDropsAreSubstitutedAndCounted) {
  const int port = Port() + 3;
  const std::string sc = MultirateWith(
      "rt_proxy_drop.toml",
      {{"duration = 5 ", "duration = 2 "},
       {R"(\[federates\.damper\]\nkind = "damper"\nrate = 20\nconfig = \{ damping = 0\.2 \})",
        "[federates.damper]\nkind = \"hardware\"\nrate = 20\nconfig = { replaces = \"damper\", address = \"127.0.0.1:" +
            std::to_string(port) + "\", timeout_ms = 30, on_fault = \"substitute\", model = { damping = 0.2 } }"}});
  const std::string batch_sc = MultirateWith("rt_proxy_drop_sw.toml", {{"duration = 5 ", "duration = 2 "}});
  const auto batch = Avfed({"run", batch_sc, "--executive", "inprocess"});
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  BackgroundProcess emu({Bin("avfed-hwemu"), "--scenario", sc, "--name", "damper", "--udp",
                         "127.0.0.1:" + std::to_string(port), "--drop-every", "5"});
  ASSERT_TRUE(emu.WaitForOutput("avfed-hwemu: damper on", 10)) << emu.Output();
  const std::string run_id = NextRunId();
  const auto r =
      RunAtScaleOne(sc, run_id, 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(batch.output)) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("missing ([0-9]+) .* substituted ([0-9]+) "))) << r.output;
  EXPECT_GE(std::stol(m[1]), 8);  // 41 frames: frames 4, 9, ..., 39
  EXPECT_EQ(std::stol(m[1]), std::stol(m[2]));
  ExpectNothingLeft(run_id);
}

}  // namespace
}  // namespace avfed::testing
