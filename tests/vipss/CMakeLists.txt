loft_add_test(test_vipss SOURCES vipss.cpp hermite.cpp policies.cpp)
