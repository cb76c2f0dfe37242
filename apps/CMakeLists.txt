# Command-line programs. finger_sim and finger_sweep need the simulator and
# the reference reader (FINGERSMC_BUILD_APPS, host only); the benchmarks are
# optional (FINGERSMC_BUILD_BENCHMARKS). Explicit subdirectories: a missing
# one fails the configure instead of dropping its program silently. The
# Python module (FINGERSMC_BUILD_PYTHON) links the programs' libraries
# (finger_sim_options, finger_sweep_options), so they are configured for it
# too; its build compiles only the targets the module needs.
if((FINGERSMC_BUILD_APPS OR FINGERSMC_BUILD_PYTHON) AND FINGERSMC_BUILD_SIM AND FINGERSMC_BUILD_IO)
  add_subdirectory(common)
  add_subdirectory(finger_sim)
  add_subdirectory(finger_sweep)
elseif(FINGERSMC_BUILD_APPS)
  message(STATUS "fingersmc: finger_sim and finger_sweep skipped (they need FINGERSMC_BUILD_SIM and FINGERSMC_BUILD_IO)")
endif()
if(FINGERSMC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
