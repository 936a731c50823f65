# The recorder: an observer core writing the run's topics to MCAP (plugin), and the derivation of a
# recording scenario for `avfed run --record` (library of the CLI).
avfed_plugin(NAME avfed_recorder SOURCES src/recorder.cpp LIBS avfed_mcap PkgConfig::XXHASH)
target_include_directories(avfed_recorder PRIVATE include)
add_library(avfed_recording_scenario STATIC src/recording_scenario.cpp)
target_include_directories(avfed_recording_scenario PUBLIC include)
target_link_libraries(avfed_recording_scenario PUBLIC avfed_fedkit)
