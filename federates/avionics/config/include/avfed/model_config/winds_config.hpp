// The winds' config: model (1 zero, 2 constant or shear, 3 with correlated winds and gusts),
// shear_heights_m, shear_speeds_mps, shear_directions_deg (same length, at most 4),
// sigma_speed_mps, sigma_direction_deg, sigma_vertical_mps, correlation_distance_speed_m,
// correlation_distance_direction_m, correlation_distance_vertical_m, gust_sigma_horizontal_mps,
// gust_sigma_vertical_mps (all optional). `seed` and `federate` key the random streams.
#pragma once
#include <cstdint>
#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/winds/winds.hpp"

namespace avfed::model_config {

models::winds::WindConfig ReadWindConfig(const fedkit::Config& c, std::uint64_t seed, const std::string& federate);

}  // namespace avfed::model_config
