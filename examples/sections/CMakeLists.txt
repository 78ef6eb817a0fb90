# sections_demo: draws the labelled planes and arrangement cells of a cross-section input as SVG
# (docs/images/sections_mug_planes.svg).
loft_add_example(sections_demo sections_demo.cpp)
# candidates_demo: the candidates of one cell as slices coloured by label
# (docs/images/sections_liver_candidates.svg).
loft_add_example(candidates_demo candidates_demo.cpp)
