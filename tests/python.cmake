# The Python package (pyproject.toml, python/): scripts/python-test.sh
# builds it with pip, installs it into venvs of the machine's python3 and of
# Debian's /usr/bin/python3 under the build tree, and runs tests/python with
# pytest in each; fingersmc_py_reference prints the C++ values that the
# tests compare with bit for bit. The test exits 77 (skipped) only when an
# interpreter lacks what scripts/install-deps.sh installs (venv, headers).
# It builds the package in a nested tree, so nested trees (sanitizer, fuzz)
# skip it, and its helper with it.
if(NOT FINGERSMC_NESTED_TESTS)
  return()
endif()
add_executable(fingersmc_py_reference python/cpp_reference.cpp)
target_link_libraries(fingersmc_py_reference PRIVATE fingersmc::core fingersmc::io fingersmc_warnings)
add_test(NAME python_package
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/python-test.sh
          --source ${PROJECT_SOURCE_DIR}
          --work ${CMAKE_BINARY_DIR}/python-test
          --cpp-reference $<TARGET_FILE:fingersmc_py_reference>)
set_tests_properties(python_package PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 900)
