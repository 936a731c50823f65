// Counter-based random streams (Philox4x32-10: Salmon, Moraes, Dror, Shaw, "Parallel random
// numbers: as easy as 1, 2, 3", SC'11). A draw is a pure function of (run seed, federate,
// stream, index): results never depend on call order, thread timing or the standard library.
// Gaussian deviates use our own inverse normal CDF (Wichura, "Algorithm AS 241", Applied
// Statistics 37(3), 1988, PPND16: relative accuracy about 1e-16), which needs only log and sqrt.
#pragma once
#include <array>
#include <cstdint>
#include <string_view>

namespace avfed::base {

// 64-bit FNV-1a of a name: stable stream keys from federate and error-source names.
constexpr std::uint64_t StableHash(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

// One Philox4x32-10 block: counter (4 x 32 bit) and key (2 x 32 bit) -> 4 x 32 random bits.
std::array<std::uint32_t, 4> Philox4x32(std::array<std::uint32_t, 4> counter, std::array<std::uint32_t, 2> key);

// Inverse of the standard normal CDF for p in (0, 1) (AS 241 PPND16).
double InverseNormalCdf(double p);

class RandomStream {
 public:
  RandomStream(std::uint64_t run_seed, std::string_view federate, std::string_view stream)
      : RandomStream(run_seed, StableHash(federate) ^ (StableHash(stream) * 0x9E3779B97F4A7C15ull)) {}
  RandomStream(std::uint64_t run_seed, std::uint64_t stream_key) : seed_(run_seed), stream_(stream_key) {}

  // Uniform in the open interval (0, 1), 53 random bits, for draw `index`.
  double Uniform(std::uint64_t index) const;
  // Standard normal deviate N(0, 1) for draw `index`.
  double Gaussian(std::uint64_t index) const { return InverseNormalCdf(Uniform(index)); }
  // The raw 64 bits of draw `index`.
  std::uint64_t Bits(std::uint64_t index) const;

 private:
  std::uint64_t seed_;
  std::uint64_t stream_;
};

}  // namespace avfed::base
