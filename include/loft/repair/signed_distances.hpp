/// \file
/// \brief `loft::signed_distances`: the initial vector function of a triangulated plane
/// (dissertation 3.3.1, "Initial vector function").
#ifndef LOFT_REPAIR_SIGNED_DISTANCES_HPP
#define LOFT_REPAIR_SIGNED_DISTANCES_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/core/parallel.hpp"
#include "loft/curves/flood_labels.hpp"

namespace loft {

/// Signed-distance vector function at the vertices of a triangulated plane.
///
/// For a vertex `v` of label `i` (from `regions`), `F(v, j)` is `+d_j(v)` for `j = i` and
/// `−d_j(v)` otherwise, where `d_j(v)` is the distance from `v` to the nearest curve edge that
/// bounds label `j`; labels absent from the plane get `−∞`. A vertex on the curves, bounded by
/// the labels Φ, gets the lowest label of Φ, `+ε` for it, `−ε` for the other labels of Φ.
///
/// \tparam Mesh a mesh-traits model of a triangulated plane (`dimension` 2)
/// \param mesh `#V` vertices
/// \param curve_edges `#C × 2` mesh edges on the curves
/// \param curve_labels `#C × 2` (left, right) labels
/// \param regions the region labels from `loft::flood_labels`
/// \param num_labels `n`, the number of labels of the whole network
/// \param epsilon the magnitude ε on curve vertices (> 0)
/// \param threads worker threads (0: all cores)
/// \return `#V × n` matrix `F`
/// \throws loft::InvalidInput on a label outside `[0, n)` or `epsilon <= 0`
template <class Mesh, class DerivedE, class DerivedL>
Eigen::Matrix<typename mesh_traits<Mesh>::Scalar, Eigen::Dynamic, Eigen::Dynamic> signed_distances(
    const Mesh& mesh, const Eigen::MatrixBase<DerivedE>& curve_edges,
    const Eigen::MatrixBase<DerivedL>& curve_labels, const RegionLabels& regions, int num_labels,
    typename mesh_traits<Mesh>::Scalar epsilon, int threads = 0) {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  using Scalar = typename T::Scalar;
  const std::string where = "loft::signed_distances";
  if (!(epsilon > 0)) throw InvalidInput(where, "epsilon must be > 0");
  const int nv = int(T::num_vertices(mesh));
  const int n = num_labels;
  std::vector<char> present(std::size_t(std::max(n, 1)), 0);
  for (Eigen::Index e = 0; e < curve_labels.rows(); ++e)
    for (int s = 0; s < 2; ++s) {
      const int l = int(curve_labels(e, s));
      if (l < 0 || l >= n)
        throw InvalidInput(where, "curve label " + std::to_string(l) + " outside [0, n)");
      present[std::size_t(l)] = 1;
    }
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> F(nv, n);
  // curve vertex label sets
  std::vector<std::vector<int>> phi(static_cast<std::size_t>(nv));
  for (Eigen::Index e = 0; e < curve_edges.rows(); ++e)
    for (int s = 0; s < 2; ++s)
      for (int t = 0; t < 2; ++t)
        phi[std::size_t(curve_edges(e, s))].push_back(int(curve_labels(e, t)));
  const Eigen::Index nc = curve_edges.rows();
  std::vector<Scalar> ax(static_cast<std::size_t>(nc)), ay(ax), bx(ax), by(ax);
  for (Eigen::Index e = 0; e < nc; ++e) {
    ax[std::size_t(e)] = T::coordinate(mesh, curve_edges(e, 0), 0);
    ay[std::size_t(e)] = T::coordinate(mesh, curve_edges(e, 0), 1);
    bx[std::size_t(e)] = T::coordinate(mesh, curve_edges(e, 1), 0);
    by[std::size_t(e)] = T::coordinate(mesh, curve_edges(e, 1), 1);
  }
  parallel_for(
      0, nv,
      [&](std::ptrdiff_t b, std::ptrdiff_t e_) {
        std::vector<Scalar> d2(std::size_t(std::max(n, 1)));
        for (std::ptrdiff_t v = b; v < e_; ++v) {
          const Scalar px = T::coordinate(mesh, typename T::Index(v), 0);
          const Scalar py = T::coordinate(mesh, typename T::Index(v), 1);
          std::fill(d2.begin(), d2.end(), std::numeric_limits<Scalar>::max());
          for (Eigen::Index e = 0; e < nc; ++e) {
            const Scalar ux = bx[std::size_t(e)] - ax[std::size_t(e)],
                         uy = by[std::size_t(e)] - ay[std::size_t(e)];
            const Scalar wx = px - ax[std::size_t(e)], wy = py - ay[std::size_t(e)];
            const Scalar l2 = ux * ux + uy * uy;
            Scalar t = l2 > 0 ? (wx * ux + wy * uy) / l2 : Scalar(0);
            t = std::clamp(t, Scalar(0), Scalar(1));
            const Scalar dx = wx - t * ux, dy = wy - t * uy;
            const Scalar dd = dx * dx + dy * dy;
            for (int s = 0; s < 2; ++s) {
              Scalar& cur = d2[std::size_t(curve_labels(e, s))];
              cur = std::min(cur, dd);
            }
          }
          const int lab = regions.vertex_labels(Eigen::Index(v));
          for (int j = 0; j < n; ++j) {
            if (!present[std::size_t(j)]) {
              F(v, j) = -inf;
              continue;
            }
            const Scalar d = std::sqrt(d2[std::size_t(j)]);
            F(v, j) = j == lab ? d : -d;
          }
          const auto& ph = phi[std::size_t(v)];
          if (!ph.empty()) {
            const int low = *std::min_element(ph.begin(), ph.end());
            for (int j : ph) F(v, j) = j == low ? epsilon : -epsilon;
            if (low != lab)
              for (int j = 0; j < n; ++j)
                if (j != low && std::find(ph.begin(), ph.end(), j) == ph.end() &&
                    present[std::size_t(j)])
                  F(v, j) = -std::abs(F(v, j));
          }
        }
      },
      threads, 64);
  return F;
}

}  // namespace loft

#endif  // LOFT_REPAIR_SIGNED_DISTANCES_HPP
