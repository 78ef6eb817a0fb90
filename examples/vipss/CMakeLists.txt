loft_add_example(loft-vipss-curve-svg curve_svg.cpp)
loft_add_example(loft-vipss-custom-policy custom_policy.cpp)
