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

#include <cstdlib>

#include "avfed/model_config/helicopter_config.hpp"
#include "avfed/models/helicopter/messages.hpp"

TEST(HelicopterMessages, ModelOutputsMapOntoTheWireTypes) {
  const std::string dir =
      std::string(std::getenv("AVFED_SOURCE_DIR") ? std::getenv("AVFED_SOURCE_DIR") : ".") + "/models/helicopter/data/";
  namespace mh = avfed::models::helicopter;
  const auto m = avfed::model_config::LoadHelicopterModel(dir + "ch47b.toml", dir + "stabder_table.toml");
  mh::InitialConditions ic;
  ic.latitude = 0.7;
  ic.longitude = -1.29;
  ic.altitude_down = -426.7;
  ic.groundspeed = 30.48;
  auto s = m.Initialize(ic, Eigen::Vector3d(1, 2, 0), 0);
  const auto o = m.Observe(s, mh::HelicopterInputs{.wind_ned = Eigen::Vector3d(1, 2, 0)}, 0);
  avfed::msg::HelicopterOutput msg{};
  mh::ToMessage(o, msg);
  EXPECT_EQ(msg.latitude_rad, s.kin.latitude);
  EXPECT_EQ(msg.pitch_rad, s.kin.pitch);
  EXPECT_EQ(msg.dcm_body_to_ned[3 * 2 + 0], o.body_to_ned(2, 0));
  EXPECT_EQ(msg.trim_stick_m[1], s.op.sticks[1]);
  EXPECT_EQ(msg.wind_ned_mps[1], 2.0);
  std::vector<std::uint8_t> bytes;
  avfed::Encode(msg, bytes);
  const auto back = avfed::Decode<avfed::msg::HelicopterOutput>(bytes.data(), bytes.size());
  EXPECT_EQ(back.yaw_rad, msg.yaw_rad);
  avfed::msg::StickCommand c{};
  c.longitudinal_m = 0.01;
  c.directional_m = -0.02;
  c.valid = true;
  mh::HelicopterInputs in;
  mh::FromMessage(c, in);
  EXPECT_TRUE(in.stick_valid);
  EXPECT_EQ(in.stick_m[3], -0.02);
}
