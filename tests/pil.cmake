# Processor-in-the-loop (docs/embedded.md, "Processor-in-the-loop"): the
# protocol on the host, then the firmware on QEMU in closed loop with the
# simulated finger, its fault tests and the serial-port path.
# Host tests only: a cross-compiling configure builds the firmware instead.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
set(FINGERSMC_PIL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/embedded)

# ---- the protocol alone (host, no QEMU) -----------------------------------
fingersmc_add_test(test_pil_protocol SOURCES ${FINGERSMC_PIL_DIR}/pil_protocol_test.cpp LABELS "pil")
# The same headers from C99, as a C firmware includes them.
add_executable(test_pil_protocol_c99 ${FINGERSMC_PIL_DIR}/pil_protocol_c99.c)
target_include_directories(test_pil_protocol_c99 PRIVATE ${PROJECT_SOURCE_DIR}/include)
set_target_properties(test_pil_protocol_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(test_pil_protocol_c99 PRIVATE
  $<$<C_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Werror>)
add_test(NAME test_pil_protocol_c99 COMMAND test_pil_protocol_c99)
set_tests_properties(test_pil_protocol_c99 PROPERTIES LABELS "pil")

# The host link without QEMU: a scripted firmware, start-up failures, raw mode on a pty pair.
if(TARGET fingersmc::pil)
  fingersmc_add_test(test_pil_controller SOURCES ${FINGERSMC_PIL_DIR}/pil_controller_test.cpp
    LIBS fingersmc::pil LABELS "pil")
endif()

# ---- the closed-loop driver (host + firmware over the link) -----------------
if(TARGET fingersmc::pil_sim AND TARGET fingersmc::io)
  add_executable(fingersmc_pil_loop
    ${FINGERSMC_PIL_DIR}/pil_loop.cpp ${FINGERSMC_PIL_DIR}/pil_closed_loop.cpp
    ${FINGERSMC_PIL_DIR}/pil_compare.cpp ${FINGERSMC_PIL_DIR}/pil_fault_target.cpp)
  target_link_libraries(fingersmc_pil_loop PRIVATE fingersmc::pil_sim fingersmc::io fingersmc::core
    fingersmc_warnings)
  # Its float controller is the reference of the bit-equality runs: no FMA
  # contraction whatever the host's default or -march (as the exact image).
  target_compile_options(fingersmc_pil_loop PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
endif()

# ---- on QEMU: the firmware images, the closed loop, faults, serial path ----
if(TARGET fingersmc_pil_loop AND FINGERSMC_NESTED_TESTS AND NOT FINGERSMC_SANITIZE)
  set(_pil_bin ${CMAKE_CURRENT_BINARY_DIR}/pil-cm4)
  set(_pil_csv ${PROJECT_SOURCE_DIR}/data/index_finger_closing.csv)
  set(_pil_loop $<TARGET_FILE:fingersmc_pil_loop>)
  set(_pil_check bash ${FINGERSMC_PIL_DIR}/pil_check.sh)
  set(_pil_exact ${_pil_bin}/pil_firmware_exact.elf)

  # Cross-compiles apps/pil_firmware, fails on heap, new or exception
  # symbols, prints flash and RAM.
  add_test(NAME pil_cross_build COMMAND bash ${FINGERSMC_PIL_DIR}/pil_cross_build.sh ${PROJECT_SOURCE_DIR} ${_pil_bin})
  set_tests_properties(pil_cross_build PROPERTIES
    LABELS "embedded;pil" SKIP_RETURN_CODE 77 TIMEOUT 600 PROCESSORS 2 FIXTURES_SETUP fingersmc_pil_images)

  # fingersmc_pil_add_qemu_test(NAME STATUS REGEX PATH|NOPATH ARGS...): one
  # run of pil_loop under pil_check.sh (status, one-line message, no QEMU
  # left behind). Not run without the cross compiler (no image), nor
  # without QEMU, except the test that removes QEMU from PATH.
  find_program(FINGERSMC_QEMU_SYSTEM_ARM qemu-system-arm)
  find_program(FINGERSMC_ARM_NONE_EABI_GCC arm-none-eabi-gcc)
  function(fingersmc_pil_add_qemu_test name status regex path_mode)
    add_test(NAME ${name} COMMAND ${_pil_check} ${status} ${regex} ${path_mode} ${_pil_loop} --csv ${_pil_csv} ${ARGN})
    set_tests_properties(${name} PROPERTIES LABELS "embedded;pil" TIMEOUT 150 FIXTURES_REQUIRED fingersmc_pil_images)
    if(NOT FINGERSMC_ARM_NONE_EABI_GCC OR (NOT FINGERSMC_QEMU_SYSTEM_ARM AND path_mode STREQUAL "path"))
      set_tests_properties(${name} PROPERTIES DISABLED ON)
    endif()
  endfunction()

  # Closed loop, bit-equal to the host's float SMC (both -ffp-contract=off):
  # the paper scenario, twice (the step's SysTick counts must repeat). The
  # other scenarios, the default-flags image, the serial path and the
  # faults that need no relay run through finger_sim --pil
  # (pil_finger_sim.cmake).
  set(_exact_ok "bit-equal to the host")
  fingersmc_pil_add_qemu_test(pil_qemu_exact_default 0 ${_exact_ok} path --qemu ${_pil_exact} --expect exact --repeat 2)
  # The same controller through the firmware's C interface (fingersmc_smc_f).
  fingersmc_pil_add_qemu_test(pil_qemu_exact_c_interface 0 ${_exact_ok} path --qemu ${_pil_exact} --expect exact
    --interface c)

  # Faults the relay injects: each one line naming what happened and the sample, status 3.
  fingersmc_pil_add_qemu_test(pil_fault_lost_byte 3 "wrong frame length.* at sample 100$" path
    --qemu ${_pil_exact} --inject drop-byte --at 100)
  fingersmc_pil_add_qemu_test(pil_fault_crc 3 "CRC mismatch.* at sample 150$" path
    --qemu ${_pil_exact} --inject flip-bit --at 150)
  fingersmc_pil_add_qemu_test(pil_fault_crc_to_firmware 3 "firmware rejected a frame of the host: CRC.* at sample 200$"
    path --qemu ${_pil_exact} --inject flip-bit-to-firmware --at 200)
  fingersmc_pil_add_qemu_test(pil_fault_duplicate 3 "sequence number jumped to 255, expected 256.* at sample 251$"
    path --qemu ${_pil_exact} --inject duplicate --at 250)
  fingersmc_pil_add_qemu_test(pil_fault_sequence_jump 3 "sequence number jumped.* at sample 300$" path
    --qemu ${_pil_exact} --inject seq-jump --at 300)
  fingersmc_pil_add_qemu_test(pil_fault_skipped_answer 3 "did not answer within 500 ms.* at sample 350$" path
    --qemu ${_pil_exact} --inject skip --at 350 --timeout-ms 500)
  fingersmc_pil_add_qemu_test(pil_fault_late_answer 3 "did not answer within 500 ms.* at sample 400$" path
    --qemu ${_pil_exact} --inject delay --at 400 --delay-ms 1500 --timeout-ms 500)
  # Not an image QEMU can run (the reference CSV): QEMU ends at once.
  fingersmc_pil_add_qemu_test(pil_fault_qemu_exits_at_start 3 "QEMU \\(index_finger_closing.csv\\) (exited|was killed).* during set-up$"
    path --qemu ${_pil_csv})

  # ---- finger_sim --pil (the program's own PIL path) ------------------------
  # The trace of --pil against that of --scalar float (pil_sim_compare.sh,
  # pil_trace_compare.cpp): with -ffp-contract=off on the firmware its 28
  # common columns are byte-equal (the simulator library cannot fuse a*b+c
  # with the project's flags on the default x86-64 target: no __FMA__);
  # with default flags within pil_compare.hpp's tolerances.
  if(TARGET finger_sim)
    add_executable(fingersmc_pil_trace_compare ${FINGERSMC_PIL_DIR}/pil_trace_compare.cpp
      ${FINGERSMC_PIL_DIR}/pil_compare.cpp)
    target_link_libraries(fingersmc_pil_trace_compare PRIVATE fingersmc::sim fingersmc_warnings)
    set(_pil_sim $<TARGET_FILE:finger_sim>)
    set(_pil_compare bash ${FINGERSMC_PIL_DIR}/pil_sim_compare.sh)
    set(_pil_compare_tools ${_pil_sim} $<TARGET_FILE:fingersmc_pil_trace_compare>)
    set(_byte_ok "byte-equal to the host's")
    # fingersmc_pil_add_sim_test(NAME STATUS REGEX ARGS...): as
    # fingersmc_pil_add_qemu_test, the command given whole.
    function(fingersmc_pil_add_sim_test name status regex)
      add_test(NAME ${name} COMMAND ${_pil_check} ${status} ${regex} path ${ARGN})
      set_tests_properties(${name} PROPERTIES LABELS "embedded;pil" TIMEOUT 150 FIXTURES_REQUIRED fingersmc_pil_images)
      if(NOT FINGERSMC_ARM_NONE_EABI_GCC OR (NOT FINGERSMC_QEMU_SYSTEM_ARM AND NOT name MATCHES "qemu_missing"))
        set_tests_properties(${name} PROPERTIES DISABLED ON)
      endif()
    endfunction()
    # The paper scenario, a 4x stronger PIP fault, a 0.8 model mismatch.
    fingersmc_pil_add_sim_test(pil_sim_exact_default 0 ${_byte_ok}
      ${_pil_compare} exact ${_pil_compare_tools} -- --pil qemu --pil-image ${_pil_exact})
    fingersmc_pil_add_sim_test(pil_sim_exact_fault_mu 0 ${_byte_ok}
      ${_pil_compare} exact ${_pil_compare_tools} --fault-mu 2e-3 -- --pil qemu --pil-image ${_pil_exact})
    fingersmc_pil_add_sim_test(pil_sim_exact_model_scale 0 ${_byte_ok}
      ${_pil_compare} exact ${_pil_compare_tools} --model-scale 0.8 -- --pil qemu --pil-image ${_pil_exact})
    # Default flags (VFMA on the target): within the derived tolerances.
    fingersmc_pil_add_sim_test(pil_sim_tolerance_default 0 "differences to the host"
      ${_pil_compare} tolerance ${_pil_compare_tools} -- --pil qemu --pil-image ${_pil_bin}/pil_firmware.elf)

    # Faults: one line naming what happened and the sample, exit 1, no
    # trace left (pil_sim_fault.sh), no QEMU left (pil_check.sh).
    set(_pil_fault bash ${FINGERSMC_PIL_DIR}/pil_sim_fault.sh)
    fingersmc_pil_add_sim_test(pil_sim_fault_qemu_missing 1
      "^finger_sim: pil: qemu-system-arm not found on PATH.* during set-up$"
      ${_pil_fault} --no-qemu-on-path ${_pil_sim} --pil qemu --pil-image ${_pil_exact})
    fingersmc_pil_add_sim_test(pil_sim_fault_timeout 1
      "^finger_sim: pil: the firmware did not answer within 1 ms .* at sample [0-9]+$"
      ${_pil_fault} ${_pil_sim} --pil qemu --pil-image ${_pil_exact} --pil-timeout 1e-3)
    fingersmc_pil_add_sim_test(pil_sim_fault_firmware_reset 1
      "^finger_sim: pil: the firmware reset.* at sample 100$"
      ${_pil_fault} ${_pil_sim} --pil qemu --pil-image ${_pil_bin}/pil_firmware_reset_test.elf)
    fingersmc_pil_add_sim_test(pil_sim_fault_qemu_killed 1
      "^finger_sim: pil: QEMU \\(pil_firmware_exact.elf\\) was killed by signal 9 .* at sample [0-9]+$"
      ${_pil_fault} --kill-qemu-after 1 ${_pil_sim} --pil qemu --pil-image ${_pil_exact})

    # The serial-port path (SerialTarget, termios raw mode) against QEMU's
    # UART0 on a pseudo-terminal, as against a board: byte-equal too.
    add_test(NAME pil_sim_serial_pty
      COMMAND bash ${FINGERSMC_PIL_DIR}/pil_serial.sh --as-pil ${_pil_exact}
              ${_pil_compare} exact ${_pil_compare_tools} --)
    set_tests_properties(pil_sim_serial_pty PROPERTIES LABELS "embedded;pil" SKIP_RETURN_CODE 77 TIMEOUT 150
      FIXTURES_REQUIRED fingersmc_pil_images PASS_REGULAR_EXPRESSION ${_byte_ok})
    if(NOT FINGERSMC_ARM_NONE_EABI_GCC)
      set_tests_properties(pil_sim_serial_pty PROPERTIES DISABLED ON)
    endif()
  endif()
endif()
