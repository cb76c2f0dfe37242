# Text helpers shared by the command-line programs (not installed).
add_library(fingersmc_cli_text STATIC cli_text.cpp)
target_include_directories(fingersmc_cli_text PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fingersmc_cli_text PRIVATE fingersmc_warnings)
