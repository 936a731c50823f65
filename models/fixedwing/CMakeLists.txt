# Table-driven fixed-wing airplane (Whirlwind Report R-64): pure C++ and Eigen, no DDS, no toml++.
add_library(avfed_models_fixedwing STATIC src/airplane.cpp src/atmosphere.cpp src/coefficients.cpp)
target_include_directories(avfed_models_fixedwing PUBLIC include)
target_link_libraries(avfed_models_fixedwing PUBLIC Eigen3::Eigen)

# The coefficient data files (data/*.toml) are read by federates/avionics/config
# (avfed_model_config: model_config::LoadAirplaneFile), the one room where model settings are read.

# The fixed-wing automatic pilot (altitude / heading / airspeed hold, waypoints, take-off, landing).
add_library(avfed_models_fixedwing_autopilot STATIC autopilot/src/autopilot.cpp)
target_include_directories(avfed_models_fixedwing_autopilot PUBLIC autopilot/include)

# The coefficient sets are data of the installation (share/avfed/fixedwing), laid out the same way
# in the build tree (the airplane federate's `airplane = "c172_class"` finds them there).
foreach(f c172_class.toml dc3_class.toml)
  configure_file(data/${f} ${AVFED_DATA_BUILD_DIR}/fixedwing/${f} COPYONLY)
endforeach()
install(FILES data/c172_class.toml data/dc3_class.toml DESTINATION ${CMAKE_INSTALL_DATADIR}/avfed/fixedwing)
