# The Python package (pyproject.toml, python/): scripts/python-test.sh
# builds it with pip, installs it into venvs of the machine's python3 and of
# Debian's /usr/bin/python3 under the build tree, and runs tests/python with
# pytest in each; fingersmc_py_reference prints the C++ values that the
# tests compare with bit for bit; run_scenario and sweep are compared with
# the finger_sim and finger_sweep programs of this tree. The test exits 77 (skipped) only when an
# interpreter lacks what scripts/install-deps.sh installs (venv, headers).
# The timeout allows for the wheel's build (SUNDIALS plant, both programs'
# libraries, the module) on a loaded 2-core machine.
# It builds the package in a nested tree, so nested trees (sanitizer, fuzz)
# skip it, and its helper with it.
if(NOT FINGERSMC_NESTED_TESTS)
  return()
endif()
if(NOT TARGET finger_sim OR NOT TARGET finger_sweep)
  message(STATUS "python_package: skipped (it compares with finger_sim and finger_sweep, not built)")
  return()
endif()
add_executable(fingersmc_py_reference python/cpp_reference.cpp)
target_link_libraries(fingersmc_py_reference PRIVATE fingersmc::core fingersmc::io fingersmc_warnings)
add_test(NAME python_package
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/python-test.sh
          --source ${PROJECT_SOURCE_DIR}
          --work ${CMAKE_BINARY_DIR}/python-test
          --cpp-reference $<TARGET_FILE:fingersmc_py_reference>
          --finger-sim $<TARGET_FILE:finger_sim>
          --finger-sweep $<TARGET_FILE:finger_sweep>
          --cmake-build ${CMAKE_BINARY_DIR}/python-wheel-build)
set_tests_properties(python_package PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 1800)
