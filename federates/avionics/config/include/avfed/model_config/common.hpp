// Shared by the model-config readers: TOML (through fedkit::Config, which names file:line:col and
// the full key in every error) into the models' plain config structs. The models never see TOML.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/sensor_errors.hpp"

namespace avfed::model_config {

// A number that must be >= 0.
double NonNegative(const fedkit::Config& c, const std::string& key, double fallback);

// A number (applied to every channel) or an array of exactly N numbers; absent: `fallback`.
void Channels(const fedkit::Config& c, const std::string& key, double* out, std::size_t n, bool non_negative);
template <std::size_t N>
std::array<double, N> Channels(const fedkit::Config& c, const std::string& key, std::array<double, N> fallback,
                               bool non_negative) {
  Channels(c, key, fallback.data(), N, non_negative);
  return fallback;
}

// "perfect" (default) or "error".
models::ErrorModel ErrorModelOf(const fedkit::Config& c);

// model, bias_sigma, noise_sigma and (when allow_scale) scale_sigma_pct; a scale key where it does
// not apply is an error naming it.
template <std::size_t N>
models::ChannelErrorConfig<N> ChannelErrors(const fedkit::Config& c, bool allow_scale,
                                            const std::string& no_scale_why) {
  models::ChannelErrorConfig<N> e;
  e.model = ErrorModelOf(c);
  e.bias_sigma = Channels<N>(c, "bias_sigma", {}, true);
  e.noise_sigma = Channels<N>(c, "noise_sigma", {}, true);
  if (allow_scale) {
    e.scale_sigma_pct = Channels<N>(c, "scale_sigma_pct", {}, true);
  } else if (c.Has("scale_sigma_pct")) {
    c.Fail("scale_sigma_pct", no_scale_why);
  }
  return e;
}

// Runs a model's own validation (which throws models::ConfigError "<path>.<key>: what" with
// path = c.path()) and rethrows it as a fedkit::ScenarioError at the key's place in the file.
void CheckedBy(const fedkit::Config& c, const std::function<void()>& validate);

// A data-file parameter (models/helicopter/data/ch47b.toml): `dotted` = "section.name", each entry
// a table { value, unit, confidence, source } (or a bare value).
double ParameterNumber(const fedkit::Config& file, const std::string& dotted);
std::vector<double> ParameterNumbers(const fedkit::Config& file, const std::string& dotted);

// 64-bit FNV-1a of a file's bytes (the parameter hash a STABDER table records).
std::uint64_t FileHash(const std::string& path);

// Another federate's config, read on a view of its own: what the reader claims never counts for
// that federate's unknown-key check. For a replayer standing in for it, the original's settings
// (kept by `avfed replay` under `original`). Throws naming `key` when `federate` is not in the run.
fedkit::Config ConfigOfFederate(const fedkit::Config& reader, const fedkit::Scenario& scenario,
                                const std::string& federate, const std::string& key);

}  // namespace avfed::model_config
