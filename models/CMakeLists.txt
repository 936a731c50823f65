# Pure models: C++ and Eigen only. They must never link a DDS library or the federation kit.
add_library(avfed_models_common STATIC common/src/random.cpp)
target_include_directories(avfed_models_common PUBLIC common/include)
target_link_libraries(avfed_models_common PUBLIC Eigen3::Eigen)

# Helicopter and winds (issue 3).
add_subdirectory(helicopter)
add_subdirectory(winds)
