# A firmware project that takes fingersmc with FetchContent and uses the
# header-only core (docs/embedded.md, "fingersmc in your firmware build").
# SOURCE_DIR points at a local tree, so nothing is downloaded (a user would
# give GIT_REPOSITORY and GIT_TAG instead). Configured with the project's
# toolchain file by tests/firmware_consumers/run_consumer.sh.
cmake_minimum_required(VERSION 3.25)
project(consumer_fetchcontent LANGUAGES C CXX)

set(FINGERSMC_SOURCE_DIR "" CACHE PATH "fingersmc's source tree")
set(BOARD_DIR "" CACHE PATH "start-up code and linker script of the board (a folder with board.cmake)")

include(FetchContent)
FetchContent_Declare(fingersmc SOURCE_DIR ${FINGERSMC_SOURCE_DIR})
FetchContent_MakeAvailable(fingersmc)
include(${BOARD_DIR}/board.cmake)

fingersmc_board_executable(consumer_fetchcontent ../common/consumer_core.cpp)
target_link_libraries(consumer_fetchcontent PRIVATE fingersmc::core)
