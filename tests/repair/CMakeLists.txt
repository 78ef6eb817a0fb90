set(_repair_srcs contour.cpp energy.cpp)
set(_repair_libs "")
if(TARGET loft::cgal)
  list(APPEND _repair_srcs discretize.cpp pipeline.cpp)
  list(APPEND _repair_libs loft::cgal)
endif()
loft_add_test(test_repair SOURCES ${_repair_srcs} LIBS ${_repair_libs})
# GCC 12 + Eigen 3.4 dense products with -march=native (AVX-512) raise false
# -Wmaybe-uninitialized inside Eigen's GEBP kernels; see docs/repair.md.
target_compile_options(test_repair PRIVATE -Wno-maybe-uninitialized)
