// The memo's printout (TM X-3491 "Print and plot"): an initialization listing at the first
// instant, then every selected topic's fields at the printer's own rate (0.1/s in the memo).
// An observer: it reads whatever topics the run publishes, decoded from their IDL text.
#include "avfed/avionics/printer.hpp"
#include "avfed/fedkit/log.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "avfed/helicopter.hpp"

namespace avfed::avionics {

namespace {

// US customary conversions by the unit suffix of a field name (the IDL names carry units).
struct Unit {
  const char* suffix;
  double us_factor;
  const char* us_name;
};
constexpr Unit kUnits[] = {
    {"_mps2", 3.280839895013123, "ft/s2"},    {"_mps", 3.280839895013123, "ft/s"},
    {"_m", 3.280839895013123, "ft"},          {"_radps2", 57.29577951308232, "deg/s2"},
    {"_rad_s2", 57.29577951308232, "deg/s2"}, {"_radps", 57.29577951308232, "deg/s"},
    {"_rad_s", 57.29577951308232, "deg/s"},   {"_rad", 57.29577951308232, "deg"},
};

const Unit* UnitOf(std::string name) {
  if (auto b = name.find('['); b != std::string::npos) name = name.substr(0, b);
  for (const auto& u : kUnits)
    if (name.size() > std::strlen(u.suffix) &&
        name.compare(name.size() - std::strlen(u.suffix), std::string::npos, u.suffix) == 0)
      return &u;
  return nullptr;
}

// The memo's printout names (TM X-3491's list of symbols, its appendix listing) for the IDL fields
// they stand for. Each field is looked up in the type's IDL when the printer starts, so a renamed
// field fails every run that prints it, naming the column.
enum Scale { kLength, kSpeed, kAccel, kAngle, kRate, kStick, kDownRateOfClimb, kNorthOfStart, kEastOfStart };
struct MemoName {
  const char* memo;
  const char* field;
  Scale scale;
};
struct MemoType {
  const char* type;
  std::vector<MemoName> names;
};
const std::vector<MemoType>& MemoTypes() {
  static const std::vector<MemoType> types = {
      {"avfed::HelicopterOutput",
       {{"XH", "latitude_rad", kNorthOfStart},
        {"YH", "longitude_rad", kEastOfStart},
        {"ZH", "altitude_down_m", kLength},
        {"XDOTVH", "groundspeed_mps", kSpeed},
        {"ZDOTH", "velocity_ned_mps[2]", kSpeed},
        {"UH", "velocity_body_mps[0]", kSpeed},
        {"VH", "velocity_body_mps[1]", kSpeed},
        {"WH", "velocity_body_mps[2]", kSpeed},
        {"THEH", "pitch_rad", kAngle},
        {"PHIH", "roll_rad", kAngle},
        {"PSIH", "yaw_rad", kAngle},
        {"PH", "rates_body_radps[0]", kRate},
        {"QH", "rates_body_radps[1]", kRate},
        {"RH", "rates_body_radps[2]", kRate}}},
      {"avfed::GuidanceCommand",
       {{"XDOTGSC", "groundspeed_mps", kSpeed},
        {"ZGSC", "altitude_down_m", kLength},
        {"ZDOTGSC", "climb_rate_mps", kDownRateOfClimb},
        {"PSIHRC", "heading_rad", kAngle}}},
      {"avfed::StickCommand",
       {{"DCC(1)", "longitudinal_m", kStick},
        {"DCC(2)", "collective_m", kStick},
        {"DCC(3)", "lateral_m", kStick},
        {"DCC(4)", "directional_m", kStick}}},
      {"avfed::ImuBodyRate", {{"PI", "p_rad_s", kRate}, {"QI", "q_rad_s", kRate}, {"RI", "r_rad_s", kRate}}},
      {"avfed::ImuSpecificForce", {{"AXI", "fx_mps2", kAccel}, {"AYI", "fy_mps2", kAccel}, {"AZI", "fz_mps2", kAccel}}},
      {"avfed::ImuAttitude", {{"THEI", "pitch_rad", kAngle}, {"PHII", "roll_rad", kAngle}, {"PSII", "heading_rad", kAngle}}},
  };
  return types;
}

constexpr double kFeet = 3.280839895013123, kDegrees = 57.29577951308232, kInches = 39.37007874015748;
constexpr double kEarthRadius = 6378163.1;  // m (memo)

}  // namespace

Printer::Printer(fedkit::Context& ctx) : scenario_(ctx.scenario()), name_(ctx.name()) {
  const auto& c = ctx.config();
  const std::vector<std::string> wanted = c.Strings("topics", std::vector<std::string>{"*"});
  units_ = c.String("units", "si");
  if (!ctx.scenario().print_units.empty()) units_ = ctx.scenario().print_units;  // avfed run --units
  if (units_ != "si" && units_ != "us") c.Fail("units", "must be \"si\" or \"us\" (feet, degrees)");
  const std::string layout = c.String("layout", units_ == "us" ? "memo" : "fields");
  if (layout != "memo" && layout != "fields")
    c.Fail("layout", "must be \"memo\" (the memo's names) or \"fields\" (every IDL field)");
  for (const auto& t : ctx.Topics()) {
    if (!fedkit::MatchesAny(wanted, t.topic) || !t.type) continue;
    Column col{t.topic, t.producer, ctx.InRaw(t.topic, *t.type), mcap::CdrSchema::Parse(t.type->idl, t.type->name), {}};
    if (layout == "memo") {
      for (const MemoType& m : MemoTypes()) {
        if (std::string_view(t.type->name) != m.type) continue;
        const auto& names = col.schema.column_names();
        for (const MemoName& n : m.names) {
          const auto at = std::find(names.begin(), names.end(), n.field);
          if (at == names.end())
            c.Fail("layout", std::string("memo column ") + n.memo + ": no field '" + n.field + "' in " + m.type);
          col.memo.push_back({n.memo, static_cast<std::size_t>(at - names.begin()), n.scale});
        }
      }
    }
    columns_.push_back(std::move(col));
  }
  if (columns_.empty())
    log::Warning("avfed printer '" + name_ + "'", "no topic matches its `topics`; it prints the initialization only");
}

void Printer::PrintInitialization() {
  std::ostringstream o;
  o << "==== INITIALIZATION (" << scenario_.name << ", " << scenario_.file << ") ====\n";
  o << "run: duration " << scenario_.duration.ToString() << " s, seed " << scenario_.seed << ", units " << units_
    << "\n";
  o << "rates (iterations per second; 0 = off):\n";
  for (const auto& f : scenario_.federates) o << "  " << f.name << " (" << f.kind << "): " << f.rate.ToString() << "\n";
  o << "module data (trajectory, helicopter, error models):\n";
  for (const auto& f : scenario_.federates) {
    const toml::node* n = scenario_.root->at_path("federates." + f.name + ".config").node();
    if (!n || !n->is_table() || n->as_table()->empty()) continue;
    std::ostringstream t;
    t << *n->as_table();
    o << "  [" << f.name << "]\n";
    std::istringstream lines(t.str());
    for (std::string line; std::getline(lines, line);) o << "    " << line << "\n";
  }
  std::fputs(o.str().c_str(), stdout);
}

void Printer::Step(const fedkit::StepInfo& s) {
  if (s.step == 0) PrintInitialization();
  std::ostringstream o;
  char buf[64];
  std::snprintf(buf, sizeof buf, "==== TIME = %.4f S ====\n", s.time_s);
  o << buf;
  std::vector<std::string> values;
  for (auto& c : columns_) {
    const void* sample = c.input.Get();
    if (!sample) continue;
    c.input.type().encode(sample, bytes_);
    c.schema.DecodeToText(bytes_, values);
    o << c.topic << " (" << c.producer << "):\n";
    if (c.memo.empty()) {
      PrintFields(c, values, o);
    } else {
      PrintMemo(c, values, o);
    }
  }
  std::fputs(o.str().c_str(), stdout);
  std::fflush(stdout);
}

void Printer::PrintFields(const Column& c, const std::vector<std::string>& values, std::ostringstream& o) const {
  char buf[64];
  int on_line = 0;
  const auto& names = c.schema.column_names();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k].rfind("header.", 0) == 0) continue;
    std::string name = names[k], value = values[k];
    if (units_ == "us")
      if (const Unit* u = UnitOf(name)) {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (end && *end == '\0') {
          std::snprintf(buf, sizeof buf, "%.7g", v * u->us_factor);
          value = buf;
          name = name.substr(0, name.rfind(u->suffix)) + "[" + u->us_name + "]" +
                 name.substr(name.rfind(u->suffix) + std::strlen(u->suffix));
        }
      }
    o << "  " << name << " = " << value;
    if (++on_line == 3) {
      o << "\n";
      on_line = 0;
    }
  }
  if (on_line) o << "\n";
}

void Printer::PrintMemo(const Column& c, const std::vector<std::string>& values, std::ostringstream& o) {
  const bool us = units_ == "us";
  auto number = [&](std::size_t k) { return std::strtod(values[k].c_str(), nullptr); };
  char buf[96];
  int on_line = 0;
  for (const MemoValue& m : c.memo) {
    double v = number(m.column);
    const char* unit = "";
    switch (static_cast<Scale>(m.scale)) {
      case kNorthOfStart:
      case kEastOfStart: {
        if (!origin_set_) {  // the first helicopter sample printed: the start
          const auto lat = std::find_if(c.memo.begin(), c.memo.end(), [](const MemoValue& x) { return x.scale == kNorthOfStart; });
          const auto lon = std::find_if(c.memo.begin(), c.memo.end(), [](const MemoValue& x) { return x.scale == kEastOfStart; });
          origin_lat_ = number(lat->column);
          origin_lon_ = number(lon->column);
          origin_set_ = true;
        }
        v = m.scale == kNorthOfStart ? (v - origin_lat_) * kEarthRadius
                                     : (v - origin_lon_) * kEarthRadius * std::cos(origin_lat_);
        [[fallthrough]];
      }
      case kLength:
        v *= us ? kFeet : 1.0;
        unit = us ? "FT" : "M";
        break;
      case kDownRateOfClimb:
        v = -v;
        [[fallthrough]];
      case kSpeed:
        v *= us ? kFeet : 1.0;
        unit = us ? "FT/S" : "M/S";
        break;
      case kAccel:
        v *= us ? kFeet : 1.0;
        unit = us ? "FT/S2" : "M/S2";
        break;
      case kAngle:
        v *= us ? kDegrees : 1.0;
        unit = us ? "DEG" : "RAD";
        break;
      case kRate:
        v *= us ? kDegrees : 1.0;
        unit = us ? "DEG/S" : "RAD/S";
        break;
      case kStick:
        v *= us ? kInches : 1.0;
        unit = us ? "IN" : "M";
        break;
    }
    const bool last_on_line = on_line == 3 || &m == &c.memo.back();
    std::snprintf(buf, sizeof buf, last_on_line ? "  %-7s = %13.5f %s" : "  %-7s = %13.5f %-5s", m.name.c_str(), v, unit);
    o << buf;
    if (++on_line == 4) {
      o << "\n";
      on_line = 0;
    }
  }
  if (on_line) o << "\n";
}

AVFED_REGISTER_OBSERVER(Printer, "printer");

}  // namespace avfed::avionics
