loft_add_benchmark(bench_qp qp_backends.cpp)
