// The baseline of bench/alltoall7.toml on an HLA RTI (IEEE 1516-2010 API, built against OpenRTI):
// N federates in lockstep, each updating 12 doubles per step timestamped at the next step
// (lookahead 1, integer time) and reading every other member's update before its grant to that
// step: the same data dependencies as avfed's all-to-all "previous instant" benchmark.
//   alltoall URL FOM MEMBERS STEPS          all members as threads of this process (URL thread:///)
//   alltoall URL FOM MEMBERS STEPS INDEX    one member in this process (URL rti://host:port/)
// Prints steps per second (of the slowest member) and checks that every update arrived.
// bench/run.sh builds and runs it when OPENRTI_PREFIX names an OpenRTI install.
#include <memory>  // before the RTI headers: SpecificConfig.h uses std::unique_ptr without it

#include <RTI/NullFederateAmbassador.h>
#include <RTI/RTIambassador.h>
#include <RTI/RTIambassadorFactory.h>
#include <RTI/time/HLAinteger64Interval.h>
#include <RTI/time/HLAinteger64Time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kWaitLimitS = 30.0;  // no callback awaited here takes longer on a working RTI
constexpr int kDoubles = 12;          // as bench/alltoall7.toml

std::wstring Wide(const std::string& s) { return std::wstring(s.begin(), s.end()); }

struct Member : rti1516e::NullFederateAmbassador {
  int discovered = 0;
  bool regulating = false, constrained = false, granted = false;
  long long reflects = 0;
  double checksum = 0;

  void discoverObjectInstance(rti1516e::ObjectInstanceHandle, rti1516e::ObjectClassHandle,
                              std::wstring const&) override { ++discovered; }
  void discoverObjectInstance(rti1516e::ObjectInstanceHandle, rti1516e::ObjectClassHandle, std::wstring const&,
                              rti1516e::FederateHandle) override { ++discovered; }
  void Reflect(rti1516e::AttributeHandleValueMap const& values) {
    ++reflects;
    for (const auto& kv : values) {
      double first;
      std::memcpy(&first, kv.second.data(), sizeof first);
      checksum += first;  // reads the payload, as an avfed member reads its inputs
    }
  }
  void reflectAttributeValues(rti1516e::ObjectInstanceHandle, rti1516e::AttributeHandleValueMap const& v,
                              rti1516e::VariableLengthData const&, rti1516e::OrderType, rti1516e::TransportationType,
                              rti1516e::SupplementalReflectInfo) override { Reflect(v); }
  void reflectAttributeValues(rti1516e::ObjectInstanceHandle, rti1516e::AttributeHandleValueMap const& v,
                              rti1516e::VariableLengthData const&, rti1516e::OrderType, rti1516e::TransportationType,
                              rti1516e::LogicalTime const&, rti1516e::OrderType,
                              rti1516e::SupplementalReflectInfo) override { Reflect(v); }
  void reflectAttributeValues(rti1516e::ObjectInstanceHandle, rti1516e::AttributeHandleValueMap const& v,
                              rti1516e::VariableLengthData const&, rti1516e::OrderType, rti1516e::TransportationType,
                              rti1516e::LogicalTime const&, rti1516e::OrderType, rti1516e::MessageRetractionHandle,
                              rti1516e::SupplementalReflectInfo) override { Reflect(v); }
  void timeRegulationEnabled(rti1516e::LogicalTime const&) override { regulating = true; }
  void timeConstrainedEnabled(rti1516e::LogicalTime const&) override { constrained = true; }
  void timeAdvanceGrant(rti1516e::LogicalTime const&) override { granted = true; }
};

// Evokes callbacks until done() holds; throws after kWaitLimitS.
void EvokeUntil(rti1516e::RTIambassador& rti, const std::function<bool()>& done, const char* what, int index) {
  const auto start = Clock::now();
  while (!done()) {
    rti.evokeMultipleCallbacks(0.0, 0.1);
    if (std::chrono::duration<double>(Clock::now() - start).count() > kWaitLimitS)
      throw std::runtime_error("member " + std::to_string(index) + ": no " + what + " within " +
                               std::to_string(kWaitLimitS) + " s");
  }
}

struct Result {
  double seconds = 0;
  long long reflects = 0;
  std::string error;
};

void RunMember(const std::string& url, const std::string& fom, int index, int members, long long steps,
               Result& result) try {
  rti1516e::RTIambassadorFactory factory;
  auto rti = factory.createRTIambassador();
  Member member;
  rti->connect(member, rti1516e::HLA_EVOKED, Wide(url));
  try {
    rti->createFederationExecution(L"avfed-alltoall", Wide(fom), L"HLAinteger64Time");
  } catch (rti1516e::FederationExecutionAlreadyExists&) {
  }
  rti->joinFederationExecution(Wide("member" + std::to_string(index)), L"alltoall", L"avfed-alltoall");
  const auto cls = rti->getObjectClassHandle(L"HLAobjectRoot.Member");
  const auto attr = rti->getAttributeHandle(cls, L"State");
  rti1516e::AttributeHandleSet attrs;
  attrs.insert(attr);
  rti->publishObjectClassAttributes(cls, attrs);
  rti->subscribeObjectClassAttributes(cls, attrs);
  rti->enableTimeRegulation(rti1516e::HLAinteger64Interval(1));
  EvokeUntil(*rti, [&] { return member.regulating; }, "time regulation", index);
  rti->enableTimeConstrained();
  EvokeUntil(*rti, [&] { return member.constrained; }, "time constraint", index);
  const auto self = rti->registerObjectInstance(cls);
  // Every other member registers only once it regulates and is constrained: discovering them all
  // is the start line.
  EvokeUntil(*rti, [&] { return member.discovered >= members - 1; }, "discovery of every member", index);
  rti1516e::HLAinteger64Time now;
  rti->queryLogicalTime(now);
  const long long t0 = now.getTime();
  std::vector<double> state(kDoubles, 0.0);
  const auto start = Clock::now();
  for (long long k = 1; k <= steps; ++k) {
    state[0] = static_cast<double>(index) + static_cast<double>(k);
    rti1516e::AttributeHandleValueMap values;
    values[attr] = rti1516e::VariableLengthData(state.data(), state.size() * sizeof(double));
    rti->updateAttributeValues(self, values, rti1516e::VariableLengthData(), rti1516e::HLAinteger64Time(t0 + k));
    member.granted = false;
    rti->timeAdvanceRequest(rti1516e::HLAinteger64Time(t0 + k));
    EvokeUntil(*rti, [&] { return member.granted; }, "time advance grant", index);
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.reflects = member.reflects;
  rti->resignFederationExecution(rti1516e::CANCEL_THEN_DELETE_THEN_DIVEST);
  try {
    rti->destroyFederationExecution(L"avfed-alltoall");
  } catch (rti1516e::Exception&) {  // others still joined: the last one destroys it
  }
  rti->disconnect();
} catch (const rti1516e::Exception& e) {
  std::wstring w = e.what();
  result.error = "member " + std::to_string(index) + ": " + std::string(w.begin(), w.end());
} catch (const std::exception& e) {
  result.error = e.what();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 && argc != 6) {
    std::fprintf(stderr, "usage: %s URL FOM MEMBERS STEPS [INDEX]\n", argv[0]);
    return 2;
  }
  const std::string url = argv[1], fom = argv[2];
  const int members = std::stoi(argv[3]);
  const long long steps = std::stoll(argv[4]);
  std::vector<Result> results(argc == 6 ? 1 : members);
  if (argc == 6) {
    RunMember(url, fom, std::stoi(argv[5]), members, steps, results[0]);
  } else {
    std::vector<std::thread> threads;
    for (int i = 0; i < members; ++i)
      threads.emplace_back(RunMember, url, fom, i, members, steps, std::ref(results[i]));
    for (auto& t : threads) t.join();
  }
  double slowest = 0;
  for (const auto& r : results) {
    if (!r.error.empty()) {
      std::fprintf(stderr, "alltoall: %s\n", r.error.c_str());
      return 1;
    }
    // Each member reflects the others' updates of steps 1..steps-1 before its last grant, and
    // usually the last as well.
    if (r.reflects < static_cast<long long>(members - 1) * (steps - 1)) {
      std::fprintf(stderr, "alltoall: %lld updates reflected, expected at least %lld\n", r.reflects,
                   static_cast<long long>(members - 1) * (steps - 1));
      return 1;
    }
    slowest = std::max(slowest, r.seconds);
  }
  std::printf("steps per second: %.1f\n", static_cast<double>(steps) / slowest);
  return 0;
}
