/// \file
/// \brief The deformation energy `E(g) = gᵀ M g` of a vector function on a triangulated plane
/// (dissertation eqs. 3.2–3.4) and its 1D analogue along a line (eq. 3.12).
///
/// With `m = |R|` labels and `g` flattened vertex-major (`g[v * m + i] = g_i(v)`), eq. 3.4 reads
/// \f$ M = \lambda W \otimes I_m + L \otimes H_m \f$, where `W` holds the triangle areas
/// (\f$ W_{aa} = \sum_{t \ni a} \sigma_t \f$, \f$ W_{ab} = \tfrac12 \sum_{t \ni a,b} \sigma_t \f$),
/// `L` is the cotangent Laplacian (\f$ L_{ab} = -\omega_{ab} \f$, \f$ \omega_{ab} =
/// (\cot\alpha + \cot\beta)/2 \f$, \f$ L_{aa} = \sum_c \omega_{ac} \f$) and \f$ H_m = m I - 1 1^T
/// \f$ the Laplacian of the complete graph on the labels. In integral form this is \f$ E = 6\lambda
/// \int \sum_i g_i^2 + \int \sum_{i<j} |\nabla(g_i - g_j)|^2 \f$ (eq. 3.2 with the factors that
/// eq. 3.4 implies).
#ifndef LOFT_REPAIR_DEFORMATION_ENERGY_HPP
#define LOFT_REPAIR_DEFORMATION_ENERGY_HPP

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"

namespace loft {

/// The area matrix `W` and cotangent Laplacian `L` of eq. 3.4 for a triangle mesh in the plane.
/// \tparam Mesh a mesh-traits model with `simplex_dimension == 2` (2D or 3D coordinates)
/// \param mesh `#V` vertices, `#F` triangles
/// \param W receives the `#V × #V` area matrix
/// \param L receives the `#V × #V` cotangent Laplacian
/// \throws loft::InvalidInput on a degenerate (zero-area) triangle
template <class Mesh>
void plane_energy_matrices(const Mesh& mesh,
                           Eigen::SparseMatrix<typename mesh_traits<Mesh>::Scalar>& W,
                           Eigen::SparseMatrix<typename mesh_traits<Mesh>::Scalar>& L) {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  using Scalar = typename T::Scalar;
  static_assert(T::simplex_dimension == 2, "loft::plane_energy_matrices needs triangles");
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  const int nv = int(T::num_vertices(mesh)), nf = int(T::num_simplices(mesh));
  const int dim = T::ambient_dimension(mesh);
  std::vector<Eigen::Triplet<Scalar>> tw, tl;
  tw.reserve(std::size_t(9 * nf));
  tl.reserve(std::size_t(9 * nf));
  for (int f = 0; f < nf; ++f) {
    int id[3];
    V3 x[3];
    for (int k = 0; k < 3; ++k) {
      id[k] = int(T::simplex_vertex(mesh, f, k));
      x[k].setZero();
      for (int d = 0; d < dim && d < 3; ++d) x[k](d) = T::coordinate(mesh, id[k], d);
    }
    const Scalar area = (x[1] - x[0]).cross(x[2] - x[0]).norm() / 2;
    if (!(area > 0))
      throw InvalidInput("loft::plane_energy_matrices",
                         "triangle " + std::to_string(f) + " is degenerate");
    for (int k = 0; k < 3; ++k) {
      const int a = id[(k + 1) % 3], b = id[(k + 2) % 3];
      const V3 ea = x[(k + 1) % 3] - x[k], eb = x[(k + 2) % 3] - x[k];
      const Scalar cot = ea.dot(eb) / (2 * area);  // cot of the angle at k
      const Scalar w = cot / 2;
      tl.emplace_back(a, b, -w);
      tl.emplace_back(b, a, -w);
      tl.emplace_back(a, a, w);
      tl.emplace_back(b, b, w);
      tw.emplace_back(id[k], id[k], area);
      tw.emplace_back(a, b, area / 2);
      tw.emplace_back(b, a, area / 2);
    }
  }
  W.resize(nv, nv);
  L.resize(nv, nv);
  W.setFromTriplets(tw.begin(), tw.end());
  L.setFromTriplets(tl.begin(), tl.end());
}

/// The 1D matrices of eq. 3.12 along a polyline with vertex parameters `t` (strictly
/// increasing): `W_aa = Σ` lengths of the edges at `a`, `W_ab = ½ |e|`, `L_ab = −1/|e|`.
/// \param t `#N` increasing positions along the line
/// \throws loft::InvalidInput if `t` is not strictly increasing
template <class Scalar>
void line_energy_matrices(const std::vector<Scalar>& t, Eigen::SparseMatrix<Scalar>& W,
                          Eigen::SparseMatrix<Scalar>& L) {
  const int n = int(t.size());
  std::vector<Eigen::Triplet<Scalar>> tw, tl;
  for (int k = 0; k + 1 < n; ++k) {
    const Scalar len = t[std::size_t(k + 1)] - t[std::size_t(k)];
    if (!(len > 0))
      throw InvalidInput("loft::line_energy_matrices",
                         "positions are not strictly increasing at " + std::to_string(k));
    tw.emplace_back(k, k, len);
    tw.emplace_back(k + 1, k + 1, len);
    tw.emplace_back(k, k + 1, len / 2);
    tw.emplace_back(k + 1, k, len / 2);
    tl.emplace_back(k, k, 1 / len);
    tl.emplace_back(k + 1, k + 1, 1 / len);
    tl.emplace_back(k, k + 1, -1 / len);
    tl.emplace_back(k + 1, k, -1 / len);
  }
  W.resize(n, n);
  L.resize(n, n);
  W.setFromTriplets(tw.begin(), tw.end());
  L.setFromTriplets(tl.begin(), tl.end());
}

/// The full energy matrix \f$ M = \lambda W \otimes I_m + L \otimes H_m \f$ of eq. 3.3–3.4,
/// vertex-major (`(#V m) × (#V m)`).
/// \param W,L from `plane_energy_matrices` (or `line_energy_matrices`)
/// \param m the number of labels present, `|R|`
/// \param lambda the weight λ of the magnitude term (>= 0)
/// \throws loft::InvalidInput on `m < 1`, `lambda < 0` or mismatched sizes
template <class Scalar>
Eigen::SparseMatrix<Scalar> deformation_energy_matrix(const Eigen::SparseMatrix<Scalar>& W,
                                                      const Eigen::SparseMatrix<Scalar>& L, int m,
                                                      Scalar lambda) {
  if (m < 1) throw InvalidInput("loft::deformation_energy_matrix", "m must be >= 1");
  if (!(lambda >= 0)) throw InvalidInput("loft::deformation_energy_matrix", "lambda must be >= 0");
  if (W.rows() != L.rows() || W.cols() != L.cols())
    throw InvalidInput("loft::deformation_energy_matrix", "W and L have different sizes");
  std::vector<Eigen::Triplet<Scalar>> tr;
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::SparseMatrix<Scalar>& S = pass == 0 ? W : L;
    for (int c = 0; c < S.outerSize(); ++c)
      for (typename Eigen::SparseMatrix<Scalar>::InnerIterator it(S, c); it; ++it)
        for (int i = 0; i < m; ++i)
          for (int j = 0; j < m; ++j) {
            const Scalar h =
                pass == 0 ? (i == j ? lambda : Scalar(0)) : (i == j ? Scalar(m - 1) : Scalar(-1));
            if (h != 0)
              tr.emplace_back(int(it.row()) * m + i, int(it.col()) * m + j, h * it.value());
          }
  }
  Eigen::SparseMatrix<Scalar> M(W.rows() * m, W.cols() * m);
  M.setFromTriplets(tr.begin(), tr.end());
  return M;
}

}  // namespace loft

#endif  // LOFT_REPAIR_DEFORMATION_ENERGY_HPP
