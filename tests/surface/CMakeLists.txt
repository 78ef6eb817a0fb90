loft_add_test(test_surface SOURCES marching_cubes.cpp marching_squares.cpp marching_grid.cpp
  mesh_topology.cpp)
if(TARGET loft::openmesh)
  loft_add_test(test_surface_openmesh SOURCES openmesh.cpp LIBS loft::openmesh)
  # (OpenMesh 9's PropertyT::push_back() also trips GCC 12's -Wmaybe-uninitialized; loft_dev_flags
  # turns that warning off for all of loft's own targets.)
endif()
