# The library both command lines are built on (apps/common/): value
# parsing and its messages, the domains --help shows, help layout, the
# config reader, the option tables and the atomic writer.
if(NOT TARGET fingersmc_cli)
  return()
endif()
fingersmc_add_test(test_cli_common
  SOURCES test_cli_common.cpp
  LIBS fingersmc_cli
  LABELS "cli")
