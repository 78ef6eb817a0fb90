loft_add_benchmark(bench_vipss vipss.cpp LIBS loft_vipss_instances)
