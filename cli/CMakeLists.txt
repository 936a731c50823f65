# bin/avfed: the command line (run, replay, schedule, federate, mcap, play, echo). It hosts every
# federate kind of the loaded plugins for the in-process executive and, as `avfed federate`, for
# each federate process of a federated run; it links no federate kind itself.
add_executable(avfed src/main.cpp src/run_command.cpp src/processes.cpp src/mcap_commands.cpp src/security_command.cpp)
target_link_libraries(avfed PRIVATE avfed_fedkit avfed_recording_scenario avfed_replay_scenario avfed_play_commands
  avfed_mcap CLI11::CLI11 OpenSSL::Crypto)
target_compile_definitions(avfed PRIVATE AVFED_VERSION="${PROJECT_VERSION}")
# The tree's plugins are part of the program: building avfed builds them.
add_dependencies(avfed avfed_avionics avfed_recorder avfed_replayer avfed_hardware avfed-hwemu)
install(TARGETS avfed RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
