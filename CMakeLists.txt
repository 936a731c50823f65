cmake_minimum_required(VERSION 3.25)
project(avfed VERSION 0.1.0 LANGUAGES C CXX)

# Reproducible floating point: no contraction into FMA, no fast-math anywhere.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_program(IDLC idlc REQUIRED)

set(AVFED_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(AVFED_IDL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/idl)
include(cmake/avfed.cmake)
enable_testing()

# Layer order: types, time and the base library first, pure models, then the federation kit and
# federates.
add_subdirectory(idl)
add_subdirectory(clock)
add_subdirectory(base)
add_subdirectory(models)
add_subdirectory(federates)
add_subdirectory(tests)
add_subdirectory(bench)
add_subdirectory(recording)

# The STABDER trim-and-linearize tool (issue 3); its table is committed under models/helicopter/data.
add_subdirectory(tools/stabder)
