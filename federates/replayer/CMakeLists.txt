# Replayer federate (issue 6): publishes a recorded federate's samples at their logical instants.
add_library(avfed_replayer STATIC src/replayer.cpp)
target_include_directories(avfed_replayer PUBLIC include)
target_link_libraries(avfed_replayer PUBLIC avfed_fedkit PRIVATE avfed_mcap)
add_executable(avfed-replayer src/main.cpp)
target_link_libraries(avfed-replayer PRIVATE avfed_replayer)
