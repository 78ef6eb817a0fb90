loft_add_test(test_vipss SOURCES vipss.cpp hermite.cpp policies.cpp)
# GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 GEMV kernels (-march=native on
# AVX-512 machines); they are not in loft's code.
target_compile_options(test_vipss PRIVATE -Wno-maybe-uninitialized)
