// Memo-style print lines (NASA TM X-3491 "Print and plot") for the loop models:
// one labelled line per module per print instant, SI or US customary units (ft, ft/s, deg, in),
// plus the trajectory section of the initialization listing. Plain text, no I/O.
#pragma once
#include <string>

#include "avfed/models/cockpit.hpp"
#include "avfed/models/control.hpp"
#include "avfed/models/estimator.hpp"
#include "avfed/models/guidance.hpp"
#include "avfed/models/pilot.hpp"

namespace avfed::models::print {

enum class Units { kSI, kUS };

std::string Guidance(const guidance::GuidanceOutput& o, double time_s, Units u);
std::string Controller(const control::ControlOutput& o, double time_s, Units u);
std::string Estimator(const estimator::EstimatorOutput& o, double time_s, Units u);
std::string Pilot(const pilot::PilotOutput& o, double time_s, Units u);
std::string Cockpit(const cockpit::CockpitOutput& o, double time_s, Units u);
// Initialization listing, trajectory section: model pair, limits, waypoints, spiral data.
std::string Trajectory(const guidance::GuidanceConfig& c, Units u);

}  // namespace avfed::models::print
