// The `avfed` command line (run, replay, schedule, federate, mcap info, export, report; play and
// echo come in as ExternalCommand from federates/replayer).
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "avfed/fedkit/core.hpp"

namespace avfed::fedkit {

struct RunOptions {
  std::string scenario;
  std::string executive = "federated";
  std::string dds = "cyclone";
  std::string only;
  bool no_master = false;
  bool master_only = false;
  std::string run_id;
  std::optional<std::uint64_t> seed;
  std::optional<int> domain;
  double realtime = 0;
  bool shuffle = false;
  std::uint64_t shuffle_seed = 1;
  double max_start_delay_s = 0;
  bool verbose = false;
  std::string interface_address;
  std::string units;  // printout units for printer federates: si | us
  std::string record;  // --record FILE.mcap: add a recorder federate (derived scenario beside FILE)
};

// A subcommand implemented outside fedkit (`avfed play`, `avfed echo`: federates/replayer). It
// parses everything after its name itself; argv[0] is "avfed NAME".
struct ExternalCommand {
  std::string name;
  std::string description;
  std::function<int(int argc, char** argv)> main;
};

int AvfedMain(const Registry& registry, int argc, char** argv, const std::vector<ExternalCommand>& external = {});

}  // namespace avfed::fedkit
