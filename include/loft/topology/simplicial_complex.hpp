/// \file
/// \brief Former place of `loft::SimplicialComplex`, now `loft/core/simplicial_complex.hpp`
/// (below both the interface and the topology module, docs/concepts.md section 8). Kept so that
/// existing includes still compile.
#ifndef LOFT_TOPOLOGY_SIMPLICIAL_COMPLEX_HPP
#define LOFT_TOPOLOGY_SIMPLICIAL_COMPLEX_HPP

#include "loft/core/simplicial_complex.hpp"

#endif  // LOFT_TOPOLOGY_SIMPLICIAL_COMPLEX_HPP
