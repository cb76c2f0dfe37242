# finger_sim (and finger_sweep where they share behaviour) end to end
# through the real command line: the paper scenario's maxima and trace
# format, --help, each flag's effect, config files, exit codes with nothing
# partial left behind, the plot script, and the fuzz inputs generated from
# the option table. One script per group, sharing tests/cli/cli_support.py.
if(NOT TARGET finger_sim)
  return()
endif()

# Debian's interpreter: it sees python3-matplotlib (the pyenv python3 on
# PATH does not); the tests other than plots need only the standard library.
find_program(FINGERSMC_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FINGERSMC_SYSTEM_PYTHON)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(FINGERSMC_SYSTEM_PYTHON ${Python3_EXECUTABLE})
endif()

# The controllers finger_sim must run: the paper's SMC, plus each baseline
# whose header is in the tree (include/fingersmc/<header>); the others
# must be refused with exit 2 naming --controller.
set(_cli_controllers smc)
foreach(pair IN ITEMS "smc-model:model_sliding_mode.hpp" "ctc:computed_torque.hpp" "pid:pid.hpp")
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 _kind)
  list(GET pair 1 _header)
  if(EXISTS ${PROJECT_SOURCE_DIR}/include/fingersmc/${_header})
    list(APPEND _cli_controllers ${_kind})
  endif()
endforeach()
string(REPLACE ";" "," _cli_controllers "${_cli_controllers}")

set(_cli_sweep_arg "")
if(TARGET finger_sweep)
  set(_cli_sweep_arg --sweep $<TARGET_FILE:finger_sweep>)
endif()
foreach(group IN ITEMS defaults help effects gains config errors divergence pil)
  add_test(NAME cli_${group}
    COMMAND ${FINGERSMC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_${group}.py
            --exe $<TARGET_FILE:finger_sim> --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_work
            --group ${group} --controllers ${_cli_controllers} --source-dir ${PROJECT_SOURCE_DIR}
            ${_cli_sweep_arg})
  set_tests_properties(cli_${group} PROPERTIES LABELS "cli" TIMEOUT 300)
endforeach()
# --scalar and --pil's refusals need no firmware, but belong with the PIL tests too.
set_tests_properties(cli_pil PROPERTIES LABELS "cli;pil")

# The fuzz dictionary and all_keys.toml are generated from finger_sim's
# option table (finger_sim --list-keys dict|toml): a new option must be in them.
add_test(NAME cli_fuzz_corpus_current
  COMMAND ${FINGERSMC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_generated_corpus.py
          --exe $<TARGET_FILE:finger_sim>
          --dict ${CMAKE_CURRENT_SOURCE_DIR}/reliability/corpus/config_file.dict
          --toml ${CMAKE_CURRENT_SOURCE_DIR}/reliability/corpus/config_file/all_keys.toml)
set_tests_properties(cli_fuzz_corpus_current PROPERTIES LABELS "cli" TIMEOUT 60)

# The figures need Debian's matplotlib; without it the test is not added.
execute_process(COMMAND ${FINGERSMC_SYSTEM_PYTHON} -c "import matplotlib, numpy"
                RESULT_VARIABLE _cli_has_matplotlib OUTPUT_QUIET ERROR_QUIET)
if(_cli_has_matplotlib EQUAL 0)
  add_test(NAME cli_plots
    COMMAND ${FINGERSMC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_plots.py
            --exe $<TARGET_FILE:finger_sim> --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_work
            --group plots --plot ${PROJECT_SOURCE_DIR}/scripts/plot_trace.py --source-dir ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_plots PROPERTIES LABELS "cli" TIMEOUT 300)
else()
  message(WARNING "cli_plots not added: ${FINGERSMC_SYSTEM_PYTHON} lacks matplotlib/numpy (scripts/install-deps.sh)")
endif()
