# CH-47B helicopter model (NASA TM X-3491): pure C++ and Eigen, no DDS.
add_library(avfed_models_helicopter STATIC src/stabder_table.cpp src/actuators.cpp src/kinematics.cpp
  src/helicopter.cpp)
target_include_directories(avfed_models_helicopter PUBLIC include)
target_link_libraries(avfed_models_helicopter PUBLIC avfed_base Eigen3::Eigen)

# Model <-> IDL message mapping for the federate wrappers (plain generated structs, no DDS).
add_library(avfed_models_helicopter_msg STATIC msg/src/messages.cpp)
target_include_directories(avfed_models_helicopter_msg PUBLIC msg/include)
target_link_libraries(avfed_models_helicopter_msg PUBLIC avfed_models_helicopter avfed_models_winds avfed_types_helicopter)

# The CH-47B parameter file and the STABDER table are data of the installation (share/avfed), laid
# out the same way in the build tree, where the programs find them relative to the federation kit.
foreach(f ch47b.toml stabder_table.toml)
  configure_file(data/${f} ${AVFED_DATA_BUILD_DIR}/helicopter/${f} COPYONLY)
endforeach()
install(FILES data/ch47b.toml data/stabder_table.toml DESTINATION ${CMAKE_INSTALL_DATADIR}/avfed/helicopter)
