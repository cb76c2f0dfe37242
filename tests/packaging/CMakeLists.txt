# A downstream project that consumes an installed fingersmc, as a user's
# firmware or tool would (Pinocchio unittest/packaging, Sophus install_test).
# Built and run by the test suite against a fresh install prefix
# (tests/packaging.cmake); it must not see the source or build tree.
cmake_minimum_required(VERSION 3.25)
project(fingersmc_downstream LANGUAGES CXX)

find_package(fingersmc 0.1 REQUIRED)

# The package must come from the install prefix under test, not from the
# build tree or another install on the machine.
if(DEFINED FINGERSMC_EXPECTED_PREFIX)
  file(REAL_PATH "${FINGERSMC_EXPECTED_PREFIX}" _expected)
  file(REAL_PATH "${fingersmc_DIR}" _found)
  string(FIND "${_found}" "${_expected}/" _at)
  if(NOT _at EQUAL 0)
    message(FATAL_ERROR "fingersmc found at ${_found}, expected under ${_expected}")
  endif()
endif()
if(NOT TARGET fingersmc::core)
  message(FATAL_ERROR "the fingersmc package does not define fingersmc::core")
endif()
message(STATUS "fingersmc ${fingersmc_VERSION} from ${fingersmc_DIR}")

add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE fingersmc::core)
# The consumer's own strict warnings: the installed headers must not force
# warnings on a user who turns them all on (they arrive as system headers
# through the imported target, like Eigen).
target_compile_options(downstream PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Werror)

# When the package carries the simulator, linking it checks that its
# private SUNDIALS link dependency resolves from the package config alone.
if(fingersmc_HAS_SIM)
  if(NOT TARGET fingersmc::sim)
    message(FATAL_ERROR "fingersmc_HAS_SIM is set but fingersmc::sim is not defined")
  endif()
  add_executable(downstream_with_sim main.cpp)
  target_link_libraries(downstream_with_sim PRIVATE fingersmc::sim)
endif()
