# fingersmc::pil: the processor-in-the-loop host link (host only, POSIX):
# QEMU and serial-port targets and the protocol's host side
# (docs/embedded.md, "Processor-in-the-loop"). Not exported: it is a test
# and bring-up tool next to the firmware, not part of the installed API.
if(NOT UNIX)
  return()
endif()

add_library(fingersmc_pil STATIC
  pil_error.cpp
  fd_io.cpp
  qemu_target.cpp
  serial_target.cpp
  pil_controller.cpp)
add_library(fingersmc::pil ALIAS fingersmc_pil)
target_link_libraries(fingersmc_pil PUBLIC fingersmc::core PRIVATE $<BUILD_INTERFACE:fingersmc_warnings>)
target_compile_features(fingersmc_pil PUBLIC cxx_std_17)

# The link as runScenario's external controller (finger_sim --pil and the
# test driver): only where the simulator is built.
if(TARGET fingersmc::sim)
  add_library(fingersmc_pil_sim STATIC scenario_link.cpp)
  add_library(fingersmc::pil_sim ALIAS fingersmc_pil_sim)
  target_link_libraries(fingersmc_pil_sim PUBLIC fingersmc::pil fingersmc::sim
    PRIVATE $<BUILD_INTERFACE:fingersmc_warnings>)
endif()
