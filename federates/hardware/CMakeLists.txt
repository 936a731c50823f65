# Hardware in the loop: the wire format and links (avfed_hardware_link), the proxy kind "hardware"
# (plugin), and avfed-hwemu, emulated equipment hosting any registered core.
add_library(avfed_hardware_link STATIC src/wire.cpp src/link.cpp src/emulator.cpp)
set_target_properties(avfed_hardware_link PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(avfed_hardware_link PUBLIC include)
target_link_libraries(avfed_hardware_link PUBLIC avfed_fedkit)
avfed_plugin(NAME avfed_hardware SOURCES src/proxy.cpp LIBS avfed_hardware_link avfed_types_hardware_cyclone)
add_executable(avfed-hwemu src/hwemu_main.cpp)
target_link_libraries(avfed-hwemu PRIVATE avfed_hardware_link CLI11::CLI11)
set_target_properties(avfed-hwemu PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS avfed-hwemu RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
