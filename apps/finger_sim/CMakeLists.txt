# finger_sim: the command-line program that runs the paper scenario and
# writes the trace (issue 4). Needs the simulator and the reference reader.
if(NOT TARGET fingersmc::sim OR NOT TARGET fingersmc::io)
  message(STATUS "finger_sim: skipped (fingersmc::sim or fingersmc::io not built)")
  return()
endif()
find_package(CLI11 2.1 CONFIG REQUIRED)

add_executable(finger_sim
  main.cpp
  cli_options.cpp
  summary.cpp
  trace_writer.cpp)
target_link_libraries(finger_sim PRIVATE fingersmc::sim fingersmc::io CLI11::CLI11 fingersmc_warnings fingersmc_cli_text)
target_compile_definitions(finger_sim PRIVATE
  FINGERSMC_VERSION="${PROJECT_VERSION}"
  # Default reference when run from the build tree; an installed
  # finger_sim finds <prefix>/share/fingersmc/ first (cli_options.cpp).
  FINGERSMC_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(TARGETS finger_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
