cmake_minimum_required(VERSION 3.25)
project(fingersmc
  VERSION 0.1.0
  DESCRIPTION "Sliding-mode control of a tendon-driven prosthetic finger"
  LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
include(CMakePackageConfigHelpers)

option(FINGERSMC_BUILD_SIM "Build the CVODE plant (fingersmc::sim) and finger_sim" ON)
option(FINGERSMC_BUILD_TESTS "Build the test suite" ON)
# The benchmarks build by default where Google Benchmark is installed, so that
# ctest's smoke runs keep them from rotting (apps/benchmarks).
find_package(benchmark 1.7 QUIET)
option(FINGERSMC_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${benchmark_FOUND})
option(FINGERSMC_WARNINGS_AS_ERRORS "Treat warnings on our own code as errors" OFF)
option(FINGERSMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The sanitizer and fuzz tests configure nested trees of this project; those
# trees set this OFF so that they do not recurse into nested builds again
# (tests/*.cmake guard their nested-build tests with it).
option(FINGERSMC_NESTED_TESTS "Add the tests that configure nested build trees (sanitize, fuzz, cross, packaging)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Warnings for our own targets only (never for the consumers of the package).
add_library(fingersmc_warnings INTERFACE)
target_compile_options(fingersmc_warnings INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion>
  $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion>
  $<$<BOOL:${FINGERSMC_WARNINGS_AS_ERRORS}>:-Werror>)
if(FINGERSMC_SANITIZE)
  target_compile_options(fingersmc_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(fingersmc_warnings INTERFACE -fsanitize=address,undefined)
endif()

# fingersmc::core: the header-only model, tendons and controllers (Eigen only).
add_library(fingersmc_core INTERFACE)
add_library(fingersmc::core ALIAS fingersmc_core)
set_target_properties(fingersmc_core PROPERTIES EXPORT_NAME core)
target_include_directories(fingersmc_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fingersmc_core INTERFACE Eigen3::Eigen)
target_compile_features(fingersmc_core INTERFACE cxx_std_17)

# Before apps/ and src/, so that their smoke tests register with ctest.
if(FINGERSMC_BUILD_TESTS)
  enable_testing()
endif()

set(FINGERSMC_EXPORT_TARGETS fingersmc_core)
add_subdirectory(src)
add_subdirectory(apps)

# ---- install and package config ------------------------------------------
install(DIRECTORY include/fingersmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${FINGERSMC_EXPORT_TARGETS} EXPORT fingersmcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fingersmcTargets NAMESPACE fingersmc::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fingersmc)
set(FINGERSMC_CONFIG_HAS_SIM ${FINGERSMC_BUILD_SIM})
configure_package_config_file(cmake/fingersmcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fingersmcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fingersmc)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fingersmcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fingersmcConfig.cmake ${PROJECT_BINARY_DIR}/fingersmcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fingersmc)
install(FILES data/index_finger_closing.csv data/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/fingersmc)

if(FINGERSMC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
