/// \file
/// \brief Umbrella header of the generators of synthetic inputs used by the tests, benchmarks and
/// examples: structured grids and their Kuhn tetrahedralisation (`grid_mesh.hpp`) and curve
/// networks cut from a known multi-label shape of spheres (`synthetic_network.hpp`). They depend
/// only on `core/` and `curves/`.
#ifndef LOFT_GENERATORS_HPP
#define LOFT_GENERATORS_HPP

#include "loft/generators/grid_mesh.hpp"
#include "loft/generators/synthetic_network.hpp"

#endif  // LOFT_GENERATORS_HPP
