#include "avfed/models/loop_print.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>

namespace avfed::models::print {
namespace {
constexpr double kFt = 0.3048, kIn = 0.0254, kDeg = std::numbers::pi / 180.0;

std::string Format(const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}
double Len(double m, Units u) { return u == Units::kUS ? m / kFt : m; }
const char* LenU(Units u) { return u == Units::kUS ? "ft" : "m"; }
const char* SpdU(Units u) { return u == Units::kUS ? "ft/s" : "m/s"; }
double Stick(double m, Units u) { return u == Units::kUS ? m / kIn : m * 100.0; }
const char* StickU(Units u) { return u == Units::kUS ? "in" : "cm"; }
}  // namespace

std::string Guidance(const guidance::GuidanceOutput& o, double t, Units u) {
  return Format(
      "GUIDANCE   t=%9.3f s  leg %d phase %d  VG %9.3f %s  TRK %8.3f deg  Z %10.3f %s  ZDOT(up) %8.3f %s  "
      "BANK %7.3f deg  HDG %8.3f deg  dU dV dW %8.4f %8.4f %8.4f %s  XTK %9.3f %s  src %d%d%d%d",
      t, o.leg_index, static_cast<int>(o.phase), Len(o.groundspeed_mps, u), SpdU(u), o.track_rad / kDeg,
      Len(o.altitude_down_m, u), LenU(u), Len(o.climb_rate_mps, u), SpdU(u), o.bank_rad / kDeg, o.heading_rad / kDeg,
      Len(o.velocity_error_body_mps[0], u), Len(o.velocity_error_body_mps[1], u), Len(o.velocity_error_body_mps[2], u),
      SpdU(u), Len(o.cross_track_m, u), LenU(u), static_cast<int>(o.source[0]), static_cast<int>(o.source[1]),
      static_cast<int>(o.source[2]), static_cast<int>(o.source[3]));
}

std::string Controller(const control::ControlOutput& o, double t, Units u) {
  return Format(
      "CONTROLLER t=%9.3f s  dB %8.4f  dC %8.4f  dS %8.4f  dR %8.4f %s (total)  pert %8.4f %8.4f %8.4f %8.4f%s", t,
      Stick(o.stick_m[0], u), Stick(o.stick_m[1], u), Stick(o.stick_m[2], u), Stick(o.stick_m[3], u), StickU(u),
      Stick(o.perturbation_m[0], u), Stick(o.perturbation_m[1], u), Stick(o.perturbation_m[2], u),
      Stick(o.perturbation_m[3], u),
      (o.saturated[0] || o.saturated[1] || o.saturated[2] || o.saturated[3]) ? "  SATURATED" : "");
}

std::string Estimator(const estimator::EstimatorOutput& o, double t, Units u) {
  const double sn = std::sqrt(o.covariance_diagonal[0]), se = std::sqrt(o.covariance_diagonal[1]);
  return Format(
      "ESTIMATOR  t=%9.3f s  model %d  LAT %12.7f deg  LON %12.7f deg  Z %10.3f %s  VN VE VD %8.3f %8.3f %8.3f %s  "
      "WIND %7.3f %7.3f %s  sigma N E %8.3f %8.3f %s  used %d",
      t, static_cast<int>(o.model), o.lat_rad / kDeg, o.lon_rad / kDeg, Len(o.z_m, u), LenU(u),
      Len(o.velocity_ned_mps[0], u), Len(o.velocity_ned_mps[1], u), Len(o.velocity_ned_mps[2], u), SpdU(u),
      Len(o.wind_ned_mps[0], u), Len(o.wind_ned_mps[1], u), SpdU(u), Len(sn, u), Len(se, u), LenU(u),
      o.measurements_used);
}

std::string Pilot(const pilot::PilotOutput& o, double t, Units u) {
  return Format("PILOT      t=%9.3f s  source %d  %8.4f%s %8.4f%s %8.4f%s %8.4f%s %s", t, static_cast<int>(o.source),
                Stick(o.displacement_m[0], u), o.engaged[0] ? "*" : " ", Stick(o.displacement_m[1], u),
                o.engaged[1] ? "*" : " ", Stick(o.displacement_m[2], u), o.engaged[2] ? "*" : " ",
                Stick(o.displacement_m[3], u), o.engaged[3] ? "*" : " ", StickU(u));
}

std::string Cockpit(const cockpit::CockpitOutput& o, double t, Units u) {
  return Format(
      "COCKPIT    t=%9.3f s  IAS %8.3f %s  RC %8.3f %s  ALT %10.3f %s  PITCH %7.3f  BANK %7.3f  TURN %7.3f deg/s  "
      "BALL %7.3f  HDG %8.3f deg",
      t, Len(o.indicated_airspeed_mps, u), SpdU(u), Len(o.rate_of_climb_mps, u), SpdU(u), Len(o.altimeter_m, u),
      LenU(u), o.pitch_bar_rad / kDeg, o.horizon_bank_rad / kDeg, o.rate_of_turn_radps / kDeg, o.ball_bank_rad / kDeg,
      o.compass_heading_rad / kDeg);
}

std::string Trajectory(const guidance::GuidanceConfig& c, Units u) {
  std::string s = Format(
      "TRAJECTORY model pair %d (%s), max bank %.1f deg, speed rate %.3f %s/s, climb limit %.3f %s\n",
      static_cast<int>(c.model), c.model == guidance::GuidanceModel::kEnroute ? "enroute" : "spiral descent",
      c.max_bank_rad / kDeg, Len(c.acceleration_limit_mps2, u), SpdU(u), Len(c.climb_rate_limit_mps, u), SpdU(u));
  for (std::size_t k = 0; k < c.waypoints.size(); ++k) {
    const guidance::Waypoint& w = c.waypoints[k];
    s += Format("  WAYPOINT %2zu  LAT %11.6f deg  LON %11.6f deg  Z %10.3f %s  V %8.3f %s", k + 1, w.lat_rad / kDeg,
                w.lon_rad / kDeg, Len(w.altitude_down_m, u), LenU(u), Len(w.velocity_mps, u), SpdU(u));
    if (k + 1 < c.waypoints.size())
      s += Format("  leg %8.1f %s course %7.2f deg", Len(guidance::LegLength(c, k), u), LenU(u),
                  guidance::LegCourse(c, k) / kDeg);
    s += "\n";
  }
  if (c.model == guidance::GuidanceModel::kSpiralDescent) {
    const auto& sp = c.spiral;
    s += Format(
        "  SPIRAL pad LAT %11.6f LON %11.6f deg Z %9.3f %s, airspeed %.3f %s, radius %.1f %s, %s, descent %.3f %s\n",
        sp.pad_lat_rad / kDeg, sp.pad_lon_rad / kDeg, Len(sp.pad_altitude_down_m, u), LenU(u), Len(sp.airspeed_mps, u),
        SpdU(u), Len(sp.radius_m, u), LenU(u), sp.direction > 0 ? "right" : "left", Len(sp.descent_rate_mps, u),
        SpdU(u));
  }
  return s;
}

}  // namespace avfed::models::print
