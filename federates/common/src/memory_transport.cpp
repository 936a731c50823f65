#include "avfed/fedkit/memory_transport.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace avfed::fedkit {

namespace {

using Bytes = std::vector<std::uint8_t>;

class MemoryParticipant;
class MemoryWriter;
class MemoryReader;

struct MemoryTopic {
  std::vector<MemoryWriter*> writers;
  std::vector<MemoryReader*> readers;
};

// Keeps a history within its QoS: everything (KEEP_ALL) or the newest `depth` samples.
void Append(std::deque<Bytes>& history, const EndpointQos& qos, Bytes sample) {
  history.push_back(std::move(sample));
  if (!qos.keep_all)
    while (history.size() > static_cast<std::size_t>(std::max(1, qos.depth))) history.pop_front();
}

// DDS request/offer: a transient-local reader matches only a transient-local writer.
bool Matches(const EndpointQos& writer, const EndpointQos& reader) {
  return writer.transient_local || !reader.transient_local;
}

}  // namespace

class MemoryBus {
 public:
  std::mutex mu;
  // Keyed by partition, topic and type name: endpoints of another type on a topic never match.
  std::map<std::string, MemoryTopic> topics;
  MemoryTopic& Topic(const std::string& partition, const std::string& topic, const TypeOps& type) {
    return topics[partition + '\n' + topic + '\n' + type.name];
  }
};

namespace {

// Calls its readers' on_data on its own thread, as a middleware's receive thread would: a writer
// never runs a reader's callback on its own stack. Notifications of one reader coalesce.
class Dispatcher {
 public:
  Dispatcher() : thread_([this] { Loop(); }) {}
  ~Dispatcher() {
    {
      std::lock_guard l(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void Notify(MemoryReader* r) {
    {
      std::lock_guard l(mu_);
      if (std::find(pending_.begin(), pending_.end(), r) != pending_.end()) return;
      pending_.push_back(r);
    }
    cv_.notify_all();
  }
  // After this returns, r's callback is neither queued nor running.
  void Forget(MemoryReader* r) {
    std::unique_lock l(mu_);
    pending_.erase(std::remove(pending_.begin(), pending_.end(), r), pending_.end());
    cv_.wait(l, [&] { return current_ != r; });
  }

 private:
  void Loop();
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<MemoryReader*> pending_;
  MemoryReader* current_ = nullptr;
  bool stop_ = false;
  std::thread thread_;
};

class MemoryWriter : public Writer {
 public:
  MemoryWriter(std::shared_ptr<MemoryBus> bus, MemoryTopic& topic, const TypeOps& type, const EndpointQos& qos)
      : bus_(std::move(bus)), topic_(topic), type_(type), qos_(qos) {
    std::lock_guard l(bus_->mu);
    topic_.writers.push_back(this);
  }
  ~MemoryWriter() override {
    std::lock_guard l(bus_->mu);
    std::erase(topic_.writers, this);
  }
  void Write(const void* sample) override;
  int MatchedReaders() const override;
  // Delivery is synchronous: a written sample is in every matched reader's queue already.
  bool WaitForAcknowledgments(double) override { return true; }
  const EndpointQos& qos() const { return qos_; }
  const std::deque<Bytes>& history() const { return history_; }

 private:
  std::shared_ptr<MemoryBus> bus_;
  MemoryTopic& topic_;
  const TypeOps& type_;
  EndpointQos qos_;
  std::deque<Bytes> history_;  // transient-local writers only: what a late reader is replayed
};

class MemoryReader : public Reader {
 public:
  MemoryReader(std::shared_ptr<MemoryBus> bus, MemoryTopic& topic, const TypeOps& type, const EndpointQos& qos,
               std::function<void()> on_data, Dispatcher& dispatcher)
      : bus_(std::move(bus)),
        topic_(topic),
        type_(type),
        qos_(qos),
        on_data_(std::move(on_data)),
        dispatcher_(dispatcher) {
    bool replayed = false;
    {
      std::lock_guard l(bus_->mu);
      topic_.readers.push_back(this);
      for (const MemoryWriter* w : topic_.writers)
        if (Matches(w->qos(), qos_) && qos_.transient_local)
          for (const Bytes& s : w->history()) {
            Append(queue_, qos_, s);
            replayed = true;
          }
    }
    if (replayed) ScheduleCallback();
  }
  ~MemoryReader() override {
    {
      std::lock_guard l(bus_->mu);
      std::erase(topic_.readers, this);
    }
    dispatcher_.Forget(this);
  }
  bool Take(void* sample) override {
    std::lock_guard l(bus_->mu);
    if (queue_.empty()) return false;
    std::memcpy(sample, queue_.front().data(), type_.size);
    queue_.pop_front();
    return true;
  }
  int MatchedWriters() const override {
    std::lock_guard l(bus_->mu);
    int n = 0;
    for (const MemoryWriter* w : topic_.writers) n += Matches(w->qos(), qos_);
    return n;
  }
  const EndpointQos& qos() const { return qos_; }
  // Called with the bus locked (the dispatcher has its own lock, taken after the bus's).
  void Deliver(const Bytes& sample) {
    Append(queue_, qos_, sample);
    ScheduleCallback();
  }
  void Call() {
    if (on_data_) on_data_();
  }

 private:
  void ScheduleCallback() {
    if (on_data_) dispatcher_.Notify(this);
  }
  std::shared_ptr<MemoryBus> bus_;
  MemoryTopic& topic_;
  const TypeOps& type_;
  EndpointQos qos_;
  std::function<void()> on_data_;
  Dispatcher& dispatcher_;
  std::deque<Bytes> queue_;  // guarded by the bus mutex
};

void Dispatcher::Loop() {
  std::unique_lock l(mu_);
  for (;;) {
    cv_.wait(l, [&] { return stop_ || !pending_.empty(); });
    if (stop_) return;
    current_ = pending_.front();
    pending_.pop_front();
    l.unlock();
    current_->Call();
    l.lock();
    current_ = nullptr;
    cv_.notify_all();
  }
}

void MemoryWriter::Write(const void* sample) {
  const auto* p = static_cast<const std::uint8_t*>(sample);
  Bytes bytes(p, p + type_.size);
  std::lock_guard l(bus_->mu);
  for (MemoryReader* r : topic_.readers)
    if (Matches(qos_, r->qos())) r->Deliver(bytes);
  if (qos_.transient_local) Append(history_, qos_, std::move(bytes));
}

int MemoryWriter::MatchedReaders() const {
  std::lock_guard l(bus_->mu);
  int n = 0;
  for (const MemoryReader* r : topic_.readers) n += Matches(qos_, r->qos());
  return n;
}

class MemoryParticipant : public Transport {
 public:
  MemoryParticipant(std::shared_ptr<MemoryBus> bus, std::string partition)
      : bus_(std::move(bus)), partition_(std::move(partition)) {}
  std::unique_ptr<Writer> CreateWriter(const std::string& topic, const TypeOps& type, const EndpointQos& qos) override {
    return std::make_unique<MemoryWriter>(bus_, Topic(topic, type), type, qos);
  }
  std::unique_ptr<Reader> CreateReader(const std::string& topic, const TypeOps& type, const EndpointQos& qos,
                                       std::function<void()> on_data) override {
    if (qos.iceoryx_tap) throw TransportError("memory transport: no iceoryx tap for '" + topic + "'");
    return std::make_unique<MemoryReader>(bus_, Topic(topic, type), type, qos, std::move(on_data), dispatcher_);
  }
  std::string vendor() const override { return "memory"; }

 private:
  MemoryTopic& Topic(const std::string& topic, const TypeOps& type) {
    std::lock_guard l(bus_->mu);
    return bus_->Topic(partition_, topic, type);  // std::map: references stay valid
  }
  std::shared_ptr<MemoryBus> bus_;
  std::string partition_;
  Dispatcher dispatcher_;
};

}  // namespace

std::shared_ptr<MemoryBus> MakeMemoryBus() { return std::make_shared<MemoryBus>(); }

std::unique_ptr<Transport> MakeMemoryTransport(std::shared_ptr<MemoryBus> bus, const ParticipantConfig& config) {
  return std::make_unique<MemoryParticipant>(std::move(bus), config.partition);
}

}  // namespace avfed::fedkit
