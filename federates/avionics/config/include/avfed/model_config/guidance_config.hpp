// Guidance's config and the override scripts of the ATC and the pilot.
//
// [guidance]: enabled, rate_hz, model ("enroute" | "spiral_descent"), heading_mode ("track" |
// "crab"), max_bank_deg, acceleration_limit_mps2, climb_rate_mps, waypoint_descent_rates,
// altitude_capture_gain_per_s, climb_acceleration_mps2, climb_rate_limit_mps, altitude_gain_per_s, lookahead_m,
// max_intercept_deg, roll_rate_limit_deg_s, track_gain_per_s, heading_rate_limit_deg_s,
// accept_atc_overrides, accept_pilot_overrides; [[guidance.waypoints]]: latitude_deg,
// longitude_deg, altitude_m (Z, positive down), velocity_mps, descent_rate_mps (opt.), time_s
// (opt.); [guidance.spiral]: pad_latitude_deg, pad_longitude_deg, pad_altitude_m,
// centre_latitude_deg, centre_longitude_deg, airspeed_mps, radius_m, direction ("right" | "left"),
// descent_rate_mps, final_height_m, hover_height_m, final_descent_rate_mps, approach_gain_per_s,
// approach_deceleration_mps2.
// With waypoint_descent_rates, a waypoint's descent_rate_mps outside the STABDER table's
// descent-rate grid (the table at `stabder_table`, read only then) is clamped to it with a
// warning naming the key.
#pragma once
#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/guidance.hpp"

namespace avfed::model_config {

models::guidance::GuidanceConfig ReadGuidanceConfig(const fedkit::Config& c, const std::string& stabder_table = {});

// Array `key` of tables {start_s, end_s, groundspeed_mps?, track_deg?, altitude_m?, climb_rate_mps?}
// (e.g. [[commands]] of the ATC or [[guidance]] of the pilot); absent: no segments.
models::guidance::OverrideScript ReadOverrideScript(const fedkit::Config& c, const std::string& key);

}  // namespace avfed::model_config
