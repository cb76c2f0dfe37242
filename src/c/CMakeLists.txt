# fingersmc::c: the C interface (include/fingersmc/c/fingersmc.h) to the
# sliding-mode controller. Core only: no exceptions, no heap, no stdio, so
# the same sources cross-compile for a Cortex-M4F (tests/embedded).
add_library(fingersmc_c STATIC fingersmc_c.cpp)
add_library(fingersmc::c ALIAS fingersmc_c)
set_target_properties(fingersmc_c PROPERTIES EXPORT_NAME c OUTPUT_NAME fingersmc_c)
target_link_libraries(fingersmc_c PUBLIC fingersmc::core PRIVATE $<BUILD_INTERFACE:fingersmc_warnings>)
# The implementation never needs exceptions or RTTI; building it without
# them keeps the host library identical in behaviour to the firmware one.
target_compile_options(fingersmc_c PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-exceptions -fno-rtti>)
target_compile_definitions(fingersmc_c PRIVATE EIGEN_NO_MALLOC)
set(FINGERSMC_EXPORT_TARGETS ${FINGERSMC_EXPORT_TARGETS} fingersmc_c PARENT_SCOPE)
