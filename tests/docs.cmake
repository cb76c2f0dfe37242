# Every shell command the documentation shows (README.md, docs/*.md,
# data/README.md), run as written from a scratch copy of the tree whose
# build/ is this build tree, and the figures tied to them by "# expect:"
# lines (tests/docs/run_doc_commands.py; README.md, Tests).
if(NOT TARGET finger_sim OR NOT TARGET finger_sweep)
  return()
endif()
find_program(FINGERSMC_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FINGERSMC_SYSTEM_PYTHON)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(FINGERSMC_SYSTEM_PYTHON ${Python3_EXECUTABLE})
endif()

# The rules that decide what is a command, a marker and a matching figure.
add_test(NAME docs_extractor
  COMMAND ${FINGERSMC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_doc_commands.py)
set_tests_properties(docs_extractor PROPERTIES LABELS "docs" TIMEOUT 60)

# The documented commands include ctest runs of this tree (the embedded
# label, the bad-input suite), so the test is not added to the nested trees
# (sanitizer) that lack those tests; it runs alone (RUN_SERIAL), so that the
# tests it reruns are never run twice at once in the same folders, and after
# the tests whose figures it quotes.
if(FINGERSMC_NESTED_TESTS AND NOT FINGERSMC_SANITIZE)
  add_test(NAME docs_commands
    COMMAND ${FINGERSMC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_commands.py
            --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR})
  set_tests_properties(docs_commands PROPERTIES LABELS "docs" TIMEOUT 900 RUN_SERIAL TRUE
    DEPENDS "pil_cross_build;embedded_cross_build;embedded_qemu_replay;embedded_qemu_replay_exact;embedded_consumer_subdirectory;embedded_consumer_fetchcontent;embedded_consumer_find_package;bad_input_cli;test_c_api")
endif()
