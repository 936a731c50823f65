// The fixed-wing airplane's data files (models/fixedwing/data/*.toml) and the airplane and
// autopilot federates' settings, read through fedkit::Config: every error names file:line:col and
// the key (a missing or misordered axis, a non-monotonic axis, values whose nesting does not match
// the axes, an unknown key, a malformed file).
#pragma once
#include <string>

#include "avfed/fedkit/scenario.hpp"
#include "avfed/models/fixedwing/airplane.hpp"
#include "avfed/models/fixedwing/autopilot.hpp"

namespace avfed::model_config {

// A whole data file's document (its root view); every key of it must be read.
models::fixedwing::Config ReadAirplaneData(const fedkit::Config& file);
models::fixedwing::Config LoadAirplaneFile(const std::string& path);
// The same for text in memory; `file_name` names it in errors.
models::fixedwing::Config ParseAirplaneText(const std::string& text, const std::string& file_name);

// Where and how the airplane federate starts (config `initial`).
struct AirplaneStart {
  double latitude_rad = 0, longitude_rad = 0;  // the field's reference point (the model's origin)
  double height_m = 300;                       // c.g. above the field (ignored on the ground)
  double airspeed_mps = 50;
  double heading_rad = 0;
  double flight_path_rad = 0;
  double flap_rad = 0;
  double gear_down = 0;
  bool on_ground = false;  // at rest on the field, engines at `throttle`, brakes `brake`
  double throttle = 0, brake = 0;
};
AirplaneStart ReadAirplaneStart(const fedkit::Config& initial);

// The autopilot federate's config: gains, segments, waypoints, takeoff, landing, stick gearing.
models::fixedwing::AutopilotConfig ReadAutopilotConfig(const fedkit::Config& c);

}  // namespace avfed::model_config
