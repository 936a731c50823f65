// The navigation computer's config ([navigator] or a federate's config):
//   enabled (true), rate_hz (0), model = "perfect" (default) | "seven_state" | "nine_state",
//   earth_radius_m (6378163.1), earth_rate_rad_s (0), gravity_mps2 (9.80665),
//   initial_tilt_rad = [N, E, D], initial_position_error = [dL rad, dlambda rad, dZ m],
//   initial_rate_error = [dL' rad/s, dlambda' rad/s, dZ' m/s]   (defaults 0).
// Unknown models and negative radii/rates are errors naming the key.
#pragma once
#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/navigator.hpp"

namespace avfed::model_config {

models::navigator::NavigatorConfig ReadNavigatorConfig(const fedkit::Config& c);

}  // namespace avfed::model_config
