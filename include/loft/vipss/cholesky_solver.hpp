/// \file
/// \brief `loft::CholeskySolver`: the default *linear-solver policy* of `loft::Vipss`, a blocked
/// in-place Cholesky factorisation on Eigen whose trailing updates run as parallel products.
#ifndef LOFT_VIPSS_CHOLESKY_SOLVER_HPP
#define LOFT_VIPSS_CHOLESKY_SOLVER_HPP

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/info.hpp"
#include "loft/core/parallel.hpp"

namespace loft {

/// Dense symmetric positive-definite solver: \f$A=LL^T\f$ computed in place.
///
/// **Linear-solver policy concept** (what `loft::Vipss` asks of its `LinearSolver`):
///
/// | member | meaning |
/// | --- | --- |
/// | `using Scalar`, `using Matrix` (`Eigen::Matrix<Scalar, Dynamic, Dynamic>`) | types |
/// | `Info compute(Matrix&& A)` | factor the SPD matrix `A` (only its lower triangle is read); may keep `A`'s storage; `Success` or `NumericalIssue` |
/// | `void solve_in_place(Eigen::Ref<Matrix> B) const` | \f$B\leftarrow A^{-1}B\f$ |
/// | `void solve_lower_in_place(Eigen::Ref<Matrix> B) const` | \f$B\leftarrow L^{-1}B\f$ for a factor with \f$A=LL^T\f$ |
/// | `Eigen::Index rows() const` | the order of `A` |
///
/// Models: this class (Eigen only).
/// A policy object is copied into `loft::Vipss`, and a fresh copy is used per factorisation.
template <class Scalar_ = double>
class CholeskySolver {
 public:
  using Scalar = Scalar_;                                                ///< floating-point type
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix

  /// \param threads threads for the panel solves (0 = all cores); products use Eigen's threads
  /// \param block block size of the factorisation
  explicit CholeskySolver(int threads = 0, Eigen::Index block = 256)
      : m_threads(threads), m_block(std::max<Eigen::Index>(16, block)) {}

  /// Factors `A` (`N × N`, SPD; the lower triangle is read) in place.
  /// \return `Success`, or `NumericalIssue` if `A` is not numerically positive definite
  Info compute(Matrix&& A) {
    m_L = std::move(A);
    m_info = factor(m_L);
    return m_info;
  }
  /// Status of the last `compute`.
  Info info() const noexcept { return m_info; }
  /// The order `N`.
  Eigen::Index rows() const noexcept { return m_L.rows(); }
  /// The factor; only its lower triangle is meaningful.
  const Matrix& factor_matrix() const noexcept { return m_L; }

  /// \f$B\leftarrow A^{-1}B\f$ for `N × m` `B`. Many columns are split over threads; a few
  /// columns (fewer than `16 ×` threads, e.g. the lockstep optimiser starts) go through a
  /// blocked substitution whose panel products are split over the rows of the factor, so that
  /// the factor is read once per solve whatever the thread count (the solve is memory-bound).
  void solve_in_place(Eigen::Ref<Matrix> B) const {
    if (few_columns(B.cols())) {
      forward_blocked(B);
      backward_blocked(B);
      return;
    }
    for_columns(B, [this](Eigen::Ref<Matrix> X) {
      m_L.template triangularView<Eigen::Lower>().solveInPlace(X);
      m_L.template triangularView<Eigen::Lower>().adjoint().solveInPlace(X);
    });
  }
  /// \f$B\leftarrow L^{-1}B\f$ for `N × m` `B` (threads as in `solve_in_place`).
  void solve_lower_in_place(Eigen::Ref<Matrix> B) const {
    if (few_columns(B.cols())) {
      forward_blocked(B);
      return;
    }
    for_columns(B, [this](Eigen::Ref<Matrix> X) {
      m_L.template triangularView<Eigen::Lower>().solveInPlace(X);
    });
  }

 private:
  bool few_columns(Eigen::Index m) const {
    const int t = m_threads > 0 ? m_threads : default_thread_count();
    return t > 1 && m < 16 * Eigen::Index(t) && m_L.rows() >= 2 * m_block;
  }
  // L X = B by column panels of L: solve the diagonal block, then update the rows below with
  // the panel (rows split over threads).
  void forward_blocked(Eigen::Ref<Matrix> B) const {
    using Index = Eigen::Index;
    const Index N = m_L.rows();
    for (Index k = 0; k < N; k += m_block) {
      const Index kb = std::min(m_block, N - k), rem = N - k - kb;
      auto Bk = B.middleRows(k, kb);
      m_L.block(k, k, kb, kb).template triangularView<Eigen::Lower>().solveInPlace(Bk);
      if (rem == 0) break;
      parallel_for(
          0, rem,
          [&](std::ptrdiff_t b, std::ptrdiff_t e) {
            B.middleRows(k + kb + b, e - b).noalias() -=
                m_L.block(k + kb + b, k, e - b, kb) * B.middleRows(k, kb);
          },
          m_threads, 256);
    }
  }
  // L^T X = B backwards: the panel below block k contributes L_{*k}^T X_* to block k (a
  // reduction over rows, split over threads into partial sums), then the diagonal block.
  void backward_blocked(Eigen::Ref<Matrix> B) const {
    using Index = Eigen::Index;
    const Index N = m_L.rows();
    const int t = m_threads > 0 ? m_threads : default_thread_count();
    std::vector<Matrix> part(static_cast<std::size_t>(t));
    const Index last = ((N - 1) / m_block) * m_block;
    for (Index k = last; k >= 0; k -= m_block) {
      const Index kb = std::min(m_block, N - k), rem = N - k - kb;
      if (rem > 0) {
        const Index chunks = std::max<Index>(1, std::min<Index>(t, rem / 256));
        parallel_for(
            0, chunks,
            [&](std::ptrdiff_t cb, std::ptrdiff_t ce) {
              for (std::ptrdiff_t c = cb; c < ce; ++c) {
                const Index b = rem * c / chunks, e = rem * (c + 1) / chunks;
                Matrix& P = part[static_cast<std::size_t>(c)];
                P.noalias() = m_L.block(k + kb + b, k, e - b, kb).transpose() *
                              B.middleRows(k + kb + b, e - b);
              }
            },
            static_cast<int>(chunks), 1);
        for (Index c = 0; c < chunks; ++c) B.middleRows(k, kb) -= part[static_cast<std::size_t>(c)];
      }
      auto Bk = B.middleRows(k, kb);
      m_L.block(k, k, kb, kb).template triangularView<Eigen::Lower>().adjoint().solveInPlace(Bk);
    }
  }

  template <class F>
  void for_columns(Eigen::Ref<Matrix> B, F&& f) const {
    if (B.cols() < 2) {
      f(B);
      return;
    }
    parallel_for(
        0, B.cols(),
        [&](std::ptrdiff_t b, std::ptrdiff_t e) {
          Eigen::Ref<Matrix> X = B.middleCols(b, e - b);
          f(X);
        },
        m_threads, 1);
  }

  Info factor(Matrix& A) const {
    using Index = Eigen::Index;
    const Index N = A.rows();
    if (A.cols() != N) return Info::InvalidInput;
    for (Index k = 0; k < N; k += m_block) {
      const Index kb = std::min(m_block, N - k), rem = N - k - kb;
      // Unblocked left-looking Cholesky of the diagonal block.
      auto A11 = A.block(k, k, kb, kb);
      for (Index j = 0; j < kb; ++j) {
        if (j > 0)
          A11.col(j).tail(kb - j).noalias() -=
              A11.block(j, 0, kb - j, j) * A11.row(j).head(j).transpose();
        const Scalar djj = A11(j, j);
        if (!(djj > Scalar(0)) || !std::isfinite(static_cast<double>(djj)))
          return Info::NumericalIssue;
        const Scalar ljj = std::sqrt(djj);
        A11(j, j) = ljj;
        A11.col(j).tail(kb - j - 1) /= ljj;
      }
      if (rem == 0) break;
      // Panel: A21 <- A21 L11^{-T}; rows are independent.
      parallel_for(
          0, rem,
          [&](std::ptrdiff_t b, std::ptrdiff_t e) {
            auto P = A.block(k + kb + b, k, e - b, kb);
            A.block(k, k, kb, kb)
                .template triangularView<Eigen::Lower>()
                .transpose()
                .template solveInPlace<Eigen::OnTheRight>(P);
          },
          m_threads, 512);
      // Trailing update of the lower triangle, in column strips (parallel products).
      const auto A21 = A.block(k + kb, k, rem, kb);
      const Index strip = std::max<Index>(m_block, (rem + 3) / 4);
      for (Index j = 0; j < rem; j += strip) {
        const Index jb = std::min(strip, rem - j);
        A.block(k + kb + j, k + kb + j, rem - j, jb).noalias() -=
            A21.bottomRows(rem - j) * A21.middleRows(j, jb).transpose();
      }
    }
    return Info::Success;
  }

  int m_threads = 0;
  Eigen::Index m_block = 256;
  Matrix m_L;
  Info m_info = Info::NotComputed;
};

}  // namespace loft

#endif  // LOFT_VIPSS_CHOLESKY_SOLVER_HPP
