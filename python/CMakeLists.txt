# The Python extension module fingersmc._core (nanobind) and its type stubs.
# pip builds it through pyproject.toml (scikit-build-core), which configures
# the top-level project with FINGERSMC_BUILD_PYTHON=ON and
# FINGERSMC_MASTER_PROJECT=OFF: only the core, fingersmc::io and this module
# are built (no tests, apps, benchmarks or C++ install rules).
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
  src/bind_reference.cpp)
set_target_properties(fingersmc_python PROPERTIES OUTPUT_NAME _core)
target_link_libraries(fingersmc_python PRIVATE fingersmc::core fingersmc::io fingersmc_warnings)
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

install(TARGETS fingersmc_python LIBRARY DESTINATION fingersmc)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_core.pyi DESTINATION fingersmc)
