/// \file
/// \brief `loft::Dynamic` and other compile-time constants.
#ifndef LOFT_CORE_CONSTANTS_HPP
#define LOFT_CORE_CONSTANTS_HPP

#include <Eigen/Core>

namespace loft {

/// Marks a compile-time size (a dimension `Dim`, a label count `NumLabels`) as known only at
/// run time. Equal to `Eigen::Dynamic`, so that loft sizes map straight onto Eigen matrix sizes.
inline constexpr int Dynamic = Eigen::Dynamic;

static_assert(Dynamic == -1, "loft::Dynamic must equal Eigen::Dynamic (-1)");

}  // namespace loft

#endif  // LOFT_CORE_CONSTANTS_HPP
