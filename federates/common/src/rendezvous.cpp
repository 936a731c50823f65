#include "avfed/fedkit/rendezvous.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>

#include "avfed/clock.hpp"
#include "avfed/fedkit/core.hpp"
#include "avfed/fedkit/protocol.hpp"

namespace avfed::fedkit {

namespace {

// Transient-local, the newest offer only.
EndpointQos OfferQos() { return {true, false, 1}; }

std::unique_ptr<Transport> Make(ParticipantConfig pc, const std::string& name, const TransportFactory& make) {
  pc.partition = kRendezvousPartition;
  pc.name = name;
  return make ? make(pc) : MakeTransport(pc);
}

std::int64_t UnixNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

namespace {

void Offer(Writer& writer, const Scenario& sc, const std::string& run_id) {
  msg::RunOffer offer{};
  offer.run_id.assign(run_id);
  offer.scenario.assign(sc.name);
  offer.scenario_hash = protocol::ScenarioFingerprint(sc.hash, sc.seed);
  offer.master_host.assign(sc.master_host);
  offer.protocol_version = protocol::kVersion;
  offer.offered_unix_ns = UnixNs();
  writer.Write(&offer);
}

}  // namespace

RunAnnouncer::RunAnnouncer(const Scenario& sc, ParticipantConfig pc, const std::string& run_id,
                           const TransportFactory& make_transport)
    : transport_(Make(std::move(pc), "avfed:rendezvous", make_transport)) {
  writer_ = transport_->CreateWriter(kRunOfferTopic, RawEnumOpsOf<msg::RunOffer>(), OfferQos());
  Offer(*writer_, sc, run_id);
}

RunAnnouncer::RunAnnouncer(const Scenario& sc, Transport& run_participant, const std::string& run_id) {
  writer_ = run_participant.CreateWriterInPartition(kRendezvousPartition, kRunOfferTopic, RawEnumOpsOf<msg::RunOffer>(),
                                                    OfferQos());
  Offer(*writer_, sc, run_id);
}

RunAnnouncer::~RunAnnouncer() {
  writer_.reset();
  transport_.reset();
}

std::string AwaitRunId(const Scenario& sc, ParticipantConfig pc, const std::string& host, double timeout_s,
                       const TransportFactory& make_transport) {
  const auto transport = Make(std::move(pc), "avfed:rendezvous:" + host, make_transport);
  const auto reader = transport->CreateReader(kRunOfferTopic, RawEnumOpsOf<msg::RunOffer>(), OfferQos(), nullptr);
  const std::uint64_t mine = protocol::ScenarioFingerprint(sc.hash, sc.seed);
  const auto start = std::chrono::steady_clock::now();
  std::string best;
  std::int64_t best_time = 0;
  double settle_until = -1;  // after the first match, a moment for a newer offer of a later run
  msg::RunOffer offer{};
  for (;;) {
    while (reader->Take(&offer)) {
      if (offer.scenario.view() != sc.name) continue;  // another scenario's run on the same domain
      const std::string master = offer.master_host.str();
      if (offer.protocol_version != protocol::kVersion)
        throw ScenarioError("host '" + host + "': the master on host '" + master + "' speaks protocol version " +
                            std::to_string(offer.protocol_version) + ", this avfed " +
                            std::to_string(protocol::kVersion));
      if (offer.scenario_hash != mine)
        throw ScenarioError("host '" + host + "': its scenario " + sc.file + " (fingerprint " + Hex(mine) +
                            ") differs from the one the master on host '" + master + "' runs (fingerprint " +
                            Hex(offer.scenario_hash) + "): every host must load the same file and seed");
      if (best.empty() || offer.offered_unix_ns > best_time) {
        best = offer.run_id.str();
        best_time = offer.offered_unix_ns;
      }
      if (settle_until < 0) settle_until = protocol::Since(start) + 0.2;
    }
    const double elapsed = protocol::Since(start);
    if (!best.empty() && elapsed >= settle_until) return best;
    if (elapsed > timeout_s)
      throw std::runtime_error("host '" + host + "': no master announced scenario '" + sc.name + "' within " +
                               std::to_string(timeout_s) + " s (master host '" + sc.master_host + "', DDS domain " +
                               std::to_string(sc.domain) + ", peers from " + sc.hosts_file + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace avfed::fedkit
