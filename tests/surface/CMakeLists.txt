loft_add_test(test_surface SOURCES marching_cubes.cpp marching_squares.cpp mesh_topology.cpp)
if(TARGET loft::openmesh)
  loft_add_test(test_surface_openmesh SOURCES openmesh.cpp LIBS loft::openmesh)
  # OpenMesh 9's PropertyT::push_back() value-initialises VectorT through an uninitialised
  # temporary; GCC 12 reports it (inlined into our code) as maybe-uninitialized.
  target_compile_options(test_surface_openmesh PRIVATE -Wno-maybe-uninitialized)
endif()
