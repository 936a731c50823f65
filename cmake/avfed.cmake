# Project helpers: every leaf CMakeLists.txt is a few calls to these.

# avfed_idl(NAME <target> FILES a.idl b.idl [DEPENDS <other idl targets>])
# Generates, at build time and from the IDL only:
#   <target>            plain C++ structs + XCDR1 codec + type registry (no DDS headers)
#   <target>_cyclone    Cyclone idlc output + layout checks + descriptor registry
#   <target>_fastdds    fastddsgen output (used by the wire-conformance tests)
function(avfed_idl)
  cmake_parse_arguments(A "" "NAME" "FILES;DEPENDS" ${ARGN})
  set(gen_plain ${CMAKE_BINARY_DIR}/generated/plain)
  set(gen_cyc   ${CMAKE_BINARY_DIR}/generated/cyclone)
  set(gen_fast  ${CMAKE_BINARY_DIR}/generated/fastdds)
  set(plain_outputs)
  set(cyc_outputs)
  set(fast_outputs)
  set(idl_abs)
  set(fast_dirs)
  foreach(f IN LISTS A_FILES)
    get_filename_component(abs ${f} ABSOLUTE)
    list(APPEND A_FILES_ABS ${abs})
    list(APPEND idl_abs ${abs})
    file(RELATIVE_PATH rel ${AVFED_IDL_ROOT} ${abs})
    get_filename_component(dir ${rel} DIRECTORY)
    get_filename_component(base ${rel} NAME_WE)
    list(APPEND plain_outputs ${gen_plain}/${dir}/${base}.hpp ${gen_plain}/${dir}/${base}_types.cpp)
    string(REGEX REPLACE "[^A-Za-z0-9]" "_" regfn "Types_${dir}/${base}")
    set_property(GLOBAL APPEND PROPERTY AVFED_TYPE_FUNCTIONS ${regfn})
    list(APPEND cyc_outputs ${gen_cyc}/${dir}/${base}.c ${gen_cyc}/${dir}/${base}_cyclone.cpp)
    # fastddsgen also writes code for every included IDL file: each file gets its own directory and
    # only its own translation units are compiled, so included types are never defined twice.
    set(fdir ${gen_fast}/${dir}/${base})
    list(APPEND fast_outputs ${fdir}/${base}.cxx ${fdir}/${base}PubSubTypes.cxx)
    list(APPEND fast_dirs ${fdir})
    # Cyclone: idlc writes <base>.c/.h; default extensibility final (every type is @final anyway).
    add_custom_command(
      OUTPUT ${gen_cyc}/${dir}/${base}.c ${gen_cyc}/${dir}/${base}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_cyc}/${dir}
      COMMAND ${IDLC} -x final -I ${AVFED_IDL_ROOT} -o ${gen_cyc}/${dir} ${abs}
      DEPENDS ${A_FILES}
      COMMENT "idlc ${rel}" VERBATIM)
    add_custom_command(
      OUTPUT ${fdir}/${base}.cxx ${fdir}/${base}PubSubTypes.cxx ${fdir}/${base}.h ${fdir}/${base}PubSubTypes.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${fdir}
      COMMAND ${FASTDDSGEN} -replace -I ${AVFED_IDL_ROOT} -d ${fdir} ${abs}
      DEPENDS ${A_FILES}
      COMMENT "fastddsgen ${rel}" VERBATIM)
    add_custom_command(
      OUTPUT ${gen_plain}/${dir}/${base}.hpp ${gen_plain}/${dir}/${base}_types.cpp ${gen_cyc}/${dir}/${base}_cyclone.cpp
      COMMAND ${Python3_EXECUTABLE} ${AVFED_SOURCE_DIR}/tools/idlgen.py --root ${AVFED_IDL_ROOT}
              --plain ${gen_plain} --cyclone ${gen_cyc} ${abs}
      DEPENDS ${A_FILES} ${AVFED_SOURCE_DIR}/tools/idlgen.py
      COMMENT "avfed idlgen ${rel}" VERBATIM)
  endforeach()
  add_library(${A_NAME} STATIC ${plain_outputs})
  set_source_files_properties(${plain_outputs} PROPERTIES GENERATED TRUE)
  target_include_directories(${A_NAME} PUBLIC ${gen_plain} ${AVFED_SOURCE_DIR}/idl/include)
  target_link_libraries(${A_NAME} PUBLIC avfed_codec ${A_DEPENDS})

  set_property(GLOBAL APPEND PROPERTY AVFED_TYPE_LIBRARIES ${A_NAME})
  add_library(${A_NAME}_cyclone STATIC ${cyc_outputs})
  target_include_directories(${A_NAME}_cyclone PUBLIC ${gen_cyc})
  target_link_libraries(${A_NAME}_cyclone PUBLIC ${A_NAME} CycloneDDS::ddsc)
  foreach(d IN LISTS A_DEPENDS)
    target_link_libraries(${A_NAME}_cyclone PUBLIC ${d}_cyclone)
  endforeach()

  add_library(${A_NAME}_fastdds STATIC ${fast_outputs})
  target_include_directories(${A_NAME}_fastdds PUBLIC ${fast_dirs})
  # fastddsgen 2.3 output is not warning-clean; it is not our code.
  target_compile_options(${A_NAME}_fastdds PRIVATE -w)
  target_link_libraries(${A_NAME}_fastdds PUBLIC fastrtps fastcdr)
  foreach(d IN LISTS A_DEPENDS)
    target_link_libraries(${A_NAME}_fastdds PUBLIC ${d}_fastdds)
  endforeach()
endfunction()

# avfed_add_test(NAME <name> SOURCES ... LIBS ... LABELS ...)
function(avfed_add_test)
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  add_test(NAME ${A_NAME} COMMAND ${A_NAME})
  set_tests_properties(${A_NAME} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "AVFED_BIN_DIR=${CMAKE_BINARY_DIR}/bin;AVFED_SOURCE_DIR=${AVFED_SOURCE_DIR}")
endfunction()

# avfed_add_federate(NAME <exe> SOURCES ... LIBS ...): a federate executable beside bin/avfed.
function(avfed_add_federate)
  cmake_parse_arguments(A "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE avfed_fedkit ${A_LIBS})
endfunction()

# avfed_all_types(<target>): one library that registers every generated sample type of the build
# (AllTypes(), FindType()), for the recorder, the replayer and the MCAP tools. Call it after every
# avfed_idl().
function(avfed_all_types target)
  get_property(fns GLOBAL PROPERTY AVFED_TYPE_FUNCTIONS)
  get_property(libs GLOBAL PROPERTY AVFED_TYPE_LIBRARIES)
  set(decl "")
  set(calls "")
  foreach(fn IN LISTS fns)
    string(APPEND decl "void ${fn}(std::vector<const ::avfed::TypeOps*>&);\n")
    string(APPEND calls "    ${fn}(out);\n")
  endforeach()
  set(src ${CMAKE_BINARY_DIR}/generated/all_types.cpp)
  file(GENERATE OUTPUT ${src} CONTENT "// Generated by cmake/avfed.cmake from the IDL list. Do not edit.
#include <string_view>
#include <vector>
#include \"avfed/type_ops.hpp\"
namespace avfed::msg::registry {
${decl}}
namespace avfed {
const std::vector<const TypeOps*>& AllTypes() {
  static const std::vector<const TypeOps*> all = [] {
    std::vector<const TypeOps*> out;
    using namespace avfed::msg::registry;
${calls}    return out;
  }();
  return all;
}
const TypeOps* FindType(std::string_view name) {
  for (const TypeOps* t : AllTypes())
    if (name == t->name) return t;
  return nullptr;
}
}  // namespace avfed
")
  add_library(${target} STATIC ${src})
  foreach(l IN LISTS libs)
    target_link_libraries(${target} PUBLIC ${l} ${l}_cyclone)
  endforeach()
endfunction()
