// `avfed security init SCENARIO -o DIR`: the DDS Security artefacts of a scenario (docs/security.md).
#pragma once
#include <string>

namespace avfed::cli {

struct SecurityInitOptions {
  std::string scenario;
  std::string output;
  int days = 365;      // validity of the certificates and the grants
  bool force = false;  // replace the artefacts of an existing directory
};

int SecurityInitCommand(const SecurityInitOptions& options);

}  // namespace avfed::cli
