// Wire conformance of the sensor, navaid and navigator types against idlc and fastddsgen.
#include <gtest/gtest.h>

#include "avfed/imu.hpp"
#include "avfed/navaid.hpp"
#include "avfed/navigator.hpp"
#include "avfed/sensors.hpp"
// Vendor-generated code (build tree only; no model includes these).
#include "avfed/imu.h"
#include "avfed/navaid.h"
#include "avfed/navigator.h"
#include "avfed/sensors.h"
#include "imuPubSubTypes.h"
#include "navaidPubSubTypes.h"
#include "navigatorPubSubTypes.h"
#include "sensorsPubSubTypes.h"
#include "wire_conformance.hpp"

using avfed::testing::CheckType;

TEST(WireConformance, EverySensorTypeMatchesBothVendors) {
  CheckType<avfed::msg::ImuAttitude, avfed::ImuAttitude, avfed::ImuAttitudePubSubType>();
  CheckType<avfed::msg::ImuBodyRate, avfed::ImuBodyRate, avfed::ImuBodyRatePubSubType>();
  CheckType<avfed::msg::ImuSpecificForce, avfed::ImuSpecificForce, avfed::ImuSpecificForcePubSubType>();
  CheckType<avfed::msg::ImuAngularAccel, avfed::ImuAngularAccel, avfed::ImuAngularAccelPubSubType>();
  CheckType<avfed::msg::AirData, avfed::AirData, avfed::AirDataPubSubType>();
  CheckType<avfed::msg::GroundVelocity, avfed::GroundVelocity, avfed::GroundVelocityPubSubType>();
  CheckType<avfed::msg::HeadingReference, avfed::HeadingReference, avfed::HeadingReferencePubSubType>();
  CheckType<avfed::msg::AbsoluteAltitude, avfed::AbsoluteAltitude, avfed::AbsoluteAltitudePubSubType>();
  CheckType<avfed::msg::DmeRanges, avfed::DmeRanges, avfed::DmeRangesPubSubType>();
  CheckType<avfed::msg::MlsAngles, avfed::MlsAngles, avfed::MlsAnglesPubSubType>();
  CheckType<avfed::msg::RangeDifference, avfed::RangeDifference, avfed::RangeDifferencePubSubType>();
  CheckType<avfed::msg::NavigatorSolution, avfed::NavigatorSolution, avfed::NavigatorSolutionPubSubType>();
}
