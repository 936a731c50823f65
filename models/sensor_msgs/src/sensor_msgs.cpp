#include "avfed/models/sensor_msgs.hpp"

namespace avfed::models::msgs {

msg::ImuAttitude ToAttitudeMsg(const imu::ImuOutput& o, const msg::Stamp& h) {
  return {h, o.measured[0], o.measured[1], o.measured[2]};
}
msg::ImuBodyRate ToBodyRateMsg(const imu::ImuOutput& o, const msg::Stamp& h) {
  return {h, o.measured[0], o.measured[1], o.measured[2]};
}
msg::ImuSpecificForce ToSpecificForceMsg(const imu::ImuOutput& o, const msg::Stamp& h) {
  return {h, o.measured[0], o.measured[1], o.measured[2]};
}
msg::ImuAngularAccel ToAngularAccelMsg(const imu::ImuOutput& o, const msg::Stamp& h) {
  return {h, o.measured[0], o.measured[1], o.measured[2]};
}
msg::AirData ToMsg(const sensors::AirDataOutput& o, const msg::Stamp& h) {
  return {h, o.u_mps, o.v_mps, o.w_mps, o.baro_z_m, o.alpha_rad, o.beta_rad};
}
msg::GroundVelocity ToMsg(const sensors::GroundspeedOutput& o, const msg::Stamp& h) {
  return {h, o.north_mps, o.east_mps, o.down_mps};
}
msg::HeadingReference ToMsg(const sensors::HeadingOutput& o, const msg::Stamp& h) { return {h, o.track_rad}; }
msg::AbsoluteAltitude ToMsg(const sensors::AbsoluteAltitudeOutput& o, const msg::Stamp& h) {
  return {h, o.z_above_terrain_m};
}
msg::DmeRanges ToMsg(const navaid::DmeOutput& o, const msg::Stamp& h) {
  msg::DmeRanges m{};
  m.header = h;
  for (std::size_t i = 0; i < navaid::kDmeChannels; ++i) {
    const auto& c = o.channels[i];
    m.station_index[i] = c.station_index;
    m.valid[i] = c.valid;
    m.range_m[i] = c.range_m;
    m.nominal_range_m[i] = c.nominal_range_m;
    m.last_valid_time_s[i] = c.last_valid_time_s;
  }
  return m;
}
msg::MlsAngles ToMsg(const navaid::MlsOutput& o, const msg::Stamp& h) {
  return {h,
          o.valid,
          o.azimuth_rad,
          o.elevation_rad,
          o.range_m,
          o.nominal_azimuth_rad,
          o.nominal_elevation_rad,
          o.last_valid_time_s};
}
msg::RangeDifference ToMsg(const navaid::RangeDifferenceOutput& o, const msg::Stamp& h) {
  msg::RangeDifference m{};
  m.header = h;
  for (std::size_t i = 0; i < 2; ++i) {
    m.valid[i] = o.valid[i];
    m.updated[i] = o.updated[i];
    m.delta_range_m[i] = o.delta_range_m[i];
    m.nominal_delta_range_m[i] = o.nominal_delta_range_m[i];
    m.last_valid_time_s[i] = o.last_valid_time_s[i];
  }
  return m;
}
msg::NavigatorSolution ToMsg(const navigator::NavigatorOutput& o, const msg::Stamp& h) {
  return {h,
          o.lat_rad,
          o.lon_rad,
          o.z_m,
          o.v_north_mps,
          o.v_east_mps,
          o.v_down_mps,
          o.tilt_north_rad,
          o.tilt_east_rad,
          o.tilt_down_rad};
}

}  // namespace avfed::models::msgs
