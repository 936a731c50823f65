// TOML helpers for model configurations (toml++). Every error names the full scenario key.
#pragma once
#include <toml++/toml.h>

#include <array>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>

#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::cfg {

[[noreturn]] void Fail(std::string_view path, std::string_view key, std::string_view msg);
std::string Join(std::string_view path, std::string_view key);

// Throws for any key of `t` not in `known`.
void RejectUnknownKeys(const toml::table& t, std::string_view path, std::initializer_list<std::string_view> known);

double GetDouble(const toml::table& t, std::string_view path, std::string_view key, double def);
// As GetDouble, and throws when the value is negative.
double GetNonNegative(const toml::table& t, std::string_view path, std::string_view key, double def);
bool GetBool(const toml::table& t, std::string_view path, std::string_view key, bool def);
std::string GetString(const toml::table& t, std::string_view path, std::string_view key, std::string_view def);

// A number (applied to every channel) or an array of exactly N numbers; `non_negative` checks >= 0.
void GetVector(const toml::table& t, std::string_view path, std::string_view key, double* out, std::size_t n,
               bool non_negative);
template <std::size_t N>
std::array<double, N> GetVector(const toml::table& t, std::string_view path, std::string_view key,
                                std::array<double, N> def, bool non_negative) {
  GetVector(t, path, key, def.data(), N, non_negative);
  return def;
}

// "perfect" or "error".
ErrorModel GetErrorModel(const toml::table& t, std::string_view path);

// model, bias_sigma, noise_sigma and (when allow_scale) scale_sigma_pct.
template <std::size_t N>
ChannelErrorConfig<N> GetChannelErrors(const toml::table& t, std::string_view path, bool allow_scale) {
  ChannelErrorConfig<N> c;
  c.model = GetErrorModel(t, path);
  c.bias_sigma = GetVector<N>(t, path, "bias_sigma", {}, true);
  c.noise_sigma = GetVector<N>(t, path, "noise_sigma", {}, true);
  if (allow_scale) c.scale_sigma_pct = GetVector<N>(t, path, "scale_sigma_pct", {}, true);
  return c;
}

// A sub-table, or an empty table when absent; throws when the key holds something else.
const toml::table& SubTable(const toml::table& t, std::string_view path, std::string_view key);

}  // namespace avfed::models::cfg
