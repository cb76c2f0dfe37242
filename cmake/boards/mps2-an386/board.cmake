# The mps2-an386 board (QEMU's Cortex-M4 with FPU) as a CMake function:
#   include(<fingersmc>/cmake/boards/mps2-an386/board.cmake)
#   fingersmc_board_executable(my_image main.c ...)
# builds an ELF with this board's start-up code, semihosting console, UART0
# driver (uart.h) and linker script. Porting to a real part: copy this
# folder, change the MEMORY lines of the linker script and the vector
# table, and replace board.c (console, exit, timer) and uart.c by the part's
# drivers (docs/embedded.md).
# Included once per build: a firmware project that includes it next to
# fingersmc's own images gets one board library.
include_guard(GLOBAL)
set(FINGERSMC_BOARD_DIR ${CMAKE_CURRENT_LIST_DIR})

add_library(fingersmc_board_mps2_an386 STATIC
  ${FINGERSMC_BOARD_DIR}/startup.c
  ${FINGERSMC_BOARD_DIR}/board.c
  ${FINGERSMC_BOARD_DIR}/uart.c)
target_include_directories(fingersmc_board_mps2_an386 PUBLIC ${FINGERSMC_BOARD_DIR})

function(fingersmc_board_executable name)
  # This folder, whichever directory calls the function.
  set(_board_dir ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  # --whole-archive: the vector table is only referenced by the linker
  # script, so the start-up object must be kept explicitly.
  target_link_libraries(${name} PRIVATE
    "-Wl,--whole-archive" fingersmc_board_mps2_an386 "-Wl,--no-whole-archive")
  # -nostartfiles: our start-up code replaces crt0; no syscall stubs
  # (nosys.specs) are linked, so anything that needs _sbrk (malloc) or
  # file I/O fails to link instead of being stubbed out.
  target_link_options(${name} PRIVATE
    -nostartfiles -T${_board_dir}/mps2_an386.ld
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--print-memory-usage)
  target_link_libraries(${name} PRIVATE m)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${_board_dir}/mps2_an386.ld)
endfunction()
