// The federate side of the clock protocol, and the `main` every federate executable shares.
#pragma once
#include <optional>
#include <string>

#include "avfed/fedkit/core.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

struct FederateOptions {
  std::string scenario_file;
  std::string name;
  std::string vendor = "cyclone";
  std::string run_id;
  std::optional<int> domain;
  std::optional<std::uint64_t> seed;
  std::string interface_address;  // overrides [network] interface (differs per host)
  std::string hosts_file;         // avfed run --hosts: the run's hosts file
  double realtime_factor = 0;     // Scenario::realtime_factor (avfed run --realtime)
  std::string print_units;        // Scenario::print_units (avfed run --units)
  bool no_shared_memory = false;  // avfed run --no-shm
  // The participant: MakeTransport when empty (tests inject the in-memory transport), then
  // wrapped by `decorate_transport` when given (test federates inject faults with it).
  TransportFactory make_transport;
  TransportDecorator decorate_transport;
};

// Joins the run, steps the core under the master's grants, and returns the process exit code.
int RunFederate(const Registry& registry, const FederateOptions& options);

// Parses the standard federate command line and runs it:
//   PROGRAM --scenario FILE --name NAME --run-id ID [--dds cyclone|fastdds] [--domain N] [--seed N]
// `decorate_transport` wraps the federate's participant (see FederateOptions).
int FederateMain(const Registry& registry, int argc, char** argv, const TransportDecorator& decorate_transport = {});

}  // namespace avfed::fedkit
