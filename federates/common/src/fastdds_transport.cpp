// Fast DDS 2.9 backend. One TopicDataType serves every generated type: it (de)serializes the
// plain struct with avfed's XCDR1 codec, which the wire-conformance test proves byte-identical to
// fastddsgen's code. With ParticipantConfig::shared_memory, Fast DDS participants on this host
// exchange data through its SHM transport (UDPv4 stays for discovery, other hosts and Cyclone
// peers); a killed process's segments are reclaimed by the next participant that opens its port.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <regex>
#include <map>
#include <mutex>

#include "avfed/fedkit/security.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

class PlainType : public dds::TopicDataType {
 public:
  explicit PlainType(const TypeOps& ops) : ops_(ops) {
    setName(ops.name);
    m_typeSize = static_cast<uint32_t>(ops.max_cdr_size);
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    thread_local std::vector<std::uint8_t> buf;
    ops_.encode(data, buf);
    if (buf.size() > payload->max_size) return false;
    std::memcpy(payload->data, buf.data(), buf.size());
    payload->length = static_cast<uint32_t>(buf.size());
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    try {
      ops_.decode(payload->data, payload->length, data);
      return true;
    } catch (const std::exception&) {
      return false;  // a malformed sample is dropped, never half-applied
    }
  }
  // Fast DDS asks this before each write to reserve the payload: the type's bound (every avfed
  // type has one) instead of the sample's exact size, which took encoding every sample twice.
  // (is_bounded() stays false: it would also switch on Fast DDS data sharing, which ran alltoall7
  // at 0.65x its UDP frame rate where the SHM transport runs it at 1.6x, and whose readers did not
  // acknowledge the opening sample before taking it.)
  std::function<uint32_t()> getSerializedSizeProvider(void*) override {
    return [this] { return static_cast<uint32_t>(ops_.max_cdr_size); };
  }
  void* createData() override { return std::calloc(1, ops_.size); }
  void deleteData(void* data) override { std::free(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }

 private:
  const TypeOps& ops_;
};

void Apply(dds::ReliabilityQosPolicy& rel, dds::HistoryQosPolicy& hist, dds::DurabilityQosPolicy& dur,
           const EndpointQos& e) {
  rel.kind = dds::RELIABLE_RELIABILITY_QOS;
  rel.max_blocking_time = eprosima::fastrtps::Duration_t(10, 0);
  hist.kind = e.keep_all ? dds::KEEP_ALL_HISTORY_QOS : dds::KEEP_LAST_HISTORY_QOS;
  hist.depth = e.keep_all ? 1 : e.depth;
  dur.kind = e.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
}

class FastWriter : public Writer {
 public:
  FastWriter(dds::Publisher* pub, dds::DataWriter* w, std::string topic) : pub_(pub), w_(w), topic_(std::move(topic)) {}
  ~FastWriter() override { pub_->delete_datawriter(w_); }
  void Write(const void* sample) override {
    if (!w_->write(const_cast<void*>(sample))) throw TransportError("Fast DDS: write on '" + topic_ + "' failed");
  }
  int MatchedReaders() const override {
    dds::PublicationMatchedStatus st;
    w_->get_publication_matched_status(st);
    return st.current_count;
  }
  bool WaitForAcknowledgments(double timeout_s) override {
    const auto whole = static_cast<std::int32_t>(timeout_s);
    const auto nanos = static_cast<std::uint32_t>((timeout_s - whole) * 1e9);
    return w_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(whole, nanos)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

 private:
  dds::Publisher* pub_;
  dds::DataWriter* w_;
  std::string topic_;
};

class FastReader : public Reader, public dds::DataReaderListener {
 public:
  FastReader(std::string topic, std::function<void()> on_data)
      : topic_(std::move(topic)), on_data_(std::move(on_data)) {}
  ~FastReader() override {
    if (r_) {
      r_->set_listener(nullptr);
      sub_->delete_datareader(r_);
    }
  }
  void Attach(dds::Subscriber* sub, dds::DataReader* r) {
    sub_ = sub;
    r_ = r;
  }
  bool Take(void* sample) override {
    dds::SampleInfo info;
    while (r_->take_next_sample(sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) return true;
    return false;
  }
  int MatchedWriters() const override {
    dds::SubscriptionMatchedStatus st;
    r_->get_subscription_matched_status(st);
    return st.current_count;
  }
  void on_data_available(dds::DataReader*) override {
    if (on_data_) on_data_();
  }

 private:
  std::string topic_;
  std::function<void()> on_data_;
  dds::Subscriber* sub_ = nullptr;
  dds::DataReader* r_ = nullptr;
};

// The participant QoS a user's Fast DDS XML profile file asks for: the default participant profile
// of the file FASTRTPS_DEFAULT_PROFILES_FILE names (Fast DDS's own variable; without it, the
// DEFAULT_FASTRTPS_PROFILES.xml of the working directory, as Fast DDS reads it), else Fast DDS's
// built-in defaults. A file Fast DDS cannot load is an error naming it, never silently ignored.
dds::DomainParticipantQos UserParticipantQos() {
  static std::once_flag once;
  static std::string error;
  auto* factory = dds::DomainParticipantFactory::get_instance();
  std::call_once(once, [&] {
    const char* file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    if (file && *file) {
      const std::string where = std::string("FASTRTPS_DEFAULT_PROFILES_FILE=") + file;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec)) {
        error = where + ": no such file";
        return;
      }
      if (factory->load_XML_profiles_file(file) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        error = where + ": not a valid Fast DDS XML profile file";
        return;
      }
    }
    factory->load_profiles();
  });
  if (!error.empty()) throw TransportError("Fast DDS: " + error);
  return factory->get_default_participant_qos();
}

// DDS Security's built-in plugins and one participant's artefacts (Fast DDS wants file:// URIs with
// an absolute path). They replace any dds.sec.* property of a user's profile: a profile never turns
// security off or points it elsewhere.
void ApplySecurity(eprosima::fastrtps::rtps::PropertyPolicy& policy, const SecurityFiles& f) {
  auto& props = policy.properties();
  props.erase(std::remove_if(props.begin(), props.end(), [](const eprosima::fastrtps::rtps::Property& p) {
                return p.name().rfind("dds.sec.", 0) == 0;
              }),
              props.end());
  auto uri = [](const std::string& path) { return "file://" + path; };
  const std::pair<const char*, std::string> settings[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.identity_certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : settings) props.emplace_back(name, value);
}

bool SameDuration(const eprosima::fastrtps::Duration_t& a, const eprosima::fastrtps::Duration_t& b) {
  return a.seconds == b.seconds && a.nanosec == b.nanosec;
}

class FastTransport : public Transport {
 public:
  explicit FastTransport(const ParticipantConfig& c)
      : topic_key_(c.security.enabled() ? ReadTopicKey(c.security.topic_key) : std::string()) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // The user's profile is the base; avfed's settings (loopback or the given interface, unicast
    // peers only, its transports, its lease) fill in what the profile leaves at Fast DDS's own
    // default, so whatever the user sets wins, as with Cyclone's CYCLONEDDS_URI.
    const dds::DomainParticipantQos builtin_qos = dds::PARTICIPANT_QOS_DEFAULT;
    dds::DomainParticipantQos pq = UserParticipantQos();
    pq.name(c.name);
    auto& transport = pq.transport();
    if (transport.user_transports.empty() && transport.use_builtin_transports) {
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      const std::string iface = c.interface_address.empty() ? "127.0.0.1" : c.interface_address;
      udp->interfaceWhiteList.push_back(iface);
      udp->maxInitialPeersRange = static_cast<uint32_t>(c.max_participants_per_host);
      // Fast DDS applies the participant's socket buffer sizes to its built-in transports only.
      udp->sendBufferSize = transport.send_socket_buffer_size;
      udp->receiveBufferSize = transport.listen_socket_buffer_size;
      // Shared memory first: Fast DDS then prefers it for every peer on this host that offers it.
      if (c.shared_memory)
        transport.user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
      transport.user_transports.push_back(udp);
      transport.use_builtin_transports = false;  // only the transports above, no default interfaces
    }
    auto& builtin = pq.wire_protocol().builtin;
    const auto& builtin_default = builtin_qos.wire_protocol().builtin;
    // Unicast discovery to the peer list only (port 0: every participant index up to the range).
    if (builtin.initialPeersList.empty()) {
      const std::vector<std::string> peers = c.peers.empty() ? std::vector<std::string>{"127.0.0.1"} : c.peers;
      for (const auto& p : peers) {
        eprosima::fastrtps::rtps::Locator_t loc;
        eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, p);
        loc.port = 0;
        builtin.initialPeersList.push_back(loc);
      }
    }
    if (SameDuration(builtin.discovery_config.leaseDuration, builtin_default.discovery_config.leaseDuration))
      builtin.discovery_config.leaseDuration =
          eprosima::fastrtps::Duration_t(c.lease_ms / 1000, (c.lease_ms % 1000) * 1000000u);
    if (SameDuration(builtin.discovery_config.leaseDuration_announcementperiod,
                     builtin_default.discovery_config.leaseDuration_announcementperiod)) {
      const int announce_ms = std::max(50, c.lease_ms / 4);
      builtin.discovery_config.leaseDuration_announcementperiod =
          eprosima::fastrtps::Duration_t(announce_ms / 1000, (announce_ms % 1000) * 1000000u);
    }
    if (c.security.enabled()) ApplySecurity(pq.properties(), c.security);
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(c.domain), pq);
    if (!participant_)
      throw TransportError("Fast DDS: cannot create a participant in domain " + std::to_string(c.domain) +
                           (c.security.enabled() ? " with DDS Security (identity " + c.security.identity_certificate +
                                                       ", permissions " + c.security.permissions +
                                                       "; Fast DDS's message above says why)"
                                                 : std::string()));
    dds::PublisherQos pubq = dds::PUBLISHER_QOS_DEFAULT;
    pubq.partition().push_back(c.partition.c_str());
    publisher_ = participant_->create_publisher(pubq);
    dds::SubscriberQos subq = dds::SUBSCRIBER_QOS_DEFAULT;
    subq.partition().push_back(c.partition.c_str());
    subscriber_ = participant_->create_subscriber(subq);
    if (!publisher_ || !subscriber_) throw TransportError("Fast DDS: cannot create publisher/subscriber");
  }
  ~FastTransport() override {
    if (participant_) {
      participant_->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }
  }

  std::unique_ptr<Writer> CreateWriter(const std::string& topic, const TypeOps& type, const EndpointQos& e) override {
    dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
    Apply(q.reliability(), q.history(), q.durability(), e);
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    // Fast's default heartbeat period is 3 s: a lost datagram would stall the lockstep that long.
    // 100 ms matches Cyclone's default, so repair after loss takes about the same on both.
    q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
    q.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 1000000);
    dds::DataWriter* w = publisher_->create_datawriter(Topic(topic, type), q);
    if (!w) throw TransportError("Fast DDS: cannot create a writer for '" + topic + "'");
    return std::make_unique<FastWriter>(publisher_, w, topic);
  }

  std::unique_ptr<Reader> CreateReader(const std::string& topic, const TypeOps& type, const EndpointQos& e,
                                       std::function<void()> on_data) override {
    if (e.iceoryx_tap) throw TransportError("Fast DDS: no iceoryx tap for '" + topic + "' (Cyclone DDS only)");
    auto reader = std::make_unique<FastReader>(topic, std::move(on_data));
    dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
    Apply(q.reliability(), q.history(), q.durability(), e);
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    dds::DataReader* r = subscriber_->create_datareader(Topic(topic, type), q, reader.get());
    if (!r) throw TransportError("Fast DDS: cannot create a reader for '" + topic + "'");
    reader->Attach(subscriber_, r);
    return reader;
  }

  std::unique_ptr<Writer> CreateWriterInPartition(const std::string& partition, const std::string& topic,
                                                  const TypeOps& type, const EndpointQos& e) override {
    dds::PublisherQos pubq = dds::PUBLISHER_QOS_DEFAULT;
    pubq.partition().push_back(partition.c_str());
    dds::Publisher* pub = participant_->create_publisher(pubq);
    if (!pub) throw TransportError("Fast DDS: cannot create a publisher in partition '" + partition + "'");
    dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
    Apply(q.reliability(), q.history(), q.durability(), e);
    dds::DataWriter* w = pub->create_datawriter(Topic(topic, type), q);
    if (!w) throw TransportError("Fast DDS: cannot create a writer for '" + topic + "' in partition '" + partition + "'");
    return std::make_unique<FastWriter>(pub, w, topic);
  }

  std::string vendor() const override { return "fastdds"; }

 private:
  dds::Topic* Topic(const std::string& name, const TypeOps& type) {
    std::lock_guard lock(mu_);
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    if (!registered_.count(type.name)) {
      dds::TypeSupport ts(new PlainType(type));
      if (ts.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
        throw TransportError(std::string("Fast DDS: cannot register type ") + type.name);
      registered_.emplace(type.name, true);
    }
    dds::Topic* t = participant_->create_topic(OpaqueTopicName(name, topic_key_), type.name, dds::TOPIC_QOS_DEFAULT);
    if (!t) throw TransportError("Fast DDS: cannot create topic '" + name + "'");
    topics_.emplace(name, t);
    return t;
  }

  std::string topic_key_;  // secured: DDS topic names are keyed hashes (OpaqueTopicName)
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mu_;
  std::map<std::string, dds::Topic*> topics_;
  std::map<std::string, bool> registered_;
};

}  // namespace

int ReclaimFastddsSharedMemory() {
  // Fast DDS 2.9 keeps each participant's segment in /dev/shm/fastrtps_<16 characters> with a lock
  // file "<segment>_el" that its process holds (flock) while it lives. Ports (fastrtps_port*) are
  // shared and reclaimed by Fast DDS itself when reopened.
  const std::regex lock_name("fastrtps_[0-9a-z]{16}_el");
  std::error_code ec;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = entry.path().filename().string();
    if (!std::regex_match(name, lock_name)) continue;
    const int fd = open(entry.path().c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) continue;
    const bool orphaned = flock(fd, LOCK_EX | LOCK_NB) == 0;
    if (orphaned) {
      std::filesystem::remove(entry.path().parent_path() / name.substr(0, name.size() - 3), ec);
      std::filesystem::remove(entry.path(), ec);
      ++removed;
    }
    close(fd);
  }
  return removed;
}

std::unique_ptr<Transport> MakeFastddsTransport(const ParticipantConfig& config) {
  return std::make_unique<FastTransport>(config);
}

}  // namespace avfed::fedkit
