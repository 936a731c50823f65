// Wire conformance of the hardware proxy's audit sample against idlc and fastddsgen.
#include <gtest/gtest.h>

#include "avfed/hardware.hpp"
// Vendor-generated code (build tree only; no model includes these).
#include "avfed/hardware.h"
#include "hardwarePubSubTypes.h"
#include "wire_conformance.hpp"

using avfed::testing::CheckType;

TEST(WireConformance, TheHardwareAuditTypesMatchBothVendors) {
  CheckType<avfed::msg::HardwareLinkFrame, avfed::HardwareLinkFrame, avfed::HardwareLinkFramePubSubType>();
}
