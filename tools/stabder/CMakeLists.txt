# avfed-stabder: the nonlinear tandem-rotor trim-and-linearize tool behind the STABDER table.
add_library(avfed_stabder STATIC src/tandem.cpp src/trim.cpp src/report.cpp)
target_include_directories(avfed_stabder PUBLIC include)
target_link_libraries(avfed_stabder PUBLIC avfed_models_helicopter avfed_model_config Eigen3::Eigen)

add_executable(avfed-stabder src/main.cpp)
target_compile_definitions(avfed-stabder PRIVATE AVFED_SOURCE_DIR="${AVFED_SOURCE_DIR}")
target_link_libraries(avfed-stabder PRIVATE avfed_stabder CLI11::CLI11)

add_test(NAME stabder_table_check COMMAND avfed-stabder --check)
set_tests_properties(stabder_table_check PROPERTIES LABELS helicopter TIMEOUT 300)
