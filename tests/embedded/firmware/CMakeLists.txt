# The board images of fingersmc, added by the top-level CMakeLists when it is
# configured with a cross toolchain and FINGERSMC_BOARD is set (by default
# mps2-an386 under cmake/toolchains/arm-none-eabi-cortex-m4f.cmake):
#   firmware_loop.elf  C firmware: the C interface in a 1 kHz SysTick loop
#   replay.elf         C++: SlidingModeController<float> over the host's
#                      recorded default scenario (FINGERSMC_REPLAY_DATA),
#                      with instruction counts per step
# This file is the one list of board images: a new image is one
# fingersmc_firmware_image() call below (and its QEMU test in
# tests/embedded.cmake). Each image is checked after its link for heap,
# operator new and exception symbols (cmake/check_firmware_image.cmake),
# so the cross build itself fails on them.
if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "FINGERSMC_BOARD='${FINGERSMC_BOARD}' needs a cross toolchain, e.g. "
                      "-DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-none-eabi-cortex-m4f.cmake")
endif()
set(_board_cmake ${PROJECT_SOURCE_DIR}/cmake/boards/${FINGERSMC_BOARD}/board.cmake)
if(NOT EXISTS ${_board_cmake})
  message(FATAL_ERROR "FINGERSMC_BOARD='${FINGERSMC_BOARD}': no ${_board_cmake}")
endif()
include(${_board_cmake})
set(CMAKE_C_STANDARD 11)
if(NOT CMAKE_NM)
  message(FATAL_ERROR "no nm for the cross toolchain: the board images cannot be checked for heap symbols")
endif()

# The replay embeds data that only the host can make: the host simulator's
# run of the default scenario (fingersmc_replay_tool generate, a host target
# of tests/embedded.cmake). It is not committed: it is an output of
# src/sim, would go stale silently when the plant or the scenario changes,
# and the replay is checked against the host anyway. So replay.elf is built
# only when the data is given; a cross-only configure builds the others.
set(FINGERSMC_REPLAY_DATA "" CACHE FILEPATH
  "Replay data generated on the host (fingersmc_replay_tool generate <csv> <out.cpp>); empty: no replay.elf")

set(FINGERSMC_FIRMWARE_IMAGES "")
# fingersmc_firmware_image(name sources...): a board executable linked with
# the board files, checked for forbidden symbols after the link.
function(fingersmc_firmware_image name)
  fingersmc_board_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE fingersmc_warnings)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DIMAGE=$<TARGET_FILE:${name}>
            -P ${PROJECT_SOURCE_DIR}/cmake/check_firmware_image.cmake
    VERBATIM)
  set(FINGERSMC_FIRMWARE_IMAGES ${FINGERSMC_FIRMWARE_IMAGES} ${name} PARENT_SCOPE)
endfunction()

fingersmc_firmware_image(firmware_loop firmware_loop.c)
target_link_libraries(firmware_loop PRIVATE fingersmc::c)

if(FINGERSMC_REPLAY_DATA)
  fingersmc_firmware_image(replay replay_main.cpp ${FINGERSMC_REPLAY_DATA})
  target_link_libraries(replay PRIVATE fingersmc::c fingersmc::core)
endif()

# The built images, one path a line, for tests/embedded/cross_build.sh
# (sizes) and for a user who flashes them.
set(_image_list "")
foreach(image IN LISTS FINGERSMC_FIRMWARE_IMAGES)
  string(APPEND _image_list "$<TARGET_FILE:${image}>\n")
endforeach()
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/firmware_images.txt CONTENT "${_image_list}")
list(JOIN FINGERSMC_FIRMWARE_IMAGES ", " _image_names)
message(STATUS "fingersmc: ${FINGERSMC_BOARD} images: ${_image_names}")
