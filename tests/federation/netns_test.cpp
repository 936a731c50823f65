// Federates on three "hosts" (network namespaces this test creates: own addresses, a bridge,
// unicast peers only) with packet loss and added delay: the digest is still the in-process one.
#include <unistd.h>

#include "federation_support.hpp"

using namespace avfed::testing;

namespace {

const std::pair<std::string, std::string> kThreePeers = {
    "\\[federates\\.oscillator\\]",
    "[network]\npeers = [\"10.231.0.1\", \"10.231.0.2\", \"10.231.0.3\"]\n\n[federates.oscillator]"};
// A lossy network repairs by retransmission: allow more silence than on loopback.
const std::pair<std::string, std::string> kLivenessForLoss = {"lookahead = 0\\.25",
                                                              "lookahead = 0.25\nliveness_timeout = 3"};

std::string GoldenDigest() { return ReadFile(Source("tests/data/golden/multirate.digest")).substr(0, 16); }

// How many packets nfq_delay reported dropping of the given writers ("application", ...).
int DroppedPackets(const std::string& output, const std::string& writers) {
  const auto at = output.find(" packets of " + writers + " writers dropped");
  if (at == std::string::npos) return -1;
  const auto begin = output.rfind(' ', at - 1) + 1;
  return std::stoi(output.substr(begin, at - begin));
}

}  // namespace

class ThreeHosts : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreeHosts, LossyDelayedLinksGiveTheInProcessDigest) {
  if (!CanMakeNamespaces()) GTEST_SKIP() << "needs root and ip netns";
  const std::string s = MultirateWith("netns.toml", {kLivenessForLoss, kThreePeers});
  const auto r = RunOnThreeHosts(s, GetParam(), "0.05", "2000");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), GoldenDigest()) << r.output;
  ExpectOwnNamespacesGone(r.output);
}

// Every packet of an application writer from host b to host c is dropped for the first 1.5 s
// (nfq_delay's DROP_WRITERS_MS), discovery unharmed: each data session's first heartbeats and
// samples are lost. A volatile reader starts a session at the first heartbeat it sees, so without
// the opening sample (runner's OpenDataStreams) a Cyclone reader of a Fast DDS writer skipped
// every sample written before it and the mixed run stalled at instant 0.
TEST_P(ThreeHosts, DataSessionsWhoseFirstPacketsAreLostGiveTheInProcessDigest) {
  if (!CanMakeNamespaces()) GTEST_SKIP() << "needs root and ip netns";
  const std::string s = MultirateWith("netns-start-drop.toml", {kThreePeers});
  const auto r = RunOnThreeHosts(s, GetParam(), "0", "2000", {{"START_DROP_MS", "1500"}});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), GoldenDigest()) << r.output;
  // The drop did happen: its queue counts the packets it dropped.
  EXPECT_GT(DroppedPackets(r.output, "application"), 0) << r.output;
  ExpectOwnNamespacesGone(r.output);
}

// Host b's announcements of its readers to host a (the master) are dropped for 3.5 s, longer than
// liveness_timeout (3 s): the master matches them, and can beat to them, only then, while host b's
// federates have waited since their Join. The first grant is proof that the master lives; before,
// a federate measured the strict limit from its Join and reported a live master lost on it.
TEST_P(ThreeHosts, ReadersTheMasterDiscoversLateGiveTheInProcessDigest) {
  if (!CanMakeNamespaces()) GTEST_SKIP() << "needs root and ip netns";
  const std::string s = MultirateWith("netns-readers-late.toml", {kLivenessForLoss, kThreePeers});
  const auto r = RunOnThreeHosts(s, GetParam(), "0", "2000", {{"READERS_DROP_MS", "3500"}});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), GoldenDigest()) << r.output;
  EXPECT_EQ(r.output.find("lost the master"), std::string::npos) << r.output;
  EXPECT_GT(DroppedPackets(r.output, "subscription-announcing"), 0) << r.output;
  ExpectOwnNamespacesGone(r.output);
}

// One hosts table, `avfed run S --host NAME` in each namespace and no other flag: each host's
// federates, the master on host a, DDS on the host's address, peers and run id derived. (Clean
// links: loss and delay are the test above's subject.)
TEST_P(ThreeHosts, OneHostsTableAndHostNameOnlyGiveTheInProcessDigest) {
  if (!CanMakeNamespaces()) GTEST_SKIP() << "needs root and ip netns";
  const std::string vendor = GetParam();
  const std::string dds_b = vendor == "cyclone" ? "cyclone" : "fastdds";
  const std::string dds_ac = vendor == "fastdds" ? "fastdds" : "cyclone";
  const std::string hosts = "[hosts.a]\naddress = \"10.231.0.1\"\ndds = \"" + dds_ac +
                            "\"\n[hosts.b]\naddress = \"10.231.0.2\"\ndds = \"" + dds_b +
                            "\"\n[hosts.c]\naddress = \"10.231.0.3\"\ndds = \"" + dds_ac + "\"\n\n";
  std::vector<std::pair<std::string, std::string>> edits = {
      {"lookahead = 0\\.25", "lookahead = 0.25\nliveness_timeout = 3\nmaster_host = \"a\""},
      {"\\[federates\\.oscillator\\]", hosts + "[federates.oscillator]"}};
  for (const auto& [fed, host] : std::vector<std::pair<std::string, std::string>>{
           {"oscillator", "a"}, {"damper", "a"}, {"sampler", "b"}, {"noise", "b"}, {"mixer", "b"},
           {"stats", "c"}, {"energy", "c"}, {"spare_noise", "c"}})
    edits.push_back({"\\[federates\\." + fed + "\\]\n", "[federates." + fed + "]\nhost = \"" + host + "\"\n"});
  const std::string s = MultirateWith("netns-hosts-" + vendor + ".toml", edits);
  const auto r = RunProcess(
      {"/bin/bash", Source("tests/federation/netns_run.sh"), BinDir(), s, vendor, "0", "0", "hosts"}, 240);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(RunDigestOf(r.output), GoldenDigest()) << r.output;
  EXPECT_NE(r.output.find("joining run"), std::string::npos) << r.output;
  ExpectOwnNamespacesGone(r.output);
}

INSTANTIATE_TEST_SUITE_P(Vendors, ThreeHosts, ::testing::Values("cyclone", "fastdds", "mixed"));
