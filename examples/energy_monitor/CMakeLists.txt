# An avfed federate built outside the avfed tree, against the installed SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<avfed prefix> && cmake --build build
# gives build/libenergy_monitor.so; a scenario loads it with [run] plugins = ["build/libenergy_monitor.so"].
cmake_minimum_required(VERSION 3.25)
project(avfed_energy_monitor LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(avfed 0.2 REQUIRED)

# idl/avfed/example/energy.idl -> energy_types (plain structs) and energy_types_cyclone (type support).
avfed_idl(NAME energy_types FILES idl/avfed/example/energy.idl ROOT idl DEPENDS avfed::types_core)
avfed_add_federate(NAME energy_monitor SOURCES energy_monitor.cpp
  LIBS energy_types_cyclone avfed::types_helicopter_cyclone)
