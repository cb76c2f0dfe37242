# fingersmc::sim: the SUNDIALS plant and the scenario runner (host only).
# SUNDIALS is a PRIVATE dependency: no SUNDIALS type is in include/fingersmc/sim.
if(NOT FINGERSMC_BUILD_SIM)
  return()
endif()

# Debian's SUNDIALS 6.4.1 config: components cvode and arkode, targets
# SUNDIALS::cvode / SUNDIALS::arkode (aliases of the *_shared libraries).
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense sunlinsoldense sunnonlinsolfixedpoint sunnonlinsolnewton)

add_library(fingersmc_sim STATIC
  plant.cpp
  plant_dynamics.cpp
  stepper.cpp
  sundials_stepper.cpp
  small_vector_ops.cpp
  cvode_stepper.cpp
  erk_own_stepper.cpp
  etd_stepper.cpp
  scenario.cpp
  measurement.cpp
  simulation_error.cpp)
add_library(fingersmc::sim ALIAS fingersmc_sim)
set_target_properties(fingersmc_sim PROPERTIES EXPORT_NAME sim POSITION_INDEPENDENT_CODE ON)
target_link_libraries(fingersmc_sim
  PUBLIC fingersmc::core
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
          SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint SUNDIALS::sunnonlinsolnewton
          $<BUILD_INTERFACE:fingersmc_warnings>)
target_compile_features(fingersmc_sim PUBLIC cxx_std_17)

set(FINGERSMC_EXPORT_TARGETS ${FINGERSMC_EXPORT_TARGETS} fingersmc_sim PARENT_SCOPE)
