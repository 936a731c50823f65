// libFuzzer harness for the scenario loader (TOML parse, [run], [network], [hosts], [federates]).
// Oracle: a malformed scenario is a ScenarioError naming the file; any other exception, a crash or
// a sanitizer report is a bug.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "avfed/fedkit/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A host address that is not numeric is resolved by DNS; the fuzzer must not send queries.
  if (text.find("address") != std::string::npos && text.find("hosts") != std::string::npos) return -1;
  try {
    const avfed::fedkit::Scenario s = avfed::fedkit::ParseScenario(text, "fuzz.toml");
    (void)s;
  } catch (const avfed::fedkit::ScenarioError& e) {
    if (std::string_view(e.what()).find("fuzz.toml") == std::string_view::npos) std::abort();
  }
  return 0;
}
