/// \file
/// \brief `loft::marching_squares`: closed, oriented polylines of the zero level set of a 2D
/// implicit function.
#ifndef LOFT_SURFACE_MARCHING_SQUARES_HPP
#define LOFT_SURFACE_MARCHING_SQUARES_HPP

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/surface/detail/marching_grid.hpp"
#include "loft/surface/implicit_function.hpp"
#include "loft/surface/polylines.hpp"
#include "loft/surface/surface_params.hpp"

namespace loft {

namespace detail {
/// Chains directed segments between `n` vertices, each vertex with at most one outgoing and one
/// incoming segment, into polylines: open chains first (from their starts), then closed loops
/// (first vertex repeated at the end).
inline std::vector<std::vector<int>> chain_segments(const std::vector<std::array<int, 2>>& segs,
                                                    std::size_t n) {
  std::vector<int> next(n, -1), prev(n, -1);
  for (const auto& sgm : segs) {
    next[static_cast<std::size_t>(sgm[0])] = sgm[1];
    prev[static_cast<std::size_t>(sgm[1])] = sgm[0];
  }
  std::vector<std::vector<int>> lines;
  std::vector<char> done(n, 0);
  auto trace = [&](int start) {
    std::vector<int> line{start};
    done[static_cast<std::size_t>(start)] = 1;
    int v = next[static_cast<std::size_t>(start)];
    while (v >= 0) {
      line.push_back(v);
      if (done[static_cast<std::size_t>(v)]) break;  // closed (v == start)
      done[static_cast<std::size_t>(v)] = 1;
      v = next[static_cast<std::size_t>(v)];
    }
    if (line.size() >= 2) lines.push_back(std::move(line));
  };
  for (std::size_t v = 0; v < n; ++v)  // open chains first, from their starts
    if (!done[v] && prev[v] < 0 && next[v] >= 0) trace(static_cast<int>(v));
  for (std::size_t v = 0; v < n; ++v)
    if (!done[v] && next[v] >= 0) trace(static_cast<int>(v));
  return lines;
}
}  // namespace detail

/// Traces the zero level set \f$f = 0\f$ of a 2D implicit function as polylines.
///
/// The 2D counterpart of `loft::marching_cubes`, with the same grid, modes, refinement, batching
/// and guarantees: each square is split into two triangles along its (0,0)-(1,1) diagonal (the
/// 2D Freudenthal split, which removes the saddle ambiguity of marching squares), one vertex per
/// crossed edge, segments chained into polylines. Every polyline is closed (first index repeated
/// at the end) unless the walk hit its limit or the curve leaves a `FullGrid` box. Curves run
/// with the inside (\f$f < 0\f$) on their left: outer boundaries counter-clockwise.
///
/// \tparam Function a model of the implicit-function concept in 2D
/// \param f the function
/// \param seeds `#S × 2` points near the curve
/// \param params grid, mode, refinement, threads and progress
/// \param stats optional counters
/// \return `#V × 2` vertices and the polylines
/// \throws loft::InvalidInput for bad parameters or seeds that are not `#S × 2` or not finite
/// \throws loft::NumericalError if `f` returns NaN or Inf
/// \throws loft::Cancelled if the progress callback asks to stop
template <class Function, class DerivedS>
Polylines<typename DerivedS::Scalar> marching_squares(
    const Function& f, const Eigen::MatrixBase<DerivedS>& seeds,
    const SurfaceParams<typename DerivedS::Scalar>& params = {}, SurfaceStats* stats = nullptr) {
  using Scalar = typename DerivedS::Scalar;
  static_assert(is_implicit_function_v<Function, Scalar, 2>,
                "loft::marching_squares: Function must provide evaluate(const Eigen::Ref<const "
                "Eigen::Matrix<Scalar, Eigen::Dynamic, 2>>&, Eigen::Ref<Eigen::Matrix<Scalar, "
                "Eigen::Dynamic, 1>>) const (see loft/surface/implicit_function.hpp)");
  std::vector<std::array<int, 2>> segs;
  // One segment per crossed triangle, with the inside on its left.
  const auto emit = [&](const detail::CrossedSimplex<2, Scalar>& s, const auto& vid) {
    const int lone = s.ni == 1 ? s.in[0] : s.out[0];
    const int a = (lone + 1) % 3, b = (lone + 2) % 3;
    std::array<int, 2> e0 = {lone, a}, e1 = {lone, b};
    const Eigen::Vector2d d = s.mid(e1[0], e1[1]) - s.mid(e0[0], e0[1]);
    // Inside on the left <=> outside direction on the right: cross(d, dir) < 0.
    if (d.x() * s.dir.y() - d.y() * s.dir.x() > 0) std::swap(e0, e1);
    segs.push_back({vid(e0[0], e0[1]), vid(e1[0], e1[1])});
  };
  const auto finish = [&](Eigen::Matrix<Scalar, Eigen::Dynamic, 2>&& vertices, std::size_t n) {
    Polylines<Scalar> out;
    out.vertices = std::move(vertices);
    out.lines = detail::chain_segments(segs, n);
    return out;
  };
  return detail::march_grid<2>(f, seeds, params, stats, "loft::marching_squares", emit, finish);
}

}  // namespace loft

#endif  // LOFT_SURFACE_MARCHING_SQUARES_HPP
