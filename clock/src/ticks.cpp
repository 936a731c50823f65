#include "avfed/clock/ticks.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace avfed::clock {

// 128-bit intermediates keep products of 64-bit ticks exact (a GCC/Clang extension).
__extension__ using Int128 = __int128;

TickBase TickBase::Choose(const std::vector<DeclaredRate>& rates, const Rational& max_duration) {
  // Period of rate p/q is q/p seconds. The gcd of fractions a_i/b_i is gcd(a_i)/lcm(b_i).
  std::int64_t g = 0, l = 1;
  for (const auto& r : rates) {
    if (r.rate.num < 0)
      throw std::invalid_argument("federate '" + r.federate + "': rate " + r.rate.ToString() + " is negative");
    if (r.rate.IsZero()) continue;
    try {
      g = std::gcd(g, r.rate.den);
      l = Lcm(l, r.rate.num);
      const Rational tick = Rational::Make(g, l);
      if (tick.ToDouble() < kMinTickSeconds)
        throw std::invalid_argument("the base tick would be " + tick.ToString() + " s, below 1 ns");
      // Every instant of the run must fit in 64 bits with room to spare.
      (void)CheckedMul(CheckedMul(max_duration.num, l), 4);
    } catch (const std::exception& e) {
      throw std::invalid_argument("federate '" + r.federate + "': rate " + r.rate.ToString() +
                                  "/s cannot share an integer base tick with the other rates (" + e.what() + ")");
    }
  }
  if (g == 0) return TickBase(Rational{1, 1});
  return TickBase(Rational::Make(g, l));
}

std::int64_t TickBase::PeriodTicks(const Rational& rate) const {
  if (rate.IsZero()) return 0;
  const Rational p = Rational::Make(1, 1) / (rate * tick_);
  if (p.den != 1)
    throw std::invalid_argument("rate " + rate.ToString() + " has no integer period in ticks of " + tick_.ToString() +
                                " s");
  return p.num;
}

std::int64_t TickBase::TicksFor(const Rational& seconds) const {
  const Rational t = seconds / tick_;
  if (t.den != 1)
    throw std::invalid_argument(seconds.ToString() + " s is not a whole number of ticks of " + tick_.ToString() + " s");
  return t.num;
}

double TickBase::Seconds(Instant t) const {
  return static_cast<double>(static_cast<Int128>(t) * tick_.num) / static_cast<double>(tick_.den);
}

std::int64_t TickBase::Nanoseconds(Instant t) const {
  const Int128 n = static_cast<Int128>(t) * tick_.num * 1'000'000'000;
  return static_cast<std::int64_t>((n + tick_.den / 2) / tick_.den);
}

}  // namespace avfed::clock
