/// \file
/// \brief Umbrella header of the interface module: labels with offsets (eq. 2.2), dual
/// (piecewise-constant) and piecewise-linear interface sets, Taubin fairing, grid meshes.
#ifndef LOFT_INTERFACE_HPP
#define LOFT_INTERFACE_HPP

#include "loft/interface/dual_interface.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/labels.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/interface/taubin_fair.hpp"

#endif  // LOFT_INTERFACE_HPP
