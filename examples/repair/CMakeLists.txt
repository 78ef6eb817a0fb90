# loft-repair-demo: synthetic inconsistent network, repaired, one plane drawn before and after
# (writes docs/images/repair_plane_before_after.svg). loft::NativeTriangulator: no CGAL needed.
loft_add_example(loft-repair-demo repair_demo.cpp)
