#include "avfed/models/navigator_toml.hpp"

#include "avfed/models/toml_config.hpp"

namespace avfed::models::navigator {

NavigatorConfig LoadNavigatorConfig(const toml::table& t, std::string_view path) {
  cfg::RejectUnknownKeys(t, path, {"enabled", "rate_hz", "model", "earth_radius_m", "earth_rate_rad_s", "gravity_mps2",
                                   "initial_tilt_rad", "initial_position_error", "initial_rate_error"});
  NavigatorConfig c;
  c.enabled = cfg::GetBool(t, path, "enabled", true);
  c.rate_hz = cfg::GetNonNegative(t, path, "rate_hz", 0.0);
  const std::string m = cfg::GetString(t, path, "model", "perfect");
  if (m == "perfect") {
    c.model = NavModel::kPerfect;
  } else if (m == "seven_state") {
    c.model = NavModel::kSevenState;
  } else if (m == "nine_state") {
    c.model = NavModel::kNineState;
  } else {
    cfg::Fail(path, "model", "unknown model '" + m + "' (expected \"perfect\", \"seven_state\" or \"nine_state\")");
  }
  c.earth_radius_m = cfg::GetNonNegative(t, path, "earth_radius_m", c.earth_radius_m);
  c.earth_rate_rad_s = cfg::GetNonNegative(t, path, "earth_rate_rad_s", c.earth_rate_rad_s);
  c.gravity_mps2 = cfg::GetNonNegative(t, path, "gravity_mps2", c.gravity_mps2);
  c.initial_tilt_rad = cfg::GetVector<3>(t, path, "initial_tilt_rad", {}, false);
  c.initial_position_error = cfg::GetVector<3>(t, path, "initial_position_error", {}, false);
  c.initial_rate_error = cfg::GetVector<3>(t, path, "initial_rate_error", {}, false);
  Validate(c, path);
  return c;
}

}  // namespace avfed::models::navigator
