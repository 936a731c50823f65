// DDS Security (docs/security.md): a run secured with the artefacts of `avfed security init` gives
// the in-process digest on Cyclone, Fast DDS and mixed; rogue participants get nothing in and
// change nothing; the wire shows neither topic names nor sample values; a missing or tampered
// artefact ends the run at once, naming the file.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "avfed/fedkit/security.hpp"
#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

// The oscillator's initial position: its first sample carries these 8 bytes (little-endian double),
// which nothing else on the wire is likely to contain.
constexpr double kMarker = 1.2345678901234567;

std::string MarkerBytes() {
  std::string b(sizeof kMarker, '\0');
  std::memcpy(b.data(), &kMarker, sizeof kMarker);
  return b;
}

// multirate.toml with the marker as x0, a 10 s join timeout and, if `dir` is given, [security]
// directory = dir.
std::string Scenario(const std::string& name, const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> edits = {{"x0 = 1\\.0", "x0 = 1.2345678901234567"}};
  // A pair that never matched would end the run after join_timeout: 10 s rather than 30.
  std::string run_settings = "lookahead = 0.25\njoin_timeout = 10";
  if (!dir.empty()) run_settings += "\n\n[security]\ndirectory = \"" + dir + "\"";
  edits.push_back({"lookahead = 0\\.25", run_settings});
  return MultirateWith(name, edits);
}

std::size_t Count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = haystack.find(needle); p != std::string::npos; p = haystack.find(needle, p + 1)) ++n;
  return n;
}

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = "/tmp/avfed-" + std::to_string(getpid()) + "-security";
    std::filesystem::remove_all(dir_);
    const auto init = Avfed({"security", "init", Source("tests/data/multirate.toml"), "-o", dir_});
    ASSERT_EQ(init.exit_code, 0) << init.output;
    scenario_ = Scenario("secured.toml", dir_);
    const auto ref = Avfed({"run", scenario_, "--executive", "inprocess"});
    ASSERT_EQ(ref.exit_code, 0) << ref.output;
    reference_ = RunDigestOf(ref.output);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }

  ProcessResult Run(const std::string& scenario, const std::string& dds, const std::string& run_id, int domain,
                    std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"run",      scenario, "--dds",    dds,
                                     "--run-id", run_id,   "--domain", std::to_string(domain)};
    args.insert(args.end(), extra.begin(), extra.end());
    return Avfed(args, 120);
  }

  static std::string dir_, scenario_, reference_;
};
std::string Security::dir_, Security::scenario_, Security::reference_;

}  // namespace

TEST_F(Security, InitMakesEveryIdentityWithTheVendorPrefixRule) {
  // Per identity, one certificate per vendor; the tool printed the prefixes it checked: Cyclone's
  // below c0, Fast DDS's from c0 up (the Cyclone side must start every mixed handshake).
  for (const char* id : {"master", "federates/oscillator", "federates/stats", "federates/recorder"})
    for (const char* f :
         {"cyclone_cert.pem", "cyclone_key.pem", "fastdds_cert.pem", "fastdds_key.pem", "permissions.p7s"})
      EXPECT_TRUE(std::filesystem::exists(dir_ + "/" + id + "/" + f)) << id << "/" << f;
  // One topic-name key for the run, readable by its owner only; the permissions name topics by
  // their keyed hashes, never by avfed's names (the handshake shows these documents in clear).
  const auto key_status = std::filesystem::status(dir_ + "/topic_key");
  EXPECT_EQ(key_status.permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_TRUE(std::regex_match(ReadFile(dir_ + "/topic_key"), std::regex("[0-9a-f]{64}\n")));
  const std::string permissions = ReadFile(dir_ + "/master/permissions.p7s");
  EXPECT_TRUE(std::regex_search(permissions, std::regex("<topic>t[0-9a-f]{32}</topic>"))) << permissions;
  EXPECT_EQ(permissions.find("avfed_"), std::string::npos) << permissions;
  const std::string again = dir_ + "-again";
  const auto init = Avfed({"security", "init", Source("tests/data/multirate.toml"), "-o", again});
  ASSERT_EQ(init.exit_code, 0) << init.output;
  std::smatch m;
  std::string rest = init.output;
  int checked = 0;
  while (std::regex_search(rest, m, std::regex("\\((cyclone|fastdds)\\): .*, GUID prefix ([0-9a-f]{12})"))) {
    const int first = std::stoi(m[2].str().substr(0, 2), nullptr, 16);
    if (m[1] == "cyclone")
      EXPECT_LT(first, 0xc0) << m[0];
    else
      EXPECT_GE(first, 0xc0) << m[0];
    ++checked;
    rest = m.suffix();
  }
  EXPECT_EQ(checked, 2 * 9) << init.output;  // 7 federates + recorder + master, two vendors each
  // A second run of the tool on the same directory refuses to overwrite it.
  const auto twice = Avfed({"security", "init", Source("tests/data/multirate.toml"), "-o", again});
  EXPECT_NE(twice.exit_code, 0);
  EXPECT_NE(twice.output.find("--force"), std::string::npos) << twice.output;
  std::filesystem::remove_all(again);
}

TEST_F(Security, SecuredRunsGiveTheInProcessDigest) {
  for (const char* dds : {"cyclone", "fastdds", "mixed"}) {
    SCOPED_TRACE(dds);
    const std::string run_id = NextRunId();
    const auto r = Run(scenario_, dds, run_id, NextDomain());
    ExpectNothingLeft(run_id);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), reference_) << r.output;
  }
}

TEST_F(Security, MissingArtefactEndsTheRunAtOnceNamingTheFile) {
  const std::string broken = dir_ + "-missing";
  std::filesystem::remove_all(broken);
  std::filesystem::copy(dir_, broken, std::filesystem::copy_options::recursive);
  const std::string s = Scenario("missing.toml", broken);
  for (const std::string& gone : {broken + "/federates/noise/fastdds_key.pem", broken + "/topic_key"}) {
    std::filesystem::remove(gone);
    const std::string run_id = NextRunId();
    const auto r = Run(s, "fastdds", run_id, NextDomain());
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(gone + " does not exist"), std::string::npos) << r.output;
    EXPECT_LT(r.seconds, 1.0) << r.output;
    EXPECT_EQ(r.output.find("run digest"), std::string::npos) << "no run may start: " << r.output;
    ExpectNothingLeft(run_id);
  }
  std::filesystem::remove_all(broken);
}

TEST_F(Security, TamperedArtefactEndsTheRunAtOnceNamingTheFile) {
  const std::string broken = dir_ + "-tampered";
  std::filesystem::remove_all(broken);
  std::filesystem::copy(dir_, broken, std::filesystem::copy_options::recursive);
  // The permissions' text edited after signing: sampler would be allowed to publish 'noise'.
  const std::string file = broken + "/federates/sampler/permissions.p7s";
  std::string text = ReadFile(file);
  const std::string key = avfed::fedkit::ReadTopicKey(broken + "/topic_key");
  const std::string sample = avfed::fedkit::OpaqueTopicName("sample", key), noise = avfed::fedkit::OpaqueTopicName("noise", key);
  const auto at = text.find("<topic>" + sample + "</topic>");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at + 7, sample.size(), noise);
  std::ofstream(file, std::ios::trunc) << text;
  const std::string s = Scenario("tampered.toml", broken);
  for (const char* dds : {"cyclone", "fastdds"}) {
    SCOPED_TRACE(dds);
    const std::string run_id = NextRunId();
    const auto r = Run(s, dds, run_id, NextDomain());
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("permissions " + file + ": its signature does not verify"), std::string::npos) << r.output;
    EXPECT_LT(r.seconds, 1.0) << r.output;
    ExpectNothingLeft(run_id);
  }
  // A single federate started by hand (another host) checks its own files the same way.
  const auto f = Avfed({"federate", "--scenario", s, "--name", "sampler", "--run-id", NextRunId(), "--dds", "cyclone",
                        "--domain", std::to_string(NextDomain())},
                       30);
  EXPECT_NE(f.exit_code, 0) << f.output;
  EXPECT_NE(f.output.find(file), std::string::npos) << f.output;
  EXPECT_LT(f.seconds, 1.0) << f.output;
  std::filesystem::remove_all(broken);
}

// Three rogues join the run's domain and partition for the whole run, publish plausible 'noise'
// samples and read 'measurement': one with no identity, one with an identity of another CA, one
// with a permitted identity (sampler's) that may neither write 'noise' nor read 'measurement'.
// Without security the same unauthenticated rogue's samples reach the run and break it (the
// control: the rogue is a real threat).
TEST_F(Security, RoguesDeliverAndReceiveNothing) {
  const std::string other = dir_ + "-other-ca";
  std::filesystem::remove_all(other);
  ASSERT_EQ(Avfed({"security", "init", Source("tests/data/multirate.toml"), "-o", other}).exit_code, 0);
  // The run paced at real time: the rogues are there for all of it.
  struct Rogue {
    std::string what;
    std::vector<std::string> identity;
  };
  const std::vector<Rogue> rogues = {
      {"unauthenticated", {}},
      {"another CA", {"--security-dir", other, "--identity", "federates/noise"}},
      {"unpermitted topic", {"--security-dir", dir_, "--identity", "federates/sampler"}},
  };
  auto run_with_rogues = [&](const std::string& scenario, const std::string& dds, bool secured) {
    const std::string run_id = NextRunId();
    const int domain = NextDomain();
    std::vector<std::unique_ptr<BackgroundProcess>> procs;
    for (const auto& rogue : rogues) {
      if (!secured && !rogue.identity.empty()) continue;
      std::vector<std::string> args = {Bin("security_rogue"),
                                       "--vendor",
                                       dds == "fastdds" ? "fastdds" : "cyclone",
                                       "--domain",
                                       std::to_string(domain),
                                       "--run-id",
                                       run_id,
                                       "--seconds",
                                       "7",
                                       "--write",
                                       "noise",
                                       "--read",
                                       "measurement"};
      args.insert(args.end(), rogue.identity.begin(), rogue.identity.end());
      procs.push_back(std::make_unique<BackgroundProcess>(args));
    }
    const auto r = Run(scenario, dds, run_id, domain, {"--realtime", "1"});
    std::vector<std::string> reports;
    for (auto& p : procs) reports.push_back(p->Wait(30).output);
    ExpectNothingLeft(run_id);
    return std::make_pair(r, reports);
  };
  {
    SCOPED_TRACE("control: no security");
    const auto [r, reports] = run_with_rogues(Scenario("plain.toml", ""), "cyclone", false);
    ASSERT_EQ(reports.size(), 1u);
    // The rogue's samples reach the run's readers and break it.
    std::smatch m;
    ASSERT_TRUE(std::regex_search(reports[0], m, std::regex("matched_readers (\\d+)"))) << reports[0];
    EXPECT_GT(std::stol(m[1]), 0) << reports[0];
    EXPECT_TRUE(r.exit_code != 0 || RunDigestOf(r.output) != reference_) << r.output;
  }
  for (const char* dds : {"cyclone", "fastdds"}) {
    SCOPED_TRACE(dds);
    const auto [r, reports] = run_with_rogues(scenario_, dds, true);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), reference_) << r.output;
    ASSERT_EQ(reports.size(), rogues.size());
    for (std::size_t k = 0; k < rogues.size(); ++k) {
      SCOPED_TRACE(rogues[k].what + ": " + reports[k]);
      if (rogues[k].what == "unpermitted topic") {
        // Its own participant authenticates, but neither endpoint may exist.
        EXPECT_NE(reports[k].find("writer refused"), std::string::npos);
        EXPECT_NE(reports[k].find("reader refused"), std::string::npos);
      }
      EXPECT_NE(reports[k].find("received 0 matched_writers 0"), std::string::npos);
      std::smatch m;
      ASSERT_TRUE(std::regex_search(reports[k], m, std::regex("matched_readers (\\d+)")));
      EXPECT_EQ(m[1], "0") << "a rogue writer matched a reader";
    }
  }
  std::filesystem::remove_all(other);
}

// A capture of the run's ports on loopback: without security the marker value and the topic and
// type names are on the wire (the control); with it, none of them ever is: discovery and data are
// encrypted, and the permissions documents the participants show each other in clear in the
// authentication handshake name topics by their keyed hashes (docs/security.md).
TEST_F(Security, TheWireShowsNoTopicNamesAndNoSampleValues) {
  // Each vendor alone: each one's own traffic, all of it on UDP (a secured run never uses shared
  // memory; the unsecured control is told so).
  auto capture = [&](const std::string& scenario, const std::string& dds, const std::string& name) {
    const int domain = NextDomain();
    const int base = 7400 + 250 * domain;  // the RTPS port range of the domain (both vendors)
    const std::string pcap = "/tmp/avfed-" + std::to_string(getpid()) + "-" + name + ".pcap";
    std::remove(pcap.c_str());
    BackgroundProcess dump({"/usr/bin/tcpdump", "-i", "lo", "-U", "-s", "0", "-w", pcap, "udp", "portrange",
                            std::to_string(base) + "-" + std::to_string(base + 249)});
    EXPECT_TRUE(dump.WaitForOutput("listening on", 10)) << dump.Output();
    const std::string run_id = NextRunId();
    const auto r = Run(scenario, dds, run_id, domain, {"--no-shm"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(RunDigestOf(r.output), reference_) << r.output;
    usleep(300000);
    ::kill(dump.pid(), SIGINT);
    dump.Wait(5);
    ExpectNothingLeft(run_id);
    std::string bytes = ReadFile(pcap);
    std::remove(pcap.c_str());
    return bytes;
  };
  const std::string plain = capture(Scenario("wire-plain.toml", ""), "cyclone", "plain");
  ASSERT_GT(plain.size(), 10000u);
  EXPECT_GT(Count(plain, MarkerBytes()), 0u);
  EXPECT_GT(Count(plain, "OscillatorState"), 0u);
  for (const char* topic : {"measurement", "statistics", "avfed_progress", "avfed_control"})
    EXPECT_GT(Count(plain, topic), 0u) << topic;
  for (const char* dds : {"cyclone", "fastdds"}) {
    SCOPED_TRACE(dds);
    const std::string secured = capture(scenario_, dds, std::string("secured-") + dds);
    ASSERT_GT(secured.size(), 10000u);
    EXPECT_EQ(Count(secured, MarkerBytes()), 0u);
    for (const char* type : {"OscillatorState", "Scalar"}) EXPECT_EQ(Count(secured, type), 0u) << type;
    // (Federate names are not among these topics: a participant's certificate subject, which
    // names its federate, is in clear in discovery.)
    for (const char* topic : {"measurement", "statistics", "avfed_progress", "avfed_control", "avfed_join"})
      EXPECT_EQ(Count(secured, topic), 0u) << topic;
  }
}

// The acceptance run: three network namespaces on a bridge, one hosts table, `avfed run S --host
// NAME` in each and nothing else, secured: the in-process digest. The hosts' rendezvous
// participants have identities of their own (hosts/b, hosts/c), and the master's may announce the run.
class SecuredThreeHosts : public ::testing::TestWithParam<std::string> {};

TEST_P(SecuredThreeHosts, HostNameOnlyGivesTheInProcessDigest) {
  if (!CanMakeNamespaces()) GTEST_SKIP() << "needs root and ip netns";
  const std::string vendor = GetParam();
  const std::string dds_b = vendor == "cyclone" ? "cyclone" : "fastdds";
  const std::string dds_ac = vendor == "fastdds" ? "fastdds" : "cyclone";
  const std::string hosts = "[hosts.a]\naddress = \"10.231.0.1\"\ndds = \"" + dds_ac +
                            "\"\n[hosts.b]\naddress = \"10.231.0.2\"\ndds = \"" + dds_b +
                            "\"\n[hosts.c]\naddress = \"10.231.0.3\"\ndds = \"" + dds_ac + "\"\n\n";
  const std::string dir = "/tmp/avfed-" + std::to_string(getpid()) + "-netns-security-" + vendor;
  std::filesystem::remove_all(dir);
  std::vector<std::pair<std::string, std::string>> edits = {
      {"x0 = 1\\.0", "x0 = 1.2345678901234567"},  // the marker (MarkerBytes) in the first sample
      {"lookahead = 0\\.25", "lookahead = 0.25\nliveness_timeout = 3\nmaster_host = \"a\""},
      {"\\[federates\\.oscillator\\]", hosts + "[security]\ndirectory = \"" + dir + "\"\n\n[federates.oscillator]"}};
  for (const auto& [fed, host] : std::vector<std::pair<std::string, std::string>>{{"oscillator", "a"},
                                                                                  {"damper", "a"},
                                                                                  {"sampler", "b"},
                                                                                  {"noise", "b"},
                                                                                  {"mixer", "b"},
                                                                                  {"stats", "c"},
                                                                                  {"energy", "c"},
                                                                                  {"spare_noise", "c"}})
    edits.push_back({"\\[federates\\." + fed + "\\]\n", "[federates." + fed + "]\nhost = \"" + host + "\"\n"});
  const std::string s = MultirateWith("netns-secured-" + vendor + ".toml", edits);
  const auto init = Avfed({"security", "init", s, "-o", dir});
  ASSERT_EQ(init.exit_code, 0) << init.output;
  EXPECT_NE(init.output.find("hosts/b (cyclone)"), std::string::npos) << init.output;
  const auto ref = Avfed({"run", s, "--executive", "inprocess"});
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  // Every UDP packet that crosses the bridge is captured: no sample value, no topic or type name.
  const std::string pcap = "/tmp/avfed-" + std::to_string(getpid()) + "-bridge-" + vendor + ".pcap";
  std::remove(pcap.c_str());
  const auto r = RunProcess(
      {"/bin/bash", Source("tests/federation/netns_run.sh"), BinDir(), s, vendor, "0", "0", "hosts"}, 240,
      {{"CAPTURE", pcap}});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), RunDigestOf(ref.output)) << r.output;
  EXPECT_NE(r.output.find("joining run"), std::string::npos) << r.output;
  // This run's namespaces only: other tests on the machine may have theirs.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("namespaces: (avf[0-9]+)"))) << r.output;
  EXPECT_EQ(std::system(("ip netns list | grep -q '^" + m[1].str() + "'").c_str()), 256) << "namespaces left behind";
  const std::string bytes = ReadFile(pcap);
  EXPECT_GT(bytes.size(), 10000u) << ReadFile(pcap + ".log");
  EXPECT_EQ(Count(bytes, MarkerBytes()), 0u);
  for (const char* name : {"OscillatorState", "Scalar", "measurement", "statistics", "avfed_progress",
                           "avfed_control", "avfed_join", "avfed_run_offer"})
    EXPECT_EQ(Count(bytes, name), 0u) << name;
  std::remove(pcap.c_str());
  std::remove((pcap + ".log").c_str());
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, SecuredThreeHosts, ::testing::Values("cyclone", "fastdds", "mixed"));

// The DDS topic names of a secured run: "t" and 32 hex digits, one per topic and key, and the key
// file checked (its path in the error).
TEST(SecurityNames, OpaqueTopicNamesAreKeyedHashes) {
  const std::string a(64, 'a'), b(64, 'b');
  const std::string name = avfed::fedkit::OpaqueTopicName("helicopter", a);
  EXPECT_TRUE(std::regex_match(name, std::regex("t[0-9a-f]{32}"))) << name;
  EXPECT_EQ(name, avfed::fedkit::OpaqueTopicName("helicopter", a));
  EXPECT_NE(name, avfed::fedkit::OpaqueTopicName("helicopter", b));
  EXPECT_NE(name, avfed::fedkit::OpaqueTopicName("helicopter_", a));
  EXPECT_EQ(avfed::fedkit::OpaqueTopicName("helicopter", ""), "helicopter");  // unsecured: avfed's names
  const std::string file = "/tmp/avfed-" + std::to_string(getpid()) + "-topic_key";
  std::ofstream(file) << "not a key\n";
  try {
    avfed::fedkit::ReadTopicKey(file);
    ADD_FAILURE() << "a malformed key was accepted";
  } catch (const avfed::fedkit::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find(file + " is not 64 lowercase hex digits"), std::string::npos) << e.what();
  }
  std::ofstream(file) << a << "\n";
  EXPECT_EQ(avfed::fedkit::ReadTopicKey(file), a);
  std::remove(file.c_str());
}
