// The fixed-wing airplane and its automatic pilot as federates (thin wrappers around
// models/fixedwing): IDL samples in and out, the flat-earth model placed on TM X-3491's spherical
// Earth for the vehicle interface.
#include "avfed/avionics/fixedwing.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "avfed/avionics/topics.hpp"
#include "avfed/fedkit/log.hpp"
#include "avfed/fedkit/plugins.hpp"
#include "avfed/model_config/common.hpp"

namespace avfed::avionics {

namespace fw = avfed::models::fixedwing;
namespace mc = avfed::model_config;
using fedkit::Context;
using fedkit::StepInfo;
using fedkit::Timing;

namespace {

// TM X-3491's spherical Earth (models/helicopter/data/ch47b.toml, earth.radius): the airplane's
// flat field is placed on it at the initial point, so lat/lon mean what they mean for the
// helicopter (the legs are a few kilometres: the flat-earth error is below a metre).
constexpr double kEarthRadiusM = 6378163.1;

fw::AirplaneModel LoadAirplane(const Context& ctx) {
  const auto& c = ctx.config();
  if (c.Has("data") && c.Has("airplane")) c.Fail("data", "give either `data` (a file) or `airplane` (a set), not both");
  std::string file;
  if (c.Has("data")) {
    file = c.Path("data");
    if (!std::filesystem::is_regular_file(file)) c.Fail("data", "cannot open the airplane data file " + file);
  } else {
    const std::string set = c.String("airplane", "dc3_class");
    try {
      file = fedkit::DataFile("fixedwing/" + set + ".toml");
    } catch (const std::exception& e) {
      c.Fail("airplane", "no coefficient set '" + set + "' (" + e.what() + ")");
    }
  }
  return fw::AirplaneModel(mc::LoadAirplaneFile(file));
}

void Put(const Eigen::Vector3d& v, double (&a)[3]) {
  for (int i = 0; i < 3; ++i) a[i] = v(i);
}

Eigen::Matrix3d BodyToNed(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

double Clamp01(double v) { return std::min(std::max(v, 0.0), 1.0); }

}  // namespace

FixedWing::FixedWing(Context& ctx)
    : name_(ctx.name()),
      model_(LoadAirplane(ctx)),
      start_(mc::ReadAirplaneStart(ctx.config().Table("initial"))),
      command_(ctx.In<msg::SurfaceCommand>(ctx.config().String("command_topic", topics::kSurfaceCommands),
                                           Timing::kPreviousInstant)),
      wind_(ctx.In<msg::WindOutput>(ctx.config().String("wind_topic", topics::kWind))),
      vehicle_(ctx.Out<msg::HelicopterOutput>(ctx.config().String("topic", topics::kVehicle))),
      status_(ctx.Out<msg::AirplaneStatus>(ctx.config().String("status_topic", topics::kAirplaneStatus))),
      feel_(ctx.Out<msg::ControlFeel>(ctx.config().String("feel_topic", topics::kControlFeel))) {
  // Trim (or park) here, so that a configuration the airplane cannot fly is an error before the run.
  try {
    if (start_.on_ground) {
      trim_inputs_.flap = start_.flap_rad;
      trim_inputs_.gear = 1;
      trim_inputs_.SetThrottle(start_.throttle);
      trim_inputs_.brake_left = trim_inputs_.brake_right = start_.brake;
      trim_ = model_.OnGround(start_.heading_rad, trim_inputs_);
    } else {
      const fw::TrimResult t = model_.Trim({.airspeed_mps = start_.airspeed_mps,
                                            .altitude_m = start_.height_m,
                                            .flight_path_rad = start_.flight_path_rad,
                                            .heading_rad = start_.heading_rad,
                                            .flap = start_.flap_rad,
                                            .gear = start_.gear_down});
      trim_ = t.state;
      trim_inputs_ = t.inputs;
    }
  } catch (const std::runtime_error& e) {
    ctx.config().Fail("initial", std::string("the airplane cannot start so: ") + e.what());
  }
}

void FixedWing::Step(const StepInfo& s) {
  try {
    fw::Outputs y;
    if (s.step == 0) {
      state_ = trim_;
      state_.time_s = s.time_s;
      held_ = trim_inputs_;
      if (const auto* w = wind_.Get())
        held_.wind_ned = Eigen::Vector3d(w->wind_ned_mps[0], w->wind_ned_mps[1], w->wind_ned_mps[2]);
      // The trim is air-relative: in the air the airplane starts moving with the air mass.
      if (!state_.on_ground)
        state_.velocity_body += BodyToNed(state_.roll, state_.pitch, state_.yaw).transpose() * held_.wind_ned;
      y = model_.Observe(state_, held_);
    } else {
      // The commands held over the last frame; the wind of this instant (as for the helicopter).
      if (const auto* w = wind_.Get())
        held_.wind_ned = Eigen::Vector3d(w->wind_ned_mps[0], w->wind_ned_mps[1], w->wind_ned_mps[2]);
      if (const auto* c = command_.Get(); c && c->valid) {
        held_.elevator = c->elevator_rad;
        held_.SetAileron(c->aileron_rad);
        held_.rudder = c->rudder_rad;
        held_.SetThrottle(Clamp01(c->throttle));
        held_.flap = c->flap_rad;
        held_.gear = Clamp01(c->gear_down);
        held_.brake_left = Clamp01(c->brake_left);
        held_.brake_right = Clamp01(c->brake_right);
      }
      y = model_.Step(held_, s.dt_s, state_);
    }
    const double height = model_.config().field_elevation_m + y.altitude_m;
    const Eigen::Matrix3d c_bn = BodyToNed(y.roll, y.pitch, y.yaw);

    msg::HelicopterOutput v{};
    v.time_s = s.time_s;
    v.latitude_rad = start_.latitude_rad + y.position_ned(0) / kEarthRadiusM;
    v.longitude_rad = start_.longitude_rad + y.position_ned(1) / (kEarthRadiusM * std::cos(start_.latitude_rad));
    v.altitude_down_m = -height;
    Put(y.velocity_ned, v.velocity_ned_mps);
    // Acceleration relative to (flat, non-rotating) inertial space: the body components' rates
    // plus the transport term omega x v.
    const Eigen::Vector3d accel_body = y.acceleration_body + y.rates_body.cross(y.velocity_body);
    Put(c_bn * accel_body, v.acceleration_ned_mps2);
    Put(y.velocity_body, v.velocity_body_mps);
    Put(y.specific_force_body, v.specific_force_body_mps2);
    Put(accel_body, v.acceleration_body_mps2);
    Put(y.rates_body, v.rates_body_radps);
    Put(y.angular_accel_body, v.angular_accel_body_radps2);
    v.roll_rad = y.roll, v.pitch_rad = y.pitch, v.yaw_rad = y.yaw;
    Put(y.euler_rates, v.euler_rates_radps);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v.dcm_body_to_ned[3 * r + c] = c_bn(r, c);
    const Eigen::Vector3d air_body = y.velocity_body - c_bn.transpose() * held_.wind_ned;
    Put(air_body, v.airspeed_body_mps);
    v.true_airspeed_mps = y.true_airspeed;
    v.angle_of_attack_rad = y.alpha;
    v.sideslip_rad = y.beta;
    Put(held_.wind_ned, v.wind_ned_mps);
    // The helicopter's STABDER operating point has no airplane counterpart: the airplane's flight
    // condition and its initial trim stand in (docs/vehicle-interface.md). The four "stick"
    // channels carry elevator, throttle, aileron, rudder (rad, fraction, rad, rad).
    const Eigen::Vector3d air_ned = c_bn * air_body;
    v.operating_airspeed_mps = std::hypot(air_ned(0), air_ned(1));
    v.operating_descent_rate_mps = -y.rate_of_climb;
    v.trim_pitch_rad = trim_.pitch;
    v.trim_roll_rad = trim_.roll;
    Put(trim_.velocity_body, v.trim_airspeed_body_mps);
    const double trim_ch[4] = {trim_inputs_.elevator, trim_inputs_.throttle[0],
                               0.5 * (trim_inputs_.aileron_left + trim_inputs_.aileron_right), trim_inputs_.rudder};
    const double now_ch[4] = {held_.elevator, held_.throttle[0], 0.5 * (held_.aileron_left + held_.aileron_right),
                              held_.rudder};
    for (int k = 0; k < 4; ++k) {
      v.trim_stick_m[k] = trim_ch[k];
      v.equivalent_stick_m[k] = now_ch[k];
      v.perturbation_stick_m[k] = now_ch[k] - trim_ch[k];
    }
    v.groundspeed_mps = std::hypot(y.velocity_ned(0), y.velocity_ned(1));
    v.ground_track_rad = std::atan2(y.velocity_ned(1), y.velocity_ned(0));
    v.altitude_rate_up_mps = -y.velocity_ned(2);
    v.table_clamped = y.clamped_lookups > 0;
    v.operating_point_updates = 0;
    vehicle_.Write(v);

    std::int64_t clamped = 0;
    for (auto n : state_.clamped) clamped += n;
    msg::AirplaneStatus a{};
    a.time_s = s.time_s;
    a.on_ground = y.on_ground;
    a.stalled = y.stalled;
    a.stall_warning = y.stall_warning;
    a.stalls = state_.stalls;
    a.height_m = y.altitude_m;
    a.wheel_height_m = y.wheel_height_m;
    a.indicated_airspeed_mps = y.indicated_airspeed;
    a.mach = y.mach;
    a.load_factor = y.load_factor;
    a.ball_angle_rad = y.ball_angle;
    a.rate_of_climb_mps = y.rate_of_climb;
    a.lift_coefficient = y.lift_coefficient;
    a.drag_coefficient = y.drag_coefficient;
    a.thrust_total_n = y.thrust_total_n;
    a.normal_force_n = y.normal_force_n;
    a.touchdown_sink_rate_mps = state_.last_touchdown_sink_rate;
    a.clamped_lookups = clamped;
    a.elevator_rad = held_.elevator;
    a.aileron_rad = now_ch[2];
    a.rudder_rad = held_.rudder;
    a.throttle = held_.throttle[0];
    a.flap_rad = held_.flap;
    a.gear_down = held_.gear;
    a.brake_left = held_.brake_left;
    a.brake_right = held_.brake_right;
    status_.Write(a);

    msg::ControlFeel f{};
    f.column_force_n = y.column_force_n;
    f.wheel_force_n = y.wheel_force_n;
    f.pedal_force_n = y.pedal_force_n;
    f.elevator_hinge_moment_nm = y.elevator_hinge_moment;
    f.aileron_left_hinge_moment_nm = y.aileron_left_hinge_moment;
    f.aileron_right_hinge_moment_nm = y.aileron_right_hinge_moment;
    f.rudder_hinge_moment_nm = y.rudder_hinge_moment;
    f.dynamic_pressure_pa = y.dynamic_pressure;
    f.buffet = y.buffet;
    f.stall_warning = y.stall_warning;
    feel_.Write(f);

    // The run's envelope, for the summary.
    if (!y.on_ground) {
      max_height_m_ = std::max(max_height_m_, y.altitude_m);
      min_height_m_ = std::min(min_height_m_, y.altitude_m);
      min_airspeed_mps_ = std::min(min_airspeed_mps_, y.true_airspeed);
      max_alpha_rad_ = std::max(max_alpha_rad_, y.alpha);
    }
    if (y.stall_warning && s.step > 0) stall_warning_s_ += s.dt_s;
    // The last lift-off and the last touchdown (a skip after rotation counts as a touchdown).
    if (s.step > 0 && was_on_ground_ && !y.on_ground) {
      liftoff_time_s_ = s.time_s;
      liftoff_distance_m_ = (y.position_ned - trim_.position_ned).head<2>().norm();
    }
    if (s.step > 0 && !was_on_ground_ && y.on_ground) {
      touchdown_time_s_ = s.time_s;
      ++touchdowns_;
    }
    was_on_ground_ = y.on_ground;
    final_groundspeed_mps_ = v.groundspeed_mps;
    if (y.clamped_lookups > 0 && !warned_clamp_) {
      warned_clamp_ = true;
      log::Warning("avfed fixedwing '" + name_ + "'",
                   "a table lookup left its axis at instant " + std::to_string(s.instant) +
                       " (t = " + std::to_string(s.time_s) + " s): clamped to the table's end (" +
                       fw::AirplaneModel::ClampSummary(state_.clamped) + "); the summary counts them all");
    }
  } catch (const fw::NonFiniteStateError& e) {
    throw std::runtime_error("federate '" + name_ + "' at instant " + std::to_string(s.instant) + ": " + e.what());
  }
}

void FixedWing::Finish() {
  const std::string who = "avfed fixedwing '" + name_ + "'";
  constexpr double kDeg = 180 / 3.14159265358979323846;
  char line[320];
  if (max_height_m_ >= min_height_m_) {
    std::snprintf(line, sizeof line,
                  "summary: airborne height %.2f .. %.2f m, minimum airspeed %.2f m/s, maximum alpha %.2f deg, "
                  "stalls %lld, stall warning %.2f s, on ground at end %s, last touchdown sink rate %.2f m/s",
                  min_height_m_, max_height_m_, min_airspeed_mps_, max_alpha_rad_ * kDeg,
                  static_cast<long long>(state_.stalls), stall_warning_s_, state_.on_ground ? "yes" : "no",
                  state_.last_touchdown_sink_rate == 0 ? 0.0 : state_.last_touchdown_sink_rate);
  } else {
    std::snprintf(line, sizeof line, "summary: never airborne, stalls %lld, on ground at end yes",
                  static_cast<long long>(state_.stalls));
  }
  log::Info(who, line);
  if (liftoff_time_s_ >= 0 || touchdown_time_s_ >= 0 || state_.on_ground) {
    std::snprintf(line, sizeof line,
                  "ground: last lift-off at %.2f s, %.1f m from the start (-1: none), touchdowns %d, the last at "
                  "%.2f s, final groundspeed %.2f m/s",
                  liftoff_time_s_, liftoff_distance_m_, touchdowns_, touchdown_time_s_, final_groundspeed_mps_);
    log::Info(who, line);
  }
  const std::string clamped = fw::AirplaneModel::ClampSummary(state_.clamped);
  if (!clamped.empty())
    log::Warning(who, "table lookups out of range, clamped to the tables' ends (steps per table): " + clamped);
}

FixedWingAutopilot::FixedWingAutopilot(Context& ctx)
    : name_(ctx.name()),
      vehicle_(ctx.In<msg::HelicopterOutput>(ctx.config().String("vehicle_topic", topics::kVehicle))),
      status_(ctx.In<msg::AirplaneStatus>(ctx.config().String("status_topic", topics::kAirplaneStatus))),
      pilot_(ctx.In<msg::PilotStick>(ctx.config().String("pilot_topic", topics::kPilotSticks))),
      out_(ctx.Out<msg::SurfaceCommand>(ctx.config().String("topic", topics::kSurfaceCommands))) {
  const fw::AutopilotConfig cfg = mc::ReadAutopilotConfig(ctx.config());
  field_height_m_ = cfg.field_height_m;
  model_.emplace(cfg);
}

void FixedWingAutopilot::Step(const StepInfo& s) {
  const auto& v = vehicle_.Value();
  fw::AutopilotInputs in;
  in.latitude_rad = v.latitude_rad, in.longitude_rad = v.longitude_rad;
  in.height_m = -v.altitude_down_m;
  in.climb_rate_mps = v.altitude_rate_up_mps;
  in.airspeed_mps = v.true_airspeed_mps;
  in.roll_rad = v.roll_rad, in.pitch_rad = v.pitch_rad, in.yaw_rad = v.yaw_rad;
  in.p_radps = v.rates_body_radps[0], in.q_radps = v.rates_body_radps[1], in.r_radps = v.rates_body_radps[2];
  in.sideslip_rad = v.sideslip_rad;
  in.wheel_height_m = in.height_m - field_height_m_;
  if (const auto* a = status_.Get()) {
    in.have_status = true;
    in.on_ground = a->on_ground;
    in.wheel_height_m = a->wheel_height_m;
    in.elevator_rad = a->elevator_rad, in.aileron_rad = a->aileron_rad, in.rudder_rad = a->rudder_rad;
    in.throttle = a->throttle, in.flap_rad = a->flap_rad, in.gear_down = a->gear_down;
  }
  if (const auto* p = pilot_.Get()) {
    in.have_pilot = true;
    const double stick[4] = {p->longitudinal_m, p->collective_m, p->lateral_m, p->directional_m};
    for (int k = 0; k < 4; ++k) in.pilot_stick_m[k] = stick[k], in.pilot_engaged[k] = p->engaged[k];
  }
  const fw::AutopilotOutputs o = model_->Step(in, s.time_s, s.dt_s, state_);
  const std::size_t reached = static_cast<std::size_t>(state_.waypoint) + (state_.waypoints_done ? 1 : 0);
  while (waypoint_times_s_.size() < reached) waypoint_times_s_.push_back(s.time_s);
  msg::SurfaceCommand c{};
  c.elevator_rad = o.elevator_rad;
  c.aileron_rad = o.aileron_rad;
  c.rudder_rad = o.rudder_rad;
  c.throttle = o.throttle;
  c.flap_rad = o.flap_rad;
  c.gear_down = o.gear_down;
  c.brake_left = o.brake_left;
  c.brake_right = o.brake_right;
  c.valid = true;
  out_.Write(c);
}

void FixedWingAutopilot::Finish() {
  const std::size_t n = model_->config().waypoints.size();
  if (n == 0) return;
  std::string times;
  for (double t : waypoint_times_s_) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%.2f", times.empty() ? "" : ", ", t);
    times += b;
  }
  log::Info("avfed fixedwing_autopilot '" + name_ + "'", "waypoints reached " +
                                                             std::to_string(waypoint_times_s_.size()) + " of " +
                                                             std::to_string(n) + " (at t = " + times + " s)");
}

AVFED_REGISTER_FEDERATE(FixedWing, "fixedwing");
AVFED_REGISTER_FEDERATE(FixedWingAutopilot, "fixedwing_autopilot");

}  // namespace avfed::avionics
