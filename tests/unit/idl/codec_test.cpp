// Wire conformance: the generated plain structs and their XCDR1 codec must agree byte for byte
// with Cyclone's idlc serializer and with fastddsgen's, for every type. This is the test that
// catches drift between tools/idlgen.py and either vendor's generator.
#include <gtest/gtest.h>

#include "avfed/clock.hpp"
#include "avfed/stamp.hpp"
#include "avfed/type_ops.hpp"
// Vendor-generated code (build tree only; no model includes these).
#include "avfed/clock.h"
#include "clockPubSubTypes.h"
#include "stampPubSubTypes.h"
#include "wire_conformance.hpp"

using avfed::testing::CheckType;

TEST(WireConformance, EveryClockTypeMatchesBothVendors) {
  CheckType<avfed::msg::Stamp, avfed::Stamp, avfed::StampPubSubType>();
  CheckType<avfed::msg::PortDecl, avfed::PortDecl, avfed::PortDeclPubSubType>();
  CheckType<avfed::msg::Join, avfed::Join, avfed::JoinPubSubType>();
  CheckType<avfed::msg::PortPlan, avfed::PortPlan, avfed::PortPlanPubSubType>();
  CheckType<avfed::msg::Control, avfed::Control, avfed::ControlPubSubType>();
  CheckType<avfed::msg::Progress, avfed::Progress, avfed::ProgressPubSubType>();
  CheckType<avfed::msg::CatalogEntry, avfed::CatalogEntry, avfed::CatalogEntryPubSubType>();
  CheckType<avfed::msg::TopicCatalog, avfed::TopicCatalog, avfed::TopicCatalogPubSubType>();
}

TEST(Codec, RejectsMalformedPayloadsWithAnOffset) {
  avfed::msg::Join j{};
  j.federate.assign("oscillator");
  std::vector<std::uint8_t> bytes;
  avfed::Encode(j, bytes);
  EXPECT_THROW(avfed::Decode<avfed::msg::Join>(bytes.data(), 3), avfed::CdrError);
  EXPECT_THROW(avfed::Decode<avfed::msg::Join>(bytes.data(), bytes.size() - 1), avfed::CdrError);
  auto bad = bytes;
  bad[1] = 0x07;
  EXPECT_THROW(avfed::Decode<avfed::msg::Join>(bad.data(), bad.size()), avfed::CdrError);
  bad = bytes;
  bad[4 + 8] = 0xff;  // run_id length after the 16-byte stamp... corrupt a string length
  try {
    avfed::Decode<avfed::msg::Join>(bad.data(), bad.size());
  } catch (const avfed::CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("byte"), std::string::npos);
  }
  EXPECT_THROW(j.federate.assign(std::string(64, 'x')), std::length_error);
}

TEST(TypeTraits, HashesDifferPerTypeAndNamesFollowTheIdl) {
  EXPECT_STREQ(avfed::TypeTraits<avfed::msg::Join>::kName, "avfed::Join");
  EXPECT_NE(avfed::TypeTraits<avfed::msg::Join>::kHash, avfed::TypeTraits<avfed::msg::Progress>::kHash);
  EXPECT_NE(std::string(avfed::TypeTraits<avfed::msg::Join>::kIdl).find("struct Stamp"), std::string::npos);
}

// The clock protocol's messages are decoded with their enumerators unchecked (the receiver names
// the sender of a bad one); every other decode rejects an enumerator its enum does not have.
TEST(Codec, RawEnumOpsPassAnUnknownEnumeratorThatOpsOfRejects) {
  avfed::msg::Join j{};
  j.port_count = 1;
  j.ports[0].direction = static_cast<avfed::msg::PortDirection>(7);
  std::vector<std::uint8_t> bytes;
  avfed::Encode(j, bytes);
  try {
    avfed::Decode<avfed::msg::Join>(bytes.data(), bytes.size());
    ADD_FAILURE() << "an enumerator 7 of PortDirection was accepted";
  } catch (const avfed::CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("enumerator 7 out of range"), std::string::npos) << e.what();
  }
  avfed::msg::Join out{};
  EXPECT_THROW(avfed::OpsOf<avfed::msg::Join>().decode(bytes.data(), bytes.size(), &out), avfed::CdrError);
  EXPECT_FALSE(avfed::OpsOf<avfed::msg::Join>().raw_enums);
  ASSERT_TRUE(avfed::RawEnumOpsOf<avfed::msg::Join>().raw_enums);
  avfed::RawEnumOpsOf<avfed::msg::Join>().decode(bytes.data(), bytes.size(), &out);
  EXPECT_EQ(static_cast<int>(out.ports[0].direction), 7);
  EXPECT_EQ(out.port_count, 1);
}
