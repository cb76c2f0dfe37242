# finger_sim end to end through its real command line (issue 4): the paper
# scenario's maxima and trace format, --help, each flag's effect, config
# files, exit codes with nothing partial left behind, and the plot script.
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

foreach(group IN ITEMS defaults help effects gains config errors)
  add_test(NAME cli_${group}
    COMMAND ${FINGERSMC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py
            --exe $<TARGET_FILE:finger_sim> --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_work
            --group ${group} --controllers ${_cli_controllers})
  set_tests_properties(cli_${group} PROPERTIES LABELS "cli" TIMEOUT 300)
endforeach()

# The figures need Debian's matplotlib; without it the test is not added.
execute_process(COMMAND ${FINGERSMC_SYSTEM_PYTHON} -c "import matplotlib, numpy"
                RESULT_VARIABLE _cli_has_matplotlib OUTPUT_QUIET ERROR_QUIET)
if(_cli_has_matplotlib EQUAL 0)
  add_test(NAME cli_plots
    COMMAND ${FINGERSMC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py
            --exe $<TARGET_FILE:finger_sim> --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli_work
            --group plots --plot ${PROJECT_SOURCE_DIR}/scripts/plot_trace.py)
  set_tests_properties(cli_plots PROPERTIES LABELS "cli" TIMEOUT 300)
else()
  message(WARNING "cli_plots not added: ${FINGERSMC_SYSTEM_PYTHON} lacks matplotlib/numpy (scripts/install-deps.sh)")
endif()
