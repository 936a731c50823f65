// The recorder federate: an observer core that writes every matching topic of the run to an MCAP
// file. Kind "recorder", in the plugin libavfed_recorder.so.
//
//   [federates.recorder]
//   kind = "recorder"
//   rate = 40                      # >= the rate of every producer it records (checked)
//   config = { file = "run.mcap", include = ["*"], exclude = [], compression = "zstd", chunk_seconds = 1 }
#pragma once
#include "avfed/fedkit/core.hpp"

namespace avfed::recorder {

inline constexpr const char* kRecorderVersion = "avfed-recorder 0.1";

}  // namespace avfed::recorder
