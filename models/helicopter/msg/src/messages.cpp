#include "avfed/models/helicopter/messages.hpp"

namespace avfed::models::helicopter {

namespace {
void Put(const Eigen::Vector3d& v, double (&a)[3]) {
  for (int i = 0; i < 3; ++i) a[i] = v(i);
}
}  // namespace

void ToMessage(const HelicopterOutputs& o, avfed::msg::HelicopterOutput& m) {
  m.time_s = o.time_s;
  m.latitude_rad = o.kin.latitude;
  m.longitude_rad = o.kin.longitude;
  m.altitude_down_m = o.kin.altitude_down;
  Put(o.kin.velocity_ned, m.velocity_ned_mps);
  Put(o.acceleration_ned, m.acceleration_ned_mps2);
  Put(o.velocity_body, m.velocity_body_mps);
  Put(o.specific_force_body, m.specific_force_body_mps2);
  Put(o.acceleration_body, m.acceleration_body_mps2);
  Put(o.kin.rates_body, m.rates_body_radps);
  Put(o.angular_accel_body, m.angular_accel_body_radps2);
  m.roll_rad = o.kin.roll;
  m.pitch_rad = o.kin.pitch;
  m.yaw_rad = o.kin.yaw;
  Put(o.euler_rates, m.euler_rates_radps);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.dcm_body_to_ned[3 * r + c] = o.body_to_ned(r, c);
  Put(o.airspeed_body, m.airspeed_body_mps);
  m.true_airspeed_mps = o.true_airspeed;
  m.angle_of_attack_rad = o.angle_of_attack;
  m.sideslip_rad = o.sideslip;
  Put(o.wind_ned, m.wind_ned_mps);
  m.operating_airspeed_mps = o.op.airspeed_mps;
  m.operating_descent_rate_mps = o.op.descent_rate_mps;
  m.trim_pitch_rad = o.op.pitch;
  m.trim_roll_rad = o.op.roll;
  Put(o.op.air_velocity_body, m.trim_airspeed_body_mps);
  for (int c = 0; c < 4; ++c) {
    m.trim_stick_m[c] = o.op.sticks[c];
    m.equivalent_stick_m[c] = o.equivalent_stick_m[c];
    m.perturbation_stick_m[c] = o.perturbation_stick_m[c];
  }
  m.groundspeed_mps = o.groundspeed;
  m.ground_track_rad = o.ground_track;
  m.altitude_rate_up_mps = o.altitude_rate_up;
  m.table_clamped = o.op.clamped;
  m.operating_point_updates = o.operating_point_updates;
}

void ToMessage(const avfed::models::winds::WindSample& w, int wind_model, avfed::msg::WindOutput& m) {
  Put(w.wind_ned, m.wind_ned_mps);
  m.horizontal_speed_mps = w.horizontal_speed_mps;
  m.direction_from_north_rad = w.direction_from_north_rad;
  m.vertical_speed_mps = w.vertical_speed_mps;
  m.wind_model = wind_model;
}

void FromMessage(const avfed::msg::StickCommand& c, HelicopterInputs& in) {
  in.stick_m = {c.longitudinal_m, c.collective_m, c.lateral_m, c.directional_m};
  in.stick_valid = c.valid;
}

}  // namespace avfed::models::helicopter
