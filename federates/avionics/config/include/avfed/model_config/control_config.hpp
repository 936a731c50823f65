// The control computer's config: enabled, rate_hz (> 0), model ("velocity"), table (the STABDER
// table file, relative to the scenario; default `default_table`), coupled, max_velocity_error_mps[3],
// max_rate_radps[3], max_attitude_rad[3], max_integral_m[3], max_stick_m[4], stick_limit_m[4]
// (each a number or an array, >= 0), inertia_kgm2 = [ixx, iyy, izz, ixz].
#pragma once
#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/control.hpp"

namespace avfed::model_config {

models::control::ControlConfig ReadControlConfig(const fedkit::Config& c, const std::string& default_table);

}  // namespace avfed::model_config
