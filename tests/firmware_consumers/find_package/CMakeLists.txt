# A firmware project that uses an installed fingersmc (find_package), as
# made by the cross build: cmake --install build-m4 --prefix <prefix>
# (docs/embedded.md, "fingersmc in your firmware build"). Configured with
# the project's toolchain file by tests/firmware_consumers/run_consumer.sh.
#
# CONSUMER_EXPECT_C: ON for an install made with the same toolchain (links
# the C interface and the core); OFF for a host install, whose compiled
# libraries are for another platform: the package must then define only the
# header-only core, which this project links.
cmake_minimum_required(VERSION 3.25)
project(consumer_find_package LANGUAGES C CXX)

set(BOARD_DIR "" CACHE PATH "start-up code and linker script of the board (a folder with board.cmake)")
option(CONSUMER_EXPECT_C "The install is for this platform: link fingersmc::c" ON)

if(CONSUMER_EXPECT_C)
  find_package(fingersmc 0.1 REQUIRED COMPONENTS core c)
else()
  find_package(fingersmc 0.1 REQUIRED COMPONENTS core)
  if(TARGET fingersmc::c OR TARGET fingersmc::sim OR TARGET fingersmc::io)
    message(FATAL_ERROR "a host install of fingersmc defined its compiled libraries for this cross build")
  endif()
endif()
# The package must come from the install prefix under test, not from the
# source tree or another install on the machine.
if(DEFINED FINGERSMC_EXPECTED_PREFIX)
  file(REAL_PATH "${FINGERSMC_EXPECTED_PREFIX}" _expected)
  file(REAL_PATH "${fingersmc_DIR}" _found)
  string(FIND "${_found}" "${_expected}/" _at)
  if(NOT _at EQUAL 0)
    message(FATAL_ERROR "fingersmc found at ${_found}, expected under ${_expected}")
  endif()
endif()
include(${BOARD_DIR}/board.cmake)

fingersmc_board_executable(consumer_find_package_core ../common/consumer_core.cpp)
target_link_libraries(consumer_find_package_core PRIVATE fingersmc::core)
if(CONSUMER_EXPECT_C)
  fingersmc_board_executable(consumer_find_package_c ../common/consumer_c.c)
  target_link_libraries(consumer_find_package_c PRIVATE fingersmc::c)
endif()
