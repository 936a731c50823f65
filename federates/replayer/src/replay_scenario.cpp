#include "avfed/replayer/replay_scenario.hpp"
#include "avfed/fedkit/log.hpp"

#include <fnmatch.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "avfed/mcap/dds_channel.hpp"
#include "avfed/mcap/reader.hpp"

namespace avfed::replayer {

std::string WriteReplayScenario(const fedkit::Registry& registry, const std::string& record_file,
                                std::vector<std::string> names, const std::vector<std::string>& topics) {
  const auto file = std::filesystem::absolute(record_file);
  const mcap::MappedFile mapped(file);
  const mcap::ScanReport scan = mcap::ScanFile(mapped.bytes());
  if (!topics.empty()) {
    std::map<std::string, std::vector<std::pair<std::string, bool>>> by_producer;  // topic, matched
    std::set<std::string> patterns_used;
    for (const auto& [id, ch] : scan.channels) {
      auto p = ch.metadata.find("producer");
      if (p == ch.metadata.end()) continue;
      bool matched = false;
      for (const auto& pattern : topics)
        if (fnmatch(pattern.c_str(), ch.topic.c_str(), 0) == 0) {
          matched = true;
          patterns_used.insert(pattern);
        }
      by_producer[p->second].emplace_back(ch.topic, matched);
    }
    for (const auto& pattern : topics)
      if (!patterns_used.count(pattern))
        log::Warning("avfed replay", "--topics pattern '" + pattern + "' matches no recorded topic of " + file.string());
    for (const auto& [producer, list] : by_producer) {
      std::string matched, unmatched;
      for (const auto& [topic, m] : list) {
        std::string& into = m ? matched : unmatched;
        into += (into.empty() ? "'" : ", '") + topic + "'";
      }
      if (matched.empty()) continue;
      if (!unmatched.empty())
        throw fedkit::ScenarioError(file.string() + ": --topics matches " + matched + " of federate '" + producer +
                                    "' but not its " + unmatched +
                                    ": a replayer stands in for a whole federate (match them too, or use --federates)");
      if (std::find(names.begin(), names.end(), producer) == names.end()) names.push_back(producer);
    }
    if (names.empty())
      throw fedkit::ScenarioError(file.string() + ": --topics matches no recorded topic: nothing to replay");
  }
  const mcap::StringMap* run = nullptr;
  for (const auto& m : scan.metadata)
    if (m.name == mcap::kRunMetadata && m.entries.count("scenario_text")) run = &m.entries;
  if (!run)
    throw std::runtime_error(
        file.string() +
        ": no 'avfed.run' metadata with the scenario text (not written by avfed-recorder 0.1 or later)");
  toml::table root;
  try {
    root = toml::parse(run->at("scenario_text"), file.string() + " (recorded scenario)");
  } catch (const toml::parse_error& e) {
    throw fedkit::ScenarioError(file.string() + ": recorded scenario: " + std::string(e.description()));
  }
  toml::table* feds = root["federates"].as_table();
  if (!feds) throw fedkit::ScenarioError(file.string() + ": recorded scenario has no [federates]");
  if (auto it = run->find("recorder"); it != run->end()) feds->erase(it->second);
  // The recorded run may have had --seed: replay under the seed it actually ran with.
  if (auto it = run->find("seed"); it != run->end())
    if (toml::table* r = root["run"].as_table())
      r->insert_or_assign("seed", static_cast<std::int64_t>(std::stoull(it->second)));
  const fedkit::Scenario original =
      fedkit::ParseScenario(run->at("scenario_text"), file.string() + " (recorded scenario)");
  for (const auto& name : names) {
    toml::table* f = (*feds)[name].as_table();
    const fedkit::FederateSpec* spec = original.Find(name);
    if (!f || !spec)
      throw fedkit::ScenarioError(file.string() + ": --federates names '" + name +
                                  "', which is not a federate of the recorded scenario");
    // The original's same-instant inputs keep the replayer in the original's schedule layer, so
    // it gets the original index and the executive stamps the recorded headers.
    toml::array inputs;
    for (const auto& in : fedkit::FederateInstance(original, *spec, registry).Declaration().inputs)
      if (in.timing == clock::Timing::kSameInstant) inputs.push_back(in.topic);
    f->insert_or_assign("kind", "replay");
    f->erase("program");  // the replayer kind comes with the tree's plugins
    toml::table config{{"file", file.string()}};
    if (!inputs.empty()) config.insert("inputs", inputs);
    // The original's own settings stay readable (the estimator reads its navigator's error model).
    if (const toml::table* c = (*f)["config"].as_table()) config.insert("original", *c);
    f->insert_or_assign("config", config);
  }
  const std::string derived = file.string() + ".replay.toml";
  std::ofstream o(derived, std::ios::binary | std::ios::trunc);
  o << "# Written by `avfed replay " << record_file << "`: the recorded scenario, replaying some federates.\n"
    << root << "\n";
  if (!o) throw std::runtime_error("replay: cannot write " + derived);
  return derived;
}

}  // namespace avfed::replayer
