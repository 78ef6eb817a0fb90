/// \file
/// \brief Umbrella header of loft: includes every module that needs only Eigen.
/// Adapters (loft/adapters/...) are never included here: include them yourself.
#ifndef LOFT_LOFT_HPP
#define LOFT_LOFT_HPP

#include "loft/core.hpp"
#if __has_include("loft/modules.hpp")
#include "loft/modules.hpp"
#endif

#endif  // LOFT_LOFT_HPP
