# finger_sim: the command-line program that runs the paper scenario and
# writes the trace. Needs the simulator and the reference reader.
if(NOT TARGET fingersmc::sim OR NOT TARGET fingersmc::io)
  message(STATUS "finger_sim: skipped (fingersmc::sim or fingersmc::io not built)")
  return()
endif()

# Everything but main(): the option table, the scenario it sets up, the
# trace and the summary. A library (not installed) so that the Python
# package runs finger_sim's options and writes finger_sim's bytes with the
# very same code.
add_library(finger_sim_options STATIC
  cli_options.cpp
  scenario_setup.cpp
  sim_option_table.cpp
  summary.cpp
  trace_writer.cpp)
target_include_directories(finger_sim_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(finger_sim_options PUBLIC fingersmc::sim fingersmc::io fingersmc_cli PRIVATE fingersmc_warnings)
target_compile_definitions(finger_sim_options PRIVATE FINGERSMC_VERSION="${PROJECT_VERSION}")
set_target_properties(finger_sim_options PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(finger_sim main.cpp)
target_link_libraries(finger_sim PRIVATE finger_sim_options fingersmc_warnings)
install(TARGETS finger_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
