add_library(avfed_clock STATIC src/rational.cpp src/ticks.cpp src/schedule.cpp)
target_include_directories(avfed_clock PUBLIC include)
