# `cmake --install`: the avfed CLI and its plugins, the federation kit and the generated types as
# a CMake package (find_package(avfed): avfed::fedkit, avfed::types_*, avfed_idl(),
# avfed_add_federate()), headers, the IDL, the data files and the scenarios under share/avfed.
set(AVFED_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/avfed)

get_property(type_targets GLOBAL PROPERTY AVFED_EXPORTED_TYPES)
install(TARGETS avfed_fedkit avfed_clock avfed_base avfed_codec avfed_type_registry ${type_targets}
  EXPORT avfedTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT avfedTargets NAMESPACE avfed:: DESTINATION ${AVFED_CMAKE_DIR})

# Headers: the kit's API, the codec and type registry, the clock, random streams, generated types.
install(DIRECTORY federates/common/include/ idl/include/ clock/include/ base/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_BINARY_DIR}/generated/plain/ ${CMAKE_BINARY_DIR}/generated/cyclone/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
# The IDL (a user's IDL includes avfed/stamp.idl), the generator, the scenarios.
install(DIRECTORY idl/avfed DESTINATION ${CMAKE_INSTALL_DATADIR}/avfed/idl FILES_MATCHING PATTERN "*.idl")
install(PROGRAMS tools/idlgen.py DESTINATION ${CMAKE_INSTALL_DATADIR}/avfed/cmake)
install(FILES cmake/AvfedIdl.cmake cmake/AvfedFederate.cmake DESTINATION ${AVFED_CMAKE_DIR})
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/avfed/scenarios FILES_MATCHING PATTERN "*.toml")

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/avfedConfig.cmake.in ${CMAKE_BINARY_DIR}/avfedConfig.cmake
  INSTALL_DESTINATION ${AVFED_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/avfedConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/avfedConfig.cmake ${CMAKE_BINARY_DIR}/avfedConfigVersion.cmake
  DESTINATION ${AVFED_CMAKE_DIR})
