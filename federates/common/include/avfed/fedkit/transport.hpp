// The one seam between avfed and a DDS implementation. Behind it: Cyclone DDS (C API, RAII) and
// Fast DDS. Cores, executives and the clock protocol include no vendor header.
#pragma once
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "avfed/type_ops.hpp"

namespace avfed::fedkit {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// DDS Security (docs/security.md): absolute paths of one participant's artefacts. Empty: no
// security (plain DDS).
struct SecurityFiles {
  std::string identity_ca;           // PEM
  std::string identity_certificate;  // PEM, issued by identity_ca
  std::string private_key;           // PEM, the certificate's key
  std::string permissions_ca;        // PEM, signs the two documents below
  std::string governance;            // S/MIME signed XML
  std::string permissions;           // S/MIME signed XML
  // 32 random bytes (hex) shared by every participant of the run: DDS topic names are keyed
  // hashes of avfed's topic names, so neither the wire nor the permissions documents (which the
  // handshake shows in clear) name a topic.
  std::string topic_key;
  bool enabled() const { return !identity_certificate.empty(); }
};

struct ParticipantConfig {
  std::string vendor = "cyclone";  // cyclone | fastdds
  int domain = 42;
  std::string partition;  // one per run: two runs on one network never mix
  std::string name;       // participant name, for diagnostics
  // Network: with no peers everything stays on loopback (no multicast). With peers, unicast
  // discovery to exactly those addresses on the given interface address; never multicast.
  std::vector<std::string> peers;
  std::string interface_address;
  int max_participants_per_host = 40;
  // Participants of one vendor on this host exchange data through shared memory (Fast DDS: its
  // SHM transport; Cyclone: iceoryx, when a RouDi runs); UDP stays for other hosts and vendors.
  bool shared_memory = false;
  int lease_ms = 1000;
  SecurityFiles security;
};

struct EndpointQos {
  bool transient_local = false;  // late joiners get history (clock protocol topics)
  bool keep_all = true;          // reliable KEEP_ALL: nothing is ever overwritten
  int depth = 1;                 // KEEP_LAST depth when keep_all is false
  // A data stream of the lockstep (keep_all): the master's grants bound how far its writer can get
  // ahead of every reader's take. On a writer, that bound in samples (0: unknown); on a reader,
  // any value > 0. A transport whose shared memory is a bounded queue that drops the oldest
  // (Cyclone's iceoryx) uses it for writers whose bound fits the queue, over UDP otherwise.
  int lead_bound = 0;
  // A reader the master planned as an iceoryx tap (PortPlan::iceoryx_tap: an observer's input from
  // a writer of this host that publishes through iceoryx): no DDS reader, the transport takes the
  // writer's samples from its iceoryx publisher directly and is polled (on_data is never called).
  // Only a transport whose UsesIceoryx() is true can make one; any other throws TransportError.
  bool iceoryx_tap = false;
};

class Writer {
 public:
  virtual ~Writer() = default;
  virtual void Write(const void* sample) = 0;  // a plain struct of the writer's type
  virtual int MatchedReaders() const = 0;
  // Blocks until every matched reader acknowledged every sample written, or timeout_s passes
  // (false). A writer about to be deleted calls it so that the last samples are not lost.
  virtual bool WaitForAcknowledgments(double timeout_s) = 0;
};

class Reader {
 public:
  virtual ~Reader() = default;
  virtual bool Take(void* sample) = 0;  // one valid sample into a plain struct; false when empty
  virtual int MatchedWriters() const = 0;
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual std::unique_ptr<Writer> CreateWriter(const std::string& topic, const TypeOps& type,
                                               const EndpointQos& qos) = 0;
  // on_data is called from a middleware thread whenever samples may be available; without one
  // (an observer's inputs, an iceoryx tap) the reader is polled.
  virtual std::unique_ptr<Reader> CreateReader(const std::string& topic, const TypeOps& type, const EndpointQos& qos,
                                               std::function<void()> on_data) = 0;
  virtual std::string vendor() const = 0;
  // Asked from inside a reader's on_data callback: whether the calling thread may write. It may if
  // the middleware processes nothing on it that a write could wait for (acknowledgments): a write
  // that waited there would wait for itself. Unknown threads: false.
  virtual bool CallbackThreadMayPublish() const { return false; }
  // Whether this participant's data endpoints go through Cyclone DDS's iceoryx (shared memory with
  // a RouDi that answered): its Join says so, and the master plans iceoryx taps by it.
  virtual bool UsesIceoryx() const { return false; }
  // A writer in another partition of this same participant (the master's run announcement under
  // DDS Security: one secured participant per process, see RunAnnouncer). Transports without it
  // throw TransportError.
  virtual std::unique_ptr<Writer> CreateWriterInPartition(const std::string& partition, const std::string& topic,
                                                          const TypeOps& type, const EndpointQos& qos);
};

// How the master and federates make their participant: MakeTransport unless told otherwise (tests
// run them over the in-memory transport), and an optional wrapper around it (test federates use one
// to inject faults into what they send).
using TransportFactory = std::function<std::unique_ptr<Transport>(const ParticipantConfig&)>;
using TransportDecorator = std::function<std::unique_ptr<Transport>(std::unique_ptr<Transport>)>;

std::unique_ptr<Transport> MakeCycloneTransport(const ParticipantConfig& config);
std::unique_ptr<Transport> MakeFastddsTransport(const ParticipantConfig& config);
std::unique_ptr<Transport> MakeTransport(const ParticipantConfig& config);

// Removes the shared-memory segments of Fast DDS participants that died without closing them
// (killed processes): a segment whose lock file nobody holds. Returns how many were removed.
int ReclaimFastddsSharedMemory();

// The Cyclone XML configuration the participant uses (exposed for tests).
std::string CycloneConfigXml(const ParticipantConfig& config);

}  // namespace avfed::fedkit
