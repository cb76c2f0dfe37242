# finger_sweep: the Monte Carlo robustness sweep, its journal (--resume),
# its slices (--shard) and their merge. Needs the simulator and the
# reference reader.
if(NOT TARGET fingersmc::sim OR NOT TARGET fingersmc::io)
  message(STATUS "finger_sweep: skipped (fingersmc::sim or fingersmc::io not built)")
  return()
endif()
find_package(CLI11 2.1 CONFIG REQUIRED)  # the merge subcommand
find_package(Threads REQUIRED)

add_executable(finger_sweep
  main.cpp
  sweep_options.cpp
  sweep_runner.cpp
  sweep_csv.cpp
  sweep_identity.cpp
  sweep_interrupt.cpp
  sweep_journal.cpp
  sweep_merge.cpp
  sweep_resume.cpp
  sweep_shard_file.cpp)
target_link_libraries(finger_sweep PRIVATE fingersmc::sim fingersmc::io fingersmc_cli CLI11::CLI11 Threads::Threads fingersmc_warnings)
target_compile_definitions(finger_sweep PRIVATE FINGERSMC_VERSION="${PROJECT_VERSION}")
install(TARGETS finger_sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
