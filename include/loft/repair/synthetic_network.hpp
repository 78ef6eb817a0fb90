/// \file
/// \brief Former place of `loft::synthetic_sphere_network`, now
/// `loft/generators/synthetic_network.hpp` (all generators of synthetic inputs live in
/// `loft/generators/`, docs/concepts.md section 8). Kept so that existing includes still compile.
#ifndef LOFT_REPAIR_SYNTHETIC_NETWORK_HPP
#define LOFT_REPAIR_SYNTHETIC_NETWORK_HPP

#include "loft/generators/synthetic_network.hpp"

#endif  // LOFT_REPAIR_SYNTHETIC_NETWORK_HPP
