/// \file
/// \brief `loft::initial_labels`: initial labels of the intersection vertices (dissertation
/// 3.4.1, eqs. 3.11–3.14).
#ifndef LOFT_REPAIR_INITIAL_LABELS_HPP
#define LOFT_REPAIR_INITIAL_LABELS_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include "loft/core/error.hpp"
#include "loft/repair/deformation_energy.hpp"
#include "loft/repair/discretize_planes.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/qp_backend.hpp"
#include "loft/repair/qp/qp_problem.hpp"

namespace loft {

namespace detail {
/// argmax over `allowed` of `score(i)`, lowest label on ties; -1 if `allowed` is empty.
template <class Fn>
int argmax_label(const std::vector<int>& allowed, Fn score) {
  int best = -1;
  double bs = -std::numeric_limits<double>::infinity();
  for (int i : allowed) {
    const double s = double(score(i));
    if (best < 0 || s > bs) {
      best = i;
      bs = s;
    }
  }
  return best;
}
}  // namespace detail

/// Labels allowed at each shared vertex: `R_v`, the labels present (finite) on every plane
/// holding it.
/// \param disc the discretisation
/// \param F per plane `#V × n` vector functions (`−∞` for absent labels)
template <class Scalar>
std::vector<std::vector<int>> allowed_labels(
    const Discretization<Scalar>& disc,
    const std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& F) {
  std::vector<std::vector<int>> out(disc.holders.size());
  for (std::size_t g = 0; g < disc.holders.size(); ++g) {
    if (disc.holders[g].empty()) continue;
    const int n = int(F[std::size_t(disc.holders[g][0].first)].cols());
    for (int i = 0; i < n; ++i) {
      bool ok = true;
      for (const auto& h : disc.holders[g])
        ok = ok && std::isfinite(double(F[std::size_t(h.first)](h.second, i)));
      if (ok) out[g].push_back(i);
    }
  }
  return out;
}

/// Initial labels of all shared vertices (dissertation 3.4.1).
///
/// Junctions (vertices on two or more intersection lines) get the label of the averaged vector
/// (eq. 3.11). Along every line `l` and for each of its planes `p`, the 1D QP of eqs. 3.12–3.13
/// finds the smallest change `h_{p,l}` (energy of eq. 3.4 on the line: edge lengths for the
/// areas, `1/|e|` for the cotangent weights) that gives the junctions of `l` their label; the other
/// vertices of `l` then take the label of the averaged `f + h` (eq. 3.14). The 1D QPs are solved
/// in their dual (one unknown per junction constraint) with a default-constructed `QpBackend`.
///
/// \param disc the discretisation
/// \param F per plane `#V × n` vector functions (`−∞` for absent labels)
/// \param lambda λ (> 0)
/// \param epsilon the margin ε of eq. 3.13
/// \return `#I` labels (-1 where no label is present on all planes of the vertex)
/// \throws loft::InvalidInput on `lambda <= 0`; loft::NumericalError if a 1D QP fails
template <class Scalar, class QpBackend = ActiveSetQp<Scalar>>
std::vector<int> initial_labels(
    const Discretization<Scalar>& disc,
    const std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& F, Scalar lambda,
    Scalar epsilon) {
  LOFT_ASSERT_QP_BACKEND(QpBackend);
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  if (!(lambda > 0)) throw InvalidInput("loft::initial_labels", "lambda must be > 0");
  const int nI = int(disc.holders.size());
  const auto allowed = allowed_labels(disc, F);
  std::vector<int> labels(std::size_t(nI), -1);
  auto avg_label = [&](int g) {
    return detail::argmax_label(allowed[std::size_t(g)], [&](int i) {
      Scalar s = 0;
      for (const auto& h : disc.holders[std::size_t(g)]) s += F[std::size_t(h.first)](h.second, i);
      return s / Scalar(disc.holders[std::size_t(g)].size());
    });
  };
  for (int g = 0; g < nI; ++g)
    if (disc.point_lines[std::size_t(g)].size() >= 2) labels[std::size_t(g)] = avg_label(g);
  for (const auto& line : disc.lines) {
    const int planes[2] = {line.plane_a, line.plane_b};
    // sum over the line's planes of f + h at each point
    std::vector<std::vector<Scalar>> acc(line.points.size());
    std::vector<int> count(line.points.size(), 0);
    const int n = F.empty() ? 0 : int(F[0].cols());
    for (auto& a : acc) a.assign(std::size_t(n), Scalar(0));
    for (int pi = 0; pi < 2; ++pi) {
      const int p = planes[pi];
      const auto& Fp = F[std::size_t(p)];
      std::vector<int> R;
      for (int i = 0; i < n; ++i) {
        bool ok = false;
        for (Eigen::Index v = 0; v < Fp.rows() && !ok; ++v) ok = std::isfinite(double(Fp(v, i)));
        if (ok) R.push_back(i);
      }
      const int m = int(R.size());
      // points of the line held by p, with their mesh vertex
      std::vector<int> idx, vert;
      std::vector<Scalar> t;
      for (std::size_t k = 0; k < line.points.size(); ++k) {
        const int g = line.points[k];
        int mv = -1;
        for (const auto& h : disc.holders[std::size_t(g)])
          if (h.first == p) mv = h.second;
        if (mv < 0) continue;
        const Scalar tk = (disc.points.row(g) - disc.points.row(line.points[0])).norm();
        if (!t.empty() && !(tk > t.back())) continue;
        idx.push_back(int(k));
        vert.push_back(mv);
        t.push_back(tk);
      }
      const int N = int(idx.size());
      if (N == 0 || m == 0) continue;
      Matrix h = Matrix::Zero(N, m);
      // junction constraints
      std::vector<std::array<int, 3>> rows;  // (point, label-local, local L)
      std::vector<Scalar> rhs;
      for (int k = 0; k < N; ++k) {
        const int g = line.points[std::size_t(idx[std::size_t(k)])];
        const int L = labels[std::size_t(g)];
        if (disc.point_lines[std::size_t(g)].size() < 2 || L < 0) continue;
        const int lL = int(std::find(R.begin(), R.end(), L) - R.begin());
        if (lL >= m) continue;
        for (int i = 0; i < m; ++i) {
          if (i == lL) continue;
          rows.push_back({k, i, lL});
          rhs.push_back(Fp(vert[std::size_t(k)], R[std::size_t(i)]) - Fp(vert[std::size_t(k)], L) +
                        epsilon);
        }
      }
      if (!rows.empty()) {
        Eigen::SparseMatrix<Scalar> W, Lm;
        line_energy_matrices(t, W, Lm);
        const auto M = deformation_energy_matrix(W, Lm, m, lambda);
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<Scalar>> ldlt(M);
        if (ldlt.info() != Eigen::Success)
          throw NumericalError("loft::initial_labels", "factorisation of a line energy failed");
        const int nc = int(rows.size());
        Matrix At = Matrix::Zero(N * m, nc);
        for (int r = 0; r < nc; ++r) {
          At(rows[std::size_t(r)][0] * m + rows[std::size_t(r)][2], r) = 1;
          At(rows[std::size_t(r)][0] * m + rows[std::size_t(r)][1], r) = -1;
        }
        const Matrix MinvAt = ldlt.solve(At);
        QpProblem<Scalar> dual;
        dual.H = (At.transpose() * MinvAt) / 2;
        dual.H = ((dual.H + dual.H.transpose()) / 2).eval();
        dual.g = -Eigen::Map<const Vector>(rhs.data(), nc);
        dual.A = Matrix::Identity(nc, nc);
        dual.b = Vector::Zero(nc);
        Vector mu = Vector::Zero(nc);
        QpBackend backend;
        const Info st = backend.solve(dual, mu);
        if (st != Info::Success)
          throw NumericalError("loft::initial_labels",
                               std::string("a 1D QP (eq. 3.12) failed: ") + to_string(st), st);
        const Vector hf = MinvAt * mu / 2;
        for (int k = 0; k < N; ++k)
          for (int i = 0; i < m; ++i) h(k, i) = hf(k * m + i);
      }
      for (int k = 0; k < N; ++k) {
        const std::size_t a = std::size_t(idx[std::size_t(k)]);
        for (int i = 0; i < n; ++i) acc[a][std::size_t(i)] += Fp(vert[std::size_t(k)], i);
        for (int i = 0; i < m; ++i) acc[a][std::size_t(R[std::size_t(i)])] += h(k, i);
        ++count[a];
      }
    }
    for (std::size_t k = 0; k < line.points.size(); ++k) {
      const int g = line.points[k];
      if (disc.point_lines[std::size_t(g)].size() >= 2 || count[k] == 0) continue;
      labels[std::size_t(g)] = detail::argmax_label(allowed[std::size_t(g)],
                                                    [&](int i) { return acc[k][std::size_t(i)]; });
    }
  }
  for (int g = 0; g < nI; ++g)
    if (labels[std::size_t(g)] < 0) labels[std::size_t(g)] = avg_label(g);
  return labels;
}

}  // namespace loft

#endif  // LOFT_REPAIR_INITIAL_LABELS_HPP
