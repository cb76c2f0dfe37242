# Reliability: bad input through the real CLI, the sanitizer
# build, libFuzzer targets, the sweep and the fault flag end to end.
set(FINGERSMC_RELIABILITY_DIR ${CMAKE_CURRENT_SOURCE_DIR}/reliability)

# Project scripts use Debian's interpreter (the one that sees python3-*).
find_program(FINGERSMC_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)

# ---- sanitizers: the whole suite again under ASan + UBSan ------------------
# A nested tree (FINGERSMC_SANITIZE=ON, no benchmarks, no nested tests of its
# own), built and tested by tests/reliability/run_sanitized_suite.sh, which
# fails on any sanitizer report. PROCESSORS 2: it builds with -j2, so ctest
# -j2 runs nothing else beside it.
if(FINGERSMC_NESTED_TESTS AND NOT FINGERSMC_SANITIZE)
  add_test(NAME sanitize_asan_ubsan
    COMMAND bash ${FINGERSMC_RELIABILITY_DIR}/run_sanitized_suite.sh
      ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/nested-asan ${CMAKE_GENERATOR}
      ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER})
  set_tests_properties(sanitize_asan_ubsan PROPERTIES LABELS "sanitize" TIMEOUT 1800 PROCESSORS 2)
endif()

# ---- exactness on a target with FMA -----------------------------------------
# A nested tree built for AVX2 + FMA (or AArch64) with the project's default
# FINGERSMC_NO_FP_CONTRACT, and the tests that compare two code paths bit for
# bit (tests/reliability/run_fma_exactness.sh); skipped (77) on a processor
# without FMA. PROCESSORS 2: it builds with -j2.
if(FINGERSMC_NESTED_TESTS AND NOT FINGERSMC_SANITIZE)
  add_test(NAME exactness_with_fma
    COMMAND bash ${FINGERSMC_RELIABILITY_DIR}/run_fma_exactness.sh
      ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/nested-fma ${CMAKE_GENERATOR}
      ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER})
  set_tests_properties(exactness_with_fma PROPERTIES LABELS "core" TIMEOUT 1200 PROCESSORS 2
                       SKIP_RETURN_CODE 77)
endif()

# ---- libFuzzer targets (clang only; the 'fuzz' preset or scripts/run-fuzz.sh)
option(FINGERSMC_FUZZ "Build the libFuzzer targets (needs clang; see scripts/run-fuzz.sh)" OFF)
if(FINGERSMC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FINGERSMC_FUZZ=ON needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # The fuzz tree is configured with FINGERSMC_BUILD_SIM=OFF: SUNDIALS'
  # config needs OpenMP, which Debian's clang 14 lacks, and no target fuzzed
  # needs the simulator. -fsanitize=fuzzer-no-link (coverage) must be on
  # everything a target reaches, so the fuzz tree passes it in
  # CMAKE_CXX_FLAGS; the targets add the libFuzzer driver.
  function(fingersmc_add_fuzzer name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE fingersmc::io fingersmc_warnings)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endfunction()
  fingersmc_add_fuzzer(fuzz_reference_csv ${FINGERSMC_RELIABILITY_DIR}/fuzz_reference_csv.cpp)
  # The config reader is internal to finger_sim's parseCommandLine, so the
  # target compiles finger_sim's option files and the shared CLI library
  # itself (they need CLI11, not the simulator).
  set(_fingersmc_cli_options ${PROJECT_SOURCE_DIR}/apps/finger_sim/cli_options.cpp)
  if(EXISTS ${_fingersmc_cli_options})
    find_package(CLI11 2.1 REQUIRED CONFIG)
    file(GLOB _fingersmc_cli_common ${PROJECT_SOURCE_DIR}/apps/common/*.cpp)
    fingersmc_add_fuzzer(fuzz_config_file ${FINGERSMC_RELIABILITY_DIR}/fuzz_config_file.cpp ${_fingersmc_cli_options}
      ${PROJECT_SOURCE_DIR}/apps/finger_sim/sim_option_table.cpp ${_fingersmc_cli_common})
    target_include_directories(fuzz_config_file PRIVATE ${PROJECT_SOURCE_DIR}/apps/finger_sim ${PROJECT_SOURCE_DIR}/apps/common)
    target_link_libraries(fuzz_config_file PRIVATE CLI11::CLI11)
    target_compile_definitions(fuzz_config_file PRIVATE
      FINGERSMC_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data" FINGERSMC_VERSION="${PROJECT_VERSION}")
  endif()
endif()

# The bounded fuzz run of CI: each target for 30 s, so that the two targets
# take about a minute of a CI run, from the seed corpus in tests/reliability/corpus/.
find_program(FINGERSMC_CLANGXX NAMES clang++-14 clang++)
find_program(FINGERSMC_CLANG NAMES clang-14 clang)
if(FINGERSMC_NESTED_TESTS AND NOT FINGERSMC_FUZZ)
  if(FINGERSMC_CLANGXX AND FINGERSMC_CLANG)
    add_test(NAME fuzz_bounded
      COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/run-fuzz.sh
        --build-dir ${CMAKE_BINARY_DIR}/nested-fuzz --seconds 30
        --cc ${FINGERSMC_CLANG} --cxx ${FINGERSMC_CLANGXX})
    set_tests_properties(fuzz_bounded PROPERTIES LABELS "fuzz" TIMEOUT 900)
  else()
    message(WARNING "clang not found: the fuzz_bounded test is not added (scripts/install-deps.sh installs clang)")
  endif()
endif()

# ---- bad input through the real CLIs ---------------------------------------
# tests/reliability/bad_input_cli.py: each case checks exit 2, the one-line
# message naming the flag or file:line:field, and that no file appeared or
# changed (the scratch folder is under the build tree).
if(TARGET finger_sim AND FINGERSMC_SYSTEM_PYTHON3)
  set(_fingersmc_sweep_arg "")
  if(TARGET finger_sweep)
    set(_fingersmc_sweep_arg --finger-sweep $<TARGET_FILE:finger_sweep>)
  endif()
  add_test(NAME bad_input_cli
    COMMAND ${FINGERSMC_SYSTEM_PYTHON3} ${FINGERSMC_RELIABILITY_DIR}/bad_input_cli.py
      --finger-sim $<TARGET_FILE:finger_sim> ${_fingersmc_sweep_arg}
      --scratch ${CMAKE_CURRENT_BINARY_DIR}/bad_input_scratch)
  set_tests_properties(bad_input_cli PROPERTIES LABELS "reliability;cli" TIMEOUT 600)
endif()

# ---- the sweep ---------------------------------------------------------------
if(TARGET finger_sweep AND TARGET finger_sim AND FINGERSMC_SYSTEM_PYTHON3)
  add_test(NAME sweep_properties
    COMMAND ${FINGERSMC_SYSTEM_PYTHON3} ${FINGERSMC_RELIABILITY_DIR}/sweep_checks.py
      --finger-sweep $<TARGET_FILE:finger_sweep> --finger-sim $<TARGET_FILE:finger_sim>
      --scratch ${CMAKE_CURRENT_BINARY_DIR}/sweep_scratch)
  set_tests_properties(sweep_properties PROPERTIES LABELS "reliability;sweep" TIMEOUT 600)
endif()

# Interruption (SIGKILL at seeded points, SIGINT, SIGTERM, damaged journals),
# --resume and --shard with merge, each compared byte for byte with an
# uninterrupted sweep.
if(TARGET finger_sweep AND FINGERSMC_SYSTEM_PYTHON3)
  add_test(NAME sweep_resume
    COMMAND ${FINGERSMC_SYSTEM_PYTHON3} ${FINGERSMC_RELIABILITY_DIR}/sweep_resume.py
      --finger-sweep $<TARGET_FILE:finger_sweep>
      --scratch ${CMAKE_CURRENT_BINARY_DIR}/sweep_resume_scratch)
  set_tests_properties(sweep_resume PROPERTIES LABELS "reliability;sweep" TIMEOUT 600)
endif()

# ---- library error messages stay one short printable line -------------------
if(TARGET fingersmc::io)
  fingersmc_add_test(test_input_messages
    SOURCES ${FINGERSMC_RELIABILITY_DIR}/test_input_messages.cpp
    LIBS fingersmc::io
    LABELS "reliability")
endif()

# ---- the fault flag end to end through the simulator -------------------------
if(TARGET fingersmc::sim AND TARGET fingersmc::io)
  fingersmc_add_test(test_fault_flag_end_to_end
    SOURCES ${FINGERSMC_RELIABILITY_DIR}/test_fault_flag_end_to_end.cpp
    LIBS fingersmc::sim fingersmc::io
    DEFS FINGERSMC_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    LABELS "reliability")
endif()
