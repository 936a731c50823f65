#include "avfed/models/loop_msgs.hpp"

namespace avfed::models::msgs {

avfed::msg::EstimatorOutput ToMsg(const estimator::EstimatorOutput& o, const avfed::msg::Stamp& st) {
  avfed::msg::EstimatorOutput m;
  m.header = st;
  m.model_id = static_cast<std::int32_t>(o.model);
  m.latitude_rad = o.lat_rad;
  m.longitude_rad = o.lon_rad;
  m.altitude_down_m = o.z_m;
  for (int i = 0; i < 3; ++i) {
    m.velocity_ned_mps[i] = o.velocity_ned_mps[i];
    m.wind_ned_mps[i] = o.wind_ned_mps[i];
    m.tilt_ned_rad[i] = o.tilt_ned_rad[i];
  }
  for (int i = 0; i < estimator::kNx; ++i) m.covariance_diagonal[i] = o.covariance_diagonal[i];
  m.measurements_used = o.measurements_used;
  m.normalized_innovation = o.nis_sum;
  return m;
}

avfed::msg::GuidanceCommand ToMsg(const guidance::GuidanceOutput& o, const avfed::msg::Stamp& st) {
  avfed::msg::GuidanceCommand m;
  m.header = st;
  m.groundspeed_mps = o.groundspeed_mps;
  m.track_rad = o.track_rad;
  m.altitude_down_m = o.altitude_down_m;
  m.climb_rate_mps = o.climb_rate_mps;
  m.bank_rad = o.bank_rad;
  m.heading_rad = o.heading_rad;
  m.turn_rate_radps = o.turn_rate_radps;
  for (int i = 0; i < 3; ++i) {
    m.velocity_ned_mps[i] = o.velocity_ned_mps[i];
    m.velocity_error_body_mps[i] = o.velocity_error_body_mps[i];
  }
  m.nominal_latitude_rad = o.nominal_lat_rad;
  m.nominal_longitude_rad = o.nominal_lon_rad;
  m.nominal_altitude_down_m = o.nominal_altitude_down_m;
  m.cross_track_m = o.cross_track_m;
  m.along_track_to_go_m = o.along_track_to_go_m;
  m.airspeed_mps = o.airspeed_mps;
  m.lateral_airspeed_mps = o.lateral_airspeed_mps;
  m.leg_index = o.leg_index;
  m.phase = static_cast<std::int32_t>(o.phase);
  for (int i = 0; i < 4; ++i) m.command_source[i] = static_cast<std::int32_t>(o.source[i]);
  return m;
}

avfed::msg::StickCommand ToMsg(const control::ControlOutput& o, const avfed::msg::Stamp& st) {
  avfed::msg::StickCommand m;
  m.header = st;
  m.longitudinal_m = o.stick_m[0];
  m.collective_m = o.stick_m[1];
  m.lateral_m = o.stick_m[2];
  m.directional_m = o.stick_m[3];
  m.valid = o.valid;
  return m;
}

avfed::msg::PilotStick ToMsg(const pilot::PilotOutput& o, const avfed::msg::Stamp& st) {
  avfed::msg::PilotStick m;
  m.header = st;
  m.longitudinal_m = o.displacement_m[0];
  m.collective_m = o.displacement_m[1];
  m.lateral_m = o.displacement_m[2];
  m.directional_m = o.displacement_m[3];
  for (int i = 0; i < 4; ++i) m.engaged[i] = o.engaged[i];
  m.source = static_cast<std::int32_t>(o.source);
  return m;
}

avfed::msg::CockpitInstruments ToMsg(const cockpit::CockpitOutput& o, const avfed::msg::Stamp& st) {
  avfed::msg::CockpitInstruments m;
  m.header = st;
  m.indicated_airspeed_mps = o.indicated_airspeed_mps;
  m.rate_of_climb_mps = o.rate_of_climb_mps;
  m.altimeter_m = o.altimeter_m;
  m.pitch_bar_rad = o.pitch_bar_rad;
  m.horizon_bank_rad = o.horizon_bank_rad;
  m.rate_of_turn_radps = o.rate_of_turn_radps;
  m.ball_bank_rad = o.ball_bank_rad;
  m.compass_heading_rad = o.compass_heading_rad;
  m.air_density_kgpm3 = o.air_density_kgpm3;
  return m;
}

void FromMsg(const avfed::msg::GuidanceCommand& g, control::ControlInputs& in) {
  for (int i = 0; i < 3; ++i) in.velocity_error_body_mps[i] = g.velocity_error_body_mps[i];
  in.bank_cmd_rad = g.bank_rad;
  in.heading_cmd_rad = g.heading_rad;
  in.turn_rate_cmd_radps = g.turn_rate_radps;
  in.schedule_airspeed_mps = g.airspeed_mps;
  in.lateral_airspeed_mps = g.lateral_airspeed_mps;
  in.schedule_descent_rate_mps = -g.climb_rate_mps;
}

void FromMsg(const avfed::msg::PilotStick& p, control::PilotInput& in) {
  in.displacement_m = {p.longitudinal_m, p.collective_m, p.lateral_m, p.directional_m};
  for (int i = 0; i < 4; ++i) in.engaged[i] = p.engaged[i];
}

avfed::msg::GuidanceOverride ToMsg(const guidance::Override& o, int source, const avfed::msg::Stamp& st) {
  avfed::msg::GuidanceOverride m;
  m.header = st;
  m.source = source;
  m.groundspeed_set = o.groundspeed_set;
  m.groundspeed_mps = o.groundspeed_mps;
  m.track_set = o.track_set;
  m.track_rad = o.track_rad;
  m.altitude_set = o.altitude_set;
  m.altitude_down_m = o.altitude_down_m;
  m.climb_rate_set = o.climb_rate_set;
  m.climb_rate_mps = o.climb_rate_mps;
  return m;
}

void FromMsg(const avfed::msg::GuidanceOverride& m, guidance::Override& o) {
  o.groundspeed_set = m.groundspeed_set;
  o.groundspeed_mps = m.groundspeed_mps;
  o.track_set = m.track_set;
  o.track_rad = m.track_rad;
  o.altitude_set = m.altitude_set;
  o.altitude_down_m = m.altitude_down_m;
  o.climb_rate_set = m.climb_rate_set;
  o.climb_rate_mps = m.climb_rate_mps;
}

void FromMsg(const avfed::msg::EstimatorOutput& e, guidance::GuidanceInputs& in) {
  in.lat_rad = e.latitude_rad;
  in.lon_rad = e.longitude_rad;
  in.altitude_down_m = e.altitude_down_m;
  for (int i = 0; i < 3; ++i) {
    in.velocity_ned_mps[i] = e.velocity_ned_mps[i];
    in.wind_ned_mps[i] = e.wind_ned_mps[i];
  }
}

}  // namespace avfed::models::msgs
