#include "avfed/model_config/winds_config.hpp"

#include <stdexcept>

namespace avfed::model_config {

models::winds::WindConfig ReadWindConfig(const fedkit::Config& c, std::uint64_t seed, const std::string& federate) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  models::winds::WindConfig w;
  w.model = static_cast<int>(c.Integer("model", 1));
  if (w.model < 1 || w.model > 3)
    c.Fail("model", "must be 1 (zero), 2 (constant or shear) or 3 (with correlated winds and gusts)");
  const auto heights = c.Numbers("shear_heights_m", std::vector<double>{});
  const auto speeds = c.Numbers("shear_speeds_mps", std::vector<double>{});
  const auto dirs = c.Numbers("shear_directions_deg", std::vector<double>{});
  if (heights.size() != speeds.size() || heights.size() != dirs.size())
    c.Fail("shear_heights_m", "shear_heights_m, shear_speeds_mps and shear_directions_deg need the same length");
  if (heights.size() > 4) c.Fail("shear_heights_m", "at most 4 shear points (memo)");
  for (std::size_t i = 0; i < heights.size(); ++i) w.shear.push_back({heights[i], speeds[i], dirs[i] * kDeg});
  w.horizontal_speed = {c.Number("sigma_speed_mps", 0.0), c.Number("correlation_distance_speed_m", 533.4)};
  w.horizontal_direction = {c.Number("sigma_direction_deg", 0.0) * kDeg,
                            c.Number("correlation_distance_direction_m", 533.4)};
  w.vertical_speed = {c.Number("sigma_vertical_mps", 0.0), c.Number("correlation_distance_vertical_m", 152.4)};
  w.gust_sigma_horizontal = c.Number("gust_sigma_horizontal_mps", 0.0);
  w.gust_sigma_vertical = c.Number("gust_sigma_vertical_mps", 0.0);
  w.seed = seed;
  w.federate_name = federate;
  try {
    w.Validate();
  } catch (const std::invalid_argument& e) {
    c.Fail("", e.what());
  }
  return w;
}

}  // namespace avfed::model_config
