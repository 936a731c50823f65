#include "avfed/model_config/navigator_config.hpp"

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

using models::navigator::NavModel;

models::navigator::NavigatorConfig ReadNavigatorConfig(const fedkit::Config& c) {
  models::navigator::NavigatorConfig out;
  out.enabled = c.Bool("enabled", true);
  out.rate_hz = NonNegative(c, "rate_hz", 0.0);
  const std::string m = c.String("model", "perfect");
  if (m == "perfect") {
    out.model = NavModel::kPerfect;
  } else if (m == "seven_state") {
    out.model = NavModel::kSevenState;
  } else if (m == "nine_state") {
    out.model = NavModel::kNineState;
  } else {
    c.Fail("model", "unknown model '" + m + "' (expected \"perfect\", \"seven_state\" or \"nine_state\")");
  }
  out.earth_radius_m = NonNegative(c, "earth_radius_m", out.earth_radius_m);
  out.earth_rate_rad_s = NonNegative(c, "earth_rate_rad_s", out.earth_rate_rad_s);
  out.gravity_mps2 = NonNegative(c, "gravity_mps2", out.gravity_mps2);
  out.initial_tilt_rad = Channels<3>(c, "initial_tilt_rad", {}, false);
  out.initial_position_error = Channels<3>(c, "initial_position_error", {}, false);
  out.initial_rate_error = Channels<3>(c, "initial_rate_error", {}, false);
  CheckedBy(c, [&] { models::navigator::Validate(out, c.path()); });
  return out;
}

}  // namespace avfed::model_config
