// The memo's printout (TM X-3491 "Print and plot"): an initialization listing at the first
// instant, then every selected topic's fields at the printer's own rate (0.1/s in the memo).
// An observer: it reads whatever topics the run publishes, decoded from their IDL text.
#include "avfed/avionics/printer.hpp"
#include "avfed/fedkit/log.hpp"

#include <cmath>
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

}  // namespace

Printer::Printer(fedkit::Context& ctx) : scenario_(ctx.scenario()), name_(ctx.name()) {
  const auto& c = ctx.config();
  const std::vector<std::string> wanted = c.Strings("topics", std::vector<std::string>{"*"});
  units_ = c.String("units", "si");
  if (!ctx.scenario().print_units.empty()) units_ = ctx.scenario().print_units;  // avfed run --units
  if (units_ != "si" && units_ != "us") c.Fail("units", "must be \"si\" or \"us\" (feet, degrees)");
  for (const auto& t : ctx.Topics()) {
    if (!fedkit::MatchesAny(wanted, t.topic) || !t.type) continue;
    Column col{t.topic, t.producer, ctx.InRaw(t.topic, *t.type), mcap::CdrSchema::Parse(t.type->idl, t.type->name)};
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
      o << (on_line == 0 ? "  " : "  ") << name << " = " << value;
      if (++on_line == 3) {
        o << "\n";
        on_line = 0;
      }
    }
    if (on_line) o << "\n";
  }
  std::fputs(o.str().c_str(), stdout);
  std::fflush(stdout);
}

AVFED_REGISTER_OBSERVER(Printer, "printer");

}  // namespace avfed::avionics
