# Cross-section reconstruction, part 1: each stage on the shipped Multitopo inputs (mug, liver).
# Run with --benchmark_out=sections.json --benchmark_out_format=json to write JSON.
loft_add_benchmark(bench_sections sections.cpp)
if(TARGET loft::tetgen)  # adds the TetGen mesher rows (AGPL adapter)
  target_link_libraries(bench_sections PRIVATE loft::tetgen)
endif()
# Part 3: the selection (CandidateSelection::solve) on synthetic grids and on mug/liver.
loft_add_benchmark(bench_selection selection.cpp)
# Part 2: frontier, cell fields and the enumeration of candidates on mug/liver (all cells, and
# per cell the richest).
loft_add_benchmark(bench_candidates candidates.cpp)
