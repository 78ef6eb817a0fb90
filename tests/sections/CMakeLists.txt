loft_add_test(test_sections SOURCES input.cpp arrangement.cpp mesh.cpp frontier.cpp candidates.cpp selection.cpp)
# The TetGen mesher adapter (AGPL, opt in with -DLOFT_WITH_TETGEN=ON): the native mesher's
# invariants on the TetGen mesh, in its own executable so that test_sections stays light.
if(TARGET loft::tetgen)
  loft_add_test(test_sections_tetgen SOURCES tetgen.cpp LIBS loft::tetgen)
endif()
