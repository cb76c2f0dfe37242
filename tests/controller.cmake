# The controllers (spec 5, 7): the filter, the paper's SMC and the baselines.
# The closed-loop tests share the RK4 test plant and the paper's reference
# of tests/support/.
fingersmc_add_test(test_filter SOURCES test_filter.cpp LABELS controller)
foreach(name IN ITEMS test_sliding_mode test_sliding_mode_guard test_baselines test_baselines_guard)
  fingersmc_add_test(${name}
    SOURCES ${name}.cpp
    LIBS fingersmc::io
    DEFS FINGERSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LABELS controller)
endforeach()
# No heap in step(): Eigen's EIGEN_RUNTIME_NO_MALLOC checks need
# assertions, so NDEBUG is undefined after the Release flags. It links no
# fingersmc::io (a library compiled without the guard would lend its Eigen
# allocation code to this test).
fingersmc_add_test(test_controllers_no_malloc
  SOURCES test_controllers_no_malloc.cpp
  DEFS EIGEN_RUNTIME_NO_MALLOC
  LABELS controller)
target_compile_options(test_controllers_no_malloc PRIVATE -UNDEBUG)
