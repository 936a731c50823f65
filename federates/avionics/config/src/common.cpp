#include "avfed/model_config/common.hpp"

#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "avfed/base/random.hpp"

namespace avfed::model_config {

namespace {
std::string NonNegativeMessage(double v) {
  std::ostringstream os;
  os << "must be >= 0 (got " << v << ")";
  return os.str();
}
}  // namespace

double NonNegative(const fedkit::Config& c, const std::string& key, double fallback) {
  const double v = c.Number(key, fallback);
  if (!(v >= 0.0)) c.Fail(key, NonNegativeMessage(v));
  return v;
}

void Channels(const fedkit::Config& c, const std::string& key, double* out, std::size_t n, bool non_negative) {
  if (!c.Has(key)) {
    c.Claim(key);
    return;
  }
  const std::string shape = "must be a number or an array of " + std::to_string(n) + " numbers";
  std::vector<double> v;
  if (c.IsArray(key)) {
    v = c.Numbers(key);
    if (v.size() != n) c.Fail(key, shape);
  } else {
    v.assign(n, c.Number(key));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (non_negative && !(v[i] >= 0.0)) c.Fail(key, NonNegativeMessage(v[i]));
    out[i] = v[i];
  }
}

models::ErrorModel ErrorModelOf(const fedkit::Config& c) {
  const std::string m = c.String("model", "perfect");
  if (m == "perfect") return models::ErrorModel::kPerfect;
  if (m == "error") return models::ErrorModel::kError;
  c.Fail("model", "unknown model '" + m + "' (expected \"perfect\" or \"error\")");
}

void CheckedBy(const fedkit::Config& c, const std::function<void()>& validate) {
  try {
    validate();
  } catch (const models::ConfigError& e) {
    // "<path>.<key...>: what" -> the key's own place in the file.
    const std::string msg = e.what();
    const std::string prefix = c.path() + ".";
    const auto colon = msg.find(": ");
    if (msg.rfind(prefix, 0) == 0 && colon != std::string::npos && colon > prefix.size()) {
      const std::string key = msg.substr(prefix.size(), colon - prefix.size());
      const std::string first = key.substr(0, key.find_first_of(".["));
      throw fedkit::ScenarioError(c.Location(c.Has(first) ? first : "") + ": key '" + prefix + key +
                                  "': " + msg.substr(colon + 2));
    }
    throw fedkit::ScenarioError(c.Location() + ": key '" + c.path() + "': " + msg);
  }
}

namespace {
// "section.name" -> the section's view and the entry's name.
std::pair<fedkit::Config, std::string> Entry(const fedkit::Config& file, const std::string& dotted) {
  const auto dot = dotted.rfind('.');
  if (dot == std::string::npos) return {file, dotted};
  fedkit::Config section = file;
  std::size_t start = 0;
  while (start < dot) {
    const auto next = dotted.find('.', start);
    section = section.Table(dotted.substr(start, next - start));
    start = next + 1;
  }
  if (!section.Has(dotted.substr(dot + 1))) section.Fail(dotted.substr(dot + 1), "missing parameter");
  return {section, dotted.substr(dot + 1)};
}

fedkit::Config ValueTable(const fedkit::Config& section, const std::string& name) {
  const fedkit::Config t = section.Table(name);
  for (const char* k : {"unit", "confidence", "source"}) t.Claim(k);
  return t;
}
}  // namespace

double ParameterNumber(const fedkit::Config& file, const std::string& dotted) {
  const auto [section, name] = Entry(file, dotted);
  if (!section.IsTable(name)) return section.Number(name);
  return ValueTable(section, name).Number("value");
}

std::vector<double> ParameterNumbers(const fedkit::Config& file, const std::string& dotted) {
  const auto [section, name] = Entry(file, dotted);
  if (!section.IsTable(name)) return section.Numbers(name);
  return ValueTable(section, name).Numbers("value");
}

std::uint64_t FileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fedkit::ScenarioError(path + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return base::StableHash(ss.str());
}

fedkit::Config ConfigOfFederate(const fedkit::Config& reader, const fedkit::Scenario& scenario,
                                const std::string& federate, const std::string& key) {
  const fedkit::FederateSpec* f = scenario.Find(federate);
  if (!f) reader.Fail(key, "names '" + federate + "', which is not a federate of " + scenario.file);
  std::string path = "federates." + federate + ".config";
  const toml::table* t = scenario.root ? scenario.root->at_path(path).as_table() : nullptr;
  if (f->kind == "replay" && t)
    if (const toml::table* o = t->get_as<toml::table>("original")) {
      t = o;
      path += ".original";
    }
  return fedkit::Config(scenario.file, path, scenario.root, t);
}

}  // namespace avfed::model_config
