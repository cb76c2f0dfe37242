# fingersmc::io: host-only reading of reference data (CSV) and the
# polynomial fit (spec 6). It allocates and throws; the core never links it.
add_library(fingersmc_io STATIC
  reference_csv.cpp
  reference_fit.cpp)
add_library(fingersmc::io ALIAS fingersmc_io)
set_target_properties(fingersmc_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(fingersmc_io
  PUBLIC fingersmc::core
  PRIVATE $<BUILD_INTERFACE:fingersmc_warnings>)
target_compile_features(fingersmc_io PUBLIC cxx_std_17)
set(FINGERSMC_EXPORT_TARGETS ${FINGERSMC_EXPORT_TARGETS} fingersmc_io PARENT_SCOPE)
