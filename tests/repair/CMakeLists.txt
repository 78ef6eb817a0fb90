loft_add_test(test_repair SOURCES contour.cpp)
