// The fixed-wing airplane (models/fixedwing, Whirlwind Report R-64) and its automatic pilot as
// federates. The airplane publishes the vehicle interface (avfed::HelicopterOutput on the vehicle
// topic, "helicopter" by default: docs/vehicle-interface.md), so winds, IMU, sensors, navaids,
// navigator, estimator, cockpit, recorder and printer run unchanged with it in the helicopter's
// place; plus its own status and its control feel.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "avfed/fedkit/core.hpp"
#include "avfed/fixedwing.hpp"
#include "avfed/helicopter.hpp"
#include "avfed/loop.hpp"
#include "avfed/model_config/fixedwing_config.hpp"
#include "avfed/models/fixedwing/airplane.hpp"
#include "avfed/models/fixedwing/autopilot.hpp"
#include "avfed/winds.hpp"

namespace avfed::avionics {

// Kind "fixedwing". Config: `airplane` (an installed coefficient set, default "dc3_class") or
// `data` (a data file, relative to the scenario), `initial` (where and how it starts:
// model_config::AirplaneStart). Inputs: surface_commands (previous instant: the feedback edge),
// wind (same instant). Outputs: helicopter (the vehicle interface), airplane (AirplaneStatus),
// control_feel (ControlFeel). Finish reports the stalls and the clamped table lookups.
class FixedWing : public fedkit::Core {
 public:
  explicit FixedWing(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;
  void Finish() override;

 private:
  std::string name_;
  models::fixedwing::AirplaneModel model_;
  model_config::AirplaneStart start_;
  models::fixedwing::State state_;
  models::fixedwing::Inputs held_;  // the controls held over the next frame
  models::fixedwing::State trim_;   // the initial (trim or parked) state, the interface's "trim"
  models::fixedwing::Inputs trim_inputs_;
  double max_height_m_ = -1e300, min_height_m_ = 1e300, min_airspeed_mps_ = 1e300, max_alpha_rad_ = -1e300;
  double stall_warning_s_ = 0;
  double liftoff_time_s_ = -1, liftoff_distance_m_ = 0, touchdown_time_s_ = -1, final_groundspeed_mps_ = 0;
  int touchdowns_ = 0;
  bool was_on_ground_ = false;
  bool warned_clamp_ = false;
  fedkit::Input<msg::SurfaceCommand> command_;
  fedkit::Input<msg::WindOutput> wind_;
  fedkit::Output<msg::HelicopterOutput> vehicle_;
  fedkit::Output<msg::AirplaneStatus> status_;
  fedkit::Output<msg::ControlFeel> feel_;
};

// Kind "fixedwing_autopilot": in place of guidance + control for the airplane.
// Config: model_config::ReadAutopilotConfig (mode and targets, or [[segments]]; waypoints;
// takeoff; landing; gains; stick). Inputs (same instant): helicopter (the vehicle interface),
// airplane (status: ground contact and the held controls), pilot_sticks (optional: a pilot's
// stick adds to or overrides the automatic commands). Output: surface_commands.
class FixedWingAutopilot : public fedkit::Core {
 public:
  explicit FixedWingAutopilot(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;
  void Finish() override;  // reports the waypoints reached and when

 private:
  std::string name_;
  std::vector<double> waypoint_times_s_;  // when each waypoint was reached
  std::optional<models::fixedwing::Autopilot> model_;
  models::fixedwing::AutopilotState state_;
  double field_height_m_ = 0;
  fedkit::Input<msg::HelicopterOutput> vehicle_;
  fedkit::Input<msg::AirplaneStatus> status_;
  fedkit::Input<msg::PilotStick> pilot_;
  fedkit::Output<msg::SurfaceCommand> out_;
};

}  // namespace avfed::avionics
