# The library both command-line programs are built on (not installed): value
# parsing, the option tables, --help, the config reader, the atomic output
# writer and the messages. It needs the library's headers only, so that the
# fuzz tree (no simulator) can build the config reader too.
find_package(CLI11 2.1 CONFIG REQUIRED)
add_library(fingersmc_cli STATIC
  atomic_output.cpp
  cli_text.cpp
  config_file.cpp
  exit_status.cpp
  help_layout.cpp
  library_refusal.cpp
  option_help.cpp
  option_parser.cpp
  run_options.cpp
  shipped_data.cpp
  value_parsers.cpp)
target_include_directories(fingersmc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fingersmc_cli PUBLIC fingersmc::core PRIVATE CLI11::CLI11 fingersmc_warnings)
target_compile_definitions(fingersmc_cli PRIVATE
  # Default reference when run from the build tree; an installed program
  # finds <prefix>/share/fingersmc/ first (shipped_data.cpp).
  FINGERSMC_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# Linked into the Python extension module as well.
set_target_properties(fingersmc_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
