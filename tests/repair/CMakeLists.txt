# The repair's tests use loft::NativeTriangulator (MIT) and need no CGAL. With CGAL found,
# test_repair_cgal cross-checks it against the CGAL adapter (GPL-3) on the same inputs.
loft_add_test(
  test_repair
  SOURCES contour.cpp
          energy.cpp
          label_qp.cpp
          predicates.cpp
          triangulation.cpp
          discretize.cpp
          pipeline.cpp
          report.cpp)
# The test cases tagged [.slow] (larger instances of checks that also run at a small size, and
# the shipped-data repairs that take tens of seconds under the sanitizers) are hidden from a plain
# run of the executable and from the discovery in loft_add_test; they are registered here with
# the ctest label `slow`: the Release run has them, the sanitizer run leaves them out
# (`ctest -LE slow`), `ctest -L slow` runs them alone.
catch_discover_tests(test_repair TEST_SPEC "[slow]" TEST_PREFIX "test_repair."
                     PROPERTIES TIMEOUT 600 LABELS slow ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
if(TARGET loft::cgal)
  loft_add_test(test_repair_cgal SOURCES cgal_crosscheck.cpp LIBS loft::cgal)
endif()
