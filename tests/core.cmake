# Tests of the header-only core: the model, kinematics, dynamics,
# energies, tendons, float/double agreement and the no-heap guarantee.
fingersmc_add_test(test_dynamics SOURCES test_dynamics.cpp LABELS core)
fingersmc_add_test(test_kinematics SOURCES test_kinematics.cpp LABELS core)
fingersmc_add_test(test_params SOURCES test_params.cpp LABELS core)
fingersmc_add_test(test_tendons SOURCES test_tendons.cpp LABELS core)
fingersmc_add_test(test_energy SOURCES test_energy.cpp LABELS core)
fingersmc_add_test(test_core_spd_solve SOURCES test_core_spd_solve.cpp LABELS core)
fingersmc_add_test(test_float_double SOURCES test_float_double.cpp LABELS core)
# EIGEN_RUNTIME_NO_MALLOC needs assertions: NDEBUG off for this target even
# in Release (the source undefines it too, before any include).
fingersmc_add_test(test_no_heap SOURCES test_no_heap.cpp DEFS EIGEN_RUNTIME_NO_MALLOC LABELS core)
target_compile_options(test_no_heap PRIVATE -UNDEBUG)
