/// \file
/// \brief `loft::Polylines`: the curves that marching squares returns.
#ifndef LOFT_SURFACE_POLYLINES_HPP
#define LOFT_SURFACE_POLYLINES_HPP

#include <vector>

#include <Eigen/Core>

namespace loft {

/// Polylines in 2D: `#V × 2` positions and a list of vertex index chains. A closed curve repeats
/// its first index at the end. Curves run with the inside (`f < 0`) on their left, so an outer
/// boundary is counter-clockwise and a hole clockwise.
template <class Scalar = double>
struct Polylines {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 2> vertices;  ///< `#V × 2` positions
  std::vector<std::vector<int>> lines;                ///< chains of 0-based vertex indices
  /// True when every chain is closed.
  bool closed() const {
    for (const auto& l : lines)
      if (l.size() < 3 || l.front() != l.back()) return false;
    return true;
  }
};

}  // namespace loft

#endif  // LOFT_SURFACE_POLYLINES_HPP
