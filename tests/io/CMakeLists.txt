loft_add_test(test_io SOURCES xyz.cpp ply.cpp obj_svg.cpp topology_protocol.cpp fuzz_regressions.cpp)
