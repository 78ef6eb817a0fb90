loft_add_test(test_core SOURCES info.cpp error.cpp simplex_mesh.cpp parallel.cpp version.cpp
                        umbrellas.cpp)
target_compile_definitions(test_core PRIVATE LOFT_CMAKE_VERSION="${PROJECT_VERSION}")
