add_subdirectory(common)
add_executable(avfed avfed_main.cpp)
target_link_libraries(avfed PRIVATE avfed_fedkit avfed_testfeds)
