/// \file
/// \brief `loft::marching_squares`: closed, oriented polylines of the zero level set of a 2D
/// implicit function.
#ifndef LOFT_SURFACE_MARCHING_SQUARES_HPP
#define LOFT_SURFACE_MARCHING_SQUARES_HPP

#include <array>
#include <chrono>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/surface/detail/lattice_walk.hpp"
#include "loft/surface/implicit_function.hpp"
#include "loft/surface/polylines.hpp"
#include "loft/surface/surface_params.hpp"

namespace loft {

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
  const std::string where = "loft::marching_squares";
  params.check();
  detail::check_seeds<2>(seeds, params, where);
  const auto t0 = std::chrono::steady_clock::now();
  SurfaceStats local;
  SurfaceStats& st = stats ? *stats : local;
  st = SurfaceStats{};
  const auto g = detail::make_grid<2, Scalar>(seeds, params, where);
  detail::LatticeSampler<2, Scalar, Function> S(f, g, params.threads);
  const auto cells = detail::find_crossed_cells<2, Scalar>(S, g, seeds, params, st);
  static const auto tris = detail::freudenthal_simplices<2>();
  detail::EdgeVertices<2, Scalar> ev;
  std::vector<std::array<int, 2>> segs;
  for (const auto key : cells) {
    const auto c = detail::lattice_unkey<2>(key);
    for (const auto& tri : tris) {
      std::array<detail::LatticePoint<2>, 3> P;
      std::array<Scalar, 3> v;
      int in[3], out[3], ni = 0, no = 0;
      for (int k = 0; k < 3; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        P[ks] = detail::corner<2>(c, tri[ks]);
        v[ks] = S.value(P[ks]);
        if (v[ks] < 0)
          in[ni++] = k;
        else
          out[no++] = k;
      }
      if (ni == 0 || no == 0) continue;
      const int s = ni == 1 ? in[0] : out[0];
      const int a = (s + 1) % 3, b = (s + 2) % 3;
      auto mid = [&](int x, int y) {
        return Eigen::Vector2d(
            (P[static_cast<std::size_t>(x)][0] + P[static_cast<std::size_t>(y)][0]) / 2.0,
            (P[static_cast<std::size_t>(x)][1] + P[static_cast<std::size_t>(y)][1]) / 2.0);
      };
      Eigen::Vector2d dir = Eigen::Vector2d::Zero();  // inside -> outside
      for (int k = 0; k < no; ++k) dir += mid(out[k], out[k]) / no;
      for (int k = 0; k < ni; ++k) dir -= mid(in[k], in[k]) / ni;
      std::array<int, 2> e0 = {s, a}, e1 = {s, b};
      const Eigen::Vector2d d = mid(e1[0], e1[1]) - mid(e0[0], e0[1]);
      // Inside on the left <=> outside direction on the right: cross(d, dir) < 0.
      if (d.x() * dir.y() - d.y() * dir.x() > 0) std::swap(e0, e1);
      const auto id = [&](const std::array<int, 2>& e) {
        return ev.get(P[static_cast<std::size_t>(e[0])], P[static_cast<std::size_t>(e[1])],
                      v[static_cast<std::size_t>(e[0])], v[static_cast<std::size_t>(e[1])]);
      };
      segs.push_back({id(e0), id(e1)});
    }
  }
  st.cells = cells.size();
  st.layers = S.batches();
  st.grid_evaluations = S.evaluations();
  st.evaluations = S.evaluations();
  Polylines<Scalar> out;
  out.vertices =
      ev.positions(g, f, params.refine_iterations, params.threads, params.progress, st.evaluations);
  // Chain the segments: each vertex has at most one outgoing and one incoming segment.
  const std::size_t n = ev.size();
  std::vector<int> next(n, -1), prev(n, -1);
  for (const auto& sgm : segs) {
    next[static_cast<std::size_t>(sgm[0])] = sgm[1];
    prev[static_cast<std::size_t>(sgm[1])] = sgm[0];
  }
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
    if (line.size() >= 2) out.lines.push_back(std::move(line));
  };
  for (std::size_t v = 0; v < n; ++v)  // open chains first, from their starts
    if (!done[v] && prev[v] < 0 && next[v] >= 0) trace(static_cast<int>(v));
  for (std::size_t v = 0; v < n; ++v)
    if (!done[v] && next[v] >= 0) trace(static_cast<int>(v));
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace loft

#endif  // LOFT_SURFACE_MARCHING_SQUARES_HPP
