loft_add_example(loft-render-mesh render_mesh.cpp)
loft_add_example(loft-example-implicit-torus implicit_torus.cpp)
