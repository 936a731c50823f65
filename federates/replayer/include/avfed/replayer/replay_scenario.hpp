// `avfed replay FILE.mcap --federates a,b | --topics PATTERNS`: the recorded run's scenario with
// some federates turned into replayers of FILE.
#pragma once
#include <string>
#include <vector>

#include "avfed/fedkit/core.hpp"

namespace avfed::replayer {

// Writes FILE.mcap.replay.toml: the scenario text the recorder stored (metadata avfed.run,
// scenario_text, under the seed the recorded run actually used), the recorder left out, and each
// named federate (plus the producers of the recorded topics matching `topics`, fnmatch patterns;
// a producer must then be matched whole, since a replayer stands in for all of a federate's
// outputs) turned into a replayer under its own name and rate. `registry` must host the original
// kinds: the original's same-instant inputs are read from its declaration. Returns the path.
std::string WriteReplayScenario(const fedkit::Registry& registry, const std::string& record_file,
                                std::vector<std::string> federates, const std::vector<std::string>& topics = {});

}  // namespace avfed::replayer
