/// \file
/// \brief Umbrella header of loft: every module that needs only Eigen.
/// Adapters (`loft/adapters/...`) are never included here: include them yourself and link the
/// matching `loft::<adapter>` CMake target.
#ifndef LOFT_LOFT_HPP
#define LOFT_LOFT_HPP

#include "loft/core.hpp"
#include "loft/curves.hpp"
#include "loft/generators.hpp"
#include "loft/interface.hpp"
#include "loft/io.hpp"
#include "loft/repair.hpp"
#include "loft/sections.hpp"
#include "loft/surface.hpp"
#include "loft/topology.hpp"
#include "loft/vipss.hpp"

#endif  // LOFT_LOFT_HPP
