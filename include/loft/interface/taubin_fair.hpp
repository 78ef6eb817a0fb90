/// \file
/// \brief `loft::taubin_fair`: non-shrinking Taubin fairing of a PL interface set that keeps each
/// point on its primal edge, face or cell (dissertation 3.3.1, after Taubin 1995).
#ifndef LOFT_INTERFACE_TAUBIN_FAIR_HPP
#define LOFT_INTERFACE_TAUBIN_FAIR_HPP

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/interface/pl_interface.hpp"

namespace loft {

/// Parameters of `loft::taubin_fair`.
struct FairingParams {
  int iterations = 10;        ///< number of (lambda, mu) double steps, >= 0
  double lambda = 0.5;        ///< shrinking step, in (0, 1]
  double mu = -0.53;          ///< inflating step, < -lambda (Taubin's non-shrinking condition)
  bool fix_boundary = false;  ///< keep points on the boundary of the interface set fixed
  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    const std::string w = "loft::FairingParams::";
    if (iterations < 0) throw InvalidInput(w + "iterations", "must be >= 0");
    if (!(lambda > 0 && lambda <= 1)) throw InvalidInput(w + "lambda", "must lie in (0, 1]");
    if (!(mu < -lambda)) throw InvalidInput(w + "mu", "must be < -lambda");
  }
};

/// The former name of `loft::FairingParams` (docs/concepts.md, section 2), kept for one release.
using FairingOptions [[deprecated("renamed loft::FairingParams")]] = FairingParams;

namespace detail {
/// Moves `x` (size dim) to the point of the simplex `P` (rows = dimension + 1 vertices) given by
/// the least-squares barycentric coordinates of `x`, clamped to be >= 0 and renormalised.
template <class Scalar>
void clamp_to_simplex(Scalar* x, const Scalar* P, int m, int dim) {
  // Affine coordinates lambda_1..lambda_m of x relative to P_0, by the normal equations.
  Eigen::Matrix<Scalar, 3, 3> G = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Eigen::Matrix<Scalar, 3, 1> r = Eigen::Matrix<Scalar, 3, 1>::Zero();
  for (int a = 0; a < m; ++a) {
    for (int bb = 0; bb < m; ++bb) {
      Scalar s = 0;
      for (int d = 0; d < dim; ++d)
        s += (P[(a + 1) * dim + d] - P[d]) * (P[(bb + 1) * dim + d] - P[d]);
      G(a, bb) = s;
    }
    Scalar s = 0;
    for (int d = 0; d < dim; ++d) s += (P[(a + 1) * dim + d] - P[d]) * (x[d] - P[d]);
    r(a) = s;
  }
  Eigen::Matrix<Scalar, 3, 1> lam = G.ldlt().solve(r);
  Scalar w[4];
  Scalar sum = 0;
  w[0] = 1;
  for (int a = 0; a < m; ++a) {
    w[a + 1] = lam(a);
    w[0] -= lam(a);
  }
  for (int a = 0; a <= m; ++a) {
    w[a] = std::max(Scalar(0), w[a]);
    sum += w[a];
  }
  if (!(sum > 0)) {
    for (int a = 0; a <= m; ++a) w[a] = Scalar(1);
    sum = Scalar(m + 1);
  }
  for (int d = 0; d < dim; ++d) {
    Scalar s = 0;
    for (int a = 0; a <= m; ++a) s += w[a] * P[a * dim + d];
    x[d] = s / sum;
  }
}
}  // namespace detail

/// Fairs a PL interface set in place with Taubin's non-shrinking (lambda | mu) smoothing of the
/// uniform graph Laplacian of its cells, then puts each point back on its primal simplex (the
/// edge, face or cell recorded in `iface.primal`), so that the fairing never changes which
/// side of the primal vertices a point lies on (dissertation 3.3.1).
///
/// \param mesh the primal mesh `iface` was extracted from
/// \param iface the interface set (`vertices` are updated; topology is unchanged)
/// \param opts fairing parameters
/// \throws loft::InvalidInput if `opts` is invalid or `iface` does not match `mesh`
template <class Mesh, class Scalar, int Dim, int K>
void taubin_fair(const Mesh& mesh, PLInterface<Scalar, Dim, K>& iface,
                 const FairingParams& opts = {}) {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  const char* where = "loft::taubin_fair";
  opts.check();
  const int n = static_cast<int>(iface.vertices.rows());
  const int dim = static_cast<int>(iface.vertices.cols());
  if (static_cast<int>(iface.primal.size()) != n)
    throw InvalidInput(where, "iface.primal has " + std::to_string(iface.primal.size()) +
                                  " records for " + std::to_string(n) + " vertices");
  if (n > 0 && dim != T::ambient_dimension(mesh))
    throw InvalidInput(where, "interface and mesh differ in ambient dimension");
  const long long nv = static_cast<long long>(T::num_vertices(mesh));
  for (int q = 0; q < n; ++q) {
    const PrimalSimplex& p = iface.primal[static_cast<std::size_t>(q)];
    if (p.dimension < 1 || p.dimension > 3)
      throw InvalidInput(where, "primal record " + std::to_string(q) + " has dimension " +
                                    std::to_string(p.dimension));
    for (int a = 0; a <= p.dimension; ++a)
      if (p.vertices[a] < 0 || p.vertices[a] >= nv)
        throw InvalidInput(
            where, "primal record " + std::to_string(q) + " refers to a vertex outside the mesh");
  }
  // Undirected adjacency of the interface graph (edges of the cells).
  std::vector<std::vector<int>> nb(static_cast<std::size_t>(n));
  auto add = [&](int a, int b) {
    if (a < 0 || b < 0 || a >= n || b >= n)
      throw InvalidInput(where, "a cell refers to a vertex outside the interface");
    auto& na = nb[static_cast<std::size_t>(a)];
    if (std::find(na.begin(), na.end(), b) == na.end()) {
      na.push_back(b);
      nb[static_cast<std::size_t>(b)].push_back(a);
    }
  };
  for (Eigen::Index c = 0; c < iface.cells.rows(); ++c)
    for (int k = 0; k < K; ++k) add(iface.cells(c, k), iface.cells(c, (k + 1) % K));
  std::vector<char> fixed(static_cast<std::size_t>(n), 0);
  if (opts.fix_boundary) {
    if (K == 2) {
      for (int q = 0; q < n; ++q) fixed[q] = nb[q].size() == 1;
    } else {
      std::vector<std::pair<int, int>> es;
      for (Eigen::Index c = 0; c < iface.cells.rows(); ++c)
        for (int k = 0; k < K; ++k) {
          int a = iface.cells(c, k), b = iface.cells(c, (k + 1) % K);
          if (a > b) std::swap(a, b);
          es.emplace_back(a, b);
        }
      std::sort(es.begin(), es.end());
      for (std::size_t i = 0; i < es.size();) {
        std::size_t j = i;
        while (j < es.size() && es[j] == es[i]) ++j;
        if (j - i == 1) fixed[es[i].first] = fixed[es[i].second] = 1;
        i = j;
      }
    }
  }
  std::vector<Scalar> P(static_cast<std::size_t>(4 * dim));
  Eigen::Matrix<Scalar, Eigen::Dynamic, Dim> X = iface.vertices, Y(n, dim);
  auto step = [&](double factor) {
    for (int q = 0; q < n; ++q) {
      const auto& nq = nb[static_cast<std::size_t>(q)];
      if (fixed[q] || nq.empty()) {
        Y.row(q) = X.row(q);
        continue;
      }
      for (int d = 0; d < dim; ++d) {
        Scalar mean = 0;
        for (int o : nq) mean += X(o, d);
        mean /= Scalar(nq.size());
        Y(q, d) = X(q, d) + Scalar(factor) * (mean - X(q, d));
      }
      const PrimalSimplex& p = iface.primal[static_cast<std::size_t>(q)];
      for (int a = 0; a <= p.dimension; ++a)
        for (int d = 0; d < dim; ++d)
          P[static_cast<std::size_t>(a * dim + d)] =
              static_cast<Scalar>(T::coordinate(mesh, p.vertices[a], d));
      Eigen::Matrix<Scalar, Dim, 1> xv(dim);
      for (int d = 0; d < dim; ++d) xv(d) = Y(q, d);
      detail::clamp_to_simplex(xv.data(), P.data(), p.dimension, dim);
      Y.row(q) = xv.transpose();
    }
    X.swap(Y);
  };
  for (int it = 0; it < opts.iterations; ++it) {
    step(opts.lambda);
    step(opts.mu);
  }
  iface.vertices = X;
}

}  // namespace loft

#endif  // LOFT_INTERFACE_TAUBIN_FAIR_HPP
