# Install rules and the package config (included by the top-level
# CMakeLists when FINGERSMC_INSTALL is ON).
#
# Two export sets: fingersmcCoreTargets holds the header-only core, which
# carries no compiled code and so suits every target; fingersmcTargets holds
# the compiled libraries (fingersmc::c, and on the host fingersmc::io and
# fingersmc::sim), which suit only the platform they were built for. The
# version file therefore does not check the pointer size
# (ARCH_INDEPENDENT); fingersmcConfig.cmake compares the consumer's platform
# with the one recorded here and loads the compiled targets only on a match.
# The headers of the libraries this tree builds: io/ and sim/ only with them.
set(_fingersmc_header_excludes "")
if(NOT FINGERSMC_BUILD_IO)
  list(APPEND _fingersmc_header_excludes PATTERN io EXCLUDE)
endif()
if(NOT FINGERSMC_BUILD_SIM)
  list(APPEND _fingersmc_header_excludes PATTERN sim EXCLUDE)
endif()
install(DIRECTORY include/fingersmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${_fingersmc_header_excludes})
set(_fingersmc_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/fingersmc)
install(TARGETS fingersmc_core EXPORT fingersmcCoreTargets INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fingersmcCoreTargets NAMESPACE fingersmc:: DESTINATION ${_fingersmc_cmake_dir})
install(TARGETS ${FINGERSMC_EXPORT_TARGETS} EXPORT fingersmcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fingersmcTargets NAMESPACE fingersmc:: DESTINATION ${_fingersmc_cmake_dir})

# Recorded for fingersmcConfig.cmake: what was built, and for which platform.
set(FINGERSMC_CONFIG_HAS_SIM ${FINGERSMC_BUILD_SIM})
set(FINGERSMC_CONFIG_COMPONENTS core)
foreach(_target IN LISTS FINGERSMC_EXPORT_TARGETS)
  get_target_property(_name ${_target} EXPORT_NAME)
  list(APPEND FINGERSMC_CONFIG_COMPONENTS ${_name})
endforeach()
set(FINGERSMC_CONFIG_SYSTEM_NAME ${CMAKE_SYSTEM_NAME})
set(FINGERSMC_CONFIG_SYSTEM_PROCESSOR ${CMAKE_SYSTEM_PROCESSOR})
set(FINGERSMC_CONFIG_SIZEOF_VOID_P ${CMAKE_SIZEOF_VOID_P})
configure_package_config_file(cmake/fingersmcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fingersmcConfig.cmake
  INSTALL_DESTINATION ${_fingersmc_cmake_dir})
# Before 1.0 a minor release may change the API: 0.1.x accepts a request for
# 0.1, never one for 0.2 (docs/embedded.md, "Version compatibility").
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fingersmcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/fingersmcConfig.cmake ${PROJECT_BINARY_DIR}/fingersmcConfigVersion.cmake
  DESTINATION ${_fingersmc_cmake_dir})
install(FILES data/index_finger_closing.csv data/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/fingersmc)
