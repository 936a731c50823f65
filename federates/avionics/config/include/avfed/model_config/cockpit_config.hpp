// The cockpit instruments' config: enabled, rate_hz, sea_level_density_kgpm3 (> 0),
// standard_atmosphere, altimeter_offset_m, compass_variation_deg.
#pragma once
#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/cockpit.hpp"

namespace avfed::model_config {

models::cockpit::CockpitConfig ReadCockpitConfig(const fedkit::Config& c);

}  // namespace avfed::model_config
