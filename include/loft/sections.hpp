/// \file
/// \brief Umbrella header of the sections module: reconstruction of a multi-labelled domain
/// from cross-sections (dissertation 2.4–2.5). Part 1: input checks, the raw consistency
/// report along plane–plane lines, the plane arrangement of a padded box, the native conforming
/// tetrahedral mesh, its labelling and the per-plane check. Part 2: the frontier network, the
/// harmonic vector function of each cell, its loops and its ranked candidates, scribbles and
/// the candidate file. Part 3: the exact selection of one candidate per cell under per-label
/// topology constraints and pins.
#ifndef LOFT_SECTIONS_HPP
#define LOFT_SECTIONS_HPP

#include "loft/sections/arrangement.hpp"
#include "loft/sections/candidates.hpp"
#include "loft/sections/candidates_io.hpp"
#include "loft/sections/cell_candidates.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/consistency.hpp"
#include "loft/sections/frontier.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "loft/sections/section_input.hpp"
#include "loft/sections/section_mesh.hpp"
#include "loft/sections/selection.hpp"

#endif  // LOFT_SECTIONS_HPP
