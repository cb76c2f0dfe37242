# The SUNDIALS plant and the scenario runner (fingersmc::sim).
if(TARGET fingersmc::sim)
  fingersmc_add_test(test_plant
    SOURCES test_plant.cpp
    LIBS fingersmc::sim fingersmc::io
    DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LABELS sim)
  fingersmc_add_test(test_plant_names
    SOURCES test_plant_names.cpp
    LIBS fingersmc::sim fingersmc::io
    DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LABELS sim)
  fingersmc_add_test(test_plant_erk_fixed
    SOURCES test_plant_erk_fixed.cpp
    LIBS fingersmc::sim fingersmc::io
    DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LABELS sim)
  fingersmc_add_test(test_plant_erk_adaptive
    SOURCES test_plant_erk_adaptive.cpp
    LIBS fingersmc::sim fingersmc::io
    DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LABELS sim)
  fingersmc_add_test(test_plant_etd
    SOURCES test_plant_etd.cpp
    LIBS fingersmc::sim fingersmc::io
    DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LABELS sim)
  fingersmc_add_test(test_scenario
    SOURCES test_scenario.cpp
    LIBS fingersmc::sim fingersmc::io
    DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LABELS sim)
  # The controller registry against the controllers it lists.
  fingersmc_add_test(test_controller_registry
    SOURCES test_controller_registry.cpp
    LIBS fingersmc::sim
    LABELS sim controller)
  # Counts allocations by interposing glibc's malloc: Linux only, and not
  # with the sanitizers, which replace malloc themselves.
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT FINGERSMC_SANITIZE)
    fingersmc_add_test(test_plant_alloc
      SOURCES test_plant_alloc.cpp
      LIBS fingersmc::sim
      LABELS sim)
  endif()
endif()
