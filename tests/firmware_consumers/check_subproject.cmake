# Checks that fingersmc, built as a subproject (add_subdirectory or
# FetchContent), does not impose itself on the parent. run_consumer.sh
# passes it as CMAKE_PROJECT_fingersmc_INCLUDE_BEFORE, so it runs in
# fingersmc's directory just before its project() call:
# - it empties the parent's CMAKE_BUILD_TYPE (saved first), so that a
#   forced build type would show,
# - at the end of fingersmc's directory (cmake_language(DEFER)) it fails
#   when fingersmc forced a build type, set the global output folder, took
#   the master-project role, added tests, apps, benchmarks, board images or
#   install rules, then restores the parent's build type.
set(_consumer_saved_build_type "${CMAKE_BUILD_TYPE}")
set(CMAKE_BUILD_TYPE "" CACHE STRING "Build type" FORCE)

function(consumer_check_subproject saved_build_type)
  set(_problems "")
  if(NOT "${CMAKE_BUILD_TYPE}" STREQUAL "")
    list(APPEND _problems "it set CMAKE_BUILD_TYPE to '${CMAKE_BUILD_TYPE}'")
  endif()
  if(DEFINED CMAKE_RUNTIME_OUTPUT_DIRECTORY)
    list(APPEND _problems "it set CMAKE_RUNTIME_OUTPUT_DIRECTORY")
  endif()
  foreach(_option IN ITEMS FINGERSMC_MASTER_PROJECT FINGERSMC_BUILD_TESTS FINGERSMC_BUILD_APPS
                           FINGERSMC_BUILD_BENCHMARKS FINGERSMC_INSTALL FINGERSMC_BOARD)
    if(${_option})
      list(APPEND _problems "${_option} is '${${_option}}'")
    endif()
  endforeach()
  foreach(_target IN ITEMS fingersmc_catch_main test_c_api finger_sim fingersmc_bench_core firmware_loop)
    if(TARGET ${_target})
      list(APPEND _problems "it added the target ${_target}")
    endif()
  endforeach()
  get_property(_tests DIRECTORY PROPERTY TESTS)
  if(_tests)
    list(APPEND _problems "it added tests (${_tests})")
  endif()
  if(_problems)
    list(JOIN _problems "; " _problems)
    message(FATAL_ERROR "fingersmc as a subproject imposes itself on the parent: ${_problems}")
  endif()
  message(STATUS "fingersmc as a subproject: no build type, output folder, tests, apps or install rules imposed")
  set(CMAKE_BUILD_TYPE "${saved_build_type}" CACHE STRING "Build type" FORCE)
endfunction()
cmake_language(EVAL CODE "cmake_language(DEFER CALL consumer_check_subproject [[${_consumer_saved_build_type}]])")
