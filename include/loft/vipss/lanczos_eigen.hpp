/// \file
/// \brief `loft::LanczosEigen`: the default *eigen policy* of `loft::Vipss` — the smallest
/// eigenvector of every \f$H(\lambda_0+\lambda_i)\f$ (section 4.4.1) by thick-restart Lanczos on
/// \f$H^{-1}\f$, all offsets in lockstep so that each step is one block product.
#ifndef LOFT_VIPSS_LANCZOS_EIGEN_HPP
#define LOFT_VIPSS_LANCZOS_EIGEN_HPP

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "loft/core/info.hpp"
#include "loft/vipss/vipss_params.hpp"

namespace loft {

/// Smallest eigenvectors by Lanczos iteration on the inverses \f$S_j=H_j^{-1}\f$ (whose
/// *largest* eigenvalue is \f$1/\lambda_{\min}(H_j)\f$): the shift-invert method with shift 0,
/// without any factorisation of \f$H_j\f$ and without forming it.
///
/// **Eigen policy concept** (what `loft::Vipss` asks of its `EigenPolicy`):
///
/// `Info compute(const Family& family, Eigen::Ref<Matrix> V, const VipssParams<Scalar>& params)`
/// fills column `j` of the `N × family.count()` matrix `V` with a unit eigenvector of the
/// smallest eigenvalue of the PSD matrix \f$H_j\f$, where `Family` provides
///
/// | member | meaning |
/// | --- | --- |
/// | `Eigen::Index count() const` | number of matrices \f$H_j\f$ (one per offset) |
/// | `Eigen::Index rows() const` | their order `N = Dim·n` |
/// | `void apply_inverse(const Eigen::Ref<const Matrix>& X, Eigen::Ref<Matrix> Y) const` | `Y.col(j)` \f$=H_j^{-1}\f$`X.col(j)` for `N × count()` `X` (cheap: one block product) |
/// | `Matrix dense(Eigen::Index j) const` | \f$H_j\f$ as a dense matrix (\f$O(N^3)\f$, for reference policies) |
///
/// Return `Success`, or `NoConvergence` (the vectors are then the best approximations found).
/// Models: this class and `loft::DenseEigen` (the reference).
template <class Scalar_ = double>
class LanczosEigen {
 public:
  using Scalar = Scalar_;                                                ///< floating-point type
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector

  /// \param basis maximum Krylov basis size before a thick restart
  /// \param keep Ritz vectors kept at a restart
  explicit LanczosEigen(int basis = 40, int keep = 10) : m_basis(basis), m_keep(keep) {}

  /// Operator applications (block products) of the last `compute`.
  int iterations() const noexcept { return m_iterations; }

  /// See the eigen policy concept above.
  template <class Family>
  Info compute(const Family& family, Eigen::Ref<Matrix> V, const VipssParams<Scalar>& params) {
    using Index = Eigen::Index;
    const Index N = family.rows(), J = family.count();
    const Index m = std::max<Index>(2, std::min<Index>(m_basis, N));
    const Index p = std::max<Index>(1, std::min<Index>(m_keep, m - 1));
    struct State {
      Matrix basis;  // N × (m+1)
      Matrix T;      // (m+1) × (m+1) projected matrix
      Index size = 0;
      bool done = false;
      Vector best;
    };
    std::vector<State> st(static_cast<std::size_t>(J));
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    Vector start(N);
    for (Index i = 0; i < N; ++i) start(i) = Scalar(uni(rng));
    start.normalize();
    for (auto& s : st) {
      s.basis.resize(N, m + 1);
      s.T.setZero(m + 1, m + 1);
      s.basis.col(0) = start;
      s.best = start;
    }
    Matrix X(N, J), Y(N, J);
    m_iterations = 0;
    Index remaining = J;
    while (remaining > 0 && m_iterations < params.eigen_max_iterations) {
      for (Index j = 0; j < J; ++j) {
        auto& s = st[static_cast<std::size_t>(j)];
        X.col(j) = s.done ? s.best : Vector(s.basis.col(s.size));
      }
      family.apply_inverse(X, Y);
      ++m_iterations;
      for (Index j = 0; j < J; ++j) {
        auto& s = st[static_cast<std::size_t>(j)];
        if (s.done) continue;
        const Index c = s.size;  // the column just applied
        Vector w = Y.col(j);
        auto Vb = s.basis.leftCols(c + 1);
        Vector h = Vb.transpose() * w;
        w.noalias() -= Vb * h;
        const Vector h2 = Vb.transpose() * w;  // re-orthogonalise
        w.noalias() -= Vb * h2;
        h += h2;
        s.T.col(c).head(c + 1) = h;
        s.T.row(c).head(c + 1) = h.transpose();
        const Scalar beta = w.norm();
        // Ritz pairs of the projected matrix.
        Eigen::SelfAdjointEigenSolver<Matrix> es(s.T.topLeftCorner(c + 1, c + 1));
        const Index top = c;  // eigenvalues ascending: the largest is last
        const Scalar theta = es.eigenvalues()(top);
        const Scalar resid = beta * std::abs(es.eigenvectors()(c, top));
        s.best = (Vb * es.eigenvectors().col(top)).normalized();
        const bool invariant = !(beta > Scalar(1e-14) * std::max(std::abs(theta), Scalar(1e-300)));
        if (invariant || resid <= params.eigen_tolerance * std::abs(theta) || c + 1 >= N) {
          s.done = true;
          --remaining;
          continue;
        }
        if (c + 1 < m) {
          s.basis.col(c + 1) = w / beta;
          s.size = c + 1;
        } else {
          // Thick restart: keep the p largest Ritz vectors and the residual direction.
          const Index k = std::min<Index>(p, c + 1);
          Matrix Yk = es.eigenvectors().rightCols(k);
          Matrix kept = Vb * Yk;
          s.basis.leftCols(k) = kept;
          s.basis.col(k) = w / beta;
          s.T.setZero();
          for (Index i = 0; i < k; ++i) {
            s.T(i, i) = es.eigenvalues()(c + 1 - k + i);
            s.T(k, i) = s.T(i, k) = beta * Yk(c, i);
          }
          s.size = k;
        }
      }
    }
    for (Index j = 0; j < J; ++j) V.col(j) = st[static_cast<std::size_t>(j)].best;
    return remaining == 0 ? Info::Success : Info::NoConvergence;
  }

 private:
  int m_basis = 40;
  int m_keep = 10;
  int m_iterations = 0;
};

/// The reference eigen policy: forms every \f$H_j\f$ (`family.dense(j)`) and runs Eigen's full
/// `SelfAdjointEigenSolver` — \f$O(N^3)\f$ per offset, what the published program does. For tests.
template <class Scalar_ = double>
class DenseEigen {
 public:
  using Scalar = Scalar_;                                                ///< floating-point type
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  /// See the eigen policy concept (`loft::LanczosEigen`).
  template <class Family>
  Info compute(const Family& family, Eigen::Ref<Matrix> V, const VipssParams<Scalar>&) {
    for (Eigen::Index j = 0; j < family.count(); ++j) {
      const Matrix H = family.dense(j);
      Eigen::SelfAdjointEigenSolver<Matrix> es(H);
      if (es.info() != Eigen::Success) return Info::NumericalIssue;
      V.col(j) = es.eigenvectors().col(0);
    }
    return Info::Success;
  }
};

}  // namespace loft

#endif  // LOFT_VIPSS_LANCZOS_EIGEN_HPP
