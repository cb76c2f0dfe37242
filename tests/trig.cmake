fingersmc_add_test(test_trig SOURCES test_trig.cpp)
