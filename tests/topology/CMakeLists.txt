loft_add_test(test_topology SOURCES label_topology.cpp link.cpp)
