// Model outputs -> IDL samples: every field lands in its IDL member and survives the codec.
#include <gtest/gtest.h>

#include <vector>

#include "avfed/models/sensor_msgs.hpp"

using namespace avfed::models;

namespace {
template <class M>
M RoundTrip(const M& m) {
  std::vector<std::uint8_t> bytes;
  avfed::Encode(m, bytes);
  return avfed::Decode<M>(bytes.data(), bytes.size());
}
}  // namespace

TEST(SensorMsgs, OutputsMapToTheirIdlMembers) {
  const avfed::msg::Stamp h{1234, 7, 42};
  const auto att = msgs::ToAttitudeMsg({{0.1, -0.2, 3.0}}, h);
  EXPECT_EQ(att.header, h);
  EXPECT_EQ(att.pitch_rad, 0.1);
  EXPECT_EQ(att.roll_rad, -0.2);
  EXPECT_EQ(att.heading_rad, 3.0);
  EXPECT_EQ(RoundTrip(att), att);
  EXPECT_EQ(msgs::ToBodyRateMsg({{1, 2, 3}}, h).r_rad_s, 3.0);
  EXPECT_EQ(msgs::ToSpecificForceMsg({{1, 2, -9.8}}, h).fz_mps2, -9.8);
  EXPECT_EQ(msgs::ToAngularAccelMsg({{1, 2, 3}}, h).q_dot_rad_s2, 2.0);
  const auto ad = msgs::ToMsg(sensors::AirDataOutput{30, 1, 2, -400, 0.05, 0.01}, h);
  EXPECT_EQ(ad.baro_z_m, -400.0);
  EXPECT_EQ(ad.beta_rad, 0.01);
  EXPECT_EQ(RoundTrip(ad), ad);
  EXPECT_EQ(msgs::ToMsg(sensors::GroundspeedOutput{1, 2, 3}, h).down_mps, 3.0);
  EXPECT_EQ(msgs::ToMsg(sensors::HeadingOutput{0.7}, h).track_rad, 0.7);
  EXPECT_EQ(msgs::ToMsg(sensors::AbsoluteAltitudeOutput{-300}, h).z_above_terrain_m, -300.0);

  navaid::DmeOutput d;
  d.channels[1] = {4, true, 12345.5, 12340.0, 17.5};
  const auto dm = msgs::ToMsg(d, h);
  EXPECT_EQ(dm.station_index[0], -1);
  EXPECT_EQ(dm.station_index[1], 4);
  EXPECT_TRUE(dm.valid[1]);
  EXPECT_EQ(dm.range_m[1], 12345.5);
  EXPECT_EQ(dm.nominal_range_m[1], 12340.0);
  EXPECT_EQ(dm.last_valid_time_s[1], 17.5);
  EXPECT_EQ(dm.last_valid_time_s[2], -1.0);
  EXPECT_EQ(RoundTrip(dm), dm);
  const auto mm = msgs::ToMsg(navaid::MlsOutput{true, 0.1, 0.05, 9000, 0.11, 0.051, 3.0}, h);
  EXPECT_EQ(mm.nominal_elevation_rad, 0.051);
  EXPECT_EQ(mm.range_m, 9000.0);
  EXPECT_EQ(RoundTrip(mm), mm);
  navaid::RangeDifferenceOutput r;
  r.valid = {true, false};
  r.updated = {true, false};
  r.delta_range_m = {100.5, 0};
  r.nominal_delta_range_m = {99.0, 0};
  r.last_valid_time_s = {10, -1};
  const auto rm = msgs::ToMsg(r, h);
  EXPECT_TRUE(rm.valid[0] && rm.updated[0] && !rm.valid[1]);
  EXPECT_EQ(rm.delta_range_m[0], 100.5);
  EXPECT_EQ(rm.last_valid_time_s[1], -1.0);
  EXPECT_EQ(RoundTrip(rm), rm);
  navigator::NavigatorOutput n;
  n.lat_rad = 0.7;
  n.lon_rad = -1.29;
  n.z_m = -400;
  n.v_north_mps = 20;
  n.v_east_mps = 10;
  n.v_down_mps = -1;
  n.tilt_north_rad = 1e-6;
  n.tilt_east_rad = 2e-6;
  n.tilt_down_rad = 3e-6;
  const auto nm = msgs::ToMsg(n, h);
  EXPECT_EQ(nm.latitude_rad, 0.7);
  EXPECT_EQ(nm.down_mps, -1.0);
  EXPECT_EQ(nm.tilt_down_rad, 3e-6);
  EXPECT_EQ(RoundTrip(nm), nm);
}
