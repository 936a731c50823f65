# The replayer: publishes a recorded federate's samples at their logical instants (plugin), and
# the derivation of a replay scenario for `avfed replay` (library of the CLI).
avfed_plugin(NAME avfed_replayer SOURCES src/replayer.cpp LIBS avfed_mcap)
target_include_directories(avfed_replayer PRIVATE include)
add_library(avfed_replay_scenario STATIC src/replay_scenario.cpp)
target_include_directories(avfed_replay_scenario PUBLIC include)
target_link_libraries(avfed_replay_scenario PUBLIC avfed_fedkit PRIVATE avfed_mcap)

# `avfed play` / `avfed echo`: wall-clock-paced viewing. The player logic and the plan loader have
# no DDS (unit-tested alone); play_commands.cpp is the thin DDS layer.
add_library(avfed_playback STATIC src/playback.cpp src/play_plan.cpp)
target_include_directories(avfed_playback PUBLIC include)
target_link_libraries(avfed_playback PUBLIC avfed_type_registry PRIVATE avfed_mcap)
add_library(avfed_play_commands STATIC src/play_commands.cpp)
target_link_libraries(avfed_play_commands PUBLIC avfed_fedkit PRIVATE avfed_playback avfed_mcap CLI11::CLI11)
