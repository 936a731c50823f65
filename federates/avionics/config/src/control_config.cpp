#include "avfed/model_config/control_config.hpp"

#include "avfed/model_config/common.hpp"
#include "avfed/model_config/helicopter_config.hpp"

namespace avfed::model_config {

models::control::ControlConfig ReadControlConfig(const fedkit::Config& c, const std::string& default_table) {
  models::control::ControlConfig out;
  out.enabled = c.Bool("enabled", out.enabled);
  out.rate_hz = c.Number("rate_hz", out.rate_hz);
  if (!(out.rate_hz > 0.0)) c.Fail("rate_hz", "must be > 0 (the gains are designed at this rate)");
  const std::string model = c.String("model", "velocity");
  if (model != "velocity") c.Fail("model", "unknown model \"" + model + "\" (velocity)");
  const std::string table = c.Path("table", default_table);
  if (table.empty()) c.Fail("table", "the STABDER table path is required");
  try {
    out.table = std::make_shared<const models::helicopter::StabderTable>(ReadStabderTable(table));
  } catch (const std::exception& e) {
    c.Fail("table", "cannot load " + table + ": " + e.what());
  }
  out.coupled = c.Bool("coupled", out.coupled);
  out.max_velocity_error_mps = Channels<3>(c, "max_velocity_error_mps", out.max_velocity_error_mps, true);
  out.max_rate_radps = Channels<3>(c, "max_rate_radps", out.max_rate_radps, true);
  out.max_attitude_rad = Channels<3>(c, "max_attitude_rad", out.max_attitude_rad, true);
  out.max_integral_m = Channels<3>(c, "max_integral_m", out.max_integral_m, true);
  out.max_stick_m = Channels<4>(c, "max_stick_m", out.max_stick_m, true);
  out.stick_limit_m = Channels<4>(c, "stick_limit_m", out.stick_limit_m, true);
  std::array<double, 4> inertia{out.inertia.ixx, out.inertia.iyy, out.inertia.izz, out.inertia.ixz};
  inertia = Channels<4>(c, "inertia_kgm2", inertia, false);
  out.inertia = {inertia[0], inertia[1], inertia[2], inertia[3]};
  return out;
}

}  // namespace avfed::model_config
