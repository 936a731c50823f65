// `avfed play` (wall-clock-paced publishing of a recording, for viewing) and `avfed echo` (print a
// topic's samples as CSV), the thin DDS layer over playback.hpp / play_plan.hpp. Both parse their
// own arguments (argv[0] = "avfed play" / "avfed echo") and return the exit status.
#pragma once

namespace avfed::replayer {

int PlayMain(int argc, char** argv);
int EchoMain(int argc, char** argv);

}  // namespace avfed::replayer
