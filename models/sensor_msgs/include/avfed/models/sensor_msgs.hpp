// Model outputs -> IDL samples (avfed::msg types of idl/avfed/{imu,sensors,navaid,navigator}.idl),
// for the federate wrappers. Plain structs only: no DDS library is involved.
#pragma once
#include "avfed/imu.hpp"
#include "avfed/models/imu.hpp"
#include "avfed/models/navaid.hpp"
#include "avfed/models/navigator.hpp"
#include "avfed/models/onboard_sensors.hpp"
#include "avfed/navaid.hpp"
#include "avfed/navigator.hpp"
#include "avfed/sensors.hpp"

namespace avfed::models::msgs {

msg::ImuAttitude ToAttitudeMsg(const imu::ImuOutput& o, const msg::Stamp& h);
msg::ImuBodyRate ToBodyRateMsg(const imu::ImuOutput& o, const msg::Stamp& h);
msg::ImuSpecificForce ToSpecificForceMsg(const imu::ImuOutput& o, const msg::Stamp& h);
msg::ImuAngularAccel ToAngularAccelMsg(const imu::ImuOutput& o, const msg::Stamp& h);
msg::AirData ToMsg(const sensors::AirDataOutput& o, const msg::Stamp& h);
msg::GroundVelocity ToMsg(const sensors::GroundspeedOutput& o, const msg::Stamp& h);
msg::HeadingReference ToMsg(const sensors::HeadingOutput& o, const msg::Stamp& h);
msg::AbsoluteAltitude ToMsg(const sensors::AbsoluteAltitudeOutput& o, const msg::Stamp& h);
msg::DmeRanges ToMsg(const navaid::DmeOutput& o, const msg::Stamp& h);
msg::MlsAngles ToMsg(const navaid::MlsOutput& o, const msg::Stamp& h);
msg::RangeDifference ToMsg(const navaid::RangeDifferenceOutput& o, const msg::Stamp& h);
msg::NavigatorSolution ToMsg(const navigator::NavigatorOutput& o, const msg::Stamp& h);

}  // namespace avfed::models::msgs
