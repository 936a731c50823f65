// Sample statistics for the error-model tests.
#pragma once
#include <cmath>
#include <vector>

namespace avfed::testing {

struct Moments {
  double mean = 0, sigma = 0;
  std::size_t n = 0;
};

inline Moments MomentsOf(const std::vector<double>& x) {
  Moments m;
  m.n = x.size();
  double s = 0;
  for (double v : x) s += v;
  m.mean = s / static_cast<double>(m.n);
  double ss = 0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.sigma = std::sqrt(ss / static_cast<double>(m.n - 1));
  return m;
}

// 5-sigma sampling tolerances for the mean and the standard deviation of n Gaussian samples.
inline double MeanTol(double sigma, std::size_t n) { return 5.0 * sigma / std::sqrt(static_cast<double>(n)); }
inline double SigmaTol(double sigma, std::size_t n) { return 5.0 * sigma / std::sqrt(2.0 * static_cast<double>(n)); }

}  // namespace avfed::testing
