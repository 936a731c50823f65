// Sensor error scheme shared by the IMU, onboard-sensor and navaid models.
//
// NASA TM X-3491, "Inertial Measuring Unit (IMU) Modules", eq. (1): every error term is
// E = sigma * N with N a standard normal deviate; bias errors are drawn once before the run,
// random errors at every call; gyro scale factors S = 0.01 * sigma_S * N + 1 (eq. (2)) with
// sigma_S in percent. A measurement is y = S * x + bias + noise. A zero sigma leaves its term out
// entirely, so an all-zero error model returns its input bit for bit (also for -0.0).
//
// Random draws are counter based (avfed::base::RandomStream): the bias and scale of channel c
// are draw c of the streams "<source>.bias" and "<source>.scale"; the noise of channel c at call
// k (k = 0, 1, ... counted in the State) is draw k of "<source>.noise.<channel>". Results are a
// pure function of (seed, federate, source, channel, k), never of call order between federates.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "avfed/base/random.hpp"

namespace avfed::models {

// Thrown for any bad configuration; the message starts with the scenario key, e.g.
// "imu.rate_gyro.bias_sigma: must be >= 0 (got -1)".
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// "<path>.<key>" (either may be empty), the key a validation error names.
inline std::string ConfigKey(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  if (key.empty()) return std::string(path);
  return std::string(path) + "." + std::string(key);
}
// Throws ConfigError "<path>.<key>: <what>".
[[noreturn]] inline void ConfigFail(std::string_view path, std::string_view key, std::string_view what) {
  throw ConfigError(ConfigKey(path, key) + ": " + std::string(what));
}

// Which run and federate the random streams belong to (set by the federate wrapper).
struct RandomContext {
  std::uint64_t seed = 0;
  std::string federate = "";
};

enum class ErrorModel { kPerfect, kError };

// Wraps an angle to (-pi, pi]; returns x itself (same bits) when it is already in range.
inline double WrapPi(double x) {
  if (x > -std::numbers::pi && x <= std::numbers::pi) return x;
  double y = std::remainder(x, 2.0 * std::numbers::pi);
  if (y <= -std::numbers::pi) y += 2.0 * std::numbers::pi;
  return y;
}

template <std::size_t N>
struct ChannelErrorConfig {
  ErrorModel model = ErrorModel::kPerfect;
  std::array<double, N> bias_sigma{};       // SI units of the channel
  std::array<double, N> noise_sigma{};      // SI units of the channel
  std::array<double, N> scale_sigma_pct{};  // percent (S = 1 + 0.01 sigma_S N)
};

template <std::size_t N>
struct ChannelErrorState {
  std::uint64_t step = 0;  // calls made so far: the noise draw index
  std::array<double, N> bias{};
  std::array<double, N> scale{};
};

template <std::size_t N>
class ChannelErrors {
 public:
  // channel_names name the noise streams; wrap[c] wraps channel c to (-pi, pi] after an error.
  ChannelErrors(const ChannelErrorConfig<N>& cfg, const RandomContext& rc, std::string_view source,
                const std::array<std::string_view, N>& channel_names, std::array<bool, N> wrap = {})
      : cfg_(cfg),
        wrap_(wrap),
        bias_(rc.seed, rc.federate, std::string(source) + ".bias"),
        scale_(rc.seed, rc.federate, std::string(source) + ".scale"),
        noise_{MakeNoise(rc, source, channel_names, std::make_index_sequence<N>{})} {}

  const ChannelErrorConfig<N>& config() const { return cfg_; }

  // Draws the biases and scale factors once, before the run.
  ChannelErrorState<N> InitialState() const {
    ChannelErrorState<N> s;
    for (std::size_t c = 0; c < N; ++c) {
      s.bias[c] = Active(cfg_.bias_sigma[c]) ? cfg_.bias_sigma[c] * bias_.Gaussian(c) : 0.0;
      s.scale[c] = Active(cfg_.scale_sigma_pct[c]) ? 1.0 + 0.01 * cfg_.scale_sigma_pct[c] * scale_.Gaussian(c) : 1.0;
    }
    return s;
  }

  // y = S x + b + sigma N(step); advances the step count.
  std::array<double, N> Apply(const std::array<double, N>& x, ChannelErrorState<N>& s) const {
    std::array<double, N> y = x;
    if (cfg_.model == ErrorModel::kError) {
      for (std::size_t c = 0; c < N; ++c) {
        bool touched = false;
        if (Active(cfg_.scale_sigma_pct[c])) {
          y[c] = s.scale[c] * y[c];
          touched = true;
        }
        if (Active(cfg_.bias_sigma[c])) {
          y[c] = y[c] + s.bias[c];
          touched = true;
        }
        if (Active(cfg_.noise_sigma[c])) {
          y[c] = y[c] + cfg_.noise_sigma[c] * noise_[c].Gaussian(s.step);
          touched = true;
        }
        if (touched && wrap_[c]) y[c] = WrapPi(y[c]);
      }
    }
    ++s.step;
    return y;
  }

 private:
  bool Active(double sigma) const { return cfg_.model == ErrorModel::kError && sigma != 0.0; }
  template <std::size_t... I>
  static std::array<base::RandomStream, N> MakeNoise(const RandomContext& rc, std::string_view source,
                                                     const std::array<std::string_view, N>& names,
                                                     std::index_sequence<I...>) {
    return {base::RandomStream(rc.seed, rc.federate, std::string(source) + ".noise." + std::string(names[I]))...};
  }

  ChannelErrorConfig<N> cfg_;
  std::array<bool, N> wrap_;
  base::RandomStream bias_;
  base::RandomStream scale_;
  std::array<base::RandomStream, N> noise_;
};

}  // namespace avfed::models
