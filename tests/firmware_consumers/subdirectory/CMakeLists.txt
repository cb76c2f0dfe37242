# A firmware project that builds fingersmc from its source tree with
# add_subdirectory() and links the C interface (docs/embedded.md, "fingersmc
# in your firmware build"). Configured with the project's toolchain file by
# tests/firmware_consumers/run_consumer.sh; BOARD_DIR is the firmware's own
# board support (here fingersmc's QEMU board).
cmake_minimum_required(VERSION 3.25)
project(consumer_subdirectory LANGUAGES C CXX)

set(FINGERSMC_SOURCE_DIR "" CACHE PATH "fingersmc's source tree")
set(BOARD_DIR "" CACHE PATH "start-up code and linker script of the board (a folder with board.cmake)")

add_subdirectory(${FINGERSMC_SOURCE_DIR} fingersmc)
include(${BOARD_DIR}/board.cmake)

fingersmc_board_executable(consumer_subdirectory ../common/consumer_c.c)
target_link_libraries(consumer_subdirectory PRIVATE fingersmc::c)
