// Coefficient tables of one to five variables, looked up by multilinear interpolation: the
// "point by point method of data representation" of Whirlwind Report R-64 (eqs. 26-48).
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace avfed::models::fixedwing {

// A table that cannot be used: names the table (and the axis) at fault.
class TableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// values are row-major: the last axis varies fastest. An empty table (no axes filled) is "absent".
template <std::size_t N>
struct Table {
  static_assert(N >= 1 && N <= 5, "R-64 functions have one to five variables");
  static constexpr std::size_t kDimensions = N;
  std::array<std::vector<double>, N> axes;
  std::vector<double> values;

  bool Present() const { return !values.empty(); }

  // Throws TableError naming `name` for an empty axis, a non-increasing axis, a value count that is
  // not the product of the axis lengths, or a non-finite number.
  void Validate(const std::string& name) const {
    std::size_t count = 1;
    for (std::size_t d = 0; d < N; ++d) {
      const auto& a = axes[d];
      if (a.empty()) throw TableError(name + ": axis " + std::to_string(d + 1) + " has no points");
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (!std::isfinite(a[i]))
          throw TableError(name + ": axis " + std::to_string(d + 1) + " point " + std::to_string(i + 1) +
                           " is not finite");
        if (i > 0 && !(a[i] > a[i - 1]))
          throw TableError(name + ": axis " + std::to_string(d + 1) + " is not strictly increasing at point " +
                           std::to_string(i + 1));
      }
      count *= a.size();
    }
    if (values.size() != count)
      throw TableError(name + ": " + std::to_string(values.size()) + " values for " + std::to_string(count) +
                       " grid points");
    for (double v : values)
      if (!std::isfinite(v)) throw TableError(name + ": a value is not finite");
  }

  // Multilinear interpolation. A coordinate outside its axis is clamped to the end point (no
  // extrapolation: the data say nothing there) and `clamped` is set; an axis of one point is constant.
  double Lookup(const std::array<double, N>& x, bool& clamped) const {
    std::array<std::size_t, N> lo{};
    std::array<double, N> frac{};
    for (std::size_t d = 0; d < N; ++d) {
      const auto& a = axes[d];
      const std::size_t n = a.size();
      if (n == 1) {  // a one-point axis is constant by design
        lo[d] = 0;
        frac[d] = 0;
        continue;
      }
      double v = x[d];
      if (!(v >= a.front())) {
        v = a.front();
        clamped = true;
      }  // also catches NaN: lands on the end
      else if (v > a.back()) {
        v = a.back();
        clamped = true;
      }
      // Binary search for the interval [a[i], a[i+1]] holding v.
      std::size_t i = 0, j = n - 1;
      while (j - i > 1) {
        const std::size_t m = (i + j) / 2;
        if (a[m] <= v)
          i = m;
        else
          j = m;
      }
      lo[d] = i;
      frac[d] = (v - a[i]) / (a[i + 1] - a[i]);
    }
    std::array<std::size_t, N> stride{};
    stride[N - 1] = 1;
    for (std::size_t d = N - 1; d > 0; --d) stride[d - 1] = stride[d] * axes[d].size();
    double sum = 0;
    for (std::size_t corner = 0; corner < (std::size_t{1} << N); ++corner) {
      double w = 1;
      std::size_t index = 0;
      for (std::size_t d = 0; d < N; ++d) {
        const bool up = (corner >> d) & 1u;
        if (up && axes[d].size() == 1) {
          w = 0;
          break;
        }
        w *= up ? frac[d] : 1 - frac[d];
        index += (lo[d] + (up ? 1 : 0)) * stride[d];
      }
      if (w != 0) sum += w * values[index];
    }
    return sum;
  }
};

using Table1D = Table<1>;
using Table2D = Table<2>;
using Table3D = Table<3>;
using Table4D = Table<4>;
using Table5D = Table<5>;

}  // namespace avfed::models::fixedwing
