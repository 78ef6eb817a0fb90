find_package(Catch2 2.13 REQUIRED CONFIG)
include(Catch)

# Unity build of each test executable: its sources are compiled as one translation unit, so the
# heavy templates they share (Eigen's solvers, the QP backends, the repair with CGAL) are
# instantiated and optimised once per executable instead of once per file. docs/development.md
# has the measurements behind it. Off: -DLOFT_UNITY_TESTS=OFF (one object per file, e.g. to
# find which file a compile error or warning comes from faster).
option(LOFT_UNITY_TESTS "Compile each test executable as one translation unit" ON)

# loft_add_test(<name> [SLOW] SOURCES <files...> [LIBS <targets...>])
# One Catch2 executable per module; ctest sees each TEST_CASE through catch_discover_tests.
# SLOW: the executable has test cases tagged [.slow] (larger instances of checks that also run at a
# small size, shipped-data runs). Hidden from a plain run and from the first discovery, they are
# registered a second time with the ctest label `slow`: the Release run has them, the sanitizer
# run of scripts/test.sh leaves them out (`ctest -LE slow`), `ctest -L slow` runs them alone.
# The sources of one executable share a translation unit (LOFT_UNITY_TESTS): names in their
# anonymous namespaces must not clash.
function(loft_add_test name)
  cmake_parse_arguments(ARG "SLOW" "" "SOURCES;LIBS" ${ARGN})
  loft_dev_executable(${name} SOURCES ${ARG_SOURCES} LIBS Catch2::Catch2WithMain ${ARG_LIBS} DATA_DIRS)
  if(LOFT_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  # One BLAS thread per test: ctest runs tests in parallel, and OpenBLAS's own threads then
  # oversubscribe the cores (the LAPACKE policy tests took 20 s instead of 3 under load).
  catch_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES TIMEOUT 600
                       ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
  if(ARG_SLOW)
    catch_discover_tests(${name} TEST_SPEC "[slow]" TEST_PREFIX "${name}." PROPERTIES TIMEOUT 600
                         LABELS slow ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
  endif()
endfunction()

# Each module has <dir>/<module>/CMakeLists.txt; adding one needs no edit here.
loft_add_subdirectories(FIRST vipss repair sections qp)
