loft_add_test(test_topology SOURCES label_topology.cpp link.cpp ray_sampling.cpp enumerate_topologies.cpp incremental_topology.cpp label_cells.cpp)
