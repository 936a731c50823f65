# avfed_idl(): IDL -> plain C++ structs, XCDR1 codec and Cyclone DDS type support.
# Part of the avfed SDK (installed with find_package(avfed)) and used by the tree itself.
#
#   avfed_idl(NAME <target> FILES a.idl b.idl [ROOT <dir>] [DEPENDS <idl targets>] [FASTDDS])
#
# Generates, at build time and from the IDL only:
#   <target>          STATIC: plain C++ structs, XCDR1 codec, TypeTraits (no DDS header)
#   <target>_cyclone  SHARED: Cyclone idlc output, compile-time layout checks against it, and the
#                     registration of every sample type (a struct whose first member is
#                     `avfed::Stamp header`) into the process's type registry when it is loaded
#   <target>_fastdds  STATIC, with FASTDDS only: fastddsgen's code (wire-conformance tests)
# ROOT is the include root the files' names are relative to (default: the current source dir);
# `#include "avfed/stamp.idl"` is found under avfed's own IDL directory.
# DEPENDS names other avfed_idl targets whose IDL these files include (e.g. avfed::types_core).
#
# Needs, set by the caller (the tree's CMakeLists or avfedConfig.cmake): AVFED_IDLGEN (idlgen.py),
# AVFED_IDL_INCLUDE_DIR (avfed's IDL root), AVFED_IDLC, Python3_EXECUTABLE, and the targets
# avfed::codec and avfed::type_registry; FASTDDSGEN with FASTDDS.
function(avfed_idl)
  cmake_parse_arguments(A "FASTDDS" "NAME;ROOT" "FILES;DEPENDS" ${ARGN})
  if(NOT A_NAME OR NOT A_FILES)
    message(FATAL_ERROR "avfed_idl: NAME and FILES are required")
  endif()
  if(NOT A_ROOT)
    set(A_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  get_filename_component(A_ROOT ${A_ROOT} ABSOLUTE)
  set(gen_plain ${CMAKE_BINARY_DIR}/generated/plain)
  set(gen_cyc   ${CMAKE_BINARY_DIR}/generated/cyclone)
  set(gen_fast  ${CMAKE_BINARY_DIR}/generated/fastdds)
  set(includes -I ${A_ROOT})
  set(idlgen_includes)
  if(NOT A_ROOT STREQUAL AVFED_IDL_INCLUDE_DIR)
    list(APPEND includes -I ${AVFED_IDL_INCLUDE_DIR})
    list(APPEND idlgen_includes -I ${AVFED_IDL_INCLUDE_DIR})
  endif()
  set(plain_outputs)
  set(cyc_outputs)
  set(fast_outputs)
  set(fast_dirs)
  foreach(f IN LISTS A_FILES)
    get_filename_component(abs ${f} ABSOLUTE)
    file(RELATIVE_PATH rel ${A_ROOT} ${abs})
    if(rel MATCHES "^\\.\\.")
      message(FATAL_ERROR "avfed_idl(${A_NAME}): ${f} is not under ROOT ${A_ROOT}")
    endif()
    get_filename_component(dir ${rel} DIRECTORY)
    get_filename_component(base ${rel} NAME_WE)
    list(APPEND plain_outputs ${gen_plain}/${dir}/${base}.hpp ${gen_plain}/${dir}/${base}_types.cpp)
    list(APPEND cyc_outputs ${gen_cyc}/${dir}/${base}.c ${gen_cyc}/${dir}/${base}_cyclone.cpp)
    # Cyclone: idlc writes <base>.c/.h; default extensibility final (every type is @final anyway).
    add_custom_command(
      OUTPUT ${gen_cyc}/${dir}/${base}.c ${gen_cyc}/${dir}/${base}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_cyc}/${dir}
      COMMAND ${AVFED_IDLC} -x final ${includes} -o ${gen_cyc}/${dir} ${abs}
      DEPENDS ${abs}
      COMMENT "idlc ${rel}" VERBATIM)
    add_custom_command(
      OUTPUT ${gen_plain}/${dir}/${base}.hpp ${gen_plain}/${dir}/${base}_types.cpp ${gen_cyc}/${dir}/${base}_cyclone.cpp
      COMMAND ${Python3_EXECUTABLE} ${AVFED_IDLGEN} --root ${A_ROOT} ${idlgen_includes}
              --plain ${gen_plain} --cyclone ${gen_cyc} ${abs}
      DEPENDS ${abs} ${AVFED_IDLGEN}
      COMMENT "avfed idlgen ${rel}" VERBATIM)
    if(A_FASTDDS)
      # fastddsgen also writes code for every included IDL file: each file gets its own directory
      # and only its own translation units are compiled, so included types are never defined twice.
      set(fdir ${gen_fast}/${dir}/${base})
      list(APPEND fast_outputs ${fdir}/${base}.cxx ${fdir}/${base}PubSubTypes.cxx)
      list(APPEND fast_dirs ${fdir})
      # One fastddsgen at a time per library: each also rewrites the included files' headers
      # (stamp.h) in its own directory, and every directory is on the library's include path, so
      # a compile must never read one of them while another run is rewriting it.
      add_custom_command(
        OUTPUT ${fdir}/${base}.cxx ${fdir}/${base}PubSubTypes.cxx ${fdir}/${base}.h ${fdir}/${base}PubSubTypes.h
        COMMAND ${CMAKE_COMMAND} -E make_directory ${fdir}
        COMMAND ${FASTDDSGEN} -replace ${includes} -d ${fdir} ${abs}
        DEPENDS ${abs} ${previous_fastddsgen}
        COMMENT "fastddsgen ${rel}" VERBATIM)
      set(previous_fastddsgen ${fdir}/${base}PubSubTypes.h)
    endif()
  endforeach()

  add_library(${A_NAME} STATIC ${plain_outputs})
  set_target_properties(${A_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${A_NAME} PUBLIC $<BUILD_INTERFACE:${gen_plain}>)
  target_link_libraries(${A_NAME} PUBLIC avfed::codec ${A_DEPENDS})

  add_library(${A_NAME}_cyclone SHARED ${cyc_outputs})
  target_include_directories(${A_NAME}_cyclone PUBLIC $<BUILD_INTERFACE:${gen_cyc}>)
  target_link_libraries(${A_NAME}_cyclone PUBLIC ${A_NAME} avfed::type_registry CycloneDDS::ddsc)
  # Linking the library is what registers its types, even in a program that names none of them
  # (a tool that only looks types up by name): keep it when the linker drops unused libraries.
  target_link_options(${A_NAME}_cyclone INTERFACE "LINKER:--no-as-needed")
  foreach(d IN LISTS A_DEPENDS)
    target_link_libraries(${A_NAME}_cyclone PUBLIC ${d}_cyclone)
  endforeach()

  if(A_FASTDDS)
    add_library(${A_NAME}_fastdds STATIC ${fast_outputs})
    target_include_directories(${A_NAME}_fastdds PUBLIC ${fast_dirs})
    # fastddsgen 2.x output is not warning-clean; it is not our code.
    target_compile_options(${A_NAME}_fastdds PRIVATE -w)
    target_link_libraries(${A_NAME}_fastdds PUBLIC fastrtps fastcdr)
    foreach(d IN LISTS A_DEPENDS)
      target_link_libraries(${A_NAME}_fastdds PUBLIC ${d}_fastdds)
    endforeach()
  endif()
endfunction()
