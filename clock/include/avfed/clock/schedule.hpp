// The schedule of a run, derived from each federate's rate, inputs and outputs (never numbered
// by hand): same-instant inputs order federates inside an instant, previous-instant inputs are
// feedback and impose no order. A same-instant cycle is a configuration error.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "avfed/clock/ticks.hpp"

namespace avfed::clock {

enum class Timing { kSameInstant, kPreviousInstant };

struct InputDecl {
  std::string topic;
  Timing timing = Timing::kSameInstant;
};

struct FederateDecl {
  std::string name;
  Rational rate;  // 0 = off
  std::vector<InputDecl> inputs;
  std::vector<std::string> outputs;
};

struct ScheduledFederate {
  std::string name;
  int index = 0;            // position in schedule order (layer, then name)
  int layer = 0;            // 0-based same-instant dependency depth
  std::int64_t period = 0;  // ticks; 0 = off
  struct Input {
    std::string topic;
    Timing timing;
    int producer = -1;  // schedule index of the producer, -1 if none is active
    std::int64_t producer_period = 0;
  };
  std::vector<Input> inputs;
  std::vector<std::string> outputs;
};

// A copy of a topic for its readers of one period much longer than the producer's: a printer at
// 0.1 Hz reading a 32 Hz topic needs 2 of every 320 samples (the ones its same-instant and
// previous-instant reads name), so its producer also publishes those alone, under another topic.
struct DecimatedStream {
  std::string topic;                 // the full stream's topic
  int producer = -1;                 // schedule index of the producer
  std::int64_t producer_period = 0;  // ticks
  std::int64_t reader_period = 0;    // ticks; every reader of the copy has this period
  int readers = 0;
};

class Schedule {
 public:
  // Throws std::invalid_argument with a message naming the federates involved: duplicate
  // federate, two producers of one topic, a same-instant cycle, a rate that does not fit.
  static Schedule Derive(std::vector<FederateDecl> decls, const Rational& duration);

  const TickBase& ticks() const { return ticks_; }
  Instant end_instant() const { return end_; }  // last instant (inclusive) of the run
  const std::vector<ScheduledFederate>& federates() const { return feds_; }
  int layer_count() const { return layers_; }
  const ScheduledFederate* Find(const std::string& name) const;
  // Federates due at instant t grouped by layer, in schedule order.
  std::vector<std::vector<int>> Due(Instant t) const;
  // The instant whose sample a consumer at t reads from a producer of that period: the latest
  // producer instant <= t (same instant) or < t (previous instant); nullopt if there is none.
  static std::optional<Instant> SourceInstant(Instant t, std::int64_t producer_period, Timing timing);
  // Whether readers of `reader_period` get a decimated copy of a `producer_period` topic: only
  // when the period is more than twice the producer's (at twice, the copy would carry every sample).
  static bool Decimates(std::int64_t producer_period, std::int64_t reader_period);
  // Whether the copy carries the producer's sample at instant s: true when a reader instant
  // (a multiple of reader_period) names it by SourceInstant, with either timing; also for the
  // opening sample (s < 0).
  static bool DecimatedStreamCarries(Instant s, std::int64_t producer_period, std::int64_t reader_period);
  // Every copy the run's producers publish, by topic, then reader period. Readers of a period
  // that Decimates reads the copy; the others read the full stream (so does a recorder: it runs
  // at least as fast as what it records).
  std::vector<DecimatedStream> DecimatedStreams() const;
  // Human-readable listing of the schedule (layers, periods, feedback edges).
  std::string Describe() const;

 private:
  TickBase ticks_ = TickBase::FromTick({1, 1});
  Instant end_ = 0;
  int layers_ = 0;
  std::vector<ScheduledFederate> feds_;
};

}  // namespace avfed::clock
