# The embedded images of fingersmc (issue 3 "Embedded proof", issue 7),
# configured by tests/embedded/run_cross_build.cmake with the toolchain
# cmake/toolchains/arm-none-eabi-cortex-m4f.cmake for QEMU's mps2-an386:
#   firmware_loop.elf  C firmware: the C interface in a 1 kHz SysTick loop
#   replay.elf         C++: SlidingModeController<float> over the host's
#                      recorded default scenario (REPLAY_DATA), with
#                      instruction counts per step
cmake_minimum_required(VERSION 3.25)
project(fingersmc_firmware LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "configure this project with -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-none-eabi-cortex-m4f.cmake")
endif()

set(FINGERSMC_SOURCE_DIR "" CACHE PATH "fingersmc's source tree")
# Off by default (the toolchain lets GCC fuse a*b+c into the M4's VFMA,
# faster and as accurate); ON gives float results equal to a host build
# without FMA bit for bit (docs/embedded.md, "Agreement").
option(FINGERSMC_FIRMWARE_NO_FP_CONTRACT "Compile the images with -ffp-contract=off" OFF)
if(FINGERSMC_FIRMWARE_NO_FP_CONTRACT)
  add_compile_options(-ffp-contract=off)
endif()
set(REPLAY_DATA "" CACHE FILEPATH "Generated replay data source (tests/embedded/replay_tool generate)")
if(NOT EXISTS ${FINGERSMC_SOURCE_DIR}/include/fingersmc/sliding_mode.hpp)
  message(FATAL_ERROR "FINGERSMC_SOURCE_DIR='${FINGERSMC_SOURCE_DIR}' is not fingersmc's source tree")
endif()

# The core as the top-level project defines it (header-only, Eigen only),
# so that src/c's own CMakeLists builds the C interface unchanged.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(fingersmc_core INTERFACE)
add_library(fingersmc::core ALIAS fingersmc_core)
target_include_directories(fingersmc_core INTERFACE ${FINGERSMC_SOURCE_DIR}/include)
target_link_libraries(fingersmc_core INTERFACE Eigen3::Eigen)
add_library(fingersmc_warnings INTERFACE)
target_compile_options(fingersmc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Werror)
add_subdirectory(${FINGERSMC_SOURCE_DIR}/src/c ${CMAKE_BINARY_DIR}/fingersmc_c)

include(${FINGERSMC_SOURCE_DIR}/cmake/boards/mps2-an386/board.cmake)

fingersmc_board_executable(firmware_loop firmware_loop.c)
target_link_libraries(firmware_loop PRIVATE fingersmc::c fingersmc_warnings)

if(REPLAY_DATA)
  fingersmc_board_executable(replay replay_main.cpp ${REPLAY_DATA})
  target_include_directories(replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(replay PRIVATE fingersmc::c fingersmc::core fingersmc_warnings)
endif()
