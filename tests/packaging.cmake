# Packaging: install this build tree into a fresh prefix under the
# build directory, then configure, build and run the downstream project of
# tests/packaging/ against it with find_package(fingersmc). ctest runs after
# the build, and the fixtures order clean -> install -> downstream (also
# with -j, and when only the downstream test is selected).
# It configures a nested project, so nested trees (sanitizer, fuzz) skip it.
if(NOT FINGERSMC_NESTED_TESTS)
  return()
endif()

set(_pkg_dir ${CMAKE_BINARY_DIR}/packaging)
set(_pkg_prefix ${_pkg_dir}/prefix)

add_test(NAME packaging_clean
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_pkg_prefix} ${_pkg_dir}/downstream)
set(_pkg_config "")
if(CMAKE_CONFIGURATION_TYPES)  # multi-config generators install one configuration
  set(_pkg_config --config $<CONFIG>)
endif()
add_test(NAME packaging_install
  COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${_pkg_prefix} ${_pkg_config})
add_test(NAME packaging_downstream
  COMMAND ${CMAKE_CTEST_COMMAND}
          --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/packaging ${_pkg_dir}/downstream
          --build-generator ${CMAKE_GENERATOR}
          --build-makeprogram ${CMAKE_MAKE_PROGRAM}
          --build-options
            -DCMAKE_BUILD_TYPE=Release
            -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
            -DCMAKE_PREFIX_PATH=${_pkg_prefix}
            -DFINGERSMC_EXPECTED_PREFIX=${_pkg_prefix}
            -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
            -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
          --test-command ${_pkg_dir}/downstream/downstream)

set_tests_properties(packaging_clean PROPERTIES FIXTURES_SETUP fingersmc_pkg_clean LABELS packaging)
set_tests_properties(packaging_install PROPERTIES
  FIXTURES_REQUIRED fingersmc_pkg_clean FIXTURES_SETUP fingersmc_pkg_installed LABELS packaging)
set_tests_properties(packaging_downstream PROPERTIES
  FIXTURES_REQUIRED "fingersmc_pkg_clean;fingersmc_pkg_installed" LABELS packaging TIMEOUT 300)
