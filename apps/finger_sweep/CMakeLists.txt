# finger_sweep: the Monte Carlo robustness sweep, its journal (--resume),
# its slices (--shard) and their merge. Needs the simulator and the
# reference reader.
if(NOT TARGET fingersmc::sim OR NOT TARGET fingersmc::io)
  message(STATUS "finger_sweep: skipped (fingersmc::sim or fingersmc::io not built)")
  return()
endif()
find_package(CLI11 2.1 CONFIG REQUIRED)  # the merge subcommand
find_package(Threads REQUIRED)

# Everything but main(): the options, the runs, their rows and files. A
# library (not installed) so that the Python package's sweep computes and
# writes finger_sweep's rows with the very same code.
add_library(finger_sweep_options STATIC
  sweep_options.cpp
  sweep_runner.cpp
  sweep_csv.cpp
  sweep_identity.cpp
  sweep_interrupt.cpp
  sweep_journal.cpp
  sweep_merge.cpp
  sweep_resume.cpp
  sweep_shard_file.cpp
  sweep_validation.cpp)
target_include_directories(finger_sweep_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(finger_sweep_options PUBLIC fingersmc::sim fingersmc::io fingersmc_cli Threads::Threads
                      PRIVATE CLI11::CLI11 fingersmc_warnings)
target_compile_definitions(finger_sweep_options PRIVATE FINGERSMC_VERSION="${PROJECT_VERSION}")
set_target_properties(finger_sweep_options PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(finger_sweep main.cpp)
target_link_libraries(finger_sweep PRIVATE finger_sweep_options CLI11::CLI11 fingersmc_warnings)
target_compile_definitions(finger_sweep PRIVATE FINGERSMC_VERSION="${PROJECT_VERSION}")
install(TARGETS finger_sweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
