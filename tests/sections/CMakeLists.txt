set(_loft_sections_tests input.cpp arrangement.cpp mesh.cpp frontier.cpp candidates.cpp selection.cpp)
set(_loft_sections_libs "")
if(TARGET loft::tetgen)  # part 2 on liver's TetGen mesh against the published counts (AGPL)
  list(APPEND _loft_sections_tests candidates_tetgen.cpp)
  list(APPEND _loft_sections_libs loft::tetgen)
endif()
loft_add_test(test_sections SLOW SOURCES ${_loft_sections_tests} LIBS ${_loft_sections_libs})
# The TetGen mesher adapter (AGPL, opt in with -DLOFT_WITH_TETGEN=ON): the native mesher's
# invariants on the TetGen mesh, in its own executable so that test_sections stays light.
if(TARGET loft::tetgen)
  loft_add_test(test_sections_tetgen SOURCES tetgen.cpp LIBS loft::tetgen)
endif()
