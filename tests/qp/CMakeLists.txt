loft_add_test(test_qp SOURCES qp_problem.cpp qp_backend.cpp active_set_qp.cpp admm_qp.cpp
              branch_and_bound.cpp)
# GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 gemm kernel (-march=native).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(test_qp PRIVATE -Wno-maybe-uninitialized)
endif()
