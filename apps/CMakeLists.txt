# Command-line programs. finger_sim and finger_sweep need the simulator;
# the benchmarks are optional (FINGERSMC_BUILD_BENCHMARKS).
if(FINGERSMC_BUILD_SIM)
  add_subdirectory(common)
endif()
if(FINGERSMC_BUILD_SIM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/finger_sim/CMakeLists.txt)
  add_subdirectory(finger_sim)
endif()
if(FINGERSMC_BUILD_SIM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/finger_sweep/CMakeLists.txt)
  add_subdirectory(finger_sweep)
endif()
if(FINGERSMC_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
