// Multi-host runs without a copied run id: the master announces the run it holds on a fixed DDS
// partition (every host's participant reaches it through the hosts' unicast peers), and `avfed run
// S --host NAME` on every other host waits for the announcement of the same scenario and joins that
// run (docs/deploy.md). A host whose scenario file differs from the master's is refused, naming it.
#pragma once
#include <memory>
#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

inline constexpr const char* kRendezvousPartition = "avfed-rendezvous";  // never a run's "avfed.<id>"
inline constexpr const char* kRunOfferTopic = "avfed_run_offer";

// Keeps the RunOffer of one run published (transient-local: a host that starts later still
// receives it) for as long as it lives.
class RunAnnouncer {
 public:
  RunAnnouncer(const Scenario& scenario, ParticipantConfig participant, const std::string& run_id,
               const TransportFactory& make_transport = {});
  // The offer from a writer of `run_participant` (the master's own) in the rendezvous partition:
  // under DDS Security a process keeps one secured participant (Cyclone 0.10.2 crashed in its
  // handshake timers with two in one domain meeting Fast DDS peers).
  RunAnnouncer(const Scenario& scenario, Transport& run_participant, const std::string& run_id);
  ~RunAnnouncer();
  RunAnnouncer(const RunAnnouncer&) = delete;
  RunAnnouncer& operator=(const RunAnnouncer&) = delete;

 private:
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<Writer> writer_;
};

// Waits at most timeout_s for the master's offer of `scenario` (same [run] name) and returns its
// run id. Throws ScenarioError naming this host and the master's when the scenario (file or seed)
// or the protocol version differs, and std::runtime_error when no offer arrives in time.
std::string AwaitRunId(const Scenario& scenario, ParticipantConfig participant, const std::string& host,
                       double timeout_s, const TransportFactory& make_transport = {});

}  // namespace avfed::fedkit
