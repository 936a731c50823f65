// bin/avfed-test-federate: a federate program of its own (a scenario's `program` key) hosting the
// test-only kinds, for the fault tests.
//
// Fault injection for the type-mismatch test: with AVFED_FAULT_TYPE_HASH=federate:topic, that
// federate's Join claims another type hash for that port, as if it were built from another version
// of the IDL. It lives here, in a wrapper around the participant, and nowhere in fedkit.
#include <cstdlib>
#include <string>

#include "avfed/clock.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/runner.hpp"
#include "avfed/testfeds/oscillator_step.hpp"

namespace {

using namespace avfed;

class HashAlteringJoinWriter : public fedkit::Writer {
 public:
  HashAlteringJoinWriter(std::unique_ptr<fedkit::Writer> inner, std::string fault)
      : inner_(std::move(inner)), fault_(std::move(fault)) {}
  void Write(const void* sample) override {
    msg::Join j = *static_cast<const msg::Join*>(sample);
    for (int k = 0; k < j.port_count && k < 32; ++k)
      if (j.federate.str() + ":" + j.ports[k].topic.str() == fault_) j.ports[k].type_hash ^= 1;
    inner_->Write(&j);
  }
  int MatchedReaders() const override { return inner_->MatchedReaders(); }
  bool WaitForAcknowledgments(double timeout_s) override { return inner_->WaitForAcknowledgments(timeout_s); }

 private:
  std::unique_ptr<fedkit::Writer> inner_;
  std::string fault_;
};

class TypeHashFault : public fedkit::Transport {
 public:
  TypeHashFault(std::unique_ptr<fedkit::Transport> inner, std::string fault)
      : inner_(std::move(inner)), fault_(std::move(fault)) {}
  std::unique_ptr<fedkit::Writer> CreateWriter(const std::string& topic, const TypeOps& type,
                                               const fedkit::EndpointQos& qos) override {
    auto w = inner_->CreateWriter(topic, type, qos);
    if (topic == fedkit::protocol::kJoinTopic) return std::make_unique<HashAlteringJoinWriter>(std::move(w), fault_);
    return w;
  }
  std::unique_ptr<fedkit::Reader> CreateReader(const std::string& topic, const TypeOps& type,
                                               const fedkit::EndpointQos& qos, std::function<void()> on_data) override {
    return inner_->CreateReader(topic, type, qos, std::move(on_data));
  }
  std::string vendor() const override { return inner_->vendor(); }
  bool CallbackThreadMayPublish() const override { return inner_->CallbackThreadMayPublish(); }

 private:
  std::unique_ptr<fedkit::Transport> inner_;
  std::string fault_;
};

}  // namespace

int main(int argc, char** argv) {
  fedkit::TransportDecorator decorate;
  if (const char* fault = std::getenv("AVFED_FAULT_TYPE_HASH"))
    decorate = [f = std::string(fault)](std::unique_ptr<fedkit::Transport> t) -> std::unique_ptr<fedkit::Transport> {
      return std::make_unique<TypeHashFault>(std::move(t), f);
    };
  return fedkit::FederateMain(fedkit::Registry::Global(), argc, argv, decorate);
}
