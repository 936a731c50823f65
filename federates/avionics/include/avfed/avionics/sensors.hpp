// IMU, onboard sensors, navaids and navigation computer federates. Each reads the
// helicopter output of the same instant (topic "helicopter"); config keys are the models'
// (see federates/avionics/config), plus `topic` and `helicopter_topic`.
#pragma once
#include <optional>

#include "avfed/fedkit/core.hpp"
#include "avfed/helicopter.hpp"
#include "avfed/imu.hpp"
#include "avfed/loop.hpp"
#include "avfed/models/imu.hpp"
#include "avfed/models/navaid.hpp"
#include "avfed/models/navigator.hpp"
#include "avfed/models/onboard_sensors.hpp"
#include "avfed/navaid.hpp"
#include "avfed/navigator.hpp"
#include "avfed/sensors.hpp"

namespace avfed::avionics {

// One IMU module: config `module` = attitude | rate_gyro | linear_accelerometer | angular_accelerometer.
class Imu : public fedkit::Core {
 public:
  explicit Imu(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  models::imu::Kind kind_;
  models::imu::ImuModule model_;
  models::imu::ImuState state_;
  fedkit::Input<msg::HelicopterOutput> truth_;
  std::optional<fedkit::Output<msg::ImuAttitude>> attitude_;
  std::optional<fedkit::Output<msg::ImuBodyRate>> rate_;
  std::optional<fedkit::Output<msg::ImuSpecificForce>> force_;
  std::optional<fedkit::Output<msg::ImuAngularAccel>> angular_;
};

// A sensor federate: the model, its state, the helicopter truth input, any extra members, the output.
#define AVFED_SENSOR_FEDERATE(Name, Model, State, Msg, ...) \
  class Name : public fedkit::Core {                        \
   public:                                                  \
    explicit Name(fedkit::Context& ctx);                    \
    void Step(const fedkit::StepInfo& s) override;          \
                                                            \
   private:                                                 \
    Model model_;                                           \
    State state_;                                           \
    fedkit::Input<msg::HelicopterOutput> truth_;            \
    __VA_ARGS__                                             \
    fedkit::Output<msg::Msg> out_;                          \
  };

AVFED_SENSOR_FEDERATE(AirData, models::sensors::AirDataSensor, models::sensors::AirDataState, AirData)
AVFED_SENSOR_FEDERATE(Groundspeed, models::sensors::GroundspeedSensor, models::sensors::GroundspeedState,
                      GroundVelocity)
AVFED_SENSOR_FEDERATE(HeadingReference, models::sensors::HeadingReferenceSensor, models::sensors::HeadingState,
                      HeadingReference)
// Navaids also read the guidance's nominal position (previous instant: guidance runs after the
// estimator that reads the navaids) as the "desired" position of model-2 nominal measurements;
// without a guidance sample (first instant, no guidance federate) the actual position stands in.
#define AVFED_GUIDANCE_INPUT fedkit::Input<msg::GuidanceCommand> guidance_;
AVFED_SENSOR_FEDERATE(Dme, models::navaid::DmeModel, models::navaid::DmeState, DmeRanges, AVFED_GUIDANCE_INPUT)
AVFED_SENSOR_FEDERATE(Mls, models::navaid::MlsModel, models::navaid::MlsState, MlsAngles, AVFED_GUIDANCE_INPUT)
AVFED_SENSOR_FEDERATE(RangeDifference, models::navaid::RangeDifferenceModel, models::navaid::RangeDifferenceState,
                      RangeDifference, AVFED_GUIDANCE_INPUT)
#undef AVFED_GUIDANCE_INPUT
#undef AVFED_SENSOR_FEDERATE

class AbsoluteAltitude : public fedkit::Core {
 public:
  explicit AbsoluteAltitude(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  double terrain_height_m_;
  models::sensors::AbsoluteAltitudeSensor model_;
  models::sensors::AbsoluteAltitudeState state_;
  fedkit::Input<msg::HelicopterOutput> truth_;
  fedkit::Output<msg::AbsoluteAltitude> out_;
};

// Inputs: helicopter, imu_rate_gyro and imu_linear_accelerometer (same instant; when an IMU topic
// has no producer its error is zero). Output: navigator.
class Navigator : public fedkit::Core {
 public:
  explicit Navigator(fedkit::Context& ctx);
  void Step(const fedkit::StepInfo& s) override;

 private:
  models::navigator::Navigator model_;
  models::navigator::NavigatorState state_;
  fedkit::Input<msg::HelicopterOutput> truth_;
  fedkit::Input<msg::ImuBodyRate> gyro_;
  fedkit::Input<msg::ImuSpecificForce> accel_;
  fedkit::Output<msg::NavigatorSolution> out_;
};

}  // namespace avfed::avionics
