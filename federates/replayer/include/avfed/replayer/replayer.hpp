// The replayer federate (issue 6): stands in for one recorded federate, publishing at each step
// exactly the sample that federate published at that instant in the recording. Kind "replay";
// executable avfed-replayer; also hosted by bin/avfed.
//
//   [federates.oscillator]          # the ORIGINAL name: it keeps the original schedule index
//   kind = "replay"
//   program = "avfed-replayer"
//   rate = 40                       # the original's rate (checked against the recording)
//   config = { file = "run.mcap", producer = "oscillator", topics = ["*"], inputs = [] }
//
// The executive re-stamps each header (instant, schedule index, seq); with the original name,
// rate and layer these are the recorded values, so the run digest is the original's. The
// schedule index follows (layer, name): `inputs` lists the original's same-instant input topics,
// read and ignored, so the replayer keeps the original's layer (`avfed replay` fills it in).
#pragma once
#include "avfed/fedkit/core.hpp"

namespace avfed::replayer {

void Register(fedkit::Registry& registry);

}  // namespace avfed::replayer
