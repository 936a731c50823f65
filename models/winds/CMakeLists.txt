# Winds (NASA TM X-3491 models 1-3): pure C++ and Eigen, no DDS.
add_library(avfed_models_winds STATIC src/winds.cpp)
target_include_directories(avfed_models_winds PUBLIC include)
target_link_libraries(avfed_models_winds PUBLIC avfed_base Eigen3::Eigen)
