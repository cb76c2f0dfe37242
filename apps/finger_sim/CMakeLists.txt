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

# --pil: the processor-in-the-loop link where the build has it (POSIX
# hosts), else a refusal. Not in finger_sim_options: the other front ends
# run the host's loop only. The default firmware is the build tree's
# (tests/pil.cmake's pil_cross_build builds it).
if(TARGET fingersmc::pil_sim)
  add_executable(finger_sim main.cpp pil_run.cpp)
  target_link_libraries(finger_sim PRIVATE fingersmc::pil_sim)
  target_compile_definitions(finger_sim PRIVATE
    FINGERSMC_PIL_DEFAULT_IMAGE="${PROJECT_BINARY_DIR}/tests/pil-cm4/pil_firmware.elf")
else()
  add_executable(finger_sim main.cpp pil_unavailable.cpp)
endif()
target_link_libraries(finger_sim PRIVATE finger_sim_options fingersmc_warnings)
install(TARGETS finger_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
