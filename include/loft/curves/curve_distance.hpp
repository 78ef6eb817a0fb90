/// \file
/// \brief `loft::curve_hausdorff`: the Hausdorff distance between the curves of two planes (how
/// far the repair moved a network), certified to a given tolerance.
#ifndef LOFT_CURVES_CURVE_DISTANCE_HPP
#define LOFT_CURVES_CURVE_DISTANCE_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/curves/curve_network.hpp"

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

// distance from p to the union of the edges of b (b has at least one edge)
template <class Scalar>
Scalar point_curves_distance(const Eigen::Matrix<Scalar, 3, 1>& p, const CurvePlane<Scalar>& b) {
  Scalar best = std::numeric_limits<Scalar>::infinity();
  for (Eigen::Index f = 0; f < b.edges.rows(); ++f)
    best =
        std::min(best, point_segment_distance3<Scalar>(p, b.vertices.row(b.edges(f, 0)).transpose(),
                                                       b.vertices.row(b.edges(f, 1)).transpose()));
  return best;
}

// Upper bound of d(., b) on the segment [x0, x1]: the smaller of two bounds.
//  - Lipschitz: d(., b) is 1-Lipschitz, so with end values d0, d1 and length l it is at most
//    (d0 + d1 + l) / 2.
//  - Convexity: d(., b) <= d(., s) for every edge s of b, and d(., s) is convex along a line,
//    so on the segment it is at most max(d(x0, s), d(x1, s)); the best edge gives the bound.
//    This one is 0 where a piece lies on an edge of b (identical or partly identical curves,
//    the common case after a repair), where the Lipschitz bound would halve the piece down to
//    the tolerance.
template <class Scalar>
Scalar piece_bound(const Eigen::Matrix<Scalar, 3, 1>& x0, const Eigen::Matrix<Scalar, 3, 1>& x1,
                   Scalar d0, Scalar d1, const CurvePlane<Scalar>& b) {
  Scalar bound = (d0 + d1 + (x1 - x0).norm()) / 2;
  for (Eigen::Index f = 0; f < b.edges.rows(); ++f) {
    const Eigen::Matrix<Scalar, 3, 1> s0 = b.vertices.row(b.edges(f, 0)).transpose();
    const Eigen::Matrix<Scalar, 3, 1> s1 = b.vertices.row(b.edges(f, 1)).transpose();
    const Scalar e0 = point_segment_distance3<Scalar>(x0, s0, s1);
    if (e0 >= bound) continue;
    bound = std::min(bound, std::max(e0, point_segment_distance3<Scalar>(x1, s0, s1)));
  }
  return bound;
}

// Directed Hausdorff distance sup_{x on a} d(x, b), by branch and bound over pieces of the edges
// of a, with the upper bound of `piece_bound`. Pieces whose bound does not exceed the best value
// found + tol are dropped, the others are halved. Returns a value h with h <= sup <= h + tol.
template <class Scalar>
Scalar directed_curve_distance(const CurvePlane<Scalar>& a, const CurvePlane<Scalar>& b,
                               Scalar tol) {
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  if (a.edges.rows() == 0) return Scalar(0);
  if (b.edges.rows() == 0) return std::numeric_limits<Scalar>::infinity();
  struct Piece {
    Scalar bound;
    V3 x0, x1;
    Scalar d0, d1;
    bool operator<(const Piece& o) const { return bound < o.bound; }
  };
  std::vector<Scalar> dv(static_cast<std::size_t>(a.vertices.rows()), Scalar(-1));
  auto vertex_distance = [&](int i) {
    Scalar& d = dv[static_cast<std::size_t>(i)];
    if (d < 0) d = point_curves_distance<Scalar>(a.vertices.row(i).transpose(), b);
    return d;
  };
  Scalar best = 0;
  std::vector<Piece> pieces;
  pieces.reserve(static_cast<std::size_t>(a.edges.rows()));
  for (Eigen::Index e = 0; e < a.edges.rows(); ++e) {
    Piece p{};
    p.x0 = a.vertices.row(a.edges(e, 0)).transpose();
    p.x1 = a.vertices.row(a.edges(e, 1)).transpose();
    p.d0 = vertex_distance(a.edges(e, 0));
    p.d1 = vertex_distance(a.edges(e, 1));
    best = std::max({best, p.d0, p.d1});
    pieces.push_back(p);
  }
  std::priority_queue<Piece> heap;
  for (Piece& p : pieces) {
    // the cheap Lipschitz bound first: most edges are dropped without the O(#E_b) pass
    p.bound = (p.d0 + p.d1 + (p.x1 - p.x0).norm()) / 2;
    if (p.bound <= best + tol) continue;
    p.bound = piece_bound<Scalar>(p.x0, p.x1, p.d0, p.d1, b);
    if (p.bound > best + tol) heap.push(p);
  }
  while (!heap.empty()) {
    const Piece p = heap.top();
    heap.pop();
    if (p.bound <= best + tol) break;  // every remaining piece is bounded by best + tol
    const V3 m = (p.x0 + p.x1) / 2;
    const Scalar dm = point_curves_distance<Scalar>(m, b);
    best = std::max(best, dm);
    for (const Piece& c :
         {Piece{Scalar(0), p.x0, m, p.d0, dm}, Piece{Scalar(0), m, p.x1, dm, p.d1}}) {
      Piece q = c;
      q.bound = piece_bound<Scalar>(q.x0, q.x1, q.d0, q.d1, b);
      if (q.bound > best + tol) heap.push(q);
    }
  }
  return best;
}

template <class Scalar>
Scalar curves_diagonal(const CurvePlane<Scalar>& a, const CurvePlane<Scalar>& b) {
  if (a.vertices.rows() + b.vertices.rows() == 0) return Scalar(0);
  Eigen::Matrix<Scalar, 1, 3> lo =
      Eigen::Matrix<Scalar, 1, 3>::Constant(std::numeric_limits<Scalar>::infinity());
  Eigen::Matrix<Scalar, 1, 3> hi = -lo;
  for (const auto* c : {&a, &b})
    for (Eigen::Index i = 0; i < c->vertices.rows(); ++i) {
      lo = lo.cwiseMin(c->vertices.row(i));
      hi = hi.cwiseMax(c->vertices.row(i));
    }
  return (hi - lo).norm();
}
}  // namespace detail

/// Symmetric Hausdorff distance between the curves (the unions of the edge segments, not only
/// their vertices) of two planes: `max(sup_{x∈a} d(x, b), sup_{y∈b} d(y, a))`.
///
/// Each directed part is computed by branch and bound over halved pieces of the edges, using
/// that the distance to a curve set is 1-Lipschitz along a segment; the result `h` is certified:
/// `h ≤ H ≤ h + tolerance` for the true distance `H`, where the absolute tolerance is
/// `rel_tolerance` times the bounding-box diagonal of both curve sets. The upper bound of a piece
/// is the smaller of the Lipschitz bound and, for the best single edge `s` of the other set, the
/// larger distance of the piece's ends to `s` (distance to a segment is convex along a line), so
/// pieces lying on the other curves (identical or partly identical curves, as after a repair) are
/// dropped without halving. Cost: `O(#E_a · #E_b)` per pass plus `O(#E_b)` per halving.
///
/// \param a,b the two curve networks (e.g. one plane before and after the repair)
/// \param rel_tolerance accuracy relative to the bounding-box diagonal, > 0
/// \return the distance (0 if both have no edges, `+∞` if exactly one has none)
/// \throws loft::InvalidInput if `rel_tolerance` is not > 0 or an edge index is out of range
template <class Scalar>
Scalar curve_hausdorff(const CurvePlane<Scalar>& a, const CurvePlane<Scalar>& b,
                       Scalar rel_tolerance = Scalar(1e-6)) {
  if (!(rel_tolerance > 0) || !std::isfinite(double(rel_tolerance)))
    throw InvalidInput("loft::curve_hausdorff", "rel_tolerance must be > 0 and finite");
  for (const auto* c : {&a, &b})
    if (c->edges.size() > 0 &&
        (c->edges.minCoeff() < 0 || c->edges.maxCoeff() >= c->vertices.rows()))
      throw InvalidInput("loft::curve_hausdorff", "an edge refers to a vertex out of range");
  if (a.edges.rows() == 0 && b.edges.rows() == 0) return Scalar(0);
  const Scalar tol = rel_tolerance * std::max(detail::curves_diagonal(a, b), Scalar(1e-30));
  return std::max(detail::directed_curve_distance(a, b, tol),
                  detail::directed_curve_distance(b, a, tol));
}

}  // namespace loft

#endif  // LOFT_CURVES_CURVE_DISTANCE_HPP
