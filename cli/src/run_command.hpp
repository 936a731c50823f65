// `avfed run` (a scenario: every federate as a process of this host, a subset with --only, or all
// in-process) and `avfed replay` (a recorded run with some federates replayed).
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace avfed::cli {

struct RunOptions {
  std::string scenario;
  std::string executive = "federated";
  std::string dds = "cyclone";
  std::string only;
  bool no_master = false;
  bool master_only = false;
  std::string run_id;
  std::int64_t seed = -1;  // -1: the scenario's
  int domain = -1;         // -1: the scenario's
  double realtime = 0;
  bool shuffle = false;
  std::uint64_t shuffle_seed = 1;
  double max_start_delay_s = 0;
  bool verbose = false;
  std::string interface_address;
  std::string host;    // --host NAME: this machine's part of a [hosts] run
  std::string hosts;   // --hosts FILE: the hosts instead of the scenario's
  std::string units;   // printout units for printer federates: si | us
  bool no_shm = false;  // --no-shm: UDP even between federates on this host
  std::string idle_poll;  // --idle-poll batch|always|never (default: [run] idle_poll)
  std::string record;  // --record FILE.mcap: add a recorder federate (derived scenario beside FILE)
};

struct ReplayOptions {
  std::string file;
  std::string federates;
  std::vector<std::string> topics;
  RunOptions run;
};

void AddRunCommand(CLI::App& app, RunOptions& o);
void AddReplayCommand(CLI::App& app, ReplayOptions& o);
int RunCommand(RunOptions o);
int ReplayCommand(ReplayOptions o);

std::vector<std::string> SplitNames(const std::string& comma_separated);

}  // namespace avfed::cli
