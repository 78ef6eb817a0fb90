loft_add_benchmark(bench_topology topology.cpp)
