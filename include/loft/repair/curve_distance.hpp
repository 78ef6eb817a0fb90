/// \file
/// \brief `loft::curve_hausdorff`: the Hausdorff distance between the curves of two planes (how
/// far the repair moved a network).
#ifndef LOFT_REPAIR_CURVE_DISTANCE_HPP
#define LOFT_REPAIR_CURVE_DISTANCE_HPP

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "loft/repair/curve_network.hpp"

namespace loft {

namespace detail {
template <class Scalar>
Scalar point_segment_distance3(const Eigen::Matrix<Scalar, 3, 1>& p,
                               const Eigen::Matrix<Scalar, 3, 1>& a,
                               const Eigen::Matrix<Scalar, 3, 1>& b) {
  const Eigen::Matrix<Scalar, 3, 1> ab = b - a;
  const Scalar l2 = ab.squaredNorm();
  const Scalar t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, Scalar(0), Scalar(1)) : Scalar(0);
  return (a + t * ab - p).norm();
}
// max over samples of `a` (vertices and `samples` points per edge) of the distance to `b`
template <class Scalar>
Scalar directed_curve_distance(const CurvePlane<Scalar>& a, const CurvePlane<Scalar>& b,
                               int samples) {
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  Scalar worst = 0;
  if (b.edges.rows() == 0)
    return a.edges.rows() == 0 ? Scalar(0) : std::numeric_limits<Scalar>::infinity();
  for (Eigen::Index e = 0; e < a.edges.rows(); ++e) {
    const V3 x0 = a.vertices.row(a.edges(e, 0)).transpose(),
             x1 = a.vertices.row(a.edges(e, 1)).transpose();
    for (int s = 0; s <= samples; ++s) {
      const V3 p = x0 + (x1 - x0) * (Scalar(s) / Scalar(std::max(samples, 1)));
      Scalar best = std::numeric_limits<Scalar>::infinity();
      for (Eigen::Index f = 0; f < b.edges.rows(); ++f)
        best = std::min(
            best, point_segment_distance3<Scalar>(p, b.vertices.row(b.edges(f, 0)).transpose(),
                                                  b.vertices.row(b.edges(f, 1)).transpose()));
      worst = std::max(worst, best);
    }
  }
  return worst;
}
}  // namespace detail

/// Symmetric Hausdorff distance between the curves (edges) of two planes, measured on the edge
/// end points and `samples - 1` interior points of every edge (exact for `samples` → ∞; the
/// error is at most half the longest edge divided by `samples`).
/// \param a,b the two curve networks (e.g. one plane before and after the repair)
/// \param samples points per edge (>= 1)
/// \return the distance (`+∞` if exactly one of them has no edges)
template <class Scalar>
Scalar curve_hausdorff(const CurvePlane<Scalar>& a, const CurvePlane<Scalar>& b, int samples = 4) {
  return std::max(detail::directed_curve_distance(a, b, samples),
                  detail::directed_curve_distance(b, a, samples));
}

}  // namespace loft

#endif  // LOFT_REPAIR_CURVE_DISTANCE_HPP
