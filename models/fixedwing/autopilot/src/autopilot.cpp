#include "avfed/models/fixedwing/autopilot.hpp"

#include <algorithm>
#include <cmath>

namespace avfed::models::fixedwing {

namespace {

constexpr double kPi = 3.14159265358979323846;

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

double WrapPi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

[[noreturn]] void Bad(const std::string& key, const std::string& why) { throw AutopilotConfigError(key + ": " + why); }

}  // namespace

const char* ModeName(AutopilotMode m) {
  switch (m) {
    case AutopilotMode::kHold:
      return "hold";
    case AutopilotMode::kWaypoints:
      return "waypoints";
    case AutopilotMode::kTakeoff:
      return "takeoff";
    case AutopilotMode::kLanding:
      return "landing";
    case AutopilotMode::kManual:
      return "manual";
  }
  return "?";
}

void AutopilotConfig::Validate() const {
  if (segments.empty()) Bad("segments", "needs at least one segment");
  if (segments.front().start_s != 0) Bad("segments[0].start_s", "the first segment must start at 0");
  for (std::size_t i = 1; i < segments.size(); ++i)
    if (!(segments[i].start_s > segments[i - 1].start_s))
      Bad("segments[" + std::to_string(i) + "].start_s", "segments must start at increasing times");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& g = segments[i];
    const std::string at = "segments[" + std::to_string(i) + "]";
    if (g.mode == AutopilotMode::kWaypoints && waypoints.empty())
      Bad(at + ".mode", "\"waypoints\" needs a `waypoints` list");
    if (g.mode == AutopilotMode::kTakeoff && !(takeoff.rotation_airspeed_mps > 0 && takeoff.climb_airspeed_mps > 0))
      Bad("takeoff", "\"takeoff\" needs rotation_airspeed_mps and climb_airspeed_mps > 0");
    if (g.throttle < 0 || g.throttle > 1) Bad(at + ".throttle", "must be within 0..1");
    if (g.gear_down < 0 || g.gear_down > 1) Bad(at + ".gear_down", "must be within 0..1");
    if ((g.mode == AutopilotMode::kHold || g.mode == AutopilotMode::kLanding) && !(g.airspeed_mps > 0))
      Bad(at + ".airspeed_mps", "must be > 0 in mode \"" + std::string(ModeName(g.mode)) + "\"");
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    if (!(waypoints[i].airspeed_mps > 0)) Bad("waypoints[" + std::to_string(i) + "].velocity_mps", "must be > 0");
  if (!(capture_radius_m > 0)) Bad("capture_radius_m", "must be > 0");
  if (!(landing.glide_path_rad > 0 && landing.glide_path_rad < 0.3))
    Bad("landing.glide_path_deg", "must be within 0..17");
  if (!(landing.flare_height_m > 0)) Bad("landing.flare_height_m", "must be > 0");
  if (landing.brake < 0 || landing.brake > 1) Bad("landing.brake", "must be within 0..1");
}

Autopilot::Autopilot(AutopilotConfig c) : c_(std::move(c)) { c_.Validate(); }

void Autopilot::DistanceAndBearing(double lat0, double lon0, double lat1, double lon1, double radius_m,
                                   double& distance_m, double& bearing_rad) {
  const double north = (lat1 - lat0) * radius_m;
  const double east = (lon1 - lon0) * radius_m * std::cos(0.5 * (lat0 + lat1));
  distance_m = std::hypot(north, east);
  bearing_rad = std::atan2(east, north);
}

AutopilotOutputs Autopilot::Step(const AutopilotInputs& in, double time_s, double dt_s, AutopilotState& s) const {
  const AutopilotGains& k = c_.gains;
  if (!s.engaged) {
    // Engage on what the airplane holds: the integrators start at its controls and attitude.
    s.engaged = true;
    s.pitch_integral = in.have_status ? in.elevator_rad : 0.0;
    s.climb_integral = in.pitch_rad;
    s.throttle_integral = in.have_status ? in.throttle : 0.0;
    s.aileron_trim = in.have_status ? in.aileron_rad : 0.0;
    s.rudder_trim = in.have_status ? in.rudder_rad : 0.0;
  }
  int seg = 0;
  while (seg + 1 < static_cast<int>(c_.segments.size()) && c_.segments[seg + 1].start_s <= time_s) ++seg;
  const AutopilotSegment& g = c_.segments[seg];
  if (seg != s.segment) {
    s.segment = seg;
    s.pitch_ramp_rad = in.pitch_rad;
    if (g.mode != AutopilotMode::kManual) s.climb_integral = Clamp(in.pitch_rad, k.min_pitch_rad, k.max_pitch_rad);
  }

  AutopilotOutputs o;
  o.mode = g.mode;
  o.segment = seg;
  o.flap_rad = g.flap_rad;
  o.gear_down = g.gear_down;
  o.height_command_m = g.height_m;
  o.heading_command_rad = g.heading_rad;
  o.airspeed_command_mps = g.airspeed_mps;

  // Targets of the mode.
  bool pitch_from_climb = true;  // else o.pitch_command_rad is set directly
  bool speed_on_throttle = true;
  double throttle_fixed = 0;
  bool speed_on_pitch = false;  // climb-out: full throttle, the pitch holds the airspeed
  switch (g.mode) {
    case AutopilotMode::kHold:
      break;
    case AutopilotMode::kWaypoints: {
      if (!s.waypoints_done) {
        const Waypoint& w = c_.waypoints[s.waypoint];
        double d = 0, b = 0;
        DistanceAndBearing(in.latitude_rad, in.longitude_rad, w.latitude_rad, w.longitude_rad, c_.earth_radius_m, d, b);
        s.final_heading_rad = b;
        if (d < c_.capture_radius_m) {
          if (s.waypoint + 1 < static_cast<int>(c_.waypoints.size()))
            ++s.waypoint;
          else
            s.waypoints_done = true;
        }
      }
      const Waypoint& w = c_.waypoints[s.waypoint];
      o.waypoint = s.waypoint;
      o.height_command_m = w.height_m;
      o.airspeed_command_mps = w.airspeed_mps;
      o.heading_command_rad = s.final_heading_rad;
      break;
    }
    case AutopilotMode::kTakeoff: {
      const TakeoffConfig& t = c_.takeoff;
      o.airspeed_command_mps = t.climb_airspeed_mps;
      if (!s.rotated && in.airspeed_mps >= t.rotation_airspeed_mps) s.rotated = true;
      if (!s.climbed_out && !in.on_ground && in.wheel_height_m >= t.climb_out_height_m) s.climbed_out = true;
      if (in.wheel_height_m < t.flap_retract_height_m)
        o.flap_rad = g.flap_rad;
      else
        o.flap_rad = 0;
      if (!s.climbed_out) {
        pitch_from_climb = false;
        speed_on_throttle = false;
        throttle_fixed = 1;
        o.pitch_command_rad = s.rotated ? t.rotation_pitch_rad : in.pitch_rad;
      } else if (g.height_m - in.height_m > 30) {
        speed_on_pitch = true;
        speed_on_throttle = false;
        throttle_fixed = 1;
      } else {
        o.airspeed_command_mps = g.airspeed_mps > 0 ? g.airspeed_mps : t.climb_airspeed_mps;
      }
      if (in.wheel_height_m > 5) o.gear_down = 0;
      break;
    }
    case AutopilotMode::kLanding: {
      const LandingConfig& l = c_.landing;
      if (in.on_ground && s.touchdown_time_s < 0) s.touchdown_time_s = time_s;
      if (s.touchdown_time_s >= 0) {
        speed_on_throttle = false;
        throttle_fixed = 0;
        pitch_from_climb = false;
        o.pitch_command_rad = 0;
        if (time_s - s.touchdown_time_s >= l.brake_delay_s) o.brake_left = o.brake_right = l.brake;
      } else if (in.wheel_height_m > l.flare_height_m) {
        o.climb_command_mps = -in.airspeed_mps * std::sin(l.glide_path_rad);
      } else {
        speed_on_throttle = false;
        throttle_fixed = 0;
        o.climb_command_mps = -std::max(l.min_sink_mps, l.flare_sink_per_height * in.wheel_height_m);
      }
      break;
    }
    case AutopilotMode::kManual:
      pitch_from_climb = false;
      speed_on_throttle = false;
      throttle_fixed = g.throttle;
      break;
  }

  // Vertical: height -> climb rate -> pitch.
  if (pitch_from_climb) {
    if (speed_on_pitch) {
      // Too fast: pitch up (the integral is the pitch that holds the speed at full throttle).
      const double e = in.airspeed_mps - o.airspeed_command_mps;
      s.climb_integral = Clamp(s.climb_integral + 0.003 * e * dt_s, k.min_pitch_rad, k.max_pitch_rad);
      o.pitch_command_rad = Clamp(s.climb_integral + 0.02 * e, k.min_pitch_rad, k.max_pitch_rad);
    } else {
      if (g.mode != AutopilotMode::kLanding)
        o.climb_command_mps =
            Clamp(k.climb_per_height * (o.height_command_m - in.height_m), -k.max_descent_mps, k.max_climb_mps);
      const double e = o.climb_command_mps - in.climb_rate_mps;
      s.climb_integral =
          Clamp(s.climb_integral + k.pitch_per_climb_integral * e * dt_s, k.min_pitch_rad, k.max_pitch_rad);
      o.pitch_command_rad = Clamp(s.climb_integral + k.pitch_per_climb * e, k.min_pitch_rad, k.max_pitch_rad);
    }
  }
  // Pitch -> elevator (trailing edge down pitches the nose down, hence the signs).
  if (g.mode == AutopilotMode::kManual && !g.hold_pitch) {
    o.elevator_rad = g.elevator_rad;
  } else {
    if (g.mode == AutopilotMode::kManual) {
      const double step = g.pitch_rate_radps > 0 ? g.pitch_rate_radps * dt_s : 1e9;
      s.pitch_ramp_rad += Clamp(g.pitch_rad - s.pitch_ramp_rad, -step, step);
      o.pitch_command_rad = s.pitch_ramp_rad;
    }
    const double e = o.pitch_command_rad - in.pitch_rad;
    s.pitch_integral =
        Clamp(s.pitch_integral - k.elevator_per_pitch_integral * e * dt_s, -k.elevator_limit_rad, k.elevator_limit_rad);
    o.elevator_rad = Clamp(s.pitch_integral - k.elevator_per_pitch * e + k.elevator_per_pitch_rate * in.q_radps,
                           -k.elevator_limit_rad, k.elevator_limit_rad);
  }

  // Speed -> throttle.
  if (speed_on_throttle) {
    const double e = o.airspeed_command_mps - in.airspeed_mps;
    s.throttle_integral = Clamp(s.throttle_integral + k.throttle_per_airspeed_integral * e * dt_s, 0.0, 1.0);
    o.throttle = Clamp(s.throttle_integral + k.throttle_per_airspeed * e, 0.0, 1.0);
  } else {
    o.throttle = throttle_fixed;
    s.throttle_integral = throttle_fixed;  // a later speed hold starts from here
  }

  // Lateral: heading -> bank -> aileron; rudder against sideslip (in the air) or steering (on the
  // ground).
  const double heading_error = WrapPi(o.heading_command_rad - in.yaw_rad);
  const bool heading_loop = g.mode != AutopilotMode::kManual;
  o.bank_command_rad = heading_loop ? Clamp(k.bank_per_heading * heading_error, -k.max_bank_rad, k.max_bank_rad) : 0.0;
  if (g.mode == AutopilotMode::kManual && !g.hold_wings_level) {
    o.aileron_rad = g.aileron_rad;
  } else {
    o.aileron_rad = Clamp(
        s.aileron_trim + k.aileron_per_bank * (o.bank_command_rad - in.roll_rad) - k.aileron_per_roll_rate * in.p_radps,
        -k.aileron_limit_rad, k.aileron_limit_rad);
  }
  if (g.mode == AutopilotMode::kManual) {
    o.rudder_rad = g.rudder_rad;
  } else if (in.on_ground) {
    o.rudder_rad =
        Clamp(s.rudder_trim - k.rudder_per_heading_ground * heading_error + k.rudder_per_yaw_rate_ground * in.r_radps,
              -k.rudder_limit_rad, k.rudder_limit_rad);
  } else {
    o.rudder_rad =
        Clamp(s.rudder_trim - k.rudder_per_sideslip * in.sideslip_rad, -k.rudder_limit_rad, k.rudder_limit_rad);
  }

  // The pilot: a held channel replaces the automatic command, a free one adds to it. Stick forward
  // = elevator trailing edge down, right stick = right roll, right pedal = nose right (rudder -).
  if (in.have_pilot) {
    auto merge = [&](double& out, int channel, double value) { out = in.pilot_engaged[channel] ? value : out + value; };
    merge(o.elevator_rad, 0, c_.stick_elevator_rad_per_m * in.pilot_stick_m[0]);
    merge(o.throttle, 1, c_.stick_throttle_per_m * in.pilot_stick_m[1]);
    merge(o.aileron_rad, 2, c_.stick_aileron_rad_per_m * in.pilot_stick_m[2]);
    merge(o.rudder_rad, 3, -c_.stick_rudder_rad_per_m * in.pilot_stick_m[3]);
    o.throttle = Clamp(o.throttle, 0.0, 1.0);
  }
  ++s.steps;
  return o;
}

}  // namespace avfed::models::fixedwing
