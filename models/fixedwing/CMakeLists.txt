# Table-driven fixed-wing airplane (Whirlwind Report R-64): pure C++ and Eigen, no DDS, no toml++.
add_library(avfed_models_fixedwing STATIC src/airplane.cpp src/atmosphere.cpp src/coefficients.cpp)
target_include_directories(avfed_models_fixedwing PUBLIC include)
target_link_libraries(avfed_models_fixedwing PUBLIC Eigen3::Eigen)

# Reader of the coefficient data files (models/fixedwing/data/*.toml) into the model's Config.
add_library(avfed_fixedwing_data STATIC data_reader/src/reader.cpp)
target_include_directories(avfed_fixedwing_data PUBLIC data_reader/include)
target_link_libraries(avfed_fixedwing_data PUBLIC avfed_models_fixedwing PRIVATE tomlplusplus::tomlplusplus)
