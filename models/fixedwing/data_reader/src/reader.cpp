#include "avfed/fixedwing_data/reader.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

namespace avfed::fixedwing_data {

namespace fw = models::fixedwing;

namespace {

constexpr double kDeg = M_PI / 180;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw DataError(file_ + ": " + key + ": " + what);
  }

  const toml::table& Section(const toml::table& root, const std::string& key, bool required) const {
    static const toml::table empty;
    const toml::node* n = root.get(key);
    if (!n) {
      if (required) Fail(key, "missing section");
      return empty;
    }
    if (!n->is_table()) Fail(key, "must be a table");
    return *n->as_table();
  }

  // Unknown keys are errors: a typo must not silently leave a coefficient at zero.
  void OnlyKeys(const toml::table& t, const std::string& where, const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      (void)v;
      if (!allowed.count(std::string(k.str()))) Fail(where + "." + std::string(k.str()), "unknown key");
    }
  }

  double Number(const toml::table& t, const std::string& where, const std::string& key, const double* fallback) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (fallback) return *fallback;
      Fail(where + "." + key, "missing");
    }
    if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
      if (!std::isfinite(*v)) Fail(where + "." + key, "must be finite");
      return *v;
    }
    Fail(where + "." + key, "must be a number");
  }
  double Required(const toml::table& t, const std::string& where, const std::string& key) const {
    return Number(t, where, key, nullptr);
  }
  double Optional(const toml::table& t, const std::string& where, const std::string& key, double fallback) const {
    return Number(t, where, key, &fallback);
  }

  std::vector<double> Numbers(const toml::node& n, const std::string& key) const {
    const toml::array* a = n.as_array();
    if (!a) Fail(key, "must be an array of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      auto v = e.value<double>();
      if (!v || !(e.is_floating_point() || e.is_integer()))
        Fail(key + "[" + std::to_string(i) + "]", "must be a number");
      out.push_back(*v);
    }
    return out;
  }

  template <std::size_t N>
  void ReadTable(const toml::table& t, const std::string& where, const std::array<fw::Variable, 5>& axes,
                 fw::Table<N>& out) const {
    std::set<std::string> allowed = {"axes", "values", "source", "confidence"};
    for (std::size_t d = 0; d < N; ++d) allowed.insert(std::string(fw::VariableName(axes[d])));
    OnlyKeys(t, where, allowed);
    // The axis order is stated in the file so that the nesting of `values` reads unambiguously.
    const toml::node* order = t.get("axes");
    if (!order || !order->is_array()) Fail(where + ".axes", "missing (the list of axis names, outermost first)");
    const toml::array& names = *order->as_array();
    std::string expected;
    for (std::size_t d = 0; d < N; ++d) expected += (d ? ", " : "") + std::string(fw::VariableName(axes[d]));
    if (names.size() != N) Fail(where + ".axes", "must be [" + expected + "]");
    for (std::size_t d = 0; d < N; ++d) {
      auto s = names.get(d)->value<std::string>();
      if (!s || *s != fw::VariableName(axes[d])) Fail(where + ".axes", "must be [" + expected + "]");
    }
    for (std::size_t d = 0; d < N; ++d) {
      const std::string name(fw::VariableName(axes[d]));
      const toml::node* n = t.get(name);
      if (!n) Fail(where + "." + name, "missing axis");
      out.axes[d] = Numbers(*n, where + "." + name);
      if (out.axes[d].empty()) Fail(where + "." + name, "axis has no points");
      for (std::size_t i = 1; i < out.axes[d].size(); ++i)
        if (!(out.axes[d][i] > out.axes[d][i - 1]))
          Fail(where + "." + name, "axis is not strictly increasing at point " + std::to_string(i + 1));
      if (fw::VariableIsAngle(axes[d]))
        for (double& v : out.axes[d]) v *= kDeg;
    }
    const toml::node* values = t.get("values");
    if (!values) Fail(where + ".values", "missing");
    out.values.clear();
    Flatten<N>(*values, where + ".values", out, 0);
    try {
      out.Validate(where);
    } catch (const fw::TableError& e) {
      Fail(where, e.what());
    }
  }

  template <std::size_t N>
  void Flatten(const toml::node& n, const std::string& key, fw::Table<N>& t, std::size_t depth) const {
    const toml::array* a = n.as_array();
    if (!a) Fail(key, "must be an array nested " + std::to_string(N) + " deep");
    if (a->size() != t.axes[depth].size())
      Fail(key, std::to_string(a->size()) + " entries where axis " + std::to_string(depth + 1) + " has " +
                    std::to_string(t.axes[depth].size()) + " points");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const std::string sub = key + "[" + std::to_string(i) + "]";
      if (depth + 1 < N) {
        Flatten<N>(e, sub, t, depth + 1);
      } else {
        auto v = e.value<double>();
        if (!v || !(e.is_floating_point() || e.is_integer())) Fail(sub, "must be a number");
        t.values.push_back(*v);
      }
    }
  }

  fw::Config Read(const toml::table& root) const {
    fw::Config c;
    OnlyKeys(root, "file", {"airplane", "gear", "stall", "feel", "constants", "manual", "engines", "tables"});
    const toml::table& ap = Section(root, "airplane", true);
    OnlyKeys(ap, "airplane",
             {"name", "description", "mass_kg", "wing_area_m2", "span_m", "chord_m", "ixx_kgm2", "iyy_kgm2", "izz_kgm2",
              "cg_from_reference_m", "field_elevation_m"});
    c.name = ap["name"].value_or(std::string(file_));
    c.mass_kg = Required(ap, "airplane", "mass_kg");
    c.wing_area_m2 = Required(ap, "airplane", "wing_area_m2");
    c.span_m = Required(ap, "airplane", "span_m");
    c.chord_m = Required(ap, "airplane", "chord_m");
    c.ixx = Required(ap, "airplane", "ixx_kgm2");
    c.iyy = Required(ap, "airplane", "iyy_kgm2");
    c.izz = Required(ap, "airplane", "izz_kgm2");
    c.field_elevation_m = Optional(ap, "airplane", "field_elevation_m", 0);
    if (const toml::node* n = ap.get("cg_from_reference_m")) {
      const auto v = Numbers(*n, "airplane.cg_from_reference_m");
      if (v.size() != 3) Fail("airplane.cg_from_reference_m", "must have 3 numbers (x forward, y right, z down)");
      c.cg_from_reference_m = Eigen::Vector3d(v[0], v[1], v[2]);
    }

    const toml::table& gear = Section(root, "gear", true);
    OnlyKeys(gear, "gear",
             {"main_x_m", "main_z_m", "tread_m", "rolling_friction", "brake_friction", "pitch_min_deg", "pitch_max_deg",
              "ground_yaw_damping"});
    c.gear.main_x_m = Required(gear, "gear", "main_x_m");
    c.gear.main_z_m = Required(gear, "gear", "main_z_m");
    c.gear.tread_m = Required(gear, "gear", "tread_m");
    c.gear.rolling_friction = Required(gear, "gear", "rolling_friction");
    c.gear.brake_friction = Required(gear, "gear", "brake_friction");
    c.gear.pitch_min_rad = Required(gear, "gear", "pitch_min_deg") * kDeg;
    c.gear.pitch_max_rad = Required(gear, "gear", "pitch_max_deg") * kDeg;
    c.gear.ground_yaw_damping = Optional(gear, "gear", "ground_yaw_damping", 0);

    const toml::table& st = Section(root, "stall", false);
    OnlyKeys(st, "stall",
             {"lift_drop", "aileron_effectiveness", "pitch_increment", "yaw_increment", "increment_duration_s",
              "warning_margin_deg"});
    c.stall.lift_drop = Optional(st, "stall", "lift_drop", c.stall.lift_drop);
    c.stall.aileron_effectiveness = Optional(st, "stall", "aileron_effectiveness", c.stall.aileron_effectiveness);
    c.stall.pitch_increment = Optional(st, "stall", "pitch_increment", c.stall.pitch_increment);
    c.stall.yaw_increment = Optional(st, "stall", "yaw_increment", c.stall.yaw_increment);
    c.stall.increment_duration_s = Optional(st, "stall", "increment_duration_s", c.stall.increment_duration_s);
    c.stall.warning_margin_rad = Optional(st, "stall", "warning_margin_deg", c.stall.warning_margin_rad / kDeg) * kDeg;

    const toml::table& fe = Section(root, "feel", false);
    OnlyKeys(fe, "feel",
             {"elevator_area_chord_m3", "rudder_area_chord_m3", "aileron_area_chord_m3", "elevator_gearing_rad_per_m",
              "rudder_gearing_rad_per_m", "aileron_gearing_rad_per_m"});
    c.feel.elevator_area_chord_m3 = Optional(fe, "feel", "elevator_area_chord_m3", 0);
    c.feel.rudder_area_chord_m3 = Optional(fe, "feel", "rudder_area_chord_m3", 0);
    c.feel.aileron_area_chord_m3 = Optional(fe, "feel", "aileron_area_chord_m3", 0);
    c.feel.elevator_gearing = Optional(fe, "feel", "elevator_gearing_rad_per_m", 0);
    c.feel.rudder_gearing = Optional(fe, "feel", "rudder_gearing_rad_per_m", 0);
    c.feel.aileron_gearing = Optional(fe, "feel", "aileron_gearing_rad_per_m", 0);

    const toml::table& k = Section(root, "constants", false);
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
    std::set<std::string> constant_keys = {"tail_pitch", "tail_yaw"};
    for (const Field& f : fields) {
      constant_keys.insert(f.key);
      *f.value = Optional(k, "constants", f.key, *f.value);
    }
    OnlyKeys(k, "constants", constant_keys);
    auto fixed = [&](const char* key, auto& arr) {
      if (const toml::node* n = k.get(key)) {
        const auto v = Numbers(*n, std::string("constants.") + key);
        if (v.size() != arr.size())
          Fail(std::string("constants.") + key, "must have " + std::to_string(arr.size()) + " numbers");
        std::copy(v.begin(), v.end(), arr.begin());
      }
    };
    fixed("tail_pitch", K.tail_pitch);
    fixed("tail_yaw", K.tail_yaw);

    const toml::table& man = Section(root, "manual", false);
    std::set<std::string> manual_keys;
    for (int i = 1; i <= 22; ++i) {
      if (i == 2) continue;
      const std::string key = "m" + std::to_string(i);
      manual_keys.insert(key);
      c.manual[i] = Optional(man, "manual", key, 0);
    }
    OnlyKeys(man, "manual", manual_keys);

    if (const toml::node* n = root.get("engines")) {
      const toml::array* engines = n->as_array();
      if (!engines || !engines->is_array_of_tables()) Fail("engines", "must be an array of tables ([[engines]])");
      for (std::size_t i = 0; i < engines->size(); ++i) {
        const toml::table& e = *engines->get(i)->as_table();
        const std::string where = "engines[" + std::to_string(i) + "]";
        OnlyKeys(e, where,
                 {"name", "lateral_position_m", "max_power_w", "propeller_rps", "propeller_diameter_m",
                  "propeller_angular_momentum", "side_force", "rudder_side_force", "pitching_moment", "rolling_moment",
                  "rolling_moment_sideslip", "yaw_damping", "thrust_per_power"});
        fw::EngineConfig en;
        en.lateral_position_m = Required(e, where, "lateral_position_m");
        en.max_power_w = Required(e, where, "max_power_w");
        en.propeller_rps = Required(e, where, "propeller_rps");
        en.propeller_diameter_m = Required(e, where, "propeller_diameter_m");
        en.propeller_angular_momentum = Optional(e, where, "propeller_angular_momentum", 0);
        en.side_force = Optional(e, where, "side_force", 0);
        en.rudder_side_force = Optional(e, where, "rudder_side_force", 0);
        en.pitching_moment = Optional(e, where, "pitching_moment", 0);
        en.rolling_moment = Optional(e, where, "rolling_moment", 0);
        en.rolling_moment_sideslip = Optional(e, where, "rolling_moment_sideslip", 0);
        en.yaw_damping = Optional(e, where, "yaw_damping", 0);
        const toml::table& tp = Section(e, "thrust_per_power", false);
        if (tp.empty()) Fail(where + ".thrust_per_power", "missing table");
        ReadTable<1>(tp, where + ".thrust_per_power", {fw::Variable::kAdvanceRatio}, en.thrust_per_power);
        c.engines.push_back(std::move(en));
      }
    }

    const toml::table& tables = Section(root, "tables", true);
    std::set<std::string> table_names;
    fw::ForEachTable(c.aero, [&](const fw::TableInfo& info, auto& table) {
      const std::string name(info.name);
      table_names.insert(name);
      const toml::node* n = tables.get(name);
      if (!n) return;  // absent: contributes nothing (or 1 for the factor tables)
      if (!n->is_table()) Fail("tables." + name, "must be a table");
      ReadTable(*n->as_table(), "tables." + name, info.axes, table);
      if (fw::TableValueIsAngle(info.name))
        for (double& v : table.values) v *= kDeg;
    });
    OnlyKeys(tables, "tables", table_names);
    try {
      c.Validate();
    } catch (const std::exception& e) {
      throw DataError(file_ + ": " + e.what());
    }
    return c;
  }

 private:
  std::string file_;
};

}  // namespace

fw::Config ParseAirplane(std::string_view text, const std::string& name) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << name << ": malformed TOML: " << e.description() << " at line " << e.source().begin.line;
    throw DataError(os.str());
  }
  return Reader(name).Read(root);
}

fw::Config LoadAirplane(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError("cannot open airplane data file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseAirplane(ss.str(), path);
}

}  // namespace avfed::fixedwing_data
