loft_add_test(test_interface SOURCES labels.cpp pl_interface.cpp taubin_fair.cpp grid_mesh.cpp dual_interface.cpp
                              owning_meshes.cpp)
