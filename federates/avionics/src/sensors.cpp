// IMU, onboard-sensor, navaid and navigation-computer federates: each reads the
// helicopter's truth of this instant and publishes its model's measurement.
#include "avfed/avionics/sensors.hpp"

#include "avfed/avionics/topics.hpp"
#include "avfed/model_config/imu_config.hpp"
#include "avfed/model_config/navaid_config.hpp"
#include "avfed/model_config/navigator_config.hpp"
#include "avfed/model_config/onboard_sensors_config.hpp"
#include "avfed/models/sensor_msgs.hpp"

namespace avfed::avionics {

namespace m = avfed::models;
namespace mc = avfed::model_config;
using fedkit::Context;
using fedkit::StepInfo;
using fedkit::Timing;

namespace {

m::RandomContext Rc(const Context& ctx) { return {ctx.seed(), ctx.name()}; }

m::imu::Kind ImuKind(const Context& ctx) {
  const std::string k = ctx.config().String("module");
  if (k == "attitude") return m::imu::Kind::kAttitude;
  if (k == "rate_gyro") return m::imu::Kind::kRateGyro;
  if (k == "linear_accelerometer") return m::imu::Kind::kLinearAccel;
  if (k == "angular_accelerometer") return m::imu::Kind::kAngularAccel;
  ctx.config().Fail("module", "must be attitude, rate_gyro, linear_accelerometer or angular_accelerometer");
}

const char* DefaultImuTopic(m::imu::Kind k) {
  switch (k) {
    case m::imu::Kind::kAttitude:
      return topics::kImuAttitude;
    case m::imu::Kind::kRateGyro:
      return topics::kImuRateGyro;
    case m::imu::Kind::kLinearAccel:
      return topics::kImuLinearAccelerometer;
    case m::imu::Kind::kAngularAccel:
      return topics::kImuAngularAccelerometer;
  }
  return "imu";
}

// The helicopter truth every sensor reads (same instant).
fedkit::Input<msg::HelicopterOutput> TruthInput(Context& ctx) {
  return ctx.In<msg::HelicopterOutput>(ctx.config().String("helicopter_topic", topics::kHelicopter));
}

m::imu::ImuTruth TruthOf(const msg::HelicopterOutput& h) {
  m::imu::ImuTruth t;
  t.euler_rad = {h.pitch_rad, h.roll_rad, h.yaw_rad};
  t.body_rate_rad_s = {h.rates_body_radps[0], h.rates_body_radps[1], h.rates_body_radps[2]};
  t.specific_force_mps2 = {h.specific_force_body_mps2[0], h.specific_force_body_mps2[1], h.specific_force_body_mps2[2]};
  t.angular_accel_rad_s2 = {h.angular_accel_body_radps2[0], h.angular_accel_body_radps2[1],
                            h.angular_accel_body_radps2[2]};
  return t;
}

}  // namespace

Imu::Imu(Context& ctx)
    : kind_(ImuKind(ctx)),
      model_(mc::ReadImuConfig(ctx.config(), kind_), Rc(ctx)),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)) {
  const std::string topic = ctx.config().String("topic", DefaultImuTopic(kind_));
  switch (kind_) {
    case m::imu::Kind::kAttitude:
      attitude_.emplace(ctx.Out<msg::ImuAttitude>(topic));
      break;
    case m::imu::Kind::kRateGyro:
      rate_.emplace(ctx.Out<msg::ImuBodyRate>(topic));
      break;
    case m::imu::Kind::kLinearAccel:
      force_.emplace(ctx.Out<msg::ImuSpecificForce>(topic));
      break;
    case m::imu::Kind::kAngularAccel:
      angular_.emplace(ctx.Out<msg::ImuAngularAccel>(topic));
      break;
  }
}

void Imu::Step(const StepInfo& s) {
  const auto y = model_.Step(m::imu::InputsFor(kind_, TruthOf(truth_.Value())), s.time_s, s.dt_s, state_);
  const msg::Stamp h{};
  if (attitude_) attitude_->Write(m::msgs::ToAttitudeMsg(y, h));
  if (rate_) rate_->Write(m::msgs::ToBodyRateMsg(y, h));
  if (force_) force_->Write(m::msgs::ToSpecificForceMsg(y, h));
  if (angular_) angular_->Write(m::msgs::ToAngularAccelMsg(y, h));
}

AirData::AirData(Context& ctx)
    : model_(mc::ReadAirDataConfig(ctx.config()), Rc(ctx)),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)),
      out_(ctx.Out<msg::AirData>(ctx.config().String("topic", topics::kAirData))) {}

void AirData::Step(const StepInfo& s) {
  const auto& h = truth_.Value();
  m::sensors::AirDataInputs in{h.airspeed_body_mps[0], h.airspeed_body_mps[1], h.airspeed_body_mps[2],
                               h.altitude_down_m,      h.angle_of_attack_rad,  h.sideslip_rad};
  out_.Write(m::msgs::ToMsg(model_.Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

Groundspeed::Groundspeed(Context& ctx)
    : model_(mc::ReadGroundspeedConfig(ctx.config()), Rc(ctx)),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)),
      out_(ctx.Out<msg::GroundVelocity>(ctx.config().String("topic", topics::kGroundspeed))) {}

void Groundspeed::Step(const StepInfo& s) {
  const auto& h = truth_.Value();
  m::sensors::GroundspeedInputs in{h.velocity_ned_mps[0], h.velocity_ned_mps[1], h.velocity_ned_mps[2]};
  out_.Write(m::msgs::ToMsg(model_.Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

HeadingReference::HeadingReference(Context& ctx)
    : model_(mc::ReadHeadingConfig(ctx.config()), Rc(ctx)),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)),
      out_(ctx.Out<msg::HeadingReference>(ctx.config().String("topic", topics::kHeadingReference))) {}

void HeadingReference::Step(const StepInfo& s) {
  const auto& h = truth_.Value();
  m::sensors::HeadingInputs in{h.velocity_ned_mps[0], h.velocity_ned_mps[1]};
  out_.Write(m::msgs::ToMsg(model_.Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

AbsoluteAltitude::AbsoluteAltitude(Context& ctx)
    : terrain_height_m_(ctx.config().Number("terrain_height_m", 0.0)),
      model_(mc::ReadAbsoluteAltitudeConfig(ctx.config()), Rc(ctx)),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)),
      out_(ctx.Out<msg::AbsoluteAltitude>(ctx.config().String("topic", topics::kAbsoluteAltitude))) {}

void AbsoluteAltitude::Step(const StepInfo& s) {
  m::sensors::AbsoluteAltitudeInputs in{truth_.Value().altitude_down_m, terrain_height_m_};
  out_.Write(m::msgs::ToMsg(model_.Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

namespace {
// The desired position of the model-2 nominal measurement (memo "External Navaids") is the
// guidance's nominal position; before guidance has published (or without guidance) the actual one.
m::navaid::NavaidInputs NavaidInputsOf(const msg::HelicopterOutput& h, const msg::GuidanceCommand* g) {
  if (!g)
    return {h.latitude_rad, h.longitude_rad, h.altitude_down_m, h.latitude_rad, h.longitude_rad, h.altitude_down_m};
  return {h.latitude_rad,          h.longitude_rad,          h.altitude_down_m,
          g->nominal_latitude_rad, g->nominal_longitude_rad, g->nominal_altitude_down_m};
}
// Guidance's nominal position of the previous instant (guidance runs after the estimator).
fedkit::Input<msg::GuidanceCommand> GuidanceInput(Context& ctx) {
  return ctx.In<msg::GuidanceCommand>(ctx.config().String("guidance_topic", topics::kGuidance),
                                      Timing::kPreviousInstant);
}
}  // namespace

Dme::Dme(Context& ctx)
    : model_(mc::ReadDmeConfig(ctx.config()), Rc(ctx)),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)),
      guidance_(GuidanceInput(ctx)),
      out_(ctx.Out<msg::DmeRanges>(ctx.config().String("topic", ctx.name()))) {}

void Dme::Step(const StepInfo& s) {
  out_.Write(m::msgs::ToMsg(model_.Step(NavaidInputsOf(truth_.Value(), guidance_.Get()), s.time_s, s.dt_s, state_),
                            msg::Stamp{}));
}

Mls::Mls(Context& ctx)
    : model_(mc::ReadMlsConfig(ctx.config()), Rc(ctx)),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)),
      guidance_(GuidanceInput(ctx)),
      out_(ctx.Out<msg::MlsAngles>(ctx.config().String("topic", ctx.name()))) {}

void Mls::Step(const StepInfo& s) {
  out_.Write(m::msgs::ToMsg(model_.Step(NavaidInputsOf(truth_.Value(), guidance_.Get()), s.time_s, s.dt_s, state_),
                            msg::Stamp{}));
}

RangeDifference::RangeDifference(Context& ctx)
    : model_(mc::ReadRangeDifferenceConfig(ctx.config()), Rc(ctx)),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)),
      guidance_(GuidanceInput(ctx)),
      out_(ctx.Out<msg::RangeDifference>(ctx.config().String("topic", ctx.name()))) {}

void RangeDifference::Step(const StepInfo& s) {
  out_.Write(m::msgs::ToMsg(model_.Step(NavaidInputsOf(truth_.Value(), guidance_.Get()), s.time_s, s.dt_s, state_),
                            msg::Stamp{}));
}

Navigator::Navigator(Context& ctx)
    : model_(mc::ReadNavigatorConfig(ctx.config())),
      state_(model_.InitialState()),
      truth_(TruthInput(ctx)),
      gyro_(ctx.In<msg::ImuBodyRate>(ctx.config().String("rate_gyro_topic", topics::kImuRateGyro))),
      accel_(
          ctx.In<msg::ImuSpecificForce>(ctx.config().String("accelerometer_topic", topics::kImuLinearAccelerometer))),
      out_(ctx.Out<msg::NavigatorSolution>(ctx.config().String("topic", topics::kNavigator))) {}

void Navigator::Step(const StepInfo& s) {
  const auto& h = truth_.Value();
  m::navigator::NavigatorInputs in;
  in.lat_rad = h.latitude_rad;
  in.lon_rad = h.longitude_rad;
  in.z_m = h.altitude_down_m;
  in.v_north_mps = h.velocity_ned_mps[0];
  in.v_east_mps = h.velocity_ned_mps[1];
  in.v_down_mps = h.velocity_ned_mps[2];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in.c_b_n(r, c) = h.dcm_body_to_ned[3 * r + c];
  in.specific_force_b =
      Eigen::Vector3d(h.specific_force_body_mps2[0], h.specific_force_body_mps2[1], h.specific_force_body_mps2[2]);
  // The INS is forced by what its instruments get wrong (TM X-3491 navigation computer).
  if (const auto* g = gyro_.Get())
    in.gyro_error_b = Eigen::Vector3d(g->p_rad_s - h.rates_body_radps[0], g->q_rad_s - h.rates_body_radps[1],
                                      g->r_rad_s - h.rates_body_radps[2]);
  if (const auto* a = accel_.Get())
    in.accel_error_b =
        Eigen::Vector3d(a->fx_mps2 - h.specific_force_body_mps2[0], a->fy_mps2 - h.specific_force_body_mps2[1],
                        a->fz_mps2 - h.specific_force_body_mps2[2]);
  out_.Write(m::msgs::ToMsg(model_.Step(in, s.time_s, s.dt_s, state_), msg::Stamp{}));
}

AVFED_REGISTER_FEDERATE(Imu, "imu");
AVFED_REGISTER_FEDERATE(AirData, "air_data");
AVFED_REGISTER_FEDERATE(Groundspeed, "groundspeed");
AVFED_REGISTER_FEDERATE(HeadingReference, "heading_reference");
AVFED_REGISTER_FEDERATE(AbsoluteAltitude, "absolute_altitude");
AVFED_REGISTER_FEDERATE(Dme, "dme");
AVFED_REGISTER_FEDERATE(Mls, "mls");
AVFED_REGISTER_FEDERATE(RangeDifference, "range_difference");
AVFED_REGISTER_FEDERATE(Navigator, "navigator");

}  // namespace avfed::avionics
