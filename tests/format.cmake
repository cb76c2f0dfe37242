# The tree stays in the style of .clang-format (the brief: "Format with
# clang-format"): format_check runs clang-format --dry-run --Werror over
# every C and C++ source of the project and fails naming each file and line
# that differs. Fix with: clang-format -i <file> (Debian's clang-format 14,
# scripts/install-deps.sh). Nested sanitizer trees skip it (same sources).
if(NOT FINGERSMC_NESTED_TESTS)
  return()
endif()
find_program(FINGERSMC_CLANG_FORMAT NAMES clang-format clang-format-14)
if(NOT FINGERSMC_CLANG_FORMAT)
  message(WARNING "format_check not added: clang-format not found (scripts/install-deps.sh installs it)")
  return()
endif()
file(GLOB_RECURSE _format_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/include/*.hpp ${PROJECT_SOURCE_DIR}/include/*.h
  ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.hpp
  ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/apps/*.hpp
  ${PROJECT_SOURCE_DIR}/python/*.cpp ${PROJECT_SOURCE_DIR}/python/*.hpp
  ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/tests/*.c
  ${PROJECT_SOURCE_DIR}/cmake/*.c ${PROJECT_SOURCE_DIR}/cmake/*.cpp ${PROJECT_SOURCE_DIR}/cmake/*.h)
add_test(NAME format_check
  COMMAND ${FINGERSMC_CLANG_FORMAT} --dry-run --Werror --style=file ${_format_sources}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(format_check PROPERTIES LABELS "format" TIMEOUT 120)
