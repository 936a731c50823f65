// libFuzzer harness for the clock protocol's messages as they arrive from the wire: the CDR
// decoding of Join / Control / Progress / TopicCatalog / RunOffer, the validation of every field
// (wire_checks), and the master's admission of a Join. The first byte picks the message; the rest
// is its CDR payload. Oracle: decoding fails only with CdrError, admission only with MasterError;
// nothing crashes or reads out of bounds (ASan, UBSan).
#include <cstdint>
#include <cstdio>
#include <vector>
#include <cstdlib>
#include <string>

#include "avfed/clock.hpp"
#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/protocol.hpp"
#include "avfed/fedkit/scenario.hpp"
#include "master_admission.hpp"
#include "wire_checks.hpp"

namespace {

using namespace avfed;

class NullWriter : public fedkit::Writer {
 public:
  void Write(const void*) override {}
  int MatchedReaders() const override { return 1; }
  bool WaitForAcknowledgments(double) override { return true; }
};

const fedkit::Scenario& TwoFederates() {
  static const fedkit::Scenario s = fedkit::ParseScenario(
      "[run]\nduration = 1\n[federates.a]\nkind = \"k\"\nrate = 10\n"
      "[federates.obs]\nkind = \"recorder\"\nrate = 10\n",
      "fuzz.toml");
  return s;
}

template <class T>
bool Decode(const std::uint8_t* data, std::size_t size, T& out) {
  try {
    RawEnumOpsOf<T>().decode(data, size, &out);  // as the transports deliver protocol messages
    return true;
  } catch (const CdrError&) {
    return false;
  }
}

template <class T>
void WriteSeed(const std::string& dir, std::uint8_t which, const T& m, const std::string& name) {
  std::vector<std::uint8_t> bytes;
  OpsOf<T>().encode(&m, bytes);
  bytes.insert(bytes.begin(), which);
  std::FILE* f = std::fopen((dir + "/" + name).c_str(), "wb");
  if (!f) return;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

}  // namespace

// With AVFED_FUZZ_SEEDS=DIR, writes well-formed messages there first (fuzz/run.sh's seed corpus).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("AVFED_FUZZ_SEEDS");
  if (!dir) return 0;
  msg::Join j{};
  j.run_id.assign("fuzz");
  j.federate.assign("a");
  j.protocol_version = fedkit::protocol::kVersion;
  j.rate_numerator = 10;
  j.rate_denominator = 1;
  j.port_total = 1;
  j.port_count = 1;
  j.ports[0].topic.assign("x");
  j.ports[0].type_name.assign("avfed::Stamp");
  WriteSeed(dir, 0, j, "join");
  msg::Control c{};
  c.run_id.assign("fuzz");
  c.kind = msg::ControlKind::CONTROL_ACCEPT;
  c.port_total = 1;
  c.port_count = 1;
  WriteSeed(dir, 1, c, "control");
  msg::Progress p{};
  p.run_id.assign("fuzz");
  p.federate.assign("a");
  WriteSeed(dir, 2, p, "progress");
  msg::TopicCatalog t{};
  t.run_id.assign("fuzz");
  t.total_count = 1;
  t.entry_count = 1;
  WriteSeed(dir, 3, t, "catalog");
  msg::RunOffer o{};
  o.run_id.assign("fuzz");
  WriteSeed(dir, 4, o, "offer");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t which = data[0] % 5;
  ++data;
  --size;
  std::string problem;
  switch (which) {
    case 0: {
      msg::Join j{};
      if (!Decode(data, size, j)) return 0;
      problem = fedkit::wire::JoinProblem(j);
      (void)fedkit::wire::Printable(j.federate);
      // The admission validates before it uses anything: with this run's id the join reaches it.
      fedkit::MasterOptions options;
      options.run_id = "fuzz";
      fedkit::Admission admission(TwoFederates(), options);
      NullWriter control, topics;
      admission.SetWriters(control, topics);
      if (size > 0 && (data[size - 1] & 1)) j.run_id.assign("fuzz");
      try {
        admission.HandleJoin(j);
        admission.SendCatalogsWhenComplete();
      } catch (const fedkit::MasterError&) {
      }
      break;
    }
    case 1: {
      msg::Control c{};
      if (Decode(data, size, c)) problem = fedkit::wire::ControlProblem(c);
      break;
    }
    case 2: {
      msg::Progress p{};
      if (Decode(data, size, p)) problem = fedkit::wire::ProgressProblem(p);
      break;
    }
    case 3: {
      msg::TopicCatalog t{};
      if (Decode(data, size, t)) problem = fedkit::wire::CatalogProblem(t);
      break;
    }
    case 4: {
      msg::RunOffer o{};
      if (Decode(data, size, o)) problem = fedkit::wire::FieldProblem(o);
      break;
    }
  }
  (void)problem;
  return 0;
}
