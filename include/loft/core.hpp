/// \file
/// \brief Umbrella header of loft's core module: status, errors, constants, version, progress,
/// the mesh-traits concept and its default model, simplicial complexes and labellings.
#ifndef LOFT_CORE_HPP
#define LOFT_CORE_HPP

#include "loft/core/constants.hpp"
#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/core/labels.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/progress.hpp"
#include "loft/core/simplex_mesh.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/core/validate.hpp"
#include "loft/core/version.hpp"

#endif  // LOFT_CORE_HPP
