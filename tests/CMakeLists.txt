# The host test suite: the tests need the reference reader and Catch2.
if(NOT TARGET fingersmc::io)
  message(FATAL_ERROR "FINGERSMC_BUILD_TESTS needs FINGERSMC_BUILD_IO (the tests read the reference data)")
endif()
find_package(Catch2 2.13 REQUIRED)

# One Catch2 main for every test executable.
add_library(fingersmc_catch_main STATIC catch_main.cpp)
target_link_libraries(fingersmc_catch_main PUBLIC Catch2::Catch2)

# fingersmc_add_test(NAME src... [LIBS libs...] [DEFS defs...])
function(fingersmc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE fingersmc::core fingersmc_catch_main fingersmc_warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFS})
  add_test(NAME ${name} COMMAND ${name})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# Each area keeps its tests in its own file, so that work on one area does
# not touch another's. The list is explicit: a missing file fails the
# configure instead of dropping its tests silently.
foreach(area IN ITEMS trig core controller reference c_api embedded pil sim cli_common cli packaging reliability format docs python)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
endforeach()
