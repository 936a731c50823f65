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
  // Human-readable listing of the schedule (layers, periods, feedback edges).
  std::string Describe() const;

 private:
  TickBase ticks_ = TickBase::FromTick({1, 1});
  Instant end_ = 0;
  int layers_ = 0;
  std::vector<ScheduledFederate> feds_;
};

}  // namespace avfed::clock
