// Helicopter and winds federates.
#pragma once
#include <optional>

#include "avfed/fedkit/core.hpp"
#include "avfed/helicopter.hpp"
#include "avfed/loop.hpp"
#include "avfed/models/helicopter/helicopter.hpp"
#include "avfed/models/winds/winds.hpp"
#include "avfed/winds.hpp"

namespace avfed::avionics {

// Inputs: control_sticks and guidance (previous instant: the feedback edges), wind (same
// instant). Output: helicopter. Config: parameters, table (paths), coupled, table_method,
// guidance (the federate whose first waypoint starts the flight), and [initial] (the three sets
// of initial errors, or an explicit position and velocity; memo eqs. 26-27).
class Helicopter : public fedkit::Core {
 public:
  explicit Helicopter(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  std::string name_;
  models::helicopter::HelicopterModel model_;
  models::helicopter::InitialConditions initial_;
  models::helicopter::HelicopterState state_;
  fedkit::Input<msg::StickCommand> sticks_;
  fedkit::Input<msg::GuidanceCommand> guidance_;
  fedkit::Input<msg::WindOutput> wind_;
  fedkit::Output<msg::HelicopterOutput> out_;
};

// Input: helicopter (previous instant: altitude and groundspeed). Output: wind. Config: model
// (1 zero, 2 constant/shear, 3 correlated + gusts), shear_* arrays, sigma_*, correlation_distance_*,
// gust_sigma_*, initial_altitude_down_m (used before the first helicopter sample).
class Winds : public fedkit::Core {
 public:
  explicit Winds(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  fedkit::Input<msg::HelicopterOutput> heli_;
  fedkit::Output<msg::WindOutput> out_;
  std::optional<models::winds::WindModel> model_;
  models::winds::WindState state_;
  int model_id_ = 1;
  double initial_altitude_down_m_;
};

}  // namespace avfed::avionics
