// Wire conformance of the fixed-wing types (surface commands, control feel, airplane status)
// against idlc and fastddsgen.
#include <gtest/gtest.h>

#include "avfed/fixedwing.hpp"
// Vendor-generated code (build tree only; no model includes these).
#include "avfed/fixedwing.h"
#include "fixedwingPubSubTypes.h"
#include "wire_conformance.hpp"

using avfed::testing::CheckType;

TEST(WireConformance, EveryFixedWingTypeMatchesBothVendors) {
  CheckType<avfed::msg::SurfaceCommand, avfed::SurfaceCommand, avfed::SurfaceCommandPubSubType>();
  CheckType<avfed::msg::ControlFeel, avfed::ControlFeel, avfed::ControlFeelPubSubType>();
  CheckType<avfed::msg::AirplaneStatus, avfed::AirplaneStatus, avfed::AirplaneStatusPubSubType>();
}
