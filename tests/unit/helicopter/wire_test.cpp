// Wire conformance of the helicopter and winds types: the avfed codec must write the same bytes
// as Cyclone's idlc serializer and fastddsgen's, field for field.
#include <gtest/gtest.h>

#include "avfed/helicopter.hpp"
#include "avfed/winds.hpp"
// Vendor-generated code (build tree only; no model includes these).
#include "avfed/helicopter.h"
#include "avfed/winds.h"
#include "helicopterPubSubTypes.h"
#include "windsPubSubTypes.h"
#include "wire_conformance.hpp"

using avfed::testing::CheckType;

TEST(HelicopterWireConformance, EveryTypeMatchesBothVendors) {
  CheckType<avfed::msg::StickCommand, avfed::StickCommand, avfed::StickCommandPubSubType>();
  CheckType<avfed::msg::HelicopterOutput, avfed::HelicopterOutput, avfed::HelicopterOutputPubSubType>();
  CheckType<avfed::msg::WindOutput, avfed::WindOutput, avfed::WindOutputPubSubType>();
}
