# The tree's own CMake helpers: the SDK functions (also installed) and the test helper.
include(${CMAKE_CURRENT_LIST_DIR}/AvfedIdl.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/AvfedFederate.cmake)

# Where the tree's plugins go: the installation's plugin directory, in the build tree as installed.
set(AVFED_PLUGIN_SUBDIR avfed/plugins)
set(AVFED_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/lib/${AVFED_PLUGIN_SUBDIR})
# Test-only plugins: loaded through AVFED_PLUGIN_PATH, which every test gets (never installed).
set(AVFED_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/avfed/test-plugins)

# avfed_plugin(NAME <plugin> SOURCES ... LIBS ...): an in-tree plugin, built into the plugin
# directory and installed there.
function(avfed_plugin)
  cmake_parse_arguments(A "" "NAME" "SOURCES;LIBS" ${ARGN})
  avfed_add_federate(NAME ${A_NAME} SOURCES ${A_SOURCES} LIBS ${A_LIBS} OUTPUT_DIRECTORY ${AVFED_PLUGIN_BUILD_DIR})
  set_target_properties(${A_NAME} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
  install(TARGETS ${A_NAME} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/${AVFED_PLUGIN_SUBDIR})
endfunction()

# avfed_add_test(NAME <name> SOURCES ... LIBS ... LABELS ... [TIMEOUT s])
function(avfed_add_test)
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  add_test(NAME ${A_NAME} COMMAND ${A_NAME})
  set_tests_properties(${A_NAME} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "AVFED_BIN_DIR=${CMAKE_BINARY_DIR}/bin;AVFED_SOURCE_DIR=${AVFED_SOURCE_DIR};AVFED_PLUGIN_PATH=${AVFED_TEST_PLUGIN_DIR}")
endfunction()
