fingersmc_add_test(test_smoke SOURCES smoke.cpp)
