add_subdirectory(common)
add_subdirectory(avionics)
add_subdirectory(recorder)
add_subdirectory(replayer)
