#include "avfed/recorder/recording_scenario.hpp"

#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "avfed/fedkit/scenario.hpp"

namespace avfed::recorder {

std::string WriteRecordingScenario(const std::string& scenario_file, const std::string& record_file) {
  const fedkit::Scenario sc = fedkit::LoadScenario(scenario_file);
  clock::Rational fastest{0, 1};
  for (const auto& f : sc.federates)
    if (!f.rate.IsZero() && fastest < f.rate) fastest = f.rate;
  if (fastest.IsZero())
    throw fedkit::ScenarioError(sc.file + ": --record: the scenario has no active federate to record");
  std::string name = "recorder";
  for (int k = 2; sc.Find(name); ++k) name = "recorder_" + std::to_string(k);
  const auto out = std::filesystem::absolute(record_file);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  std::ifstream in(scenario_file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  // The original bytes stay as they are (the recording stores them); the table is appended, its
  // values written by toml++ so that any path is quoted and escaped correctly.
  toml::table recorder{
      {"kind", "recorder"}, {"rate", fastest.ToString()}, {"config", toml::table{{"file", out.string()}}}};
  std::ostringstream table;
  table << toml::table{{"federates", toml::table{{name, recorder}}}};
  const std::string derived = out.string() + ".scenario.toml";
  std::ofstream o(derived, std::ios::binary | std::ios::trunc);
  o << text.str() << "\n\n# Added by `avfed run " << scenario_file << " --record " << record_file << "`.\n"
    << table.str() << "\n";
  if (!o) throw std::runtime_error("--record: cannot write " + derived);
  return derived;
}

}  // namespace avfed::recorder
