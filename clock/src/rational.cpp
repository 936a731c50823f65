#include "avfed/clock/rational.hpp"

#include <cmath>
#include <limits>

namespace avfed::clock {

// 128-bit intermediates keep products of 64-bit ticks exact (a GCC/Clang extension).
__extension__ using Int128 = __int128;

std::int64_t CheckedMul(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) throw std::overflow_error("integer overflow in logical-time arithmetic");
  return r;
}

std::int64_t Lcm(std::int64_t a, std::int64_t b) {
  if (a == 0 || b == 0) return 0;
  return CheckedMul(a / std::gcd(a, b), b);
}

Rational Rational::Make(std::int64_t n, std::int64_t d) {
  if (d == 0) throw std::invalid_argument("zero denominator");
  if (d < 0) {
    n = -n;
    d = -d;
  }
  const std::int64_t g = std::gcd(n < 0 ? -n : n, d);
  return g == 0 ? Rational{0, 1} : Rational{n / g, d / g};
}

Rational Rational::Parse(std::string_view text) {
  auto fail = [&] {
    return std::invalid_argument("'" + std::string(text) + "' is not a number (write 32, 0.1 or 1/3)");
  };
  if (text.empty()) throw fail();
  if (auto slash = text.find('/'); slash != std::string_view::npos) {
    const Rational a = Parse(text.substr(0, slash));
    const Rational b = Parse(text.substr(slash + 1));
    if (b.IsZero()) throw fail();
    return a / b;
  }
  bool negative = false;
  std::size_t i = 0;
  if (text[i] == '+' || text[i] == '-') negative = text[i++] == '-';
  std::int64_t mantissa = 0;
  int exponent = 0;
  bool digits = false, dot = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') {
      mantissa = CheckedMul(mantissa, 10) + (c - '0');
      if (dot) --exponent;
      digits = true;
    } else if (c == '.' && !dot) {
      dot = true;
    } else if (c == 'e' || c == 'E') {
      int e = 0;
      std::size_t j = i + 1;
      bool eneg = false;
      if (j < text.size() && (text[j] == '+' || text[j] == '-')) eneg = text[j++] == '-';
      if (j == text.size()) throw fail();
      for (; j < text.size(); ++j) {
        if (text[j] < '0' || text[j] > '9' || e > 30) throw fail();
        e = e * 10 + (text[j] - '0');
      }
      exponent += eneg ? -e : e;
      break;
    } else if (c == '_') {
      continue;
    } else {
      throw fail();
    }
  }
  if (!digits) throw fail();
  std::int64_t num = negative ? -mantissa : mantissa, den = 1;
  for (; exponent > 0; --exponent) num = CheckedMul(num, 10);
  for (; exponent < 0; ++exponent) den = CheckedMul(den, 10);
  return Make(num, den);
}

Rational Rational::FromDouble(double v, std::int64_t max_den, double rel_tol) {
  if (!std::isfinite(v)) throw std::invalid_argument("not a finite number");
  // Continued-fraction convergents (Khinchin, "Continued Fractions", 1964, ch. 1).
  std::int64_t h0 = 0, h1 = 1, k0 = 1, k1 = 0;
  double x = v;
  for (int it = 0; it < 64; ++it) {
    const double a = std::floor(x);
    if (std::fabs(a) > 9e15) break;
    const auto ai = static_cast<std::int64_t>(a);
    const std::int64_t h2 = CheckedMul(ai, h1) + h0, k2 = CheckedMul(ai, k1) + k0;
    if (k2 > max_den) break;
    h0 = h1;
    h1 = h2;
    k0 = k1;
    k1 = k2;
    const double approx = static_cast<double>(h1) / static_cast<double>(k1);
    if (std::fabs(approx - v) <= rel_tol * std::max(1.0, std::fabs(v))) return Make(h1, k1);
    const double frac = x - a;
    if (frac == 0) break;
    x = 1.0 / frac;
  }
  if (k1 != 0) {
    const double approx = static_cast<double>(h1) / static_cast<double>(k1);
    if (std::fabs(approx - v) <= rel_tol * std::max(1.0, std::fabs(v))) return Make(h1, k1);
  }
  throw std::invalid_argument("no exact fraction with denominator <= " + std::to_string(max_den));
}

std::string Rational::ToString() const {
  return den == 1 ? std::to_string(num) : std::to_string(num) + "/" + std::to_string(den);
}

Rational operator*(const Rational& a, const Rational& b) {
  const std::int64_t g1 = std::gcd(a.num, b.den), g2 = std::gcd(b.num, a.den);
  const std::int64_t n1 = g1 ? a.num / g1 : a.num, d2 = g1 ? b.den / g1 : b.den;
  const std::int64_t n2 = g2 ? b.num / g2 : b.num, d1 = g2 ? a.den / g2 : a.den;
  return Rational::Make(CheckedMul(n1, n2), CheckedMul(d1, d2));
}

Rational operator/(const Rational& a, const Rational& b) {
  if (b.num == 0) throw std::invalid_argument("division by zero");
  return a * Rational::Make(b.den, b.num);
}

bool operator<(const Rational& a, const Rational& b) {
  return static_cast<Int128>(a.num) * b.den < static_cast<Int128>(b.num) * a.den;
}

}  // namespace avfed::clock
