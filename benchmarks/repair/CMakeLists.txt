# Repair benchmarks (loft::NativeTriangulator; with CGAL also the CGAL adapter for comparison).
# Run with --benchmark_out=repair.json --benchmark_out_format=json to write JSON.
if(TARGET loft::cgal)
  loft_add_benchmark(bench_repair repair.cpp LIBS loft::cgal)
  target_compile_definitions(bench_repair PRIVATE LOFT_REPAIR_WITH_CGAL)
else()
  loft_add_benchmark(bench_repair repair.cpp)
endif()
