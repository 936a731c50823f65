// Logical time: an Instant is an integer count of one base tick chosen so that every declared
// rate has an exact integer period (like Trick's time tics, but derived instead of fixed).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "avfed/clock/rational.hpp"

namespace avfed::clock {

using Instant = std::int64_t;  // ticks since the start of the run

struct DeclaredRate {
  std::string federate;
  Rational rate;  // instants per second; 0 = off
};

class TickBase {
 public:
  // Chooses the largest tick that divides every period exactly. Throws std::invalid_argument
  // naming the federate whose rate cannot be represented (negative, or needing a tick below
  // kMinTickSeconds, or overflowing 64-bit tick counts over a run of max_duration).
  static TickBase Choose(const std::vector<DeclaredRate>& rates, const Rational& max_duration);
  static TickBase FromTick(Rational tick_seconds) { return TickBase(tick_seconds); }

  const Rational& tick() const { return tick_; }  // seconds per tick
  // Period in ticks of a rate; throws if the rate does not divide evenly.
  std::int64_t PeriodTicks(const Rational& rate) const;
  // Ticks for a duration in seconds; throws if it is not a whole number of ticks.
  std::int64_t TicksFor(const Rational& seconds) const;
  // Seconds of an instant, for printing and for the models' time argument (never accumulated).
  double Seconds(Instant t) const;
  // Nanoseconds of an instant, rounded to nearest (MCAP log time).
  std::int64_t Nanoseconds(Instant t) const;

  static constexpr double kMinTickSeconds = 1e-9;

 private:
  explicit TickBase(Rational tick) : tick_(tick) {}
  Rational tick_;
};

}  // namespace avfed::clock
