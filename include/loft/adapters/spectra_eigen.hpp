/// \file
/// \brief `loft::SpectraEigen`: an *eigen policy* of `loft::Vipss` (section 4.4.1) on Spectra's
/// implicitly restarted Lanczos (`Spectra::SymEigsSolver`), run on the products with
/// \f$H_j^{-1}\f$ that the offset family provides. Needs the CMake target `loft::spectra`
/// (Spectra 1.0, MPL-2.0).
#ifndef LOFT_ADAPTERS_SPECTRA_EIGEN_HPP
#define LOFT_ADAPTERS_SPECTRA_EIGEN_HPP

#include <algorithm>
#include <string>
#include <type_traits>

#include <Spectra/SymEigsSolver.h>
#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/vipss/vipss_params.hpp"

namespace loft {

namespace detail {
/// Spectra operation for one member \f$S_j=H_j^{-1}\f$ of an offset family: `perform_op` is
/// \f$y=S_jx\f$ through `family.apply_inverse` (the other columns of the block are zero).
template <class Family, class Scalar_>
class SpectraOffsetOp {
 public:
  using Scalar = Scalar_;                                                ///< floating-point type
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector
  SpectraOffsetOp(const Family& family, Eigen::Index j)
      : m_family(family),
        m_j(j),
        m_X(Matrix::Zero(family.rows(), family.count())),
        m_Y(family.rows(), family.count()) {}
  Eigen::Index rows() const { return m_family.rows(); }
  Eigen::Index cols() const { return m_family.rows(); }
  /// \f$y=S_jx\f$; counts the products.
  void perform_op(const Scalar* x_in, Scalar* y_out) const {
    m_X.col(m_j) = Eigen::Map<const Vector>(x_in, rows());
    m_family.apply_inverse(m_X, m_Y);
    Eigen::Map<Vector>(y_out, rows()) = m_Y.col(m_j);
    ++m_products;
  }
  /// Products so far.
  int products() const { return m_products; }

 private:
  const Family& m_family;
  Eigen::Index m_j;
  mutable Matrix m_X, m_Y;
  mutable int m_products = 0;
};
}  // namespace detail

/// Smallest eigenvectors of the offset matrices \f$H_j=H(\tilde\lambda+\lambda_j)\f$ by Spectra's
/// `SymEigsSolver` (implicitly restarted Lanczos) with `SortRule::LargestAlge` on
/// \f$S_j=H_j^{-1}\f$: the shift-invert method with shift 0 on matrix–vector products only. No
/// \f$H_j\f$ is formed or factored; \f$S_jx\f$ is the family's `apply_inverse` (one product with
/// \f$C_0\f$, \f$W\f$ and triangular solves with the factor of \f$G_0+\lambda_jI\f$).
///
/// Models the **eigen policy concept** documented at `loft::LanczosEigen`. Unlike the default
/// `LanczosEigen`, which advances all offsets in lockstep (one block product per step), Spectra
/// drives one offset at a time: each product is a block product with the other columns zero, so
/// the products cost about `family.count()` times more than in the lockstep default. It is a
/// cross-check of the default built on an independent Lanczos implementation, not a speed-up.
///
/// Stopping: Spectra's residual test with `params.eigen_tolerance`, at most about
/// `params.eigen_max_iterations` products per offset. If Spectra does not converge, the solve is
/// repeated once with twice the Krylov dimension; if it still fails, `compute` returns
/// `NoConvergence` and the column holds the normalised \f$S_jx_0\f$ of Spectra's start vector.
///
/// \tparam Scalar_ `float` or `double`
template <class Scalar_ = double>
class SpectraEigen {
  static_assert(std::is_floating_point<Scalar_>::value,
                "loft::SpectraEigen: Scalar must be a floating-point type");

 public:
  using Scalar = Scalar_;                                                ///< floating-point type
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector

  /// \param ncv Krylov subspace dimension of Spectra (clamped to the matrix order; >= 2)
  /// \throws loft::InvalidInput if `ncv < 2`
  explicit SpectraEigen(int ncv = 20) : m_ncv(ncv) {
    if (ncv < 2) throw InvalidInput("loft::SpectraEigen::ncv", "must be >= 2");
  }

  /// Operator products (\f$S_jx\f$) of the last `compute`, summed over the offsets.
  int iterations() const noexcept { return m_products; }

  /// Fills column `j` of the `N × family.count()` matrix `V` with a unit eigenvector of the
  /// smallest eigenvalue of \f$H_j\f$ (see the eigen policy concept at `loft::LanczosEigen`).
  /// \return `Success`, or `NoConvergence` if Spectra did not converge for some offset
  /// \throws loft::InvalidInput if `V` is not `family.rows() × family.count()`
  template <class Family>
  Info compute(const Family& family, Eigen::Ref<Matrix> V, const VipssParams<Scalar>& params) {
    using Index = Eigen::Index;
    const Index N = family.rows(), J = family.count();
    if (V.rows() != N || V.cols() != J)
      throw InvalidInput("loft::SpectraEigen::compute",
                         "V is " + std::to_string(V.rows()) + " x " + std::to_string(V.cols()) +
                             ", expected family.rows() x family.count() = " + std::to_string(N) +
                             " x " + std::to_string(J));
    m_products = 0;
    Info status = Info::Success;
    for (Index j = 0; j < J; ++j) {
      if (N == 1) {
        V(0, j) = Scalar(1);
        continue;
      }
      detail::SpectraOffsetOp<Family, Scalar> op(family, j);
      bool done = false;
      for (int attempt = 0; attempt < 2 && !done; ++attempt) {
        const Index ncv = std::min<Index>(N, Index(m_ncv) << attempt);
        if (attempt > 0 && ncv <= std::min<Index>(N, m_ncv)) break;  // nothing larger to try
        Spectra::SymEigsSolver<detail::SpectraOffsetOp<Family, Scalar>> eigs(op, 1, ncv);
        eigs.init();
        const Index restarts =
            std::max<Index>(1, Index(params.eigen_max_iterations) / std::max<Index>(1, ncv - 1));
        eigs.compute(Spectra::SortRule::LargestAlge, restarts, params.eigen_tolerance);
        if (eigs.info() == Spectra::CompInfo::Successful && eigs.eigenvectors().cols() == 1) {
          V.col(j) = eigs.eigenvectors().col(0).normalized();
          done = true;
        }
      }
      if (!done) {
        // Spectra returns no vector when it has not converged: one power step from its start.
        Vector x0 = Vector::Ones(N), y0(N);
        op.perform_op(x0.data(), y0.data());
        V.col(j) = y0.normalized();
        status = Info::NoConvergence;
      }
      m_products += op.products();
    }
    return status;
  }

 private:
  int m_ncv = 20;
  int m_products = 0;
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_SPECTRA_EIGEN_HPP
