// Reads an airplane data file (models/fixedwing/data/*.toml) into the pure model's Config.
// Every error names the file and the key: a missing or misordered axis, a non-monotonic axis,
// values whose shape does not match the axes, an unknown key, a malformed file.
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

#include "avfed/models/fixedwing/airplane.hpp"

namespace avfed::fixedwing_data {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

models::fixedwing::Config LoadAirplane(const std::string& path);
// `name` stands for the file in messages.
models::fixedwing::Config ParseAirplane(std::string_view text, const std::string& name);

}  // namespace avfed::fixedwing_data
