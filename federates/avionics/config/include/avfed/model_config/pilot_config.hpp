// The pilot's config: enabled, rate_hz, source ("none" | "script" | "joystick"),
// max_displacement_m[4]; [[script]]: start_s, end_s, mode ("add" | "override"), and any of
// longitudinal_m, collective_m, lateral_m, directional_m: a number (held) or [from, to] (linear
// ramp); [joystick]: device (required for the joystick source), axes[4] (ABS codes), throw_m[4],
// invert[4] (booleans), deadband, engaged.
#pragma once
#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/pilot.hpp"

namespace avfed::model_config {

models::pilot::PilotConfig ReadPilotConfig(const fedkit::Config& c);

}  // namespace avfed::model_config
