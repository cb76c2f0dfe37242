# The Python extension module fingersmc._core (nanobind) and its type stubs.
# pip builds it through pyproject.toml (scikit-build-core), which configures
# the top-level project with FINGERSMC_BUILD_PYTHON=ON and
# FINGERSMC_MASTER_PROJECT=OFF: only the core, fingersmc::io, fingersmc::sim
# (SUNDIALS), the libraries of finger_sim and finger_sweep and this module
# are built (no tests, programs, benchmarks or C++ install rules).
if(NOT TARGET finger_sim_options OR NOT TARGET finger_sweep_options)
  message(FATAL_ERROR "FINGERSMC_BUILD_PYTHON needs FINGERSMC_BUILD_SIM and FINGERSMC_BUILD_IO "
                      "(run_scenario and sweep run finger_sim's and finger_sweep's code)")
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# nanobind comes from PyPI through pip's build isolation (Debian 12 does not
# package it); its CMake package sits inside the Python package.
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT
  RESULT_VARIABLE _fingersmc_nb_result)
if(NOT _fingersmc_nb_result EQUAL 0)
  message(FATAL_ERROR "FINGERSMC_BUILD_PYTHON needs nanobind for ${Python_EXECUTABLE} "
                      "(pip install . fetches it; see docs/python.md)")
endif()
find_package(nanobind CONFIG REQUIRED)

# NOMINSIZE: the build type's -O3 for the core's functions, not nanobind's
# default -Os.
nanobind_add_module(fingersmc_python NB_STATIC NOMINSIZE
  src/module.cpp
  src/bind_params.cpp
  src/bind_model.cpp
  src/bind_controllers.cpp
  src/bind_reference.cpp
  src/bind_scenario.cpp
  src/bind_sweep.cpp
  src/program_options.cpp)
set_target_properties(fingersmc_python PROPERTIES OUTPUT_NAME _core)
target_link_libraries(fingersmc_python PRIVATE fingersmc::core fingersmc::io finger_sim_options finger_sweep_options
                      fingersmc_warnings)
# nanobind's headers as system headers: our warnings (-Wconversion, as
# errors with FINGERSMC_WARNINGS_AS_ERRORS) are for our code, and some of
# nanobind's templates trip them once instantiated with our type casters.
target_include_directories(fingersmc_python SYSTEM PRIVATE "${NB_DIR}/include")

# The stubs are generated from the built module (nanobind.stubgen), so they
# always match it; they ship in the wheel next to the module.
nanobind_add_stub(fingersmc_python_stub
  MODULE _core
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi
  PYTHON_PATH $<TARGET_FILE_DIR:fingersmc_python>
  DEPENDS fingersmc_python)

# The component: pip installs only it (pyproject.toml's install.components),
# not the programs whose libraries the module links.
install(TARGETS fingersmc_python LIBRARY DESTINATION fingersmc COMPONENT python)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION fingersmc COMPONENT python)
# The shipped reference inside the package, so that an installed wheel runs
# the paper scenario without the source tree (fingersmc/_paths.py).
install(FILES ${PROJECT_SOURCE_DIR}/data/index_finger_closing.csv DESTINATION fingersmc/data COMPONENT python)
