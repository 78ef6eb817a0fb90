# Repair benchmarks (need the CGAL adapter). Run with --benchmark_out=repair.json
# --benchmark_out_format=json to write JSON.
if(NOT TARGET loft::cgal)
  return()
endif()
loft_add_benchmark(bench_repair repair.cpp LIBS loft::cgal)
