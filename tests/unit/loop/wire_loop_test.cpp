// Wire conformance of the loop types (estimator, guidance, pilot, cockpit) against idlc and fastddsgen.
#include <gtest/gtest.h>

#include "avfed/loop.hpp"
// Vendor-generated code (build tree only; no model includes these).
#include "avfed/loop.h"
#include "loopPubSubTypes.h"
#include "wire_conformance.hpp"

using avfed::testing::CheckType;

TEST(WireConformance, EveryLoopTypeMatchesBothVendors) {
  CheckType<avfed::msg::EstimatorOutput, avfed::EstimatorOutput, avfed::EstimatorOutputPubSubType>();
  CheckType<avfed::msg::GuidanceCommand, avfed::GuidanceCommand, avfed::GuidanceCommandPubSubType>();
  CheckType<avfed::msg::PilotStick, avfed::PilotStick, avfed::PilotStickPubSubType>();
  CheckType<avfed::msg::CockpitInstruments, avfed::CockpitInstruments, avfed::CockpitInstrumentsPubSubType>();
  CheckType<avfed::msg::GuidanceOverride, avfed::GuidanceOverride, avfed::GuidanceOverridePubSubType>();
}
