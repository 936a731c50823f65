# The base library: what models, the federation kit and the tests share and that depends on
# nothing of theirs (counter-based random streams). C++ only.
add_library(avfed_base STATIC src/random.cpp)
target_include_directories(avfed_base PUBLIC include)
