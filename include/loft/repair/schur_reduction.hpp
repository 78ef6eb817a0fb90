/// \file
/// \brief `loft::SchurReduction`: the energy of eq. 3.3 reduced to a subset of the vertices by
/// the Schur complement (dissertation eqs. 3.7–3.8), with sparse Cholesky factorisations.
#ifndef LOFT_REPAIR_SCHUR_REDUCTION_HPP
#define LOFT_REPAIR_SCHUR_REDUCTION_HPP

#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"

namespace loft {

/// Reduces \f$ M = \lambda W \otimes I_m + L \otimes H_m \f$ (deformation_energy.hpp) to the
/// kept vertices `K`: \f$ N = C - B^T A^{-1} B \f$ (eq. 3.7–3.8, the Schur complement of the
/// block of the other vertices `U`), so that \f$ \min_{g_U} g^T M g = g_K^T N g_K \f$.
///
/// Since \f$ H_m = m P_1 \f$ with the projectors \f$ P_0 = 1 1^T/m \f$, \f$ P_1 = I - P_0 \f$,
/// \f$ M = K_0 \otimes P_0 + K_1 \otimes P_1 \f$ with \f$ K_0 = \lambda W \f$ and
/// \f$ K_1 = \lambda W + m L \f$, and the reduction only needs the two scalar Schur complements:
/// \f$ N = S(K_0) \otimes P_0 + S(K_1) \otimes P_1 \f$. Each uses one sparse `SimplicialLDLT`
/// of a `|U| × |U|` block; no dense inverse of the plane is formed.
template <class Scalar = double>
class SchurReduction {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Sparse = Eigen::SparseMatrix<Scalar>;                            ///< sparse matrix

  SchurReduction() = default;

 private:
  using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

 public:
  /// \param W,L `#V × #V` matrices of eq. 3.4 (`plane_energy_matrices`)
  /// \param m number of labels `|R|` (>= 1)
  /// \param lambda λ (> 0, so that the blocks are positive definite)
  /// \param kept indices of the kept vertices `K` (distinct, in range)
  /// \return `*this`
  /// \throws loft::InvalidInput on bad arguments; loft::NumericalError if a factorisation fails
  SchurReduction& compute(const Sparse& W, const Sparse& L, int m, Scalar lambda,
                          const std::vector<int>& kept) {
    const std::string where = "loft::SchurReduction::compute";
    m_info = Info::NotComputed;
    if (m < 1) throw InvalidInput(where, "m must be >= 1");
    if (!(lambda > 0)) throw InvalidInput(where, "lambda must be > 0");
    const int nv = int(W.rows());
    if (W.cols() != nv || L.rows() != nv || L.cols() != nv)
      throw InvalidInput(where, "W and L must be square of the same size");
    m_m = m;
    m_nv = nv;
    m_kept = kept;
    m_pos.assign(std::size_t(nv), -1);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const int v = kept[k];
      if (v < 0 || v >= nv)
        throw InvalidInput(where, "kept vertex " + std::to_string(v) + " out of range");
      if (m_pos[std::size_t(v)] != -1)
        throw InvalidInput(where, "kept vertex " + std::to_string(v) + " repeated");
      m_pos[std::size_t(v)] = -2 - int(k);
    }
    m_free.clear();
    for (int v = 0; v < nv; ++v)
      if (m_pos[std::size_t(v)] == -1) {
        m_pos[std::size_t(v)] = int(m_free.size());
        m_free.push_back(v);
      }
    const Sparse K0 = lambda * W;
    const Sparse K1 = lambda * W + Scalar(m) * L;
    for (int c = 0; c < 2; ++c) reduce(c == 0 ? K0 : K1, c, where);
    m_info = Info::Success;
    return *this;
  }

  /// `Info::Success` after `compute`.
  Info info() const { return m_info; }
  /// The kept vertices `K` in the order of `reduced()`.
  const std::vector<int>& kept() const { return m_kept; }
  /// Number of labels `m`.
  int labels() const { return m_m; }
  /// The scalar Schur complement \f$ S(K_c) \f$ (`|K| × |K|`), `c = 0` (mean) or `1`.
  const Matrix& scalar_complement(int c) const {
    check_computed();
    return m_S[c];
  }

  /// The reduced matrix `N` (`(|K| m) × (|K| m)`, kept-vertex-major: row `k * m + i`).
  Matrix reduced() const {
    check_computed();
    const int nk = int(m_kept.size()), m = m_m;
    Matrix P0 = Matrix::Constant(m, m, Scalar(1) / Scalar(m));
    Matrix P1 = Matrix::Identity(m, m) - P0;
    Matrix N(nk * m, nk * m);
    for (int a = 0; a < nk; ++a)
      for (int b = 0; b < nk; ++b)
        N.block(a * m, b * m, m, m) = m_S[0](a, b) * P0 + m_S[1](a, b) * P1;
    return N;
  }

  /// The inverse of `reduced()`, \f$ N^{-1} = S(K_0)^{-1} \otimes P_0 + S(K_1)^{-1} \otimes P_1
  /// \f$, computed from the two scalar complements (better conditioned than inverting `N`). \throws
  /// loft::NumericalError if a complement is not positive definite
  Matrix reduced_inverse() const {
    check_computed();
    const int nk = int(m_kept.size()), m = m_m;
    Matrix Si[2];
    for (int c = 0; c < 2; ++c) {
      Eigen::LDLT<Matrix> ldlt(m_S[c]);
      if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0))
        throw NumericalError("loft::SchurReduction::reduced_inverse",
                             "a Schur complement is not positive definite");
      Si[c] = ldlt.solve(Matrix::Identity(nk, nk));
    }
    const Matrix P0 = Matrix::Constant(m, m, Scalar(1) / Scalar(m));
    const Matrix P1 = Matrix::Identity(m, m) - P0;
    Matrix N(nk * m, nk * m);
    for (int a = 0; a < nk; ++a)
      for (int b = 0; b < nk; ++b)
        N.block(a * m, b * m, m, m) = Si[0](a, b) * P0 + Si[1](a, b) * P1;
    return N;
  }

  /// The minimiser of the energy with values `gK` on the kept vertices.
  /// \param gK `|K| × m` values at the kept vertices
  /// \return `#V × m` values at all vertices (equal to `gK` on `K`)
  /// \throws loft::InvalidInput on a wrong shape
  Matrix extend(const Matrix& gK) const {
    check_computed();
    const int nk = int(m_kept.size()), m = m_m;
    if (gK.rows() != nk || gK.cols() != m)
      throw InvalidInput("loft::SchurReduction::extend", "gK must be |K| x m");
    const Matrix P0 = Matrix::Constant(m, m, Scalar(1) / Scalar(m));
    const Matrix P1 = Matrix::Identity(m, m) - P0;
    Matrix out(m_nv, m);
    for (int k = 0; k < nk; ++k) out.row(m_kept[std::size_t(k)]) = gK.row(k);
    if (m_free.empty()) return out;
    Matrix gU = Matrix::Zero(Eigen::Index(m_free.size()), m);
    for (int c = 0; c < 2; ++c) {
      const Matrix part = gK * (c == 0 ? P0 : P1);
      const Matrix rhs = m_B[c] * part;
      gU -= m_ldlt[c].solve(rhs);
    }
    for (std::size_t u = 0; u < m_free.size(); ++u) out.row(m_free[u]) = gU.row(Eigen::Index(u));
    return out;
  }

 private:
  void check_computed() const {
    if (m_info != Info::Success) throw LogicError("loft::SchurReduction", "compute() has not run");
  }
  void reduce(const Sparse& K, int c, const std::string& where) {
    const int nk = int(m_kept.size()), nu = int(m_free.size());
    std::vector<Eigen::Triplet<Scalar>> ta, tb;
    m_S[c] = Matrix::Zero(nk, nk);
    for (int col = 0; col < K.outerSize(); ++col)
      for (typename Sparse::InnerIterator it(K, col); it; ++it) {
        const int pr = m_pos[std::size_t(it.row())], pc = m_pos[std::size_t(it.col())];
        if (pr >= 0 && pc >= 0)
          ta.emplace_back(pr, pc, it.value());
        else if (pr >= 0 && pc < 0)
          tb.emplace_back(pr, -2 - pc, it.value());
        else if (pr < 0 && pc < 0)
          m_S[c](-2 - pr, -2 - pc) += it.value();
      }
    Sparse A(nu, nu);
    A.setFromTriplets(ta.begin(), ta.end());
    m_B[c].resize(nu, nk);
    m_B[c].setFromTriplets(tb.begin(), tb.end());
    if (nu == 0) return;
    m_ldlt[c].compute(A);
    if (m_ldlt[c].info() != Eigen::Success)
      throw NumericalError(where, "sparse Cholesky factorisation failed");
    if (nk > 0) {
      // X = A^{-1} B = P^T L^{-T} D^{-1} L^{-1} P B with the factors of the LDLT, solved for
      // all |K| columns at once on a row-major panel (each step is a vector operation over the
      // columns; rows still zero in the forward pass are skipped), then S -= B^T X.
      RowMatrix& Y = m_work;
      Y.setZero(nu, nk);
      const auto& perm = m_ldlt[c].permutationP().indices();
      std::vector<char> live(std::size_t(nu), 0);
      for (int k = 0; k < nk; ++k)
        for (typename Sparse::InnerIterator it(m_B[c], k); it; ++it) {
          const int r = perm(it.row());
          Y(r, k) = it.value();
          live[std::size_t(r)] = 1;
        }
      const Sparse& Lm = m_ldlt[c].matrixL().nestedExpression();
      for (int j = 0; j < nu; ++j) {
        if (!live[std::size_t(j)]) continue;
        for (typename Sparse::InnerIterator it(Lm, j); it; ++it)
          if (it.row() > j) {
            Y.row(it.row()) -= it.value() * Y.row(j);
            live[std::size_t(it.row())] = 1;
          }
      }
      const auto& D = m_ldlt[c].vectorD();
      for (int j = 0; j < nu; ++j) Y.row(j) *= Scalar(1) / D(j);
      for (int j = nu - 1; j >= 0; --j)
        for (typename Sparse::InnerIterator it(Lm, j); it; ++it)
          if (it.row() > j) Y.row(j) -= it.value() * Y.row(it.row());
      for (int k = 0; k < nk; ++k)
        for (typename Sparse::InnerIterator it(m_B[c], k); it; ++it)
          m_S[c].row(k) -= it.value() * Y.row(perm(it.row()));
      Y.resize(0, 0);
    }
    m_S[c] = (m_S[c] + m_S[c].transpose()).eval() / 2;
  }

  Info m_info = Info::NotComputed;
  int m_m = 0, m_nv = 0;
  std::vector<int> m_kept, m_free, m_pos;
  Matrix m_S[2];
  Sparse m_B[2];
  Eigen::SimplicialLDLT<Sparse> m_ldlt[2];
  RowMatrix m_work;  // the |U| x |K| panel of the solves (released after each use)
};

}  // namespace loft

#endif  // LOFT_REPAIR_SCHUR_REDUCTION_HPP
