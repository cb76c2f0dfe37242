# finger_sim: the command-line program that runs the paper scenario and
# writes the trace. Needs the simulator and the reference reader.
if(NOT TARGET fingersmc::sim OR NOT TARGET fingersmc::io)
  message(STATUS "finger_sim: skipped (fingersmc::sim or fingersmc::io not built)")
  return()
endif()

add_executable(finger_sim
  main.cpp
  cli_options.cpp
  sim_option_table.cpp
  summary.cpp
  trace_writer.cpp)
target_link_libraries(finger_sim PRIVATE fingersmc::sim fingersmc::io fingersmc_cli fingersmc_warnings)
target_compile_definitions(finger_sim PRIVATE FINGERSMC_VERSION="${PROJECT_VERSION}")
install(TARGETS finger_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
