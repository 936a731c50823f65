#include "avfed/models/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "avfed/models/sensor_errors.hpp"

namespace avfed::models::guidance {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTurnDoneRad = 0.5 * kPi / 180.0;  // the fly-by turn ends within 0.5 deg of the course
constexpr double kMinTurnSpeed = 5.0;               // below: no bank dynamics (hover, final)
constexpr double kMinHeadingAirspeed = 5.0;         // below: the heading command is held
constexpr double kMinTrackHeadingSpeed = 5.0;       // below: "track" puts the nose into the relative wind
constexpr double kCalmWindMps = 1.0;                // below: the final approach starts anywhere on the circle
constexpr double kFinalUpwindRad = 30.0 * kPi / 180.0;  // final approach within this of the upwind direction
constexpr double kHoverCaptureM = 5.0;              // hover phase within this of the pad
constexpr double kBrakingMargin = 1.25;              // the speed command's rate limit over the braking curve's

struct Ne {
  double n = 0, e = 0;
};

// Flat-Earth projection in the north-east plane of (lat0, lon0).
Ne ToLocal(double lat0, double lon0, double lat, double lon, double re) {
  return {(lat - lat0) * re, WrapPi(lon - lon0) * re * std::cos(lat0)};
}
void FromLocal(double lat0, double lon0, Ne p, double re, double& lat, double& lon) {
  lat = lat0 + p.n / re;
  lon = lon0 + p.e / (re * std::cos(lat0));
}

double Clamp(double x, double lim) { return std::clamp(x, -lim, lim); }

// C_b^n for yaw-pitch-roll Euler angles (memo eq. 22 order); returns C_b^n' v (NED -> body).
std::array<double, 3> NedToBody(double phi, double theta, double psi, const std::array<double, 3>& v) {
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  const double c[3][3] = {{ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp},
                          {ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp},
                          {-st, sf * ct, cf * ct}};
  std::array<double, 3> b{};
  for (int j = 0; j < 3; ++j) b[j] = c[0][j] * v[0] + c[1][j] * v[1] + c[2][j] * v[2];
  return b;
}

}  // namespace

double WrapPi(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a;
}

double TurnRadius(const GuidanceConfig& c, double speed_mps) {
  return speed_mps * speed_mps / (c.gravity_mps2 * std::tan(c.max_bank_rad));
}

double LegCourse(const GuidanceConfig& c, std::size_t from) {
  const Waypoint& a = c.waypoints[from];
  const Waypoint& b = c.waypoints[from + 1];
  const Ne d = ToLocal(a.lat_rad, a.lon_rad, b.lat_rad, b.lon_rad, c.earth_radius_m);
  return std::atan2(d.e, d.n);
}

double LegLength(const GuidanceConfig& c, std::size_t from) {
  const Waypoint& a = c.waypoints[from];
  const Waypoint& b = c.waypoints[from + 1];
  const Ne d = ToLocal(a.lat_rad, a.lon_rad, b.lat_rad, b.lon_rad, c.earth_radius_m);
  return std::hypot(d.n, d.e);
}

double LegClimbRate(const GuidanceConfig& c, std::size_t from) {
  const double own = c.waypoints[from].descent_rate_mps;
  return c.waypoint_descent_rates && !std::isnan(own) ? std::fabs(own) : c.climb_rate_mps;
}

double SwitchDistance(const GuidanceConfig& c, std::size_t at) {
  if (at == 0 || at + 1 >= c.waypoints.size()) return 0.0;
  // Roll-in anticipation: half the time to roll to the turn's bank (the bank limit) at the roll
  // rate limit, at the waypoint's velocity.
  return TurnLead(c, at) + 0.5 * c.waypoints[at].velocity_mps * c.max_bank_rad / c.roll_rate_limit_rad_s;
}

double TurnLead(const GuidanceConfig& c, std::size_t at) {
  if (at == 0 || at + 1 >= c.waypoints.size()) return 0.0;
  const double dchi = WrapPi(LegCourse(c, at) - LegCourse(c, at - 1));
  return TurnRadius(c, c.waypoints[at].velocity_mps) * std::tan(0.5 * std::fabs(dchi));
}

void Validate(const GuidanceConfig& c, std::string_view path) {
  const std::size_t n = c.waypoints.size();
  if (n == 0) ConfigFail(path, "waypoints", "at least one waypoint is required");
  if (n > kMaxWaypoints) ConfigFail(path, "waypoints", "at most 10 waypoints (got " + std::to_string(n) + ")");
  if (c.model == GuidanceModel::kEnroute && n < 2)
    ConfigFail(path, "waypoints", "the enroute model needs at least two waypoints (one waypoint: spiral_descent)");
  if (!(c.max_bank_rad > 0.0 && c.max_bank_rad < 1.2)) ConfigFail(path, "max_bank_deg", "must be in (0, 68.75) deg");
  if (!(c.acceleration_limit_mps2 > 0.0)) ConfigFail(path, "acceleration_limit_mps2", "must be > 0");
  if (!(c.climb_rate_limit_mps > 0.0)) ConfigFail(path, "climb_rate_limit_mps", "must be > 0");
  if (!(c.altitude_gain_per_s >= 0.0)) ConfigFail(path, "altitude_gain_per_s", "must be >= 0");
  if (!(c.climb_rate_mps > 0.0 && c.climb_rate_mps <= c.climb_rate_limit_mps))
    ConfigFail(path, "climb_rate_mps", "must be in (0, climb_rate_limit_mps]");
  if (!(c.altitude_capture_gain_per_s > 0.0)) ConfigFail(path, "altitude_capture_gain_per_s", "must be > 0");
  if (!(c.climb_acceleration_mps2 > 0.0)) ConfigFail(path, "climb_acceleration_mps2", "must be > 0");
  if (!(c.lookahead_m > 0.0)) ConfigFail(path, "lookahead_m", "must be > 0");
  if (!(c.roll_rate_limit_rad_s > 0.0)) ConfigFail(path, "roll_rate_limit_deg_s", "must be > 0");
  if (!(c.track_gain_per_s > 0.0)) ConfigFail(path, "track_gain_per_s", "must be > 0");
  if (!(c.heading_rate_limit_rad_s > 0.0)) ConfigFail(path, "heading_rate_limit_deg_s", "must be > 0");
  for (std::size_t k = 0; k < n; ++k) {
    const std::string key = "waypoints[" + std::to_string(k) + "]";
    const Waypoint& w = c.waypoints[k];
    if (!(w.velocity_mps > 0.0)) ConfigFail(path, key + ".velocity_mps", "must be > 0");
    if (!(std::fabs(w.lat_rad) < 1.4)) ConfigFail(path, key + ".latitude_deg", "must be within +-80 deg");
    if (c.waypoint_descent_rates && !std::isnan(w.descent_rate_mps) &&
        !(w.descent_rate_mps != 0.0 && std::fabs(w.descent_rate_mps) <= c.climb_rate_limit_mps))
      ConfigFail(path, key + ".descent_rate_mps", "must be non-zero and within climb_rate_limit_mps");
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double len = LegLength(c, k);
    const double need_lead = SwitchDistance(c, k) + SwitchDistance(c, k + 1);
    const double radius = TurnRadius(c, std::max(c.waypoints[k].velocity_mps, c.waypoints[k + 1].velocity_mps));
    const double need = std::max(need_lead, radius);
    if (!(len >= need) || !std::isfinite(need_lead))
      ConfigFail(path, "waypoints[" + std::to_string(k + 1) + "]",
                 "waypoint closer than the turn radius allows: leg " + std::to_string(k) + " is " +
                     std::to_string(len) + " m, the turns need " + std::to_string(need) + " m");
  }
  if (c.model == GuidanceModel::kSpiralDescent) {
    const SpiralConfig& s = c.spiral;
    const std::string sp = std::string(path) + ".spiral";
    if (!(s.airspeed_mps > 0.0)) ConfigFail(sp, "airspeed_mps", "must be > 0");
    const double rmin = TurnRadius(c, s.airspeed_mps);
    if (!(s.radius_m >= rmin))
      ConfigFail(sp, "radius_m", "below the minimum turn radius " + std::to_string(rmin) + " m at the spiral airspeed");
    if (s.direction != 1 && s.direction != -1) ConfigFail(sp, "direction", "must be \"right\" or \"left\"");
    if (!(s.descent_rate_mps > 0.0 && s.descent_rate_mps <= c.climb_rate_limit_mps))
      ConfigFail(sp, "descent_rate_mps", "must be in (0, climb_rate_limit_mps]");
    if (!(s.final_height_m >= 0.0)) ConfigFail(sp, "final_height_m", "must be >= 0");
    if (!(s.hover_height_m >= 0.0 && s.hover_height_m <= s.final_height_m))
      ConfigFail(sp, "hover_height_m", "must be in [0, final_height_m]");
    if (!(s.final_descent_rate_mps > 0.0 && s.final_descent_rate_mps <= c.climb_rate_limit_mps))
      ConfigFail(sp, "final_descent_rate_mps", "must be in (0, climb_rate_limit_mps]");
    if (!(s.approach_gain_per_s > 0.0)) ConfigFail(sp, "approach_gain_per_s", "must be > 0");
    if (!(s.approach_deceleration_mps2 > 0.0)) ConfigFail(sp, "approach_deceleration_mps2", "must be > 0");
  }
}

Guidance::Guidance(const GuidanceConfig& c) : c_(c) {
  Validate(c_);
  centre_lat_ = std::isnan(c_.spiral.centre_lat_rad) ? c_.spiral.pad_lat_rad : c_.spiral.centre_lat_rad;
  centre_lon_ = std::isnan(c_.spiral.centre_lon_rad) ? c_.spiral.pad_lon_rad : c_.spiral.centre_lon_rad;
}

GuidanceOutput Guidance::Step(const GuidanceInputs& in, double /*time_s*/, double dt_s, GuidanceState& s) const {
  const auto& wp = c_.waypoints;
  const std::size_t n = wp.size();
  const double re = c_.earth_radius_m;
  const SpiralConfig& sp = c_.spiral;
  const double vgh = std::hypot(in.velocity_ned_mps[0], in.velocity_ned_mps[1]);
  GuidanceOutput o;

  if (!s.started) {
    s.started = true;
    s.leg = 0;
    s.groundspeed_cmd_mps = wp[0].velocity_mps;
    if (n == 1) {
      s.phase = Phase::kSpiral;
      s.z_ref_m = in.altitude_down_m;
      s.track_ref_rad = vgh > 1.0 ? std::atan2(in.velocity_ned_mps[1], in.velocity_ned_mps[0]) : 0.0;
    } else {
      s.phase = Phase::kEnroute;
      s.track_ref_rad = LegCourse(c_, 0);
      s.z_ref_m = wp[0].altitude_down_m;  // the nominal trajectory starts at the first waypoint
    }
  }

  // LEGSWCH.
  while (s.phase == Phase::kEnroute) {
    const std::size_t k = static_cast<std::size_t>(s.leg);
    const Waypoint& a = wp[k];
    const double chi = LegCourse(c_, k), len = LegLength(c_, k);
    const Ne p = ToLocal(a.lat_rad, a.lon_rad, in.lat_rad, in.lon_rad, re);
    const double along = p.n * std::cos(chi) + p.e * std::sin(chi);
    const bool last = (k + 2 == n);
    if (!last && len - along <= SwitchDistance(c_, k + 1)) {
      ++s.leg;
      s.turning = true;
      continue;
    }
    if (last && along >= len) s.phase = c_.model == GuidanceModel::kSpiralDescent ? Phase::kSpiral : Phase::kComplete;
    break;
  }

  // CLIMB: the reference altitude moves toward `target` at `rate`, captured exponentially.
  auto climb_toward = [&](double target, double rate) {
    const double togo = target - s.z_ref_m;
    const double wanted = std::copysign(std::min(rate, c_.altitude_capture_gain_per_s * std::fabs(togo)), togo);
    s.zdot_ref_mps += Clamp(wanted - s.zdot_ref_mps, c_.climb_acceleration_mps2 * dt_s);
    s.z_ref_m += s.zdot_ref_mps * dt_s;
    return s.zdot_ref_mps;
  };

  double v_target = 0, chi_target = s.track_ref_rad, z_nom = in.altitude_down_m, zdot_nom = 0, omega_ff = 0;
  Ne nominal_local;
  double nom_lat0 = 0, nom_lon0 = 0;
  if (s.phase == Phase::kEnroute || s.phase == Phase::kComplete) {
    const std::size_t k = static_cast<std::size_t>(s.leg);
    const Waypoint& a = wp[k];
    const Waypoint& b = wp[k + 1];
    const double chi = LegCourse(c_, k), len = LegLength(c_, k);
    const Ne p = ToLocal(a.lat_rad, a.lon_rad, in.lat_rad, in.lon_rad, re);
    const double along = p.n * std::cos(chi) + p.e * std::sin(chi);
    const double cross = -p.n * std::sin(chi) + p.e * std::cos(chi);
    v_target = b.velocity_mps;  // VELCOM
    zdot_nom = climb_toward(b.altitude_down_m, LegClimbRate(c_, k));
    z_nom = s.z_ref_m;
    // LATTURN: during the fly-by turn the track moves at the turn rate alone; then the
    // cross-track correction holds the aircraft on the leg.
    if (s.turning && std::fabs(WrapPi(chi - s.track_ref_rad)) < kTurnDoneRad) s.turning = false;
    chi_target = s.turning ? chi : chi - Clamp(std::atan(cross / c_.lookahead_m), c_.max_intercept_rad);
    o.cross_track_m = cross;
    o.along_track_to_go_m = len - along;
    nom_lat0 = a.lat_rad;
    nom_lon0 = a.lon_rad;
    nominal_local = {along * std::cos(chi), along * std::sin(chi)};  // PSITION
  } else {
    const Ne pc = ToLocal(centre_lat_, centre_lon_, in.lat_rad, in.lon_rad, re);
    const Ne pp = ToLocal(sp.pad_lat_rad, sp.pad_lon_rad, in.lat_rad, in.lon_rad, re);
    const double z_final = sp.pad_altitude_down_m - sp.final_height_m;
    const double z_hover = sp.pad_altitude_down_m - sp.hover_height_m;
    const double dist_pad = std::hypot(pp.n, pp.e);
    const double bearing_pad = std::atan2(-pp.e, -pp.n);
    const double wind_h = std::hypot(in.wind_ned_mps[0], in.wind_ned_mps[1]);
    const double upwind = std::atan2(-in.wind_ned_mps[1], -in.wind_ned_mps[0]);
    const bool into_wind = wind_h <= kCalmWindMps || std::fabs(WrapPi(bearing_pad - upwind)) < kFinalUpwindRad;
    if (s.phase == Phase::kSpiral && std::fabs(s.z_ref_m - z_final) < 0.5 &&
        std::fabs(in.altitude_down_m - z_final) < 5.0 && into_wind)
      s.phase = Phase::kFinal;
    if (s.phase == Phase::kFinal && dist_pad < kHoverCaptureM && vgh < 1.0 &&
        std::fabs(in.altitude_down_m - z_hover) < 2.0)
      s.phase = Phase::kHover;
    if (s.phase == Phase::kSpiral) {
      const double r = std::hypot(pc.n, pc.e);
      const double beta = std::atan2(pc.e, pc.n);
      const double d = sp.direction;
      chi_target =
          WrapPi(beta + d * 0.5 * kPi + d * Clamp(std::atan((r - sp.radius_m) / c_.lookahead_m), c_.max_intercept_rad));
      // Wind triangle along the commanded track for the commanded airspeed.
      const double wt = in.wind_ned_mps[0] * std::cos(chi_target) + in.wind_ned_mps[1] * std::sin(chi_target);
      const double wn = -in.wind_ned_mps[0] * std::sin(chi_target) + in.wind_ned_mps[1] * std::cos(chi_target);
      v_target = std::max(0.0, wt + std::sqrt(std::max(0.0, sp.airspeed_mps * sp.airspeed_mps - wn * wn)));
      omega_ff = d * s.groundspeed_cmd_mps / sp.radius_m;  // the circle's turn rate (feed-forward)
      zdot_nom = climb_toward(z_final, sp.descent_rate_mps);
      z_nom = s.z_ref_m;
      nom_lat0 = centre_lat_;
      nom_lon0 = centre_lon_;
      nominal_local = {sp.radius_m * std::cos(beta), sp.radius_m * std::sin(beta)};
      o.cross_track_m = d * (sp.radius_m - r);  // positive right of the circle's direction of travel
      o.along_track_to_go_m = std::fabs(z_final - s.z_ref_m) / sp.descent_rate_mps * v_target;
    } else {
      // Final approach to the pad on a braking curve, then the hover over it.
      if (dist_pad > 1.0) chi_target = bearing_pad;
      const double braking = std::sqrt(2.0 * sp.approach_deceleration_mps2 * dist_pad);
      v_target = std::min({sp.airspeed_mps, braking, sp.approach_gain_per_s * dist_pad});
      zdot_nom = climb_toward(z_hover, sp.final_descent_rate_mps);
      z_nom = s.z_ref_m;
      nom_lat0 = sp.pad_lat_rad;
      nom_lon0 = sp.pad_lon_rad;
      nominal_local = {0.0, 0.0};
      o.along_track_to_go_m = dist_pad;
    }
  }

  // Overrides, channel by channel: pilot > ATC > automatic.
  auto pick = [&](bool pilot_set, double pilot_v, bool atc_set, double atc_v, double& target, Source& src) {
    if (pilot_set) {
      target = pilot_v;
      src = Source::kPilot;
    } else if (atc_set) {
      target = atc_v;
      src = Source::kAtc;
    } else {
      src = Source::kAuto;
    }
  };
  pick(in.pilot.groundspeed_set, in.pilot.groundspeed_mps, in.atc.groundspeed_set, in.atc.groundspeed_mps, v_target,
       o.source[0]);
  pick(in.pilot.track_set, in.pilot.track_rad, in.atc.track_set, in.atc.track_rad, chi_target, o.source[1]);
  const double z_auto = z_nom;
  pick(in.pilot.altitude_set, in.pilot.altitude_down_m, in.atc.altitude_set, in.atc.altitude_down_m, z_nom,
       o.source[2]);
  if (z_nom != z_auto) zdot_nom = 0.0;  // an altitude override is held, not ramped
  double climb_override = 0.0;
  pick(in.pilot.climb_rate_set, in.pilot.climb_rate_mps, in.atc.climb_rate_set, in.atc.climb_rate_mps, climb_override,
       o.source[3]);

  // Bounded rates (near the pad: enough to follow the braking curve).
  const bool near_pad = s.phase == Phase::kFinal || s.phase == Phase::kHover;
  const double accel_limit = near_pad ? std::max(c_.acceleration_limit_mps2, kBrakingMargin * sp.approach_deceleration_mps2)
                                      : c_.acceleration_limit_mps2;
  const double dv = std::max(0.0, v_target) - s.groundspeed_cmd_mps;
  s.groundspeed_cmd_mps += Clamp(dv, accel_limit * dt_s);
  const double vg = s.groundspeed_cmd_mps;
  // LATTURN: desired track rate = feed-forward + track_gain x track error, at most the fly-by
  // arc's rate (radius of the waypoint's velocity, the lead LEGSWCH used) or the bank limit; the
  // bank command follows it at the roll-rate limit and the track moves at the coordinated-turn
  // rate of that bank, so bank and track commands are continuous.
  const double omega_max = s.turning ? vg / TurnRadius(c_, wp[static_cast<std::size_t>(s.leg)].velocity_mps)
                                     : c_.gravity_mps2 * std::tan(c_.max_bank_rad) / std::max(vg, 5.0);
  const double track_err = WrapPi(chi_target - s.track_ref_rad);
  const double omega_d = Clamp(omega_ff + c_.track_gain_per_s * track_err, omega_max);
  double omega = omega_d;
  if (vg >= kMinTurnSpeed) {
    const double bank_d = std::atan(vg * omega_d / c_.gravity_mps2);
    s.bank_cmd_rad += Clamp(bank_d - s.bank_cmd_rad, c_.roll_rate_limit_rad_s * dt_s);
    omega = c_.gravity_mps2 * std::tan(s.bank_cmd_rad) / vg;
    s.track_ref_rad = WrapPi(s.track_ref_rad + omega * dt_s);
  } else if (near_pad) {
    // Slow over the pad the helicopter translates in any direction: the velocity command points
    // at the pad, with no turn (the bank command returns to level at the roll-rate limit).
    omega = 0.0;
    s.bank_cmd_rad += Clamp(-s.bank_cmd_rad, c_.roll_rate_limit_rad_s * dt_s);
    s.track_ref_rad = WrapPi(chi_target);
  } else {
    s.bank_cmd_rad = std::atan(vg * omega / c_.gravity_mps2);
    s.track_ref_rad = WrapPi(s.track_ref_rad + omega * dt_s);
  }
  o.turn_rate_radps = omega;
  double zdot_cmd = (o.source[3] != Source::kAuto)
                        ? -climb_override
                        : zdot_nom + c_.altitude_gain_per_s * (z_nom - in.altitude_down_m);  // ALTHOLD
  zdot_cmd = Clamp(zdot_cmd, c_.climb_rate_limit_mps);

  o.groundspeed_mps = vg;
  o.track_rad = s.track_ref_rad;
  o.altitude_down_m = z_nom;
  o.climb_rate_mps = -zdot_cmd;
  o.bank_rad = s.bank_cmd_rad;
  o.velocity_ned_mps = {vg * std::cos(o.track_rad), vg * std::sin(o.track_rad), zdot_cmd};
  const double an = o.velocity_ned_mps[0] - in.wind_ned_mps[0], ae = o.velocity_ned_mps[1] - in.wind_ned_mps[1];
  // Heading: "track" along the commanded track; "crab" (and near the pad or slow) along the
  // commanded air velocity, held below kMinHeadingAirspeed (the air vector's direction is
  // undefined near hover); moved at most at heading_rate_limit.
  const double air_h = std::hypot(an, ae);
  const bool on_track = c_.heading_mode == HeadingMode::kTrack && !near_pad && vg >= kMinTrackHeadingSpeed;
  // Near the pad the relative wind is the wind itself once slow: into it down to a light breeze.
  const bool has_target = on_track || air_h > (near_pad ? kCalmWindMps : kMinHeadingAirspeed);
  const double target = on_track ? o.track_rad : std::atan2(ae, an);
  if (!s.heading_started) {
    s.heading_started = true;
    s.heading_cmd_rad = has_target ? target : in.yaw_rad;
  }
  const double heading_target = has_target ? target : s.heading_cmd_rad;
  s.heading_cmd_rad =
      WrapPi(s.heading_cmd_rad + Clamp(WrapPi(heading_target - s.heading_cmd_rad), c_.heading_rate_limit_rad_s * dt_s));
  o.heading_rad = s.heading_cmd_rad;
  // Commanded horizontal airspeed along the commanded heading, signed (negative = rearward flight):
  // the STABDER operating point and the control computer's gain schedule.
  o.airspeed_mps = an * std::cos(o.heading_rad) + ae * std::sin(o.heading_rad);
  o.lateral_airspeed_mps = -an * std::sin(o.heading_rad) + ae * std::cos(o.heading_rad);
  const std::array<double, 3> dvn = {o.velocity_ned_mps[0] - in.velocity_ned_mps[0],
                                     o.velocity_ned_mps[1] - in.velocity_ned_mps[1],
                                     o.velocity_ned_mps[2] - in.velocity_ned_mps[2]};
  o.velocity_error_body_mps = NedToBody(in.roll_rad, in.pitch_rad, in.yaw_rad, dvn);
  FromLocal(nom_lat0, nom_lon0, nominal_local, re, o.nominal_lat_rad, o.nominal_lon_rad);
  o.nominal_altitude_down_m = z_nom;
  o.leg_index = s.leg;
  o.phase = s.phase;
  return o;
}

Override OverrideScript::At(double time_s) const {
  Override o;
  for (const OverrideSegment& seg : segments) {
    if (!(time_s >= seg.start_s && time_s < seg.end_s)) continue;
    const Override& c = seg.command;
    if (c.groundspeed_set) {
      o.groundspeed_set = true;
      o.groundspeed_mps = c.groundspeed_mps;
    }
    if (c.track_set) {
      o.track_set = true;
      o.track_rad = c.track_rad;
    }
    if (c.altitude_set) {
      o.altitude_set = true;
      o.altitude_down_m = c.altitude_down_m;
    }
    if (c.climb_rate_set) {
      o.climb_rate_set = true;
      o.climb_rate_mps = c.climb_rate_mps;
    }
  }
  return o;
}

void ValidateOverrideSources(const GuidanceConfig& c, bool atc_federate_present, bool pilot_federate_present,
                             std::string_view path) {
  if (c.accept_pilot_overrides && !pilot_federate_present)
    ConfigFail(path, "accept_pilot_overrides", "pilot overrides need a pilot federate in the run");
  if (c.accept_atc_overrides && !atc_federate_present)
    ConfigFail(path, "accept_atc_overrides", "ATC overrides need an ATC federate in the run");
}

}  // namespace avfed::models::guidance
