/// \file
/// \brief Former place of the grid generators, now `loft/generators/grid_mesh.hpp` (all
/// generators of synthetic inputs live in `loft/generators/`, docs/concepts.md section 8). Kept
/// so that existing includes still compile.
#ifndef LOFT_INTERFACE_GRID_MESH_HPP
#define LOFT_INTERFACE_GRID_MESH_HPP

#include "loft/generators/grid_mesh.hpp"

#endif  // LOFT_INTERFACE_GRID_MESH_HPP
