#include "avfed/model_config/cockpit_config.hpp"

#include <numbers>

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

models::cockpit::CockpitConfig ReadCockpitConfig(const fedkit::Config& c) {
  models::cockpit::CockpitConfig out;
  out.enabled = c.Bool("enabled", out.enabled);
  out.rate_hz = NonNegative(c, "rate_hz", out.rate_hz);
  out.sea_level_density_kgpm3 = c.Number("sea_level_density_kgpm3", out.sea_level_density_kgpm3);
  if (!(out.sea_level_density_kgpm3 > 0.0)) c.Fail("sea_level_density_kgpm3", "must be > 0");
  out.standard_atmosphere = c.Bool("standard_atmosphere", out.standard_atmosphere);
  out.altimeter_offset_m = c.Number("altimeter_offset_m", 0.0);
  out.compass_variation_rad = c.Number("compass_variation_deg", 0.0) * std::numbers::pi / 180.0;
  return out;
}

}  // namespace avfed::model_config
