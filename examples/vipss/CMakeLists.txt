loft_add_example(loft-vipss-curve-svg curve_svg.cpp)
loft_add_example(loft-vipss-custom-policy custom_policy.cpp)
# GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels (-march=native).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(loft-vipss-curve-svg PRIVATE -Wno-maybe-uninitialized)
  target_compile_options(loft-vipss-custom-policy PRIVATE -Wno-maybe-uninitialized)
endif()
