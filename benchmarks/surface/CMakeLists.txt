# Surfacing benchmarks (issue 4): marching cubes at grid 100 on VIPSS functions (planck n = 1000,
# 2000) and on an analytic sphere, and the end-to-end loft-vipss pipeline.
loft_add_benchmark(bench_surface surface_bench.cpp LIBS loft_vipss_instances)
if(EXISTS "${PROJECT_SOURCE_DIR}/include/loft/vipss.hpp")
  target_compile_definitions(bench_surface PRIVATE LOFT_BENCH_HAVE_VIPSS=1)
endif()
