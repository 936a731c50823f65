// Scenario loading for the navigation computer. Table keys ([navigator]):
//   enabled (true), rate_hz (0), model = "perfect" (default) | "seven_state" | "nine_state",
//   earth_radius_m (6378163.1), earth_rate_rad_s (0), gravity_mps2 (9.80665),
//   initial_tilt_rad = [N, E, D], initial_position_error = [dL rad, dlambda rad, dZ m],
//   initial_rate_error = [dL' rad/s, dlambda' rad/s, dZ' m/s]   (defaults 0).
// Unknown keys or models and negative radii/rates throw ConfigError naming the key.
#pragma once
#include <toml++/toml.h>

#include <string_view>

#include "avfed/models/navigator.hpp"

namespace avfed::models::navigator {

NavigatorConfig LoadNavigatorConfig(const toml::table& t, std::string_view path);

}  // namespace avfed::models::navigator
