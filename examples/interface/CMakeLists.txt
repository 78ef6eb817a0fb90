loft_add_example(loft-interface-demo interface_demo.cpp)
