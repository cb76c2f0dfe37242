cmake_minimum_required(VERSION 3.25)
project(fingersmc
  VERSION 0.1.0
  DESCRIPTION "Sliding-mode control of a tendon-driven prosthetic finger"
  LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# As a subproject (add_subdirectory, FetchContent) fingersmc must not impose
# itself on the parent: no forced build type, no global output folder, no
# tests, benchmarks, apps or install rules unless the parent asks for them
# with the options below. The master-project switch is ON when this is the
# top-level project (the same idea as Sophus' SOPHUS_MASTER_PROJECT).
option(FINGERSMC_MASTER_PROJECT "Build fingersmc as the top-level project (tests, apps, install rules, bin/)"
  ${PROJECT_IS_TOP_LEVEL})
# Cross-compiling (a firmware build, e.g. cmake/toolchains/arm-none-eabi-
# cortex-m4f.cmake): nothing of the host stack (SUNDIALS, CLI11, Catch2,
# Google Benchmark, Python) is looked for, and the parts that need it are off.
if(CMAKE_CROSSCOMPILING)
  set(_fingersmc_host OFF)
else()
  set(_fingersmc_host ON)
endif()
if(FINGERSMC_MASTER_PROJECT AND _fingersmc_host)
  set(_fingersmc_host_master ON)
else()
  set(_fingersmc_host_master OFF)
endif()

if(FINGERSMC_MASTER_PROJECT)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(FINGERSMC_BUILD_SIM "Build the CVODE plant (fingersmc::sim); host only (needs SUNDIALS)" ${_fingersmc_host})
option(FINGERSMC_BUILD_IO "Build the reference CSV reader (fingersmc::io); host only (heap and exceptions)"
  ${_fingersmc_host})
option(FINGERSMC_BUILD_APPS "Build finger_sim and finger_sweep (need fingersmc::sim, fingersmc::io, CLI11)"
  ${_fingersmc_host_master})
option(FINGERSMC_BUILD_TESTS "Build the host test suite (Catch2, Python)" ${_fingersmc_host_master})
option(FINGERSMC_INSTALL "Add the install rules and the package config" ${FINGERSMC_MASTER_PROJECT})
# The benchmarks build by default where Google Benchmark is installed, so that
# ctest's smoke runs keep them from rotting (apps/benchmarks).
if(_fingersmc_host_master)
  find_package(benchmark 1.7 QUIET)
  set(_fingersmc_bench_default ${benchmark_FOUND})
else()
  set(_fingersmc_bench_default OFF)
endif()
option(FINGERSMC_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${_fingersmc_bench_default})
# The firmware images of cmake/boards/<board>/ (tests/embedded/firmware):
# built by default when this project itself is cross-compiled for the
# Cortex-M4F; a parent firmware project builds its own images instead.
if(FINGERSMC_MASTER_PROJECT AND CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  set(_fingersmc_board_default mps2-an386)
else()
  set(_fingersmc_board_default "")
endif()
set(FINGERSMC_BOARD "${_fingersmc_board_default}" CACHE STRING
  "Board whose firmware images to build (cmake/boards/<board>/; empty: none)")
# GCC and Clang fuse a*b+c into one FMA instruction wherever the target
# has one (-march=native or x86-64-v3 on a host, every AArch64, the M4's
# VFMA), and whether they do depends on how the code around an expression
# was inlined, so two code paths that compute the same expression no
# longer agree to the bit. ON, the default on a host, compiles fingersmc's
# own code with -ffp-contract=off, so that what the library promises bit
# for bit within one build holds on every host: the SIMD lanes equal the
# scalar code, `finger_sim --scalar float` equals the exact PIL firmware,
# a replayed controller equals the run it replays. On plain x86-64, which
# has no FMA, it changes nothing. OFF by default when cross-compiling (the
# M4's VFMA is faster and as accurate); ON there gives float results
# equal to a host build bit for bit (docs/embedded.md, "Agreement"). It
# applies to the whole tree, so that the C interface and the images agree.
# Header-only consumers compile the core with their own flags.
option(FINGERSMC_NO_FP_CONTRACT "Compile fingersmc's own code with -ffp-contract=off (no fused multiply-add)"
  ${_fingersmc_host})
if(FINGERSMC_NO_FP_CONTRACT)
  add_compile_options($<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-ffp-contract=off>
                      $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off>)
elseif(FINGERSMC_BUILD_TESTS)
  include(CheckCXXSourceCompiles)
  unset(FINGERSMC_TARGET_HAS_FMA CACHE)  # asked again at every configure: the flags may have changed
  check_cxx_source_compiles("
    #if !defined(__FMA__) && !defined(__ARM_FEATURE_FMA)
    #error no fused multiply-add
    #endif
    int main() { return 0; }" FINGERSMC_TARGET_HAS_FMA)
  if(FINGERSMC_TARGET_HAS_FMA)
    message(WARNING "fingersmc: FINGERSMC_NO_FP_CONTRACT is OFF for a target with fused multiply-add; "
                    "the tests that compare two code paths bit for bit expect it ON")
  endif()
endif()
option(FINGERSMC_WARNINGS_AS_ERRORS "Treat warnings on our own code as errors" OFF)
option(FINGERSMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The sanitizer and fuzz tests configure nested trees of this project; those
# trees set this OFF so that they do not recurse into nested builds again
# (tests/*.cmake guard their nested-build tests with it).
option(FINGERSMC_NESTED_TESTS "Add the tests that configure nested build trees (sanitize, fuzz, cross, packaging)" ON)

# One line that says what a cross configure builds and what it leaves off.
if(CMAKE_CROSSCOMPILING)
  set(_fingersmc_built fingersmc::core fingersmc::c)
  set(_fingersmc_off "")
  foreach(_part IN ITEMS "SIM=fingersmc::sim" "IO=fingersmc::io" "APPS=the apps" "BENCHMARKS=the benchmarks"
                         "TESTS=the host tests")
    string(REGEX MATCH "^([A-Z]+)=(.*)$" _part "${_part}")
    if(FINGERSMC_BUILD_${CMAKE_MATCH_1})
      list(APPEND _fingersmc_built "${CMAKE_MATCH_2}")
    else()
      list(APPEND _fingersmc_off "${CMAKE_MATCH_2}")
    endif()
  endforeach()
  if(FINGERSMC_BOARD)
    list(APPEND _fingersmc_built "the ${FINGERSMC_BOARD} images")
  else()
    list(APPEND _fingersmc_off "the board images")
  endif()
  list(JOIN _fingersmc_built ", " _fingersmc_built)
  list(JOIN _fingersmc_off ", " _fingersmc_off)
  message(STATUS "fingersmc: cross-compiling for ${CMAKE_SYSTEM_NAME}/${CMAKE_SYSTEM_PROCESSOR}: "
                 "building ${_fingersmc_built}; off: ${_fingersmc_off}")
endif()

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

# The Python package (pyproject.toml, python/): pip configures this project
# with it ON and FINGERSMC_MASTER_PROJECT OFF, so that only the extension
# module and what it links (core, io, sim and the programs' option
# libraries of apps/) are built. Declared before apps/, which reads it.
option(FINGERSMC_BUILD_PYTHON "Build the Python extension module fingersmc._core (nanobind; pip install .)" OFF)

# The compiled libraries (src/) append themselves to this list.
set(FINGERSMC_EXPORT_TARGETS "")
add_subdirectory(src)
add_subdirectory(apps)
if(FINGERSMC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FINGERSMC_BOARD)
  add_subdirectory(tests/embedded/firmware)
endif()

if(FINGERSMC_INSTALL)
  include(cmake/fingersmc_install.cmake)
endif()

if(FINGERSMC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
