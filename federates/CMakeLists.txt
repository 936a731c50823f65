# Every generated sample type, for the recorder, replayer and tools (after all avfed_idl calls).
avfed_all_types(avfed_all_types)
add_subdirectory(common)
add_subdirectory(avionics)
add_subdirectory(recorder)
add_subdirectory(replayer)
add_executable(avfed avfed_main.cpp)
target_link_libraries(avfed PRIVATE avfed_fedkit avfed_testfeds avfed_avionics avfed_recorder avfed_replayer avfed_play_commands)
