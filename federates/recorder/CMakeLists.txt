# Recorder federate (issue 6): observer core writing the run's topics to MCAP.
add_library(avfed_recorder STATIC src/recorder.cpp)
target_include_directories(avfed_recorder PUBLIC include)
target_link_libraries(avfed_recorder PUBLIC avfed_fedkit PRIVATE avfed_mcap PkgConfig::XXHASH)
add_executable(avfed-recorder src/main.cpp)
target_link_libraries(avfed-recorder PRIVATE avfed_recorder)
