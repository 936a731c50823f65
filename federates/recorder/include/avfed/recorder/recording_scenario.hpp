// `avfed run S --record FILE.mcap`: the scenario S plus a recorder federate, written beside FILE.
#pragma once
#include <string>

namespace avfed::recorder {

// Writes FILE.mcap.scenario.toml: the bytes of `scenario_file` unchanged, then a [federates.recorder]
// table (kind "recorder", at the highest active rate so that it sees every sample, config file =
// the absolute path of `record_file`). The master and every federate load this one file: they check
// each other's scenario hash. Returns the derived file's path.
std::string WriteRecordingScenario(const std::string& scenario_file, const std::string& record_file);

}  // namespace avfed::recorder
