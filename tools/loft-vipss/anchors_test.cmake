# Runs loft-vipss (lambda 0, grid 100 as the published program) on shipped anchor point files and
# checks that each mesh is closed and manifold and that its largest component has the genus of the
# sampled shape (VIPSS may add closed components away from the data: planck_500 has one).
# Variables: TOOL (the executable), DATA (data/points), WORK (scratch directory).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
# file : expected genus of the sampled shape
set(cases "torus_half241:1" "kitten_500:1" "planck_500:0")
foreach(c IN LISTS cases)
  string(REPLACE ":" ";" c "${c}")
  list(GET c 0 name)
  list(GET c 1 genus)
  execute_process(COMMAND "${TOOL}" "${DATA}/${name}.xyz" -o "${WORK}/${name}.ply"
                          --stats "${WORK}/${name}.json" --quiet
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "loft-vipss ${name}: exit code ${rc}: ${err}")
  endif()
  file(READ "${WORK}/${name}.json" j)
  string(JSON closed GET "${j}" surface closed)
  string(JSON manifold GET "${j}" surface manifold)
  string(JSON ncomp GET "${j}" surface components)
  set(best -1)
  set(best_faces 0)
  math(EXPR last "${ncomp} - 1")
  foreach(k RANGE ${last})
    string(JSON nf GET "${j}" surface component_faces ${k})
    if(nf GREATER best_faces)
      set(best_faces ${nf})
      set(best ${k})
    endif()
  endforeach()
  string(JSON g GET "${j}" surface genus ${best})
  if(NOT closed STREQUAL "ON" OR NOT manifold STREQUAL "ON" OR NOT g EQUAL genus)
    string(JSON surf GET "${j}" surface)
    message(FATAL_ERROR "${name}: expected a closed manifold mesh whose largest component has genus ${genus}, got ${surf}")
  endif()
  message(STATUS "${name}: closed, manifold, ${ncomp} component(s), largest (${best_faces} faces) of genus ${g}")
endforeach()
