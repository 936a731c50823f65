# avfed_add_federate(): a federate plugin. Part of the avfed SDK and used by the tree itself.
#
#   avfed_add_federate(NAME <plugin> SOURCES core.cpp ... [LIBS <libraries>] [OUTPUT_DIRECTORY <dir>])
#
# Builds a shared module lib<plugin>.so from SOURCES, linked with avfed::fedkit and LIBS (for
# example the _cyclone library of the plugin's own IDL, from avfed_idl). Every core in SOURCES
# registers its kind next to its definition:
#
#   AVFED_REGISTER_FEDERATE(MyCore, "my_kind");
#
# `avfed run` loads the plugin when the scenario lists it (`[run] plugins = ["path/libx.so"]`,
# relative to the scenario file), when AVFED_PLUGIN_PATH names it or its directory, or when it lies
# in the installation's plugin directory; the in-process executive and every federate process
# (`avfed federate`) then host its kinds, and the recorder, printer and tools know its types.
function(avfed_add_federate)
  cmake_parse_arguments(A "" "NAME;OUTPUT_DIRECTORY" "SOURCES;LIBS" ${ARGN})
  if(NOT A_NAME OR NOT A_SOURCES)
    message(FATAL_ERROR "avfed_add_federate: NAME and SOURCES are required")
  endif()
  add_library(${A_NAME} MODULE ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE avfed::fedkit ${A_LIBS})
  # Reproducible floating point in the user's cores too: no contraction into FMA.
  target_compile_options(${A_NAME} PRIVATE -ffp-contract=off -fno-fast-math)
  if(A_OUTPUT_DIRECTORY)
    set_target_properties(${A_NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${A_OUTPUT_DIRECTORY})
  endif()
endfunction()
