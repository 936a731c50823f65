// The hardware proxy against emulated equipment: avfed-hwemu over UDP loopback and a
// pseudo-terminal, and the independent Python emulator. A correct device gives the all-software
// digest (computed here by an in-process run of the same scenario); each injected fault is counted
// and the policy obeyed; bad input is named.
#include <gtest/gtest.h>

#include <regex>

#include "../federation/federation_support.hpp"
#include "../federation/recorded_samples.hpp"
#include "avfed/hardware.hpp"

namespace avfed::testing {
namespace {

int NextPort() {
  static int n = 0;
  return 40000 + static_cast<int>((getpid() * 13 + n++ * 7) % 20000);
}

// multirate.toml with its damper (rate 20, 101 frames in 5 s) replaced by a hardware proxy.
std::string ProxyScenario(const std::string& name, const std::string& link, const std::string& extra) {
  return MultirateWith(name, {{R"(\[federates\.damper\]\nkind = "damper"\nrate = 20\nconfig = \{ damping = 0\.2 \})",
                               "[federates.damper]\nkind = \"hardware\"\nrate = 20\n[federates.damper.config]\n"
                               "replaces = \"damper\"\n" +
                                   link + "\n" + extra + "\nmodel = { damping = 0.2 }\n"}});
}

std::string Udp(int port) { return "address = \"127.0.0.1:" + std::to_string(port) + "\""; }

std::string Reference() {
  static const std::string digest = [] {
    const auto r = Avfed({"run", Source("tests/data/multirate.toml"), "--executive", "inprocess"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return RunDigestOf(r.output);
  }();
  return digest;
}

// The number after `key ` in the proxy's summary line.
long Count(const std::string& output, const std::string& key) {
  std::smatch m;
  const std::regex re("hardware proxy [^\\n]*  " + key + " ([0-9]+)");
  if (!std::regex_search(output, m, re)) return -1;
  return std::stol(m[1]);
}

struct Emulator {
  explicit Emulator(std::vector<std::string> args) : process(Prefix(std::move(args))) {
    EXPECT_TRUE(process.WaitForOutput("avfed-hwemu: damper on", 10)) << process.Output();
  }
  static std::vector<std::string> Prefix(std::vector<std::string> args) {
    args.insert(args.begin(), Bin("avfed-hwemu"));
    return args;
  }
  BackgroundProcess process;
};

ProcessResult RunInProcess(const std::string& scenario) {
  return Avfed({"run", scenario, "--executive", "inprocess"}, 120);
}

// The memo example with its control computer behind a hardware proxy on `link` (the proxy's
// link keys, e.g. `address = "127.0.0.1:P"`), written to a temporary file.
std::string MemoWithControlProxy(const std::string& name, const std::string& link) {
  const std::string text = std::regex_replace(
      ReadFile(Source("scenarios/tmx3491-example.toml")),
      std::regex(R"(\[federates\.control\]\nkind = "control"\nrate = 32\nconfig = \{ model = "velocity" \})"),
      "[federates.control]\nkind = \"hardware\"\nrate = 32\nconfig = { replaces = \"control\", " + link +
          ", timeout_ms = 2000, model = { model = \"velocity\" } }");
  EXPECT_NE(text.find("replaces = \"control\""), std::string::npos) << "the memo example's control table changed";
  return WriteTemp(name, text);
}

// A federated run of `scenario` in its own run id and domain gives `digest` and leaves nothing.
void ExpectFederatedDigest(const std::string& scenario, const std::string& digest) {
  const std::string run_id = NextRunId();
  const auto f = Avfed({"run", scenario, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 240);
  ASSERT_EQ(f.exit_code, 0) << f.output;
  EXPECT_EQ(RunDigestOf(f.output), digest) << f.output;
  ExpectNothingLeft(run_id);
}

TEST(HardwareProxy, HwemuOverUdpGivesTheSoftwareDigestInProcessAndFederated) {
  const int port = NextPort();
  const std::string sc = ProxyScenario("hw_udp.toml", Udp(port), "timeout_ms = 1000");
  Emulator emu({"--scenario", sc, "--name", "damper", "--udp", "127.0.0.1:" + std::to_string(port)});
  const auto r = RunInProcess(sc);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Reference()) << r.output;
  EXPECT_EQ(Count(r.output, "ok"), 101) << r.output;
  EXPECT_EQ(Count(r.output, "missing"), 0) << r.output;
  const std::string run_id = NextRunId();
  const auto f = Avfed({"run", sc, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 180);
  ASSERT_EQ(f.exit_code, 0) << f.output;
  EXPECT_EQ(RunDigestOf(f.output), Reference()) << f.output;
  EXPECT_EQ(Count(f.output, "ok"), 101) << f.output;
  ExpectNothingLeft(run_id);
}

TEST(HardwareProxy, MemoExampleWithControlReplacedGivesTheSoftwareDigest) {
  const std::string software = WriteTemp("memo_sw.toml", ReadFile(Source("scenarios/tmx3491-example.toml")));
  const int port = NextPort();
  const std::string hw = MemoWithControlProxy("memo_hw.toml", "address = \"127.0.0.1:" + std::to_string(port) + "\"");
  const auto ref = RunInProcess(software);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  BackgroundProcess emu(
      {Bin("avfed-hwemu"), "--scenario", hw, "--name", "control", "--udp", "127.0.0.1:" + std::to_string(port)});
  ASSERT_TRUE(emu.WaitForOutput("avfed-hwemu: control on", 10)) << emu.Output();
  const auto r = RunInProcess(hw);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(ref.output)) << r.output;
  EXPECT_EQ(Count(r.output, "ok"), 641) << r.output;
  ExpectFederatedDigest(hw, RunDigestOf(ref.output));
}

TEST(HardwareProxy, PythonEmulatorGivesTheSoftwareDigest) {
  const int port = NextPort();
  const std::string sc = ProxyScenario("hw_py.toml", Udp(port), "timeout_ms = 1000");
  BackgroundProcess emu(
      {"/usr/bin/python3", Source("tools/hwemu.py"), "--udp", "127.0.0.1:" + std::to_string(port), "--damping", "0.2"});
  ASSERT_TRUE(emu.WaitForOutput("hwemu.py: damper on", 10)) << emu.Output();
  const auto r = RunInProcess(sc);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Reference()) << r.output;
  EXPECT_EQ(Count(r.output, "ok"), 101) << r.output;
}

// The memo example with its winds (model 2, the two-point shear) in a Python emulator written
// from the protocol page alone: the all-software digest, in-process and federated.
TEST(HardwareProxy, PythonEmulatorAsTheMemoWindsGivesTheSoftwareDigest) {
  std::string text = ReadFile(Source("scenarios/tmx3491-example.toml"));
  const std::string software = WriteTemp("memo_sw_winds.toml", text);
  const int port = NextPort();
  const std::regex winds(R"(\[federates\.winds\]\nkind = "winds"\nrate = 32\n((?:#[^\n]*\n)*)config = \{ ([^\n]*) \})");
  ASSERT_TRUE(std::regex_search(text, winds)) << "the memo example's winds table changed";
  text = std::regex_replace(text, winds,
                            "[federates.winds]\nkind = \"hardware\"\nrate = 32\n$1config = { replaces = \"winds\", "
                            "address = \"127.0.0.1:" +
                                std::to_string(port) + "\", timeout_ms = 2000, model = { $2 } }");
  const std::string hw = WriteTemp("memo_hw_winds.toml", text);
  const auto ref = RunInProcess(software);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  BackgroundProcess emu({"/usr/bin/python3", Source("tools/hwemu.py"), "--udp", "127.0.0.1:" + std::to_string(port),
                         "--device", "winds", "--scenario", hw, "--name", "winds"});
  ASSERT_TRUE(emu.WaitForOutput("hwemu.py: winds on", 10)) << emu.Output();
  const auto r = RunInProcess(hw);
  ASSERT_EQ(r.exit_code, 0) << r.output << emu.Output();
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(ref.output)) << r.output;
  EXPECT_EQ(Count(r.output, "ok"), 641) << r.output;
  ExpectFederatedDigest(hw, RunDigestOf(ref.output));
}

// The memo example's control computer in the Python emulator: trim, sideslip feed-forward (a 3 x 3
// full-pivoting LU every frame), gain interpolation and -K z in the C++ model's order of
// operations, with the gain schedule avfed-control-gains wrote: the all-software digest,
// in-process and federated.
TEST(HardwareProxy, PythonEmulatorAsTheMemoControlComputerGivesTheSoftwareDigest) {
  const std::string software = WriteTemp("memo_sw_pyctl.toml", ReadFile(Source("scenarios/tmx3491-example.toml")));
  const int port = NextPort();
  // on_fault = "substitute": the proxy also runs the C++ control computer every frame and counts
  // the frames whose outputs differ from the device's (stamps aside).
  const std::string hw = MemoWithControlProxy(
      "memo_hw_pyctl.toml", "address = \"127.0.0.1:" + std::to_string(port) + "\", on_fault = \"substitute\"");
  const std::string gains = WriteTemp("memo_gains.toml", "");
  const auto g = RunProcess({Bin("avfed-control-gains"), "--scenario", hw, "--name", "control", "-o", gains}, 60);
  ASSERT_EQ(g.exit_code, 0) << g.output;
  EXPECT_NE(ReadFile(gains).find("[schedule]"), std::string::npos);
  const auto ref = RunInProcess(software);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  BackgroundProcess emu({"/usr/bin/python3", Source("tools/hwemu.py"), "--udp", "127.0.0.1:" + std::to_string(port),
                         "--device", "control", "--gains", gains});
  ASSERT_TRUE(emu.WaitForOutput("hwemu.py: control on", 10)) << emu.Output();
  const auto r = RunInProcess(hw);
  ASSERT_EQ(r.exit_code, 0) << r.output << emu.Output();
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(ref.output)) << r.output;
  EXPECT_EQ(Count(r.output, "ok"), 641) << r.output;
  EXPECT_EQ(Count(r.output, "differs"), 0) << r.output;
  EXPECT_EQ(Count(r.output, "substituted"), 0) << r.output;
  ExpectFederatedDigest(hw, RunDigestOf(ref.output));
}

// avfed-control-gains names what it cannot do: a federate that is not a control computer, or none.
TEST(HardwareProxy, ControlGainsRefusesWhatIsNotAControlComputer) {
  const std::string memo = Source("scenarios/tmx3491-example.toml");
  const auto winds = RunProcess({Bin("avfed-control-gains"), "--scenario", memo, "--name", "winds"}, 30);
  EXPECT_EQ(winds.exit_code, 1) << winds.output;
  EXPECT_NE(winds.output.find("federate 'winds' is a 'winds', not a control computer"), std::string::npos)
      << winds.output;
  const auto none = RunProcess({Bin("avfed-control-gains"), "--scenario", memo, "--name", "autopilot"}, 30);
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("no federate named 'autopilot'"), std::string::npos) << none.output;
}

TEST(HardwareProxy, PythonEmulatorDropsAreSubstituted) {
  const int port = NextPort();
  const std::string sc = ProxyScenario("hw_py_drop.toml", Udp(port), "timeout_ms = 100\non_fault = \"substitute\"");
  BackgroundProcess emu({"/usr/bin/python3", Source("tools/hwemu.py"), "--udp", "127.0.0.1:" + std::to_string(port),
                         "--damping", "0.2", "--drop-every", "10"});
  ASSERT_TRUE(emu.WaitForOutput("hwemu.py: damper on", 10)) << emu.Output();
  const auto r = RunInProcess(sc);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Reference()) << r.output;
  EXPECT_EQ(Count(r.output, "missing"), 10) << r.output;
  EXPECT_EQ(Count(r.output, "substituted"), 10) << r.output;
}

std::string PtyPath(const BackgroundProcess& emu) {
  std::smatch m;
  const std::string out = emu.Output();
  if (!std::regex_search(out, m, std::regex("serial device: (\\S+)"))) return "";
  return m[1].str();
}

TEST(HardwareProxy, SerialOverAPseudoTerminal) {
  BackgroundProcess emu(
      {Bin("avfed-hwemu"), "--scenario", Source("tests/data/multirate.toml"), "--name", "damper", "--pty"});
  ASSERT_TRUE(emu.WaitForOutput("avfed-hwemu: damper on", 10)) << emu.Output();
  const std::string path = PtyPath(emu);
  ASSERT_FALSE(path.empty()) << emu.Output();
  const std::string sc =
      ProxyScenario("hw_pty.toml", "link = \"serial\"\ndevice = \"" + path + "\"", "timeout_ms = 1000");
  const auto r = RunInProcess(sc);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Reference()) << r.output;
  EXPECT_EQ(Count(r.output, "ok"), 101) << r.output;
}

// The memo example's control computer on a serial line (a pseudo-terminal pair): the same bytes,
// cut from a stream at the magic, give the all-software digest.
TEST(HardwareProxy, MemoControlComputerOverAPseudoTerminal) {
  const auto ref = RunInProcess(WriteTemp("memo_sw_pty.toml", ReadFile(Source("scenarios/tmx3491-example.toml"))));
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  BackgroundProcess emu(
      {Bin("avfed-hwemu"), "--scenario", Source("scenarios/tmx3491-example.toml"), "--name", "control", "--pty"});
  ASSERT_TRUE(emu.WaitForOutput("avfed-hwemu: control on", 10)) << emu.Output();
  const std::string path = PtyPath(emu);
  ASSERT_FALSE(path.empty()) << emu.Output();
  const auto r = RunInProcess(MemoWithControlProxy("memo_hw_pty.toml", "link = \"serial\", device = \"" + path + "\""));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(ref.output)) << r.output;
  EXPECT_EQ(Count(r.output, "ok"), 641) << r.output;
}

TEST(HardwareProxy, PythonEmulatorOverAPseudoTerminal) {
  BackgroundProcess emu({"/usr/bin/python3", Source("tools/hwemu.py"), "--pty", "--damping", "0.2"});
  ASSERT_TRUE(emu.WaitForOutput("hwemu.py: damper on", 10)) << emu.Output();
  const std::string path = PtyPath(emu);
  ASSERT_FALSE(path.empty()) << emu.Output();
  const std::string sc =
      ProxyScenario("hw_py_pty.toml", "link = \"serial\"\ndevice = \"" + path + "\"", "timeout_ms = 1000");
  const auto r = RunInProcess(sc);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), Reference()) << r.output;
  EXPECT_EQ(Count(r.output, "ok"), 101) << r.output;
}

struct FaultCase {
  std::string name;
  std::vector<std::string> flags;
  std::string policy;
  int timeout_ms;
  std::map<std::string, long> counts;
  bool same_digest;
};

class Faults : public ::testing::TestWithParam<FaultCase> {};

TEST_P(Faults, AreCountedAndThePolicyObeyed) {
  const FaultCase& c = GetParam();
  const int port = NextPort();
  const std::string sc =
      ProxyScenario("hw_fault_" + c.name + ".toml", Udp(port),
                    "timeout_ms = " + std::to_string(c.timeout_ms) + "\non_fault = \"" + c.policy + "\"");
  std::vector<std::string> args = {"--scenario", sc, "--name", "damper", "--udp", "127.0.0.1:" + std::to_string(port)};
  args.insert(args.end(), c.flags.begin(), c.flags.end());
  Emulator emu(args);
  const std::string recording = WriteTemp("hw_fault_" + c.name + ".mcap", "");
  const auto r = Avfed({"run", sc, "--executive", "inprocess", "--record", recording}, 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto& [key, value] : c.counts) EXPECT_EQ(Count(r.output, key), value) << key << "\n" << r.output;
  if (c.same_digest)
    EXPECT_EQ(RunDigestOf(r.output), Reference()) << r.output;
  else
    EXPECT_NE(RunDigestOf(r.output), Reference()) << r.output;

  // The recording's audit channel holds every frame and the same events as the summary, each
  // message with its raw bytes.
  std::map<std::int64_t, msg::HardwareLinkFrame> audit;
  ReadRecorded(recording, Into("damper_link", audit));
  ASSERT_EQ(audit.size(), 101u);
  std::map<std::string, long> events;
  long held = 0, substituted = 0;
  const char* names[] = {"", "missing", "garbled", "stale", "duplicate", "out_of_order"};
  std::uint32_t frame = 0;
  for (const auto& [instant, f] : audit) {
    EXPECT_EQ(f.frame, frame++);
    EXPECT_LE(f.event_count, 4) << "at instant " << instant;
    for (int i = 0; i < std::min<int>(f.event_count, 4); ++i) {
      const auto& e = f.events[i];
      ASSERT_TRUE(e.kind >= 1 && e.kind <= 5);
      ++events[names[e.kind]];
      EXPECT_EQ(e.raw_count, std::min<std::uint32_t>(e.length, 512));
      if (e.kind != 1) {
        EXPECT_GT(e.length, 0u) << names[e.kind] << " at instant " << instant;
      }
      EXPECT_GE(e.wall_time_ns, f.sent_wall_time_ns);
    }
    held += f.outcome == 1;
    substituted += f.outcome == 2;
    EXPECT_EQ(f.round_trip_ns < 0, f.outcome != 0) << "at instant " << instant;
  }
  for (const char* key : {"missing", "garbled", "stale", "duplicate", "out_of_order"})
    EXPECT_EQ(events[key], Count(r.output, key)) << key;
  EXPECT_EQ(held, Count(r.output, "held"));
  EXPECT_EQ(substituted, Count(r.output, "substituted"));

  // The same device (a new HELLO starts its frames again) in a federated run at real time: the
  // same counts and the same policy outcome.
  const std::string run_id = NextRunId();
  const auto rt =
      Avfed({"run", sc, "--realtime", "1", "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 120);
  ASSERT_EQ(rt.exit_code, 0) << rt.output;
  EXPECT_NE(rt.output.find("\nrelease lateness:"), std::string::npos) << rt.output;
  for (const auto& [key, value] : c.counts) EXPECT_EQ(Count(rt.output, key), value) << key << "\n" << rt.output;
  EXPECT_EQ(RunDigestOf(rt.output), RunDigestOf(r.output)) << rt.output;
  ExpectNothingLeft(run_id);
}

// 101 frames (0..100): "every N" hits frames N-1, 2N-1, ...
INSTANTIATE_TEST_SUITE_P(
    Emulated, Faults,
    ::testing::Values(
        FaultCase{"drop_substitute",
                  {"--drop-every", "7"},
                  "substitute",
                  200,
                  {{"missing", 14}, {"substituted", 14}, {"ok", 87}},
                  true},
        FaultCase{"drop_hold", {"--drop-every", "7"}, "hold_last", 200, {{"missing", 14}, {"held", 14}}, false},
        FaultCase{"garble_hold",
                  {"--garble-every", "5"},
                  "hold_last",
                  200,
                  {{"garbled", 20}, {"held", 20}, {"missing", 0}},
                  false},
        FaultCase{"duplicate", {"--duplicate-every", "4"}, "abort", 200, {{"duplicate", 25}, {"ok", 101}}, true},
        FaultCase{"reorder",
                  {"--reorder-every", "6"},
                  "substitute",
                  200,
                  {{"missing", 16}, {"out_of_order", 16}, {"stale", 0}},
                  true},
        // A reply 400 ms late misses its 300 ms timeout and arrives, stale, during the next frame (whose
        // own reply follows at once, 200 ms before its deadline).
        FaultCase{"delay",
                  {"--delay-every", "10", "--delay-ms", "400"},
                  "substitute",
                  300,
                  {{"missing", 10}, {"stale", 10}, {"out_of_order", 0}},
                  true}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return i.param.name; });

// The step watchdog allows the proxy's step its timeout_ms on top of the default 1 s budget:
// replies 1.2 s late (within the 1.5 s timeout) are a slow device, not a hung step, and a
// federated run gives the software digest.
TEST(HardwareProxy, SlowRepliesWithinTheTimeoutDoNotTripTheStepWatchdog) {
  const int port = NextPort();
  const std::string sc = ProxyScenario("hw_slow.toml", Udp(port), "timeout_ms = 1500\non_fault = \"abort\"");
  Emulator emu({"--scenario", sc, "--name", "damper", "--udp", "127.0.0.1:" + std::to_string(port), "--delay-every",
                "50", "--delay-ms", "1200"});
  const std::string run_id = NextRunId();
  const auto f = Avfed({"run", sc, "--run-id", run_id, "--domain", std::to_string(NextDomain())}, 180);
  ASSERT_EQ(f.exit_code, 0) << f.output;
  EXPECT_EQ(f.output.find("step watchdog"), std::string::npos) << f.output;
  EXPECT_EQ(RunDigestOf(f.output), Reference()) << f.output;
  EXPECT_EQ(Count(f.output, "ok"), 101) << f.output;
  ExpectNothingLeft(run_id);
}

TEST(HardwareProxy, AbortNamesTheProxyAndTheInstant) {
  const int port = NextPort();
  const std::string sc = ProxyScenario("hw_abort.toml", Udp(port), "timeout_ms = 100\non_fault = \"abort\"");
  Emulator emu(
      {"--scenario", sc, "--name", "damper", "--udp", "127.0.0.1:" + std::to_string(port), "--silent-after", "2"});
  const auto r = RunInProcess(sc);
  EXPECT_NE(r.exit_code, 0) << r.output;
  // 2 s at 20 Hz is frame 40: instant 40 * 2 ticks of 1/40 s... the instant is 80 in ticks of 1/40 s.
  EXPECT_NE(r.output.find("hardware proxy 'damper'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no reply for output 'force' at instant 80"), std::string::npos) << r.output;
}

TEST(HardwareProxy, MalformedReplyIsAnErrorUnderAbort) {
  const int port = NextPort();
  const std::string sc = ProxyScenario("hw_garble_abort.toml", Udp(port), "timeout_ms = 100");
  Emulator emu(
      {"--scenario", sc, "--name", "damper", "--udp", "127.0.0.1:" + std::to_string(port), "--garble-every", "3"});
  const auto r = RunInProcess(sc);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("malformed reply (CRC mismatch) at instant 4"), std::string::npos) << r.output;
}

TEST(HardwareProxy, BadInput) {
  {
    const std::string sc = ProxyScenario("hw_bad_kind.toml", Udp(NextPort()), "");
    const std::string text =
        std::regex_replace(ReadFile(sc), std::regex("replaces = \"damper\""), "replaces = \"dampr\"");
    const auto r = RunInProcess(WriteTemp("hw_bad_kind2.toml", text));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("key 'federates.damper.config.replaces'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("unknown kind 'dampr'"), std::string::npos) << r.output;
  }
  {
    // Equipment that is another kind: its ports differ from the damper's.
    const int port = NextPort();
    const std::string sc = ProxyScenario("hw_ports.toml", Udp(port), "");
    BackgroundProcess emu({Bin("avfed-hwemu"), "--scenario", sc, "--name", "damper", "--kind", "sampler", "--udp",
                           "127.0.0.1:" + std::to_string(port)});
    ASSERT_TRUE(emu.WaitForOutput("avfed-hwemu: damper on", 10)) << emu.Output();
    const auto r = RunInProcess(sc);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("declares the outputs sample"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("but kind 'damper' has force"), std::string::npos) << r.output;
  }
  {
    // Nobody at the address: named within the start timeout.
    const int port = NextPort();
    const std::string sc = ProxyScenario("hw_silent.toml", Udp(port), "start_timeout_ms = 500");
    const auto r = RunInProcess(sc);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("no answer from udp 127.0.0.1:" + std::to_string(port) + " within 500 ms"),
              std::string::npos)
        << r.output;
    EXPECT_LT(r.seconds, 5.0);
  }
  {
    const std::string sc = ProxyScenario("hw_nodev.toml", "link = \"serial\"\ndevice = \"/dev/avfed-no-such-tty\"", "");
    const auto r = RunInProcess(sc);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot open serial device /dev/avfed-no-such-tty"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace avfed::testing
