# Replayer federate (issue 6): publishes a recorded federate's samples at their logical instants.
add_library(avfed_replayer STATIC src/replayer.cpp)
target_include_directories(avfed_replayer PUBLIC include)
target_link_libraries(avfed_replayer PUBLIC avfed_fedkit PRIVATE avfed_mcap)
add_executable(avfed-replayer src/main.cpp)
target_link_libraries(avfed-replayer PRIVATE avfed_replayer)

# `avfed play` / `avfed echo` (issue 6, item 2): wall-clock-paced viewing. The player logic and the
# plan loader have no DDS (unit-tested alone); play_commands.cpp is the thin DDS layer.
add_library(avfed_playback STATIC src/playback.cpp src/play_plan.cpp)
target_include_directories(avfed_playback PUBLIC include)
target_link_libraries(avfed_playback PUBLIC avfed_all_types PRIVATE avfed_mcap)
add_library(avfed_play_commands STATIC src/play_commands.cpp)
target_link_libraries(avfed_play_commands PUBLIC avfed_fedkit PRIVATE avfed_playback avfed_mcap CLI11::CLI11)
