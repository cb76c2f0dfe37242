# finger_sweep: the Monte Carlo robustness sweep. Needs the simulator and
# the reference reader.
if(NOT TARGET fingersmc::sim OR NOT TARGET fingersmc::io)
  message(STATUS "finger_sweep: skipped (fingersmc::sim or fingersmc::io not built)")
  return()
endif()
find_package(Threads REQUIRED)

add_executable(finger_sweep
  main.cpp
  sweep_options.cpp
  sweep_runner.cpp
  sweep_csv.cpp)
target_link_libraries(finger_sweep PRIVATE fingersmc::sim fingersmc::io fingersmc_cli Threads::Threads fingersmc_warnings)
target_compile_definitions(finger_sweep PRIVATE FINGERSMC_VERSION="${PROJECT_VERSION}")
install(TARGETS finger_sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
