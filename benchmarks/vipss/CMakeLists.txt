loft_add_benchmark(bench_vipss vipss.cpp)
# GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels (-march=native).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(bench_vipss PRIVATE -Wno-maybe-uninitialized)
endif()
