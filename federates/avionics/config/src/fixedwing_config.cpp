#include "avfed/model_config/fixedwing_config.hpp"

#include <cmath>
#include <set>

#include "avfed/model_config/common.hpp"

namespace avfed::model_config {

namespace fw = models::fixedwing;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

double Finite(const fedkit::Config& c, const std::string& key, std::optional<double> fallback = std::nullopt) {
  const double v = c.Number(key, fallback);
  if (!std::isfinite(v)) c.Fail(key, "must be finite");
  return v;
}

// Keys a table may hold beyond what is read (documentation).
void ClaimDocs(const fedkit::Config& c) {
  for (const char* k : {"source", "confidence", "description", "note"})
    if (c.Has(k)) c.Claim(k);
}

template <std::size_t N>
void ReadTable(const fedkit::Config& t, const std::array<fw::Variable, 5>& axes, fw::Table<N>& out) {
  ClaimDocs(t);
  // The axis order is stated in the file so that the nesting of `values` reads unambiguously.
  std::string expected;
  for (std::size_t d = 0; d < N; ++d) expected += (d ? ", " : "") + std::string(fw::VariableName(axes[d]));
  if (!t.Has("axes")) t.Fail("axes", "missing (the list of axis names, outermost first: [" + expected + "])");
  const std::vector<std::string> names = t.Strings("axes");
  bool same = names.size() == N;
  for (std::size_t d = 0; same && d < N; ++d) same = names[d] == fw::VariableName(axes[d]);
  if (!same) t.Fail("axes", "must be [" + expected + "]");
  std::vector<std::size_t> shape;
  for (std::size_t d = 0; d < N; ++d) {
    const std::string name(fw::VariableName(axes[d]));
    if (!t.Has(name)) t.Fail(name, "missing axis");
    out.axes[d] = t.Numbers(name);
    if (out.axes[d].empty()) t.Fail(name, "axis has no points");
    for (std::size_t i = 1; i < out.axes[d].size(); ++i)
      if (!(out.axes[d][i] > out.axes[d][i - 1]))
        t.Fail(name, "axis is not strictly increasing at point " + std::to_string(i + 1));
    if (fw::VariableIsAngle(axes[d]))
      for (double& v : out.axes[d]) v *= kDeg;
    shape.push_back(out.axes[d].size());
  }
  if (!t.Has("values")) t.Fail("values", "missing");
  out.values = t.NestedNumbers("values", shape);
  for (std::size_t i = 0; i < out.values.size(); ++i)
    if (!std::isfinite(out.values[i])) t.Fail("values", "value " + std::to_string(i) + " is not finite");
  try {
    out.Validate(t.path());
  } catch (const fw::TableError& e) {
    t.Fail("", e.what());
  }
}

}  // namespace

fw::Config ReadAirplaneData(const fedkit::Config& root) {
  fw::Config c;
  const fedkit::Config ap = root.Table("airplane");
  if (!root.Has("airplane")) root.Fail("airplane", "missing section");
  ClaimDocs(ap);
  c.name = ap.String("name", "");
  c.mass_kg = Finite(ap, "mass_kg");
  c.wing_area_m2 = Finite(ap, "wing_area_m2");
  c.span_m = Finite(ap, "span_m");
  c.chord_m = Finite(ap, "chord_m");
  c.ixx = Finite(ap, "ixx_kgm2");
  c.iyy = Finite(ap, "iyy_kgm2");
  c.izz = Finite(ap, "izz_kgm2");
  c.field_elevation_m = Finite(ap, "field_elevation_m", 0.0);
  if (ap.Has("cg_from_reference_m")) {
    const auto v = ap.Numbers("cg_from_reference_m");
    if (v.size() != 3) ap.Fail("cg_from_reference_m", "must have 3 numbers (x forward, y right, z down)");
    c.cg_from_reference_m = Eigen::Vector3d(v[0], v[1], v[2]);
  }

  if (!root.Has("gear")) root.Fail("gear", "missing section");
  const fedkit::Config gear = root.Table("gear");
  ClaimDocs(gear);
  c.gear.main_x_m = Finite(gear, "main_x_m");
  c.gear.main_z_m = Finite(gear, "main_z_m");
  c.gear.tread_m = Finite(gear, "tread_m");
  c.gear.rolling_friction = Finite(gear, "rolling_friction");
  c.gear.brake_friction = Finite(gear, "brake_friction");
  c.gear.pitch_min_rad = Finite(gear, "pitch_min_deg") * kDeg;
  c.gear.pitch_max_rad = Finite(gear, "pitch_max_deg") * kDeg;
  c.gear.ground_yaw_damping = Finite(gear, "ground_yaw_damping", 0.0);

  const fedkit::Config st = root.Table("stall");
  ClaimDocs(st);
  c.stall.lift_drop = Finite(st, "lift_drop", c.stall.lift_drop);
  c.stall.aileron_effectiveness = Finite(st, "aileron_effectiveness", c.stall.aileron_effectiveness);
  c.stall.pitch_increment = Finite(st, "pitch_increment", c.stall.pitch_increment);
  c.stall.yaw_increment = Finite(st, "yaw_increment", c.stall.yaw_increment);
  c.stall.increment_duration_s = Finite(st, "increment_duration_s", c.stall.increment_duration_s);
  c.stall.warning_margin_rad = Finite(st, "warning_margin_deg", c.stall.warning_margin_rad / kDeg) * kDeg;

  const fedkit::Config fe = root.Table("feel");
  ClaimDocs(fe);
  c.feel.elevator_area_chord_m3 = Finite(fe, "elevator_area_chord_m3", 0.0);
  c.feel.rudder_area_chord_m3 = Finite(fe, "rudder_area_chord_m3", 0.0);
  c.feel.aileron_area_chord_m3 = Finite(fe, "aileron_area_chord_m3", 0.0);
  c.feel.elevator_gearing = Finite(fe, "elevator_gearing_rad_per_m", 0.0);
  c.feel.rudder_gearing = Finite(fe, "rudder_gearing_rad_per_m", 0.0);
  c.feel.aileron_gearing = Finite(fe, "aileron_gearing_rad_per_m", 0.0);

  const fedkit::Config k = root.Table("constants");
  fw::Constants& K = c.aero.k;
  struct Field {
    const char* key;
    double* value;
  };
  const Field fields[] = {{"lift_elevator_thrust", &K.lift_elevator_thrust},
                          {"side_sideslip_alpha", &K.side_sideslip_alpha},
                          {"side_sideslip_flap", &K.side_sideslip_flap},
                          {"pitch_elevator_tab", &K.pitch_elevator_tab},
                          {"pitch_gear", &K.pitch_gear},
                          {"yaw_rudder_tab", &K.yaw_rudder_tab},
                          {"aileron_divergence_speed", &K.aileron_divergence_speed},
                          {"aileron_reversal_exponent", &K.aileron_reversal_exponent},
                          {"roll_aileron_left_tab", &K.roll_aileron_left_tab},
                          {"roll_aileron_right_tab", &K.roll_aileron_right_tab},
                          {"yaw_damping_thrust", &K.yaw_damping_thrust},
                          {"structural_pitch_reduction", &K.structural_pitch_reduction},
                          {"structural_yaw_reduction", &K.structural_yaw_reduction},
                          {"aileron_left_hinge_roll_rate", &K.aileron_left_hinge_roll_rate},
                          {"aileron_right_hinge_roll_rate", &K.aileron_right_hinge_roll_rate},
                          {"drag_gear", &K.drag_gear},
                          {"thrust_coefficient_max", &K.thrust_coefficient_max}};
  for (const Field& f : fields) *f.value = Finite(k, f.key, *f.value);
  auto fixed = [&](const char* key, auto& arr) {
    if (!k.Has(key)) return;
    const auto v = k.Numbers(key);
    if (v.size() != arr.size()) k.Fail(key, "must have " + std::to_string(arr.size()) + " numbers");
    std::copy(v.begin(), v.end(), arr.begin());
  };
  fixed("tail_pitch", K.tail_pitch);
  fixed("tail_yaw", K.tail_yaw);

  const fedkit::Config man = root.Table("manual");
  for (int i = 1; i <= 22; ++i) {
    if (i == 2) continue;  // M2 is R-64's lift-curve factor table f2, not a manual setting
    c.manual[i] = Finite(man, "m" + std::to_string(i), 0.0);
  }

  for (const fedkit::Config& e : root.Tables("engines")) {
    ClaimDocs(e);
    if (e.Has("name")) e.String("name");
    fw::EngineConfig en;
    en.lateral_position_m = Finite(e, "lateral_position_m");
    en.max_power_w = Finite(e, "max_power_w");
    en.propeller_rps = Finite(e, "propeller_rps");
    en.propeller_diameter_m = Finite(e, "propeller_diameter_m");
    en.propeller_angular_momentum = Finite(e, "propeller_angular_momentum", 0.0);
    en.side_force = Finite(e, "side_force", 0.0);
    en.rudder_side_force = Finite(e, "rudder_side_force", 0.0);
    en.pitching_moment = Finite(e, "pitching_moment", 0.0);
    en.rolling_moment = Finite(e, "rolling_moment", 0.0);
    en.rolling_moment_sideslip = Finite(e, "rolling_moment_sideslip", 0.0);
    en.yaw_damping = Finite(e, "yaw_damping", 0.0);
    if (!e.IsTable("thrust_per_power")) e.Fail("thrust_per_power", "missing table");
    ReadTable<1>(e.Table("thrust_per_power"), {fw::Variable::kAdvanceRatio}, en.thrust_per_power);
    c.engines.push_back(std::move(en));
  }

  if (!root.IsTable("tables")) root.Fail("tables", "missing section");
  const fedkit::Config tables = root.Table("tables");
  fw::ForEachTable(c.aero, [&](const fw::TableInfo& info, auto& table) {
    const std::string name(info.name);
    if (!tables.Has(name)) return;  // absent: contributes nothing (or 1 for the factor tables)
    ReadTable(tables.Table(name), info.axes, table);
    if (fw::TableValueIsAngle(info.name))
      for (double& v : table.values) v *= kDeg;
  });
  // A misspelt table name must not silently leave a coefficient at zero.
  root.RejectUnknownKeys();
  try {
    c.Validate();
  } catch (const std::exception& e) {
    throw fedkit::ScenarioError(root.Location() + ": " + e.what());
  }
  if (c.name.empty()) c.name = root.Location();
  return c;
}

fw::Config LoadAirplaneFile(const std::string& path) { return ReadAirplaneData(fedkit::LoadConfigFile(path)); }

fw::Config ParseAirplaneText(const std::string& text, const std::string& file_name) {
  return ReadAirplaneData(fedkit::ParseConfigText(text, file_name));
}

AirplaneStart ReadAirplaneStart(const fedkit::Config& c) {
  AirplaneStart s;
  s.latitude_rad = Finite(c, "latitude_deg", 0.0) * kDeg;
  s.longitude_rad = Finite(c, "longitude_deg", 0.0) * kDeg;
  s.on_ground = c.Bool("on_ground", false);
  s.height_m = Finite(c, "height_m", s.on_ground ? 0.0 : s.height_m);
  s.airspeed_mps = Finite(c, "airspeed_mps", s.on_ground ? 0.0 : s.airspeed_mps);
  s.heading_rad = Finite(c, "heading_deg", 0.0) * kDeg;
  s.flight_path_rad = Finite(c, "flight_path_deg", 0.0) * kDeg;
  s.flap_rad = Finite(c, "flap_deg", 0.0) * kDeg;
  s.gear_down = Finite(c, "gear_down", s.on_ground ? 1.0 : 0.0);
  s.throttle = Finite(c, "throttle", 0.0);
  s.brake = Finite(c, "brake", s.on_ground ? 1.0 : 0.0);
  if (!s.on_ground && !(s.airspeed_mps > 0)) c.Fail("airspeed_mps", "must be > 0 in the air");
  if (!s.on_ground && !(s.height_m > 0)) c.Fail("height_m", "must be > 0 (above the field) in the air");
  if (s.gear_down < 0 || s.gear_down > 1) c.Fail("gear_down", "must be within 0..1");
  if (s.throttle < 0 || s.throttle > 1) c.Fail("throttle", "must be within 0..1");
  if (s.brake < 0 || s.brake > 1) c.Fail("brake", "must be within 0..1");
  return s;
}

namespace {

fw::AutopilotMode ModeOf(const fedkit::Config& c) {
  const std::string m = c.String("mode", "hold");
  for (auto mode : {fw::AutopilotMode::kHold, fw::AutopilotMode::kWaypoints, fw::AutopilotMode::kTakeoff,
                    fw::AutopilotMode::kLanding, fw::AutopilotMode::kManual})
    if (m == fw::ModeName(mode)) return mode;
  c.Fail("mode", "must be \"hold\", \"waypoints\", \"takeoff\", \"landing\" or \"manual\", not \"" + m + "\"");
}

fw::AutopilotSegment ReadSegment(const fedkit::Config& c, const fw::AutopilotSegment& before) {
  fw::AutopilotSegment g;
  g.start_s = Finite(c, "start_s", 0.0);
  g.mode = ModeOf(c);
  // Targets carry over from the segment before unless given.
  g.height_m = Finite(c, "height_m", before.height_m);
  g.heading_rad = Finite(c, "heading_deg", before.heading_rad / kDeg) * kDeg;
  g.airspeed_mps = Finite(c, "airspeed_mps", before.airspeed_mps);
  g.flap_rad = Finite(c, "flap_deg", before.flap_rad / kDeg) * kDeg;
  g.gear_down = Finite(c, "gear_down", before.gear_down);
  g.elevator_rad = Finite(c, "elevator_deg", 0.0) * kDeg;
  g.aileron_rad = Finite(c, "aileron_deg", 0.0) * kDeg;
  g.rudder_rad = Finite(c, "rudder_deg", 0.0) * kDeg;
  g.throttle = Finite(c, "throttle", 0.0);
  g.hold_pitch = c.Has("pitch_deg");
  g.pitch_rad = Finite(c, "pitch_deg", 0.0) * kDeg;
  g.pitch_rate_radps = Finite(c, "pitch_rate_dps", 0.0) * kDeg;
  g.hold_wings_level = c.Bool("wings_level", !c.Has("aileron_deg"));
  if (g.mode != fw::AutopilotMode::kManual)
    for (const char* k :
         {"elevator_deg", "aileron_deg", "rudder_deg", "throttle", "pitch_deg", "pitch_rate_dps", "wings_level"})
      if (c.Has(k)) c.Fail(k, "applies to mode \"manual\" only");
  return g;
}

}  // namespace

fw::AutopilotConfig ReadAutopilotConfig(const fedkit::Config& c) {
  fw::AutopilotConfig a;
  // The first segment may be written inline: mode and targets at the top level.
  fw::AutopilotSegment first;
  first.gear_down = 0;
  if (c.IsArray("segments")) {
    for (const fedkit::Config& s : c.Tables("segments"))
      a.segments.push_back(ReadSegment(s, a.segments.empty() ? first : a.segments.back()));
  } else {
    a.segments.push_back(ReadSegment(c, first));
  }
  for (const fedkit::Config& w : c.Tables("waypoints")) {
    fw::Waypoint p;
    p.latitude_rad = Finite(w, "latitude_deg") * kDeg;
    p.longitude_rad = Finite(w, "longitude_deg") * kDeg;
    p.height_m = Finite(w, "height_m");
    p.airspeed_mps = Finite(w, "velocity_mps");
    a.waypoints.push_back(p);
  }
  a.field_height_m = Finite(c, "field_height_m", 0.0);
  a.capture_radius_m = Finite(c, "capture_radius_m", a.capture_radius_m);
  const fedkit::Config t = c.Table("takeoff");
  a.takeoff.rotation_airspeed_mps = Finite(t, "rotation_airspeed_mps", 0.0);
  a.takeoff.rotation_pitch_rad = Finite(t, "rotation_pitch_deg", a.takeoff.rotation_pitch_rad / kDeg) * kDeg;
  a.takeoff.climb_airspeed_mps = Finite(t, "climb_airspeed_mps", 0.0);
  a.takeoff.climb_out_height_m = Finite(t, "climb_out_height_m", a.takeoff.climb_out_height_m);
  a.takeoff.flap_retract_height_m = Finite(t, "flap_retract_height_m", a.takeoff.flap_retract_height_m);
  const fedkit::Config l = c.Table("landing");
  a.landing.glide_path_rad = Finite(l, "glide_path_deg", a.landing.glide_path_rad / kDeg) * kDeg;
  a.landing.flare_height_m = Finite(l, "flare_height_m", a.landing.flare_height_m);
  a.landing.flare_sink_per_height = Finite(l, "flare_sink_per_height", a.landing.flare_sink_per_height);
  a.landing.min_sink_mps = Finite(l, "min_sink_mps", a.landing.min_sink_mps);
  a.landing.brake = Finite(l, "brake", a.landing.brake);
  a.landing.brake_delay_s = Finite(l, "brake_delay_s", a.landing.brake_delay_s);
  const fedkit::Config s = c.Table("stick");
  a.stick_elevator_rad_per_m = Finite(s, "elevator_rad_per_m", a.stick_elevator_rad_per_m);
  a.stick_aileron_rad_per_m = Finite(s, "aileron_rad_per_m", a.stick_aileron_rad_per_m);
  a.stick_rudder_rad_per_m = Finite(s, "rudder_rad_per_m", a.stick_rudder_rad_per_m);
  a.stick_throttle_per_m = Finite(s, "throttle_per_m", a.stick_throttle_per_m);
  const fedkit::Config g = c.Table("gains");
  fw::AutopilotGains& k = a.gains;
  struct Gain {
    const char* key;
    double* value;
    bool angle;  // written in degrees in the file
  };
  const Gain gains[] = {{"climb_per_height", &k.climb_per_height, false},
                        {"max_climb_mps", &k.max_climb_mps, false},
                        {"max_descent_mps", &k.max_descent_mps, false},
                        {"pitch_per_climb", &k.pitch_per_climb, false},
                        {"pitch_per_climb_integral", &k.pitch_per_climb_integral, false},
                        {"max_pitch_deg", &k.max_pitch_rad, true},
                        {"min_pitch_deg", &k.min_pitch_rad, true},
                        {"elevator_per_pitch", &k.elevator_per_pitch, false},
                        {"elevator_per_pitch_rate", &k.elevator_per_pitch_rate, false},
                        {"elevator_per_pitch_integral", &k.elevator_per_pitch_integral, false},
                        {"bank_per_heading", &k.bank_per_heading, false},
                        {"max_bank_deg", &k.max_bank_rad, true},
                        {"aileron_per_bank", &k.aileron_per_bank, false},
                        {"aileron_per_roll_rate", &k.aileron_per_roll_rate, false},
                        {"rudder_per_sideslip", &k.rudder_per_sideslip, false},
                        {"rudder_per_heading_ground", &k.rudder_per_heading_ground, false},
                        {"rudder_per_yaw_rate_ground", &k.rudder_per_yaw_rate_ground, false},
                        {"throttle_per_airspeed", &k.throttle_per_airspeed, false},
                        {"throttle_per_airspeed_integral", &k.throttle_per_airspeed_integral, false},
                        {"elevator_limit_deg", &k.elevator_limit_rad, true},
                        {"aileron_limit_deg", &k.aileron_limit_rad, true},
                        {"rudder_limit_deg", &k.rudder_limit_rad, true}};
  for (const Gain& e : gains) *e.value = Finite(g, e.key, e.angle ? *e.value / kDeg : *e.value) * (e.angle ? kDeg : 1);
  try {
    a.Validate();
  } catch (const fw::AutopilotConfigError& e) {
    const std::string what = e.what();
    const auto colon = what.find(": ");
    std::string key = what.substr(0, colon);
    // "segments[1].start_s" -> the key's place in the file when it is a plain key here.
    if (key.find('[') == std::string::npos && key.find('.') == std::string::npos && c.Has(key))
      c.Fail(key, what.substr(colon + 2));
    c.Fail("", what);
  }
  return a;
}

}  // namespace avfed::model_config
