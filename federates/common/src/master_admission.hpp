// The master's admission of a run's federates: every Join validated and recorded, duplicates and
// intruders rejected, and the observers' topic catalog sent once every non-observer has declared
// its ports (docs/time-protocol.md, "Sequence" and "Validation").
#pragma once
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "avfed/clock.hpp"
#include "avfed/fedkit/executive.hpp"
#include "avfed/fedkit/realtime.hpp"
#include "avfed/fedkit/transport.hpp"

namespace avfed::fedkit {

class MasterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Member {
  const FederateSpec* spec = nullptr;
  msg::Join join{};
  bool observer = false;             // its join says so: it gets the topic catalog before it declares ports
  bool awaiting_topics = false;      // an observer that has asked for the catalog
  bool declaring = false;            // some of its ports are declared (they may come in several joins)
  bool joined = false;               // all of its ports are declared
  std::vector<msg::PortDecl> ports;  // port_total of them once joined
  std::vector<bool> declared;        // per port: received
  std::size_t declared_count = 0;
  bool ready = false;
  bool stopped = false;
  const clock::ScheduledFederate* sched = nullptr;
  clock::Instant completed = -1;
  clock::Instant waiting_for = -1;
  // Nobody reads its outputs (a recorder, a printer): it cannot hold anyone back, so grants do
  // not wait for it (it may lag by protocol::SinkLagSeconds; see Grant()).
  bool sink = false;
  std::uint64_t digest = 0;
  std::uint64_t samples = 0;
  long peak_rss_kib = 0;
  // Real time: step durations reported with each DONE, frames skipped, overruns the master
  // counted, the last own instant whose deadline has been checked, and the periods of the
  // federates that read its outputs (its deadlines).
  DurationHistogram step_time;
  std::int64_t skipped = 0;
  std::uint64_t overruns = 0;
  clock::Instant deadline_checked = -1;
  std::vector<std::int64_t> consumer_periods;
  std::chrono::steady_clock::time_point last_seen = std::chrono::steady_clock::now();
};

class Admission {
 public:
  // Every active federate of `scenario` is expected. Both must outlive the admission.
  Admission(const Scenario& scenario, const MasterOptions& options);
  void SetWriters(Writer& control, Writer& topics) {
    control_ = &control;
    topics_ = &topics;
  }
  std::map<std::string, Member>& members() { return members_; }

  // Validates one Join before using any of its fields, and records it. A join of another run is
  // ignored; anything else that is wrong rejects the sender and throws MasterError.
  void HandleJoin(const msg::Join& j);
  // Once every non-observer has declared its ports and every observer has asked, sends each
  // observer the catalog of the published topics, in parts of up to 32 entries (once).
  void SendCatalogsWhenComplete();
  bool AllJoined() const;
  // From now on a join of a new process is an error: the run is scheduled.
  void Scheduled() { scheduled_ = true; }
  // 'a', 'b': the members without `flag`.
  std::string Missing(bool Member::*flag) const;

 private:
  // Every published topic of the run's non-observers, in a fixed order (federate name, then port).
  std::vector<msg::CatalogEntry> Catalog() const;
  [[noreturn]] void Reject(const std::string& name, const msg::Join& j, const std::string& why);

  const Scenario& sc_;
  const MasterOptions& opt_;
  std::map<std::string, Member> members_;
  Writer* control_ = nullptr;
  Writer* topics_ = nullptr;
  bool scheduled_ = false;
  bool catalogs_sent_ = false;
};

}  // namespace avfed::fedkit
