// The replayer federate: stands in for one recorded federate, publishing at each step exactly the
// sample that federate published at that instant in the recording. Kind "replay", in the plugin
// libavfed_replayer.so.
//
//   [federates.oscillator]          # the ORIGINAL name: its samples are stamped as the original's
//   kind = "replay"
//   rate = 40                       # the original's rate (checked against the recording)
//   config = { file = "run.mcap", producer = "oscillator", topics = ["*"], inputs = [] }
//
// The executive re-stamps each header (instant, producer = hash of the federate's name, seq); with
// the original name and rate these are the recorded values, so the run digest is the original's.
// `inputs` lists the original's same-instant input topics, read and ignored, so the replayer keeps
// the original's place in the schedule (`avfed replay` fills it in).
#pragma once
#include "avfed/fedkit/core.hpp"

namespace avfed::replayer {}  // namespace avfed::replayer
