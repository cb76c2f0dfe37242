# The C interface (fingersmc::c) tested from C11: test_c_api.c calls it and
# compares with the C++ controller run directly (cpp_reference.cpp).
add_executable(test_c_api c_api/test_c_api.c c_api/cpp_reference.cpp)
set_target_properties(test_c_api PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(test_c_api PRIVATE fingersmc::c fingersmc_warnings)
if(UNIX)
  target_link_libraries(test_c_api PRIVATE m)
endif()
add_test(NAME test_c_api COMMAND test_c_api)
set_tests_properties(test_c_api PROPERTIES LABELS "c_api")
