// Exact rational numbers for rates, periods and the base tick. No floating-point time anywhere.
#pragma once
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <string_view>

namespace avfed::clock {

struct Rational {
  std::int64_t num = 0;
  std::int64_t den = 1;

  static Rational Make(std::int64_t n, std::int64_t d);
  // Parses "32", "0.1", "2.5e1", "1/3". Decimal text is exact: "0.1" is 1/10.
  static Rational Parse(std::string_view text);
  // Nearest fraction with denominator <= max_den; throws when it is not within rel_tol of v
  // (a TOML float such as 0.1 is not exactly 1/10; its shortest decimal is).
  static Rational FromDouble(double v, std::int64_t max_den = 1'000'000, double rel_tol = 1e-14);

  double ToDouble() const { return static_cast<double>(num) / static_cast<double>(den); }
  std::string ToString() const;
  bool IsZero() const { return num == 0; }
  friend bool operator==(const Rational&, const Rational&) = default;
};

Rational operator*(const Rational& a, const Rational& b);
Rational operator/(const Rational& a, const Rational& b);
bool operator<(const Rational& a, const Rational& b);

// Checked helpers: overflow is an error, never a wrap.
std::int64_t CheckedMul(std::int64_t a, std::int64_t b);
std::int64_t Lcm(std::int64_t a, std::int64_t b);

}  // namespace avfed::clock
