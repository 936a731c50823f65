#include "avfed/model_config/guidance_config.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "avfed/fedkit/log.hpp"  // namespace avfed::log
#include "avfed/model_config/common.hpp"
#include "avfed/model_config/helicopter_config.hpp"

namespace avfed::model_config {

namespace gd = models::guidance;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

gd::GuidanceConfig ReadGuidanceConfig(const fedkit::Config& c, const std::string& stabder_table) {
  gd::GuidanceConfig out;
  out.enabled = c.Bool("enabled", out.enabled);
  out.rate_hz = NonNegative(c, "rate_hz", out.rate_hz);
  const std::string model = c.String("model", "enroute");
  if (model == "enroute") {
    out.model = gd::GuidanceModel::kEnroute;
  } else if (model == "spiral_descent") {
    out.model = gd::GuidanceModel::kSpiralDescent;
  } else {
    c.Fail("model", "unknown model \"" + model + "\" (enroute, spiral_descent)");
  }
  const std::string heading = c.String("heading_mode", "track");
  if (heading == "track") {
    out.heading_mode = gd::HeadingMode::kTrack;
  } else if (heading == "crab") {
    out.heading_mode = gd::HeadingMode::kCrab;
  } else {
    c.Fail("heading_mode", "unknown heading mode \"" + heading + "\" (track, crab)");
  }
  out.max_bank_rad = c.Number("max_bank_deg", 20.0) * kDeg;
  out.climb_rate_mps = c.Number("climb_rate_mps", out.climb_rate_mps);
  out.waypoint_descent_rates = c.Bool("waypoint_descent_rates", out.waypoint_descent_rates);
  out.altitude_capture_gain_per_s = c.Number("altitude_capture_gain_per_s", out.altitude_capture_gain_per_s);
  out.climb_acceleration_mps2 = c.Number("climb_acceleration_mps2", out.climb_acceleration_mps2);
  out.acceleration_limit_mps2 = c.Number("acceleration_limit_mps2", out.acceleration_limit_mps2);
  out.climb_rate_limit_mps = c.Number("climb_rate_limit_mps", out.climb_rate_limit_mps);
  out.altitude_gain_per_s = c.Number("altitude_gain_per_s", out.altitude_gain_per_s);
  out.lookahead_m = c.Number("lookahead_m", out.lookahead_m);
  out.max_intercept_rad = c.Number("max_intercept_deg", 30.0) * kDeg;
  out.roll_rate_limit_rad_s = c.Number("roll_rate_limit_deg_s", 5.0) * kDeg;
  out.track_gain_per_s = c.Number("track_gain_per_s", out.track_gain_per_s);
  out.heading_rate_limit_rad_s = c.Number("heading_rate_limit_deg_s", 10.0) * kDeg;
  out.accept_atc_overrides = c.Bool("accept_atc_overrides", false);
  out.accept_pilot_overrides = c.Bool("accept_pilot_overrides", false);
  std::optional<std::pair<double, double>> descent_range;
  for (const fedkit::Config& w : c.Tables("waypoints")) {
    for (const char* req : {"latitude_deg", "longitude_deg", "altitude_m", "velocity_mps"})
      if (!w.Has(req)) w.Fail(req, "required");
    gd::Waypoint wp;
    wp.lat_rad = w.Number("latitude_deg") * kDeg;
    wp.lon_rad = w.Number("longitude_deg") * kDeg;
    wp.altitude_down_m = w.Number("altitude_m");
    wp.velocity_mps = w.Number("velocity_mps");
    wp.descent_rate_mps = w.Number("descent_rate_mps", gd::kNaN);
    if (out.waypoint_descent_rates && !std::isnan(wp.descent_rate_mps)) {
      // The operating point (and the control computer's gain schedule) exists only on the
      // STABDER table's descent-rate grid: beyond it the table would be extrapolated.
      if (stabder_table.empty()) c.Fail("waypoint_descent_rates", "no STABDER table to check the rates against");
      if (!descent_range) {
        const auto table = ReadStabderTable(stabder_table);
        descent_range = {table.DescentRates().front(), table.DescentRates().back()};
      }
      const double clamped = std::clamp(wp.descent_rate_mps, descent_range->first, descent_range->second);
      if (clamped != wp.descent_rate_mps) {
        log::Warning(w.Where("descent_rate_mps"), std::to_string(wp.descent_rate_mps) +
                                           " m/s is outside the STABDER table's descent rates [" +
                                           std::to_string(descent_range->first) + ", " +
                                           std::to_string(descent_range->second) + "] m/s: clamped to " +
                                           std::to_string(clamped));
        wp.descent_rate_mps = clamped;
      }
    }
    wp.time_s = w.Number("time_s", gd::kNaN);
    out.waypoints.push_back(wp);
  }
  if (c.Has("spiral")) {
    const fedkit::Config s = c.Table("spiral");
    gd::SpiralConfig& sc = out.spiral;
    sc.pad_lat_rad = s.Number("pad_latitude_deg", 0.0) * kDeg;
    sc.pad_lon_rad = s.Number("pad_longitude_deg", 0.0) * kDeg;
    sc.pad_altitude_down_m = s.Number("pad_altitude_m", 0.0);
    sc.centre_lat_rad = s.Number("centre_latitude_deg", gd::kNaN) * kDeg;
    sc.centre_lon_rad = s.Number("centre_longitude_deg", gd::kNaN) * kDeg;
    sc.airspeed_mps = s.Number("airspeed_mps", sc.airspeed_mps);
    sc.radius_m = s.Number("radius_m", sc.radius_m);
    const std::string dir = s.String("direction", "right");
    if (dir == "right") {
      sc.direction = 1;
    } else if (dir == "left") {
      sc.direction = -1;
    } else {
      s.Fail("direction", "unknown direction \"" + dir + "\" (right, left)");
    }
    sc.descent_rate_mps = s.Number("descent_rate_mps", sc.descent_rate_mps);
    sc.final_height_m = s.Number("final_height_m", sc.final_height_m);
    sc.hover_height_m = s.Number("hover_height_m", sc.hover_height_m);
    sc.final_descent_rate_mps = s.Number("final_descent_rate_mps", sc.final_descent_rate_mps);
    sc.approach_gain_per_s = s.Number("approach_gain_per_s", sc.approach_gain_per_s);
    sc.approach_deceleration_mps2 = s.Number("approach_deceleration_mps2", sc.approach_deceleration_mps2);
  } else if (out.model == gd::GuidanceModel::kSpiralDescent) {
    c.Fail("spiral", "the spiral_descent model needs a [spiral] table (landing pad)");
  }
  CheckedBy(c, [&] { gd::Validate(out, c.path()); });
  return out;
}

gd::OverrideScript ReadOverrideScript(const fedkit::Config& c, const std::string& key) {
  gd::OverrideScript script;
  for (const fedkit::Config& seg : c.Tables(key)) {
    gd::OverrideSegment s;
    s.start_s = seg.Number("start_s", 0.0);
    s.end_s = seg.Number("end_s", 0.0);
    if (!(s.start_s >= 0.0 && s.end_s > s.start_s)) seg.Fail("end_s", "needs 0 <= start_s < end_s");
    gd::Override& o = s.command;
    if (seg.Has("groundspeed_mps")) {
      o.groundspeed_set = true;
      o.groundspeed_mps = NonNegative(seg, "groundspeed_mps", 0.0);
    }
    if (seg.Has("track_deg")) {
      o.track_set = true;
      o.track_rad = seg.Number("track_deg") * kDeg;
    }
    if (seg.Has("altitude_m")) {
      o.altitude_set = true;
      o.altitude_down_m = seg.Number("altitude_m");
    }
    if (seg.Has("climb_rate_mps")) {
      o.climb_rate_set = true;
      o.climb_rate_mps = seg.Number("climb_rate_mps");
    }
    script.segments.push_back(s);
  }
  return script;
}

}  // namespace avfed::model_config
