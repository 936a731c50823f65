add_executable(avfed-pingpong pingpong.cpp)
target_link_libraries(avfed-pingpong PRIVATE avfed_fedkit avfed_types_test avfed_types_test_cyclone CLI11::CLI11)
