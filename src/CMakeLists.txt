# Compiled parts of fingersmc. Each area adds its own targets and appends
# them to FINGERSMC_EXPORT_TARGETS (set with PARENT_SCOPE). The list is
# explicit, so that a missing area fails the configure instead of dropping
# its target silently.
#   c    the C interface: core only, also built when cross-compiling
#   io   host only: it allocates and throws (FINGERSMC_BUILD_IO)
#   sim  host only: SUNDIALS (FINGERSMC_BUILD_SIM); src/sim/CMakeLists.txt
#        also returns early when the option is OFF
#   pil  host only, POSIX: the processor-in-the-loop link (fingersmc::pil)
add_subdirectory(c)
if(FINGERSMC_BUILD_IO)
  add_subdirectory(io)
endif()
if(FINGERSMC_BUILD_SIM)
  add_subdirectory(sim)
endif()
if(UNIX AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(pil)
endif()
set(FINGERSMC_EXPORT_TARGETS ${FINGERSMC_EXPORT_TARGETS} PARENT_SCOPE)
