// The two executives: the logical-time master of a federated run, and the in-process sequential
// executive (the reference). Both print the same summary.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "avfed/fedkit/core.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

struct RunSummary {
  bool ok = false;
  std::string error;                                           // names the federate and the logical instant when !ok
  std::vector<std::pair<std::string, std::uint64_t>> digests;  // schedule order
  std::vector<std::uint64_t> samples;
  std::uint64_t run_digest = 0;
  std::uint64_t frames = 0;  // instants at which at least one federate ran
  double wall_s = 0;
  std::string schedule;
  std::vector<std::string> vendors;  // per federate, schedule order (federated runs)
  std::vector<long> peak_rss_kib;    // per federate (federated runs, reported at stop)
  long master_peak_rss_kib = 0;
  // Federated runs with sinks (federates nobody reads): the most windows they fell behind the
  // others, and the bound (-1: no sinks).
  std::int64_t sink_lag_windows = -1;
  std::int64_t sink_lag_limit_windows = -1;
  double sink_held_s = 0;  // wall time the grants waited for a sink at its lag limit
  // Real-time runs (docs/realtime.md): release lateness, and per federate (schedule order) its
  // overruns, skipped frames and step times.
  struct RealtimeFederate {
    std::string name;
    std::uint64_t overruns = 0;
    std::int64_t skipped = 0;
    std::uint64_t steps = 0;
    std::int64_t step_p50_ns = 0, step_p99_ns = 0, step_max_ns = 0;
  };
  struct Realtime {
    bool enabled = false;
    double scale = 0;
    std::string policy;
    std::uint64_t releases = 0;
    std::int64_t lateness_p50_ns = 0, lateness_p99_ns = 0, lateness_max_ns = 0;
    std::vector<RealtimeFederate> federates;
  } realtime;
};

// Peak resident set size of this process (VmHWM), KiB.
long PeakRssKib();

void PrintSummary(const RunSummary& s, const std::string& executive);

struct MasterOptions {
  std::string run_id;
  std::string vendor = "cyclone";
  std::optional<int> domain;
  std::optional<std::uint64_t> seed;
  double realtime_factor = 0;  // 0: batch (as fast as federates answer); 1: wall-clock pace
  std::string interface_address;
  // Multi-host runs ([hosts]): publish the run's RunOffer so that `avfed run --host NAME` on the
  // other hosts finds the run id (rendezvous.hpp).
  bool announce = false;
  bool no_shared_memory = false;  // avfed run --no-shm: UDP even between local participants
  // Polled while the master waits: a non-empty answer (a federate process that died before it
  // could say so, e.g. at construction) ends the run at once with that message.
  std::function<std::string()> external_failure;
  // Real time only: rewrite one status line (logical time, lateness, overruns) on stdout about
  // four times a second (set when stdout is a terminal).
  bool status_line = false;
  // The participant: MakeTransport when empty (tests inject the in-memory transport).
  TransportFactory make_transport;
};

// Runs the master of one federated run of `scenario` and returns its summary. `on_summary`, if
// given, sees the summary as soon as the run has ended, before DDS teardown (which can take a
// while): the moment a failure is reported is the moment it was detected.
RunSummary RunMaster(const Scenario& scenario, const MasterOptions& options,
                     const std::function<void(const RunSummary&)>& on_summary = {});

// Runs every active federate of the scenario in this process, sequentially, in schedule order.
RunSummary RunInProcess(const Scenario& scenario, const Registry& registry);

// Every active federate of the scenario constructed (never started: nothing is opened or
// written), in scenario order: observers after the others, seeing the topics they publish.
// What the in-process executive runs and `avfed schedule` describes.
std::vector<std::unique_ptr<FederateInstance>> ConstructFederates(const Scenario& scenario, const Registry& registry);

// Number of instants in 0..end at which at least one of the periods is due.
std::uint64_t CountFrames(const std::vector<std::int64_t>& periods, clock::Instant end);

}  // namespace avfed::fedkit
