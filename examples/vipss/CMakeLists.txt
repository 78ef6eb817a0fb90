loft_add_example(loft-vipss-curve-svg curve_svg.cpp LIBS loft_vipss_instances)
loft_add_example(loft-vipss-custom-policy custom_policy.cpp LIBS loft_vipss_instances)
