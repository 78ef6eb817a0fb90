loft_add_benchmark(bench_qp qp_backends.cpp)
# GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 gemm kernel (-march=native).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(bench_qp PRIVATE -Wno-maybe-uninitialized)
endif()
