// Estimator, guidance, control computer, pilot, ATC and cockpit instruments federates:
// thin wrappers around the models of models/{estimator,guidance,control,pilot,cockpit}.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "avfed/fedkit/core.hpp"
#include "avfed/helicopter.hpp"
#include "avfed/fixedwing.hpp"
#include "avfed/imu.hpp"
#include "avfed/loop.hpp"
#include "avfed/models/cockpit.hpp"
#include "avfed/models/control.hpp"
#include "avfed/models/estimator.hpp"
#include "avfed/models/guidance.hpp"
#include "avfed/avionics/joystick.hpp"
#include "avfed/models/pilot.hpp"
#include "avfed/navaid.hpp"
#include "avfed/navigator.hpp"
#include "avfed/sensors.hpp"
#include "avfed/winds.hpp"

namespace avfed::avionics {

// Config: the model's [estimator] keys, plus `navigator` (the navigator federate whose config the
// filter's error model uses, default "navigator") and `navaids` (navaid federates it fuses, in
// order). Inputs (same instant): helicopter, wind, navigator, imu_attitude, imu_rate_gyro,
// imu_linear_accelerometer, air_data and each navaid's topic. Output: estimator.
class Estimator : public fedkit::Core {
 public:
  explicit Estimator(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  struct NavaidInput {
    std::string kind;
    std::optional<fedkit::Input<msg::DmeRanges>> dme;
    std::optional<fedkit::Input<msg::MlsAngles>> mls;
    std::optional<fedkit::Input<msg::RangeDifference>> rd;
  };
  std::optional<models::estimator::Estimator> model_;
  models::estimator::EstimatorState state_;
  fedkit::Input<msg::HelicopterOutput> truth_;
  fedkit::Input<msg::WindOutput> wind_;
  fedkit::Input<msg::NavigatorSolution> nav_;
  fedkit::Input<msg::ImuAttitude> attitude_;
  fedkit::Input<msg::ImuBodyRate> rates_;
  fedkit::Input<msg::ImuSpecificForce> force_;
  fedkit::Input<msg::AirData> air_;
  // Previous instant (guidance reads this estimator in the same instant): the nominal position
  // the Kalman filter linearizes about with linearize = "nominal".
  fedkit::Input<msg::GuidanceCommand> guidance_;
  std::vector<NavaidInput> navaids_;
  fedkit::Output<msg::EstimatorOutput> out_;
};

// Config: the model's [guidance] keys (waypoints, spiral, limits, accept_*_overrides). Inputs:
// estimator, imu_attitude, atc_override, pilot_override. Output: guidance.
class Guidance : public fedkit::Core {
 public:
  explicit Guidance(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  std::optional<models::guidance::Guidance> model_;
  models::guidance::GuidanceState state_;
  fedkit::Input<msg::EstimatorOutput> estimate_;
  fedkit::Input<msg::ImuAttitude> attitude_;
  fedkit::Input<msg::HelicopterOutput> truth_;  // attitude when no IMU attitude module runs
  fedkit::Input<msg::GuidanceOverride> atc_, pilot_;
  fedkit::Output<msg::GuidanceCommand> out_;
};

// Config: the model's [control] keys (`table` defaults to the helicopter's STABDER table).
// Inputs: guidance, imu_attitude, imu_rate_gyro, pilot_sticks. Output: control_sticks.
class Control : public fedkit::Core {
 public:
  explicit Control(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  std::optional<models::control::ControlComputer> model_;
  models::control::ControlState state_;
  fedkit::Input<msg::GuidanceCommand> guidance_;
  fedkit::Input<msg::ImuAttitude> attitude_;
  fedkit::Input<msg::ImuBodyRate> rates_;
  fedkit::Input<msg::HelicopterOutput> truth_;  // attitude and rates when no IMU module runs
  fedkit::Input<msg::PilotStick> pilot_;
  fedkit::Output<msg::StickCommand> out_;
};

// Config: the model's [pilot] keys (source = "script" | "joystick", [[script]], [joystick]) and
// [[guidance]] override segments. A joystick makes the run real-time only; its device is opened
// in Start (a path that cannot be opened is an error naming it then). Outputs: pilot_sticks,
// pilot_override. Input (previous instant, optional): control_feel (`feel_topic`), the airplane's
// stick, wheel and pedal forces and stall buffet: what a control loader would make the pilot
// feel; Finish reports the peaks and how long the stall warning was felt.
class Pilot : public fedkit::Core {
 public:
  explicit Pilot(fedkit::Context& ctx);
  ~Pilot() override;
  void Start() override;
  void Step(const fedkit::StepInfo& s) override;
  void Finish() override;

 private:
  models::pilot::Pilot model_;
  models::pilot::PilotState state_;
  models::guidance::OverrideScript overrides_;
  fedkit::Output<msg::PilotStick> sticks_;
  fedkit::Output<msg::GuidanceOverride> override_;
  std::string joystick_key_;                 // where the device is configured, for errors
  std::unique_ptr<EvdevJoystick> joystick_;  // opened in Start for the joystick source
  fedkit::Input<msg::ControlFeel> feel_;
  std::string name_;
  std::int64_t feel_samples_ = 0;
  double peak_column_n_ = 0, peak_wheel_n_ = 0, peak_pedal_n_ = 0, peak_buffet_ = 0, stall_warning_s_ = 0;
};

// ATC: [[commands]] override segments. Output: atc_override.
class Atc : public fedkit::Core {
 public:
  explicit Atc(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  models::guidance::OverrideScript commands_;
  fedkit::Output<msg::GuidanceOverride> out_;
};

// Whirlwind cockpit instruments from the helicopter output. Output: cockpit.
class Cockpit : public fedkit::Core {
 public:
  explicit Cockpit(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  std::optional<models::cockpit::Cockpit> model_;
  models::cockpit::CockpitState state_;
  fedkit::Input<msg::HelicopterOutput> truth_;
  fedkit::Output<msg::CockpitInstruments> out_;
};

}  // namespace avfed::avionics
