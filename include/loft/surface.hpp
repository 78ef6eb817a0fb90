/// \file
/// \brief The surface module: marching cubes (3D) and marching squares (2D) of implicit
/// functions, and mesh topology statistics. See docs/surface.md.
#ifndef LOFT_SURFACE_HPP
#define LOFT_SURFACE_HPP

#include "loft/surface/implicit_function.hpp"
#include "loft/surface/marching_cubes.hpp"
#include "loft/surface/marching_squares.hpp"
#include "loft/surface/mesh_topology.hpp"
#include "loft/surface/pointwise_function.hpp"
#include "loft/surface/polylines.hpp"
#include "loft/surface/surface_params.hpp"
#include "loft/surface/triangle_mesh.hpp"

#endif  // LOFT_SURFACE_HPP
