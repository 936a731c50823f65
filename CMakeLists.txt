cmake_minimum_required(VERSION 3.25)
project(avfed VERSION 0.2.0 LANGUAGES C CXX)

# Reproducible floating point: no contraction into FMA, no fast-math anywhere.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math)
# Static libraries end up inside the shared federation kit and the federate plugins.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(BUILD_TESTING "Build the tests (GoogleTest, fastddsgen wire checks, GeographicLib references)" ON)
option(AVFED_BUILD_BENCHMARKS "Build the benchmarks in bench/ (Google Benchmark)" ON)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
# The build tree mirrors an installation (bin/, <libdir>/, <libdir>/avfed/plugins, share/avfed), so
# the programs find their plugins and data the same way in both, relative to libavfed_fedkit.so.
set(AVFED_DATA_BUILD_DIR ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/avfed)
file(RELATIVE_PATH AVFED_DATA_FROM_LIBDIR ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/avfed)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CycloneDDS REQUIRED)
# Cyclone's shared memory: observers read writers' iceoryx publishers directly (iceoryx taps).
find_package(iceoryx_binding_c REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
# DDS Security artefacts: made by `avfed security init`, checked before a participant is created.
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_program(AVFED_IDLC idlc REQUIRED)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_program(FASTDDSGEN fastddsgen REQUIRED)
  set(AVFED_WIRE_CHECKS FASTDDS)  # the wire-conformance tests compare against fastddsgen's code
endif()

set(AVFED_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(AVFED_IDL_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(AVFED_IDLGEN ${CMAKE_CURRENT_SOURCE_DIR}/tools/idlgen.py)
include(cmake/avfed.cmake)
if(BUILD_TESTING)
  enable_testing()
endif()

# Layer order: types, time and the base library first, pure models, then the federation kit,
# federates and the CLI.
# libFuzzer harnesses (fuzz/): clang, every target instrumented with ASan + UBSan.
option(AVFED_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
if(AVFED_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AVFED_FUZZ needs clang (-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_subdirectory(idl)
add_subdirectory(clock)
add_subdirectory(base)
add_subdirectory(models)
add_subdirectory(recording)
add_subdirectory(federates)
add_subdirectory(cli)
if(AVFED_FUZZ)
  add_subdirectory(fuzz)
endif()
# The STABDER trim-and-linearize tool; its table is committed under models/helicopter/data.
add_subdirectory(tools/stabder)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(AVFED_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

include(cmake/install.cmake)
