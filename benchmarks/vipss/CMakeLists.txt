loft_add_benchmark(bench_vipss vipss.cpp)
