/// \file
/// \brief Internals of marching cubes / squares: the one grid driver both run (sample the
/// function on the lattice, find the crossed cells, split them into Freudenthal simplices, hand
/// every simplex with a sign change to the caller, weld and refine the edge vertices). Not
/// public API.
#ifndef LOFT_SURFACE_DETAIL_MARCHING_GRID_HPP
#define LOFT_SURFACE_DETAIL_MARCHING_GRID_HPP

#include <array>
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/surface/detail/lattice_walk.hpp"
#include "loft/surface/surface_params.hpp"

namespace loft {
namespace detail {

/// A Freudenthal simplex of a crossed cell whose corners do not all have the same sign.
template <int Dim, class Scalar>
struct CrossedSimplex {
  static constexpr int N = Dim + 1;      ///< corners
  std::array<LatticePoint<Dim>, N> P{};  ///< lattice points of the corners
  std::array<Scalar, N> v{};             ///< function values at the corners
  std::array<int, N> in{}, out{};        ///< corners with f < 0, then those with f >= 0
  int ni = 0, no = 0;                    ///< how many of each (both >= 1)
  Eigen::Matrix<double, Dim, 1> dir;     ///< from the mean inside corner to the mean outside one

  /// Midpoint of corners `a` and `b` (the corner itself when `a == b`), in lattice units.
  Eigen::Matrix<double, Dim, 1> mid(int a, int b) const {
    Eigen::Matrix<double, Dim, 1> m;
    for (int d = 0; d < Dim; ++d)
      m(d) = (P[static_cast<std::size_t>(a)][static_cast<std::size_t>(d)] +
              P[static_cast<std::size_t>(b)][static_cast<std::size_t>(d)]) /
             2.0;
    return m;
  }
};

/// Fills `s` from corner values; false when all corners have the same sign.
template <int Dim, class Scalar, class Sampler>
bool classify_simplex(const Sampler& S, const LatticePoint<Dim>& cell,
                      const std::array<int, Dim + 1>& corners, CrossedSimplex<Dim, Scalar>& s) {
  s.ni = s.no = 0;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    s.P[k] = corner<Dim>(cell, corners[k]);
    s.v[k] = S.value(s.P[k]);
    if (s.v[k] < 0)
      s.in[static_cast<std::size_t>(s.ni++)] = static_cast<int>(k);
    else
      s.out[static_cast<std::size_t>(s.no++)] = static_cast<int>(k);
  }
  if (s.ni == 0 || s.no == 0) return false;
  s.dir.setZero();
  for (int k = 0; k < s.no; ++k) {
    const int c = s.out[static_cast<std::size_t>(k)];
    s.dir += s.mid(c, c) / s.no;
  }
  for (int k = 0; k < s.ni; ++k) {
    const int c = s.in[static_cast<std::size_t>(k)];
    s.dir -= s.mid(c, c) / s.ni;
  }
  return true;
}

/// The grid driver of `loft::marching_cubes` (Dim = 3) and `loft::marching_squares` (Dim = 2),
/// `where` being the name of the one the user called (it names every error).
///
/// Checks `params` and `seeds`, builds the grid, finds the crossed cells (seeded walk or full
/// grid), and calls `emit(s, vertex)` for every simplex `s` (a `CrossedSimplex`) of their
/// Freudenthal split that the zero set crosses, in cell order; `vertex(a, b)` is the index of
/// the one vertex on the edge between corners `a` and `b` of `s` (of opposite signs), shared by
/// every simplex with that edge. Then refines the vertices and returns
/// `finish(vertices, number of vertices)`, the caller's result. Fills `*stats` (if given).
template <int Dim, class Function, class DerivedS, class Emit, class Finish>
auto march_grid(const Function& f, const Eigen::MatrixBase<DerivedS>& seeds,
                const SurfaceParams<typename DerivedS::Scalar>& params, SurfaceStats* stats,
                const std::string& where, Emit&& emit, Finish&& finish) {
  using Scalar = typename DerivedS::Scalar;
  params.check();
  check_seeds<Dim>(seeds, params, where);
  const auto t0 = std::chrono::steady_clock::now();
  SurfaceStats local;
  SurfaceStats& st = stats ? *stats : local;
  st = SurfaceStats{};

  const auto g = make_grid<Dim, Scalar>(seeds, params, where);
  LatticeSampler<Dim, Scalar, Function> S(f, g, params.threads, where);
  const std::vector<std::uint64_t> cells =
      find_crossed_cells<Dim, Scalar>(S, g, seeds, params, st, where);

  static const auto simplices = freudenthal_simplices<Dim>();
  EdgeVertices<Dim, Scalar> ev;
  CrossedSimplex<Dim, Scalar> s;
  const CrossedSimplex<Dim, Scalar>& crossed = s;
  const auto vertex = [&](int a, int b) {
    return ev.get(s.P[static_cast<std::size_t>(a)], s.P[static_cast<std::size_t>(b)],
                  s.v[static_cast<std::size_t>(a)], s.v[static_cast<std::size_t>(b)]);
  };
  for (const auto key : cells) {
    const auto c = lattice_unkey<Dim>(key);
    for (const auto& simplex : simplices)
      if (classify_simplex<Dim>(S, c, simplex, s)) emit(crossed, vertex);
  }
  st.cells = cells.size();
  st.layers = S.batches();
  st.grid_evaluations = S.evaluations();
  st.evaluations = S.evaluations();
  auto result = finish(ev.positions(g, f, params.refine_iterations, params.threads, params.progress,
                                    st.evaluations, where),
                       ev.size());
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace detail
}  // namespace loft

#endif  // LOFT_SURFACE_DETAIL_MARCHING_GRID_HPP
