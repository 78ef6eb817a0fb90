loft_add_test(test_sections SOURCES input.cpp arrangement.cpp mesh.cpp frontier.cpp candidates.cpp selection.cpp)
# The [.slow] test cases (Release only) with the ctest label `slow`, as in tests/repair.
catch_discover_tests(test_sections TEST_SPEC "[slow]" TEST_PREFIX "test_sections."
                     PROPERTIES TIMEOUT 600 LABELS slow ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
# The TetGen mesher adapter (AGPL, opt in with -DLOFT_WITH_TETGEN=ON): the native mesher's
# invariants on the TetGen mesh, in its own executable so that test_sections stays light.
if(TARGET loft::tetgen)
  loft_add_test(test_sections_tetgen SOURCES tetgen.cpp LIBS loft::tetgen)
endif()
