# finger_sweep: the Monte Carlo robustness sweep, its journal (--resume),
# its slices (--shard) and their merge. Needs the simulator and the
# reference reader.
if(NOT TARGET fingersmc::sim OR NOT TARGET fingersmc::io)
  message(STATUS "finger_sweep: skipped (fingersmc::sim or fingersmc::io not built)")
  return()
endif()
find_package(CLI11 2.1 CONFIG REQUIRED)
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
target_link_libraries(finger_sweep PRIVATE fingersmc::sim fingersmc::io CLI11::CLI11 Threads::Threads fingersmc_warnings fingersmc_cli_text)
target_compile_definitions(finger_sweep PRIVATE
  FINGERSMC_VERSION="${PROJECT_VERSION}"
  # Default reference when run from the build tree; an installed
  # finger_sweep finds <prefix>/share/fingersmc/ first.
  FINGERSMC_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(TARGETS finger_sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
