loft_add_test(test_surface SOURCES marching_cubes.cpp marching_squares.cpp mesh_topology.cpp)
