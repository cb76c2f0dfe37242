# The processor-in-the-loop firmware for QEMU's mps2-an386 (Cortex-M4F):
# SlidingModeController<float> behind the PIL protocol on UART0
# (docs/embedded.md, "Processor-in-the-loop"). A cross project of its own,
# configured with the toolchain file (tests/embedded/pil_cross_build.sh):
#   pil_firmware.elf             default flags (FMA contraction allowed)
#   pil_firmware_exact.elf       -ffp-contract=off: bit-equal to a host float
#                                controller built the same way
#   pil_firmware_reset_test.elf  as _exact, but resets itself on sample
#                                FINGERSMC_PIL_RESET_TEST_SAMPLE (the fault test)
# The UART and tick source come from the board files; a port to a real
# part links another board's uart.c and board.c.
cmake_minimum_required(VERSION 3.25)
project(fingersmc_pil_firmware LANGUAGES C CXX ASM)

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

set(FINGERSMC_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "fingersmc's source tree")
if(NOT EXISTS ${FINGERSMC_SOURCE_DIR}/include/fingersmc/pil/protocol.h)
  message(FATAL_ERROR "FINGERSMC_SOURCE_DIR='${FINGERSMC_SOURCE_DIR}' is not fingersmc's source tree")
endif()
set(FINGERSMC_PIL_RESET_TEST_SAMPLE 100 CACHE STRING "Sample at which pil_firmware_reset_test resets itself")

# The build id of the handshake: the first 8 hex digits of the source
# revision, so that the host can tell which image it talks to (0 outside git).
set(_build_id 0)
execute_process(COMMAND git -C ${FINGERSMC_SOURCE_DIR} rev-parse --short=8 HEAD
  OUTPUT_VARIABLE _rev OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rev_rc ERROR_QUIET)
if(_rev_rc EQUAL 0 AND _rev MATCHES "^[0-9a-f]+$")
  set(_build_id 0x${_rev})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(fingersmc_core INTERFACE)
target_include_directories(fingersmc_core INTERFACE ${FINGERSMC_SOURCE_DIR}/include)
target_link_libraries(fingersmc_core INTERFACE Eigen3::Eigen)
add_library(fingersmc_warnings INTERFACE)
target_compile_options(fingersmc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Werror)

include(${FINGERSMC_SOURCE_DIR}/cmake/boards/mps2-an386/board.cmake)

# The C interface is compiled into each image (not one library for all),
# so that the image's floating-point flags apply to it too.
function(fingersmc_pil_image name)
  fingersmc_board_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/pil_main.cpp
    ${FINGERSMC_SOURCE_DIR}/src/c/fingersmc_c.cpp)
  target_link_libraries(${name} PRIVATE fingersmc_core fingersmc_warnings)
  target_compile_definitions(${name} PRIVATE FINGERSMC_PIL_BUILD_ID=${_build_id}u ${ARGN})
endfunction()

fingersmc_pil_image(pil_firmware)
fingersmc_pil_image(pil_firmware_exact)
target_compile_options(pil_firmware_exact PRIVATE -ffp-contract=off)
fingersmc_pil_image(pil_firmware_reset_test FINGERSMC_PIL_RESET_AT_SAMPLE=${FINGERSMC_PIL_RESET_TEST_SAMPLE}u)
target_compile_options(pil_firmware_reset_test PRIVATE -ffp-contract=off)
