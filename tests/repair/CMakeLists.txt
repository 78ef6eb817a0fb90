# The repair's tests use loft::NativeTriangulator (MIT) and need no CGAL. With CGAL found,
# test_repair_cgal cross-checks it against the CGAL adapter (GPL-3) on the same inputs.
loft_add_test(
  test_repair SLOW
  SOURCES contour.cpp
          energy.cpp
          label_qp.cpp
          predicates.cpp
          triangulation.cpp
          discretize.cpp
          pipeline.cpp
          report.cpp
          threads.cpp)
if(TARGET loft::cgal)
  loft_add_test(test_repair_cgal SOURCES cgal_crosscheck.cpp LIBS loft::cgal)
endif()
