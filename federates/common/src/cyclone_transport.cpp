// Cyclone DDS 0.10 backend (C API). The generated plain structs are layout-identical to idlc's C
// structs (checked at compile time by the generated _cyclone.cpp), so samples are written and
// taken in place.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/q_thread.h>
// Cyclone's iceoryx chunk header and iceoryx's C binding (declared without C linkage of their own).
extern "C" {
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_shm_transport.h>
#include <iceoryx_binding_c/subscriber.h>
}

#include <xxhash.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>

#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "avfed/fedkit/core.hpp"
#include "avfed/fedkit/iceoryx.hpp"
#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/security.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

namespace {

void Check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw TransportError("Cyclone DDS: " + what + ": " + dds_strretcode(rc));
}

class Entity {
 public:
  explicit Entity(dds_entity_t e = 0) : e_(e) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() {
    if (e_ > 0) dds_delete(e_);
  }
  dds_entity_t get() const { return e_; }
  void reset(dds_entity_t e) { e_ = e; }

 private:
  dds_entity_t e_;
};

struct QosPtr {
  dds_qos_t* q = dds_create_qos();
  ~QosPtr() { dds_delete_qos(q); }
};

// Cyclone's shared memory (iceoryx) serves KEEP_LAST endpoints only, through per-reader queues of
// at most 256 samples that drop the oldest when full. A lockstep data writer uses it when the
// grants bound its lead to that (EndpointQos::lead_bound), with a history as deep as the bound (a
// UDP reader, of another vendor, is never further behind); a data reader takes KEEP_LAST so deep
// that it never drops, so that it can be fed from such a writer. Everything else stays KEEP_ALL,
// over UDP.
constexpr int kNeverFullDepth = 1 << 20;

bool MayUseIceoryx(const EndpointQos& e) { return e.keep_all && !e.transient_local && e.lead_bound > 0; }

EndpointQos SharedMemoryQos(const EndpointQos& e, bool writer) {
  if (!MayUseIceoryx(e)) return e;
  if (!writer) return {false, false, kNeverFullDepth, e.lead_bound};
  if (e.lead_bound > protocol::kSharedMemoryQueueSamples) return e;
  return {false, false, e.lead_bound, e.lead_bound};
}

void ApplyEndpointQos(dds_qos_t* q, const EndpointQos& e) {
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  if (e.keep_all)
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  else
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, e.depth);
  if (e.transient_local) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    // The durability service keeps what the history keeps (its default depth is 1, whatever the
    // history: a keep-all writer's late joiners would get one sample).
    if (e.keep_all)
      dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_ALL, 0, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED);
    else
      dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, e.depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  }
}

class CycloneWriter : public Writer {
 public:
  CycloneWriter(dds_entity_t w, std::string topic) : w_(w), topic_(std::move(topic)) {}
  void Write(const void* sample) override { Check(dds_write(w_.get(), sample), "write on '" + topic_ + "'"); }
  int MatchedReaders() const override {
    dds_publication_matched_status_t st;
    Check(dds_get_publication_matched_status(w_.get(), &st), "matched status");
    return static_cast<int>(st.current_count);
  }
  bool WaitForAcknowledgments(double timeout_s) override {
    return dds_wait_for_acks(w_.get(), static_cast<dds_duration_t>(timeout_s * 1e9)) == DDS_RETCODE_OK;
  }

 private:
  Entity w_;
  std::string topic_;
};

class CycloneReader : public Reader {
 public:
  CycloneReader(std::string topic, std::function<void()> on_data)
      : topic_(std::move(topic)), on_data_(std::move(on_data)) {}
  bool HasCallback() const { return static_cast<bool>(on_data_); }
  void Attach(dds_entity_t r) { r_.reset(r); }
  bool Take(void* sample) override {
    void* buf[1] = {sample};
    dds_sample_info_t info;
    for (;;) {
      const dds_return_t n = dds_take(r_.get(), buf, &info, 1, 1);
      Check(n, "take on '" + topic_ + "'");
      if (n == 0) return false;
      if (info.valid_data) return true;
    }
  }
  int MatchedWriters() const override {
    dds_subscription_matched_status_t st;
    Check(dds_get_subscription_matched_status(r_.get(), &st), "matched status");
    return static_cast<int>(st.current_count);
  }
  static void OnData(dds_entity_t, void* self) {
    auto* me = static_cast<CycloneReader*>(self);
    if (me->on_data_) me->on_data_();
  }

 private:
  std::string topic_;
  std::function<void()> on_data_;
  Entity r_;  // deleted first (declared last), so no callback outlives on_data_
};

// iceoryx matches Cyclone's writers and readers by service, type and topic name only, across
// DDS domains and partitions: two runs on one host would exchange samples. The service is
// therefore the run's partition (iceoryx allows 100 characters; a longer one is hashed).
std::string IceoryxService(const std::string& partition) {
  if (partition.size() <= 90) return partition;
  return "avfed." + Hex(XXH3_64bits(partition.data(), partition.size()));
}

// An observer's input read straight from its writer's iceoryx publisher (EndpointQos::iceoryx_tap).
// A Cyclone writer whose type is fixed-size publishes every sample into iceoryx as a chunk holding
// the plain C struct, with Cyclone's iceoryx_header_t (writer, kind, size) as its user header; a
// DDS reader of it would be attached to Cyclone's shared-memory listener, which wakes for the
// reader's samples, moves each into the reader's history and calls back. A tap instead is a plain
// iceoryx subscriber attached to nothing: the writer's publish only queues the chunk (no
// notification, no wake-up of the observer's process), and the observer's thread polls it
// (Stepper, every protocol::ObserverPollMs). Its queue holds 256 samples, like a DDS reader's,
// and the master's grants bound the writer's lead over the observer's take to that
// (protocol::FitsSharedMemoryQueues), so it never overflows: an overflow would show as a gap in
// the samples' seq, which the input cache reports. Cyclone names the service of a writer's
// publisher after its `SharedMemory/Prefix` (the run's partition here), the instance after the
// type and the event after the topic, so a tap sees this run's writer of its topic only.
class IceoryxTap : public Reader {
 public:
  IceoryxTap(std::string topic, const std::string& service, const char* type_name, const std::string& dds_topic,
             std::size_t sample_size)
      : topic_(std::move(topic)), sample_size_(sample_size) {
    iox_sub_options_t options;
    iox_sub_options_init(&options);
    options.queueCapacity = iox_cfg_max_subscriber_queue_capacity();
    options.historyRequest = 0;  // volatile: samples from the subscription on
    sub_ = iox_sub_init(&storage_, service.c_str(), type_name, dds_topic.c_str(), &options);
    if (!sub_) throw TransportError("iceoryx: cannot subscribe to '" + topic_ + "' (service " + service + ")");
  }
  ~IceoryxTap() override { iox_sub_deinit(sub_); }
  IceoryxTap(const IceoryxTap&) = delete;
  IceoryxTap& operator=(const IceoryxTap&) = delete;

  bool Take(void* sample) override {
    for (;;) {
      const void* chunk = nullptr;
      const iox_ChunkReceiveResult r = iox_sub_take_chunk(sub_, &chunk);
      if (r == ChunkReceiveResult_NO_CHUNK_AVAILABLE) return false;
      if (r != ChunkReceiveResult_SUCCESS)
        throw TransportError("iceoryx: taking a sample of '" + topic_ + "' failed (iox_ChunkReceiveResult " +
                             std::to_string(static_cast<int>(r)) + ")");
      const iceoryx_header_t* h = iceoryx_header_from_chunk(chunk);
      // Unregistrations and disposals (a writer deleted at the end) carry no sample, as a DDS take
      // returns them without valid data.
      const bool data = h->data_kind == SDK_DATA && h->statusinfo == 0;
      if (data && (h->shm_data_state != IOX_CHUNK_CONTAINS_RAW_DATA || h->data_size != sample_size_)) {
        const std::string why = "state " + std::to_string(static_cast<int>(h->shm_data_state)) + ", " +
                                std::to_string(h->data_size) + " bytes";
        iox_sub_release_chunk(sub_, chunk);
        throw TransportError("iceoryx: a sample of '" + topic_ + "' is not the plain struct of " +
                             std::to_string(sample_size_) + " bytes this reader expects (" + why + ")");
      }
      if (data) std::memcpy(sample, chunk, sample_size_);
      iox_sub_release_chunk(sub_, chunk);
      if (data) return true;
    }
  }
  // Subscribed means RouDi has connected the tap to a publisher offering its topic (a topic has
  // one producer).
  int MatchedWriters() const override { return iox_sub_get_subscription_state(sub_) == SubscribeState_SUBSCRIBED; }

 private:
  std::string topic_;
  std::size_t sample_size_;
  iox_sub_storage_t storage_{};
  iox_sub_t sub_ = nullptr;
};

// A copy of `desc` whose enum fields accept any value, for TypeOps::raw_enums: Cyclone's
// deserializer (which drops a sample with an enumerator past its enum's last) passes the raw value
// to avfed's own checks, which name the sender. Only the ops change; the type information that
// discovery matches on is the descriptor's own. One copy per descriptor, for the process's life.
const dds_topic_descriptor_t* RawEnumDescriptor(const dds_topic_descriptor_t* desc) {
  struct Patched {
    std::vector<std::uint32_t> ops;
    std::unique_ptr<dds_topic_descriptor_t> desc;
  };
  static std::mutex mu;
  static std::map<const dds_topic_descriptor_t*, Patched> copies;
  std::lock_guard lock(mu);
  Patched& p = copies[desc];
  if (!p.desc) {
    const std::uint32_t words = dds_stream_countops(desc->m_ops, desc->m_nkeys, desc->m_keys);
    p.ops.assign(desc->m_ops, desc->m_ops + words);
    // DDS_OP_ADR | DDS_OP_TYPE_ENU, offset, largest enumerator: no other word of these types'
    // ops (offsets, bounds, jumps) has the ADR opcode in its top byte.
    for (std::size_t i = 0; i + 2 < p.ops.size(); ++i)
      if (DDS_OP(p.ops[i]) == DDS_OP_ADR && DDS_OP_TYPE(p.ops[i]) == DDS_OP_VAL_ENU) p.ops[i + 2] = 0xffffffffu;
    p.desc.reset(new dds_topic_descriptor_t{desc->m_size, desc->m_align, desc->m_flagset, desc->m_nkeys,
                                            desc->m_typename, desc->m_keys, desc->m_nops, p.ops.data(),
                                            desc->m_meta, desc->type_information, desc->type_mapping,
                                            desc->restrict_data_representation});
  }
  return p.desc.get();
}

class CycloneTransport : public Transport {
 public:
  explicit CycloneTransport(const ParticipantConfig& c)
      : config_(c), topic_key_(c.security.enabled() ? ReadTopicKey(c.security.topic_key) : std::string()) {
    // Shared memory only through a RouDi that answers (`avfed run` starts one), held for the
    // participant's life so that no run stops it meanwhile; without one, UDP.
    if (config_.shared_memory) {
      roudi_use_ = std::make_unique<iceoryx::RoudiUse>();
      if (!iceoryx::RoudiAnswers()) {
        roudi_use_.reset();
        config_.shared_memory = false;
      }
    }
    // The user's CYCLONEDDS_URI (XML fragments and file URIs, as Cyclone reads it) comes after
    // avfed's own settings in the same configuration list, so what it sets wins: tracing, socket
    // buffers, interfaces. avfed's loopback/unicast defaults hold for everything it leaves alone.
    std::string xml = CycloneConfigXml(config_);
    const char* user = std::getenv("CYCLONEDDS_URI");
    if (user && *user) xml += std::string(",") + user;
    const dds_entity_t dom = dds_create_domain(static_cast<dds_domainid_t>(c.domain), xml.c_str());
    if (dom < 0 && dom != DDS_RETCODE_PRECONDITION_NOT_MET)
      Check(dom, "create domain " + std::to_string(c.domain) +
                     (user && *user ? std::string(" (with CYCLONEDDS_URI=") + user + ")" : std::string()));
    domain_.reset(dom > 0 ? dom : 0);
    QosPtr pq;
    dds_qset_entity_name(pq.q, c.name.c_str());
    participant_.reset(dds_create_participant(static_cast<dds_domainid_t>(c.domain), pq.q, nullptr));
    if (participant_.get() < 0 && c.security.enabled())
      throw TransportError("Cyclone DDS: create participant in domain " + std::to_string(c.domain) +
                           " with DDS Security (identity " + c.security.identity_certificate +
                           ", permissions " + c.security.permissions + "): " + dds_strretcode(participant_.get()) +
                           " (Cyclone's message above says why)");
    Check(participant_.get(), "create participant in domain " + std::to_string(c.domain));
    QosPtr q;
    const char* partition = c.partition.c_str();
    dds_qset_partition(q.q, 1, &partition);
    publisher_.reset(dds_create_publisher(participant_.get(), q.q, nullptr));
    Check(publisher_.get(), "create publisher");
    subscriber_.reset(dds_create_subscriber(participant_.get(), q.q, nullptr));
    Check(subscriber_.get(), "create subscriber");
  }
  ~CycloneTransport() override {
    // Children first: deleting the participant deletes every endpoint it still has.
    topics_.clear();
    if (taps_ > 0)
      log::Debug("avfed participant '" + config_.name + "'", std::to_string(taps_) + " iceoryx taps");
  }

  std::unique_ptr<Writer> CreateWriter(const std::string& topic, const TypeOps& type, const EndpointQos& e) override {
    QosPtr q;
    ApplyEndpointQos(q.q, config_.shared_memory ? SharedMemoryQos(e, true) : e);
    const dds_entity_t w = dds_create_writer(publisher_.get(), Topic(topic, type), q.q, nullptr);
    Check(w, "create writer for '" + topic + "'");
    return std::make_unique<CycloneWriter>(w, topic);
  }

  std::unique_ptr<Reader> CreateReader(const std::string& topic, const TypeOps& type, const EndpointQos& e,
                                       std::function<void()> on_data) override {
    if (e.iceoryx_tap) {
      if (!config_.shared_memory)
        throw TransportError("Cyclone DDS: the master planned an iceoryx tap for '" + topic +
                             "' but this participant does not use iceoryx");
      const auto* desc = static_cast<const dds_topic_descriptor_t*>(type.cyclone_descriptor());
      ++taps_;
      return std::make_unique<IceoryxTap>(topic, IceoryxService(config_.partition), desc->m_typename,
                                          OpaqueTopicName(topic, topic_key_), type.size);
    }
    auto reader = std::make_unique<CycloneReader>(topic, std::move(on_data));
    QosPtr q;
    ApplyEndpointQos(q.q, config_.shared_memory ? SharedMemoryQos(e, false) : e);
    // No callback wanted (a polled reader): no listener, so the receive thread only stores samples.
    dds_listener_t* l = nullptr;
    if (reader->HasCallback()) {
      l = dds_create_listener(reader.get());
      dds_lset_data_available(l, &CycloneReader::OnData);
    }
    const dds_entity_t r = dds_create_reader(subscriber_.get(), Topic(topic, type), q.q, l);
    if (l) dds_delete_listener(l);
    Check(r, "create reader for '" + topic + "'");
    reader->Attach(r);
    return reader;
  }

  std::unique_ptr<Writer> CreateWriterInPartition(const std::string& partition, const std::string& topic,
                                                  const TypeOps& type, const EndpointQos& e) override {
    QosPtr pq;
    const char* name = partition.c_str();
    dds_qset_partition(pq.q, 1, &name);
    extra_publishers_.push_back(std::make_unique<Entity>(dds_create_publisher(participant_.get(), pq.q, nullptr)));
    Check(extra_publishers_.back()->get(), "create publisher in partition '" + partition + "'");
    QosPtr q;
    ApplyEndpointQos(q.q, e);
    const dds_entity_t w = dds_create_writer(extra_publishers_.back()->get(), Topic(topic, type), q.q, nullptr);
    Check(w, "create writer for '" + topic + "' in partition '" + partition + "'");
    return std::make_unique<CycloneWriter>(w, topic);
  }

  std::string vendor() const override { return "cyclone"; }

  // Cyclone's own threads (recv, recvUC, dq.*, tev) are registered ALIVE; they process the
  // acknowledgments a writer's history waits for. Shared-memory samples are delivered by
  // iceoryx's listener thread, which Cyclone only registers lazily (as it does application
  // threads), and which handles nothing else: a write there never waits for itself.
  bool UsesIceoryx() const override { return config_.shared_memory; }
  bool CallbackThreadMayPublish() const override { return lookup_thread_state()->state != THREAD_STATE_ALIVE; }

 private:
  dds_entity_t Topic(const std::string& name, const TypeOps& type) {
    std::lock_guard lock(mu_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    const auto* own = static_cast<const dds_topic_descriptor_t*>(type.cyclone_descriptor());
    const auto* desc = type.raw_enums ? RawEnumDescriptor(own) : own;
    QosPtr q;
    dds_qset_reliability(q.q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    const dds_entity_t t =
        dds_create_topic(participant_.get(), desc, OpaqueTopicName(name, topic_key_).c_str(), q.q, nullptr);
    Check(t, "create topic '" + name + "' of type " + type.name);
    topics_.emplace(name, t);
    return t;
  }

  ParticipantConfig config_;
  std::string topic_key_;  // secured: DDS topic names are keyed hashes (OpaqueTopicName)
  std::unique_ptr<iceoryx::RoudiUse> roudi_use_;  // released after the domain (declared before it)
  int taps_ = 0;                                   // iceoryx taps made (IceoryxTap)
  Entity domain_;
  Entity participant_;
  Entity publisher_;
  Entity subscriber_;
  std::vector<std::unique_ptr<Entity>> extra_publishers_;
  std::mutex mu_;
  std::map<std::string, dds_entity_t> topics_;  // owned by the participant
};

std::string XmlEscaped(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}


// DDS Security's three built-in plugins (Debian's libddsc finds them by these short names) and
// one participant's artefacts as file: URIs.
std::string SecurityXml(const SecurityFiles& f) {
  auto uri = [](const std::string& path) { return "file:" + XmlEscaped(path); };
  return "<Security><Authentication><Library initFunction=\"init_authentication\" "
         "finalizeFunction=\"finalize_authentication\" path=\"dds_security_auth\"/><IdentityCA>" +
         uri(f.identity_ca) + "</IdentityCA><IdentityCertificate>" + uri(f.identity_certificate) +
         "</IdentityCertificate><PrivateKey>" + uri(f.private_key) +
         "</PrivateKey></Authentication><Cryptographic><Library initFunction=\"init_crypto\" "
         "finalizeFunction=\"finalize_crypto\" path=\"dds_security_crypto\"/></Cryptographic>"
         "<AccessControl><Library initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\" "
         "path=\"dds_security_ac\"/><PermissionsCA>" +
         uri(f.permissions_ca) + "</PermissionsCA><Governance>" + uri(f.governance) + "</Governance><Permissions>" +
         uri(f.permissions) + "</Permissions></AccessControl></Security>";
}

}  // namespace

std::string CycloneConfigXml(const ParticipantConfig& c) {
  std::string peers;
  if (c.peers.empty()) {
    peers = "<Peer address=\"127.0.0.1\"/>";
  } else {
    for (const auto& p : c.peers) peers += "<Peer address=\"" + p + "\"/>";
  }
  const std::string iface = c.interface_address.empty() || c.interface_address == "127.0.0.1"
                                ? "<NetworkInterface name=\"lo\"/>"
                                : "<NetworkInterface address=\"" + c.interface_address + "\"/>";
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces>" + iface +
         "</Interfaces><AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>" +
         std::to_string(c.max_participants_per_host) + "</MaxAutoParticipantIndex><Peers>" + peers +
         "</Peers><LeaseDuration>" + std::to_string(c.lease_ms) +
         "ms</LeaseDuration></Discovery>"
         // A Cyclone writer asks its readers for acknowledgments only after 100 ms without a write
         // or once its unacknowledged bytes pass WhcLow + (WhcHigh - WhcLow) / 2, and frees a sample
         // only when every reader has acknowledged it. A lockstep writer is never idle for 100 ms, so
         // the watermarks alone bound what each writer holds: with a high mark of 64 MB every sample
         // of a run stayed in memory (~4 KiB each: +8 MiB per minute of the approach scenario). At
         // 128 kB acknowledgments are asked for every ~66 kB, and a write blocks (waiting for them)
         // only if the readers stay silent for another ~62 kB (docs/time-protocol.md).
         "<Internal><Watermarks><WhcLow>4kB</WhcLow><WhcHigh>128kB</WhcHigh><WhcHighInit>128kB</WhcHighInit>"
         "<WhcAdaptive>false</WhcAdaptive></Watermarks>"
         // A reliable writer with unacknowledged data postpones its deletion by up to this long
         // (Cyclone's default is 1 s), one writer after the other. Everything that must arrive at the
         // end of a run is awaited explicitly (the stop and every STOPPED are acknowledged, data is
         // consumed before the stop), so the writers that linger are those whose reader is gone: with
         // the default, a dead federate delayed the master's exit by 1 s per protocol writer.
         "<WriterLingerDuration>20ms</WriterLingerDuration></Internal>" +
         // No <Tracing>: any verbosity makes every process open ./cyclonedds.log for writing (each
         // truncating the others' file) and fails the domain where the working directory is
         // read-only. Warnings and errors reach stderr through Cyclone's log sink regardless.
         (c.shared_memory ? "<SharedMemory><Enable>true</Enable><Prefix>" + XmlEscaped(IceoryxService(c.partition)) +
                                "</Prefix><LogLevel>warn</LogLevel></SharedMemory>"
                          : std::string()) +
         (c.security.enabled() ? SecurityXml(c.security) : std::string()) + "</Domain></CycloneDDS>";
}

std::unique_ptr<Transport> MakeCycloneTransport(const ParticipantConfig& config) {
  return std::make_unique<CycloneTransport>(config);
}

}  // namespace avfed::fedkit
