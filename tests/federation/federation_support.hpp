// Shared helpers of the federation tests: unique DDS domains and run ids, scenario files written
// on the fly, and a check that nothing a run started is left behind.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "process.hpp"

namespace avfed::testing {

// Domains 100..229 for federation tests; each call gets a new one (CTest runs these serially).
inline int NextDomain() {
  static int n = 0;
  return 100 + static_cast<int>((getpid() * 7 + n++) % 130);
}

inline std::string NextRunId() {
  static int n = 0;
  // Appended piecewise: `"t" + std::string&&` draws a false -Wrestrict from GCC 12 at -O3.
  std::string id = "t";
  id += std::to_string(getpid());
  id += 'x';
  id += std::to_string(n++);
  return id;
}

inline std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/avfed-" + std::to_string(getpid()) + "-" + name;
  std::ofstream(path) << text;
  return path;
}

// multirate.toml with some lines replaced (regex -> replacement).
inline std::string MultirateWith(const std::string& name,
                                 const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = ReadFile(Source("tests/data/multirate.toml"));
  for (const auto& [re, rep] : edits) text = std::regex_replace(text, std::regex(re), rep);
  return WriteTemp(name, text);
}

inline ProcessResult Avfed(std::vector<std::string> args, double timeout_s = 120,
                           const std::map<std::string, std::string>& env = {}) {
  args.insert(args.begin(), Bin("avfed"));
  return RunProcess(args, timeout_s, env);
}

inline void ExpectNothingLeft(const std::string& run_id) {
  for (int i = 0; i < 100 && !ProcessesMatching(run_id).empty(); ++i) usleep(20000);
  EXPECT_TRUE(ProcessesMatching(run_id).empty()) << "processes of run " << run_id << " are still running";
  CleanFastddsShm();
}

// Root and `ip netns`: what netns_run.sh needs to make its three hosts.
inline bool CanMakeNamespaces() { return geteuid() == 0 && std::system("ip netns list > /dev/null 2>&1") == 0; }

// netns_run.sh: the scenario split over three hosts in network namespaces, each host's arriving
// packets lost with `loss` and its departing ones delayed by `delay_us`; `env` sets its options.
inline ProcessResult RunOnThreeHosts(const std::string& scenario, const std::string& vendor, const std::string& loss,
                                     const std::string& delay_us, const std::map<std::string, std::string>& env = {}) {
  return RunProcess({"/bin/bash", Source("tests/federation/netns_run.sh"), BinDir(), scenario, vendor, loss, delay_us},
                    240, env);
}

// The namespaces netns_run.sh made for this run (it prints their names) are gone; other tests'
// namespaces may exist at the same time.
inline void ExpectOwnNamespacesGone(const std::string& output) {
  std::smatch m;
  ASSERT_TRUE(std::regex_search(output, m, std::regex("netns_run: namespaces ([a-z0-9 ]+)"))) << output;
  std::istringstream names(m[1].str());
  const std::string listed = RunProcess({"/usr/bin/ip", "netns", "list"}, 10).output;
  for (std::string n; names >> n;)
    EXPECT_FALSE(std::regex_search(listed, std::regex("(^|\\n)" + n + "( |\\n|$)"))) << "namespace " << n << " left behind";
}

}  // namespace avfed::testing
