# The controllers (spec 5, 7): the filter, the paper's SMC and the baselines.
fingersmc_add_test(test_filter SOURCES test_filter.cpp LABELS controller)
fingersmc_add_test(test_sliding_mode
  SOURCES test_sliding_mode.cpp
  LIBS fingersmc::io
  DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LABELS controller)
fingersmc_add_test(test_baselines
  SOURCES test_baselines.cpp
  LIBS fingersmc::io
  DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LABELS controller)
# The same file with the malloc guard armed: Eigen's EIGEN_RUNTIME_NO_MALLOC
# checks need assertions, so NDEBUG is undefined after the Release flags.
# It links no fingersmc::io (a library compiled without the guard would
# lend its Eigen allocation code to this test).
fingersmc_add_test(test_controllers_no_malloc
  SOURCES test_baselines.cpp
  DEFS FINGERSMC_TEST_NO_MALLOC EIGEN_RUNTIME_NO_MALLOC
  LABELS controller)
target_compile_options(test_controllers_no_malloc PRIVATE -UNDEBUG)
