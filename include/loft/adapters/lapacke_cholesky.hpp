/// \file
/// \brief `loft::LapackeCholesky`: a *linear-solver policy* of `loft::Vipss` on LAPACK's
/// `dpotrf` / `dpotrs` / `dtrtrs` (through LAPACKE; OpenBLAS's blocked, multithreaded kernels).
/// Needs the CMake target `loft::lapacke`.
#ifndef LOFT_ADAPTERS_LAPACKE_CHOLESKY_HPP
#define LOFT_ADAPTERS_LAPACKE_CHOLESKY_HPP

#include <algorithm>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "loft/adapters/lapacke_config.hpp"
#include "loft/core/error.hpp"
#include "loft/core/info.hpp"

namespace loft {

/// Dense symmetric positive-definite solver \f$A=LL^T\f$ by LAPACK: `dpotrf` factors the lower
/// triangle in place, `dpotrs` solves with \f$LL^T\f$, `dtrtrs` with \f$L\f$ alone.
///
/// Models the **linear-solver policy concept** documented at `loft::CholeskySolver` (`Scalar`,
/// `Matrix`, `compute(Matrix&&)`, `solve_in_place`, `solve_lower_in_place`, `rows`), so it can
/// replace the default in `loft::Vipss<Dim, double, Kernel, LapackeCholesky<>>`. The number of
/// threads is OpenBLAS's (`OPENBLAS_NUM_THREADS`); set it to 1 when the caller runs its own
/// threads around the solver.
///
/// \tparam Scalar_ must be `double` (LAPACK's `d` routines)
template <class Scalar_ = double>
class LapackeCholesky {
  static_assert(std::is_same<Scalar_, double>::value,
                "loft::LapackeCholesky: only Scalar = double is supported (dpotrf/dpotrs)");

 public:
  using Scalar = Scalar_;                                                ///< floating-point type
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix

  /// An empty solver; call `compute`.
  LapackeCholesky() = default;

  /// Factors the `N × N` SPD matrix `A` in place (only its lower triangle is read; the storage
  /// is kept).
  /// \return `Success`, or `NumericalIssue` if `A` is not numerically positive definite
  /// \throws loft::InvalidInput if `A` is not square or its lower triangle holds NaN
  Info compute(Matrix&& A) {
    const std::string where = "loft::LapackeCholesky::compute";
    if (A.rows() != A.cols())
      throw InvalidInput(where, "matrix is " + std::to_string(A.rows()) + " x " +
                                    std::to_string(A.cols()) + ", expected square");
    m_L = std::move(A);
    const lapack_int n = detail::to_lapack_int(m_L.rows(), where, "rows");
    if (n == 0) return m_info = Info::Success;
    const lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', n, m_L.data(), n);
    if (info < 0) {
      m_info = Info::InvalidInput;
      throw InvalidInput(where,
                         "the lower triangle of the matrix holds NaN (LAPACKE_dpotrf "
                         "argument " +
                             std::to_string(-info) + ")");
    }
    m_info = info == 0 ? Info::Success : Info::NumericalIssue;
    return m_info;
  }

  /// Status of the last `compute` (`NotComputed` before).
  Info info() const noexcept { return m_info; }
  /// The order `N`.
  Eigen::Index rows() const noexcept { return m_L.rows(); }
  /// The factor; only its lower triangle is meaningful.
  const Matrix& factor_matrix() const noexcept { return m_L; }

  /// \f$B\leftarrow A^{-1}B\f$ for `N × m` `B` (`dpotrs`).
  /// \throws loft::LogicError before a successful `compute`; loft::InvalidInput if `B` has
  ///   other than `N` rows
  void solve_in_place(Eigen::Ref<Matrix> B) const {
    const lapack_int n = check_rhs(B, "loft::LapackeCholesky::solve_in_place");
    if (n == 0 || B.cols() == 0) return;
    const lapack_int info =
        LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', n, nrhs(B), m_L.data(), n, B.data(), ldb(B));
    if (info != 0)
      throw NumericalError("loft::LapackeCholesky::solve_in_place",
                           "LAPACKE_dpotrs failed with info " + std::to_string(info));
  }

  /// \f$B\leftarrow L^{-1}B\f$ for `N × m` `B`, \f$A=LL^T\f$ (`dtrtrs`).
  /// \throws loft::LogicError before a successful `compute`; loft::InvalidInput if `B` has
  ///   other than `N` rows
  void solve_lower_in_place(Eigen::Ref<Matrix> B) const {
    const lapack_int n = check_rhs(B, "loft::LapackeCholesky::solve_lower_in_place");
    if (n == 0 || B.cols() == 0) return;
    const lapack_int info = LAPACKE_dtrtrs(LAPACK_COL_MAJOR, 'L', 'N', 'N', n, nrhs(B), m_L.data(),
                                           n, B.data(), ldb(B));
    if (info != 0)
      throw NumericalError("loft::LapackeCholesky::solve_lower_in_place",
                           "LAPACKE_dtrtrs failed with info " + std::to_string(info));
  }

 private:
  lapack_int check_rhs(const Eigen::Ref<Matrix>& B, const char* where) const {
    if (m_info != Info::Success) throw LogicError(where, "compute() has not succeeded");
    if (B.rows() != m_L.rows())
      throw InvalidInput(where, "right-hand side has " + std::to_string(B.rows()) +
                                    " rows, the matrix has " + std::to_string(m_L.rows()));
    return static_cast<lapack_int>(m_L.rows());
  }
  static lapack_int nrhs(const Eigen::Ref<Matrix>& B) {
    return detail::to_lapack_int(B.cols(), "loft::LapackeCholesky", "right-hand sides");
  }
  static lapack_int ldb(const Eigen::Ref<Matrix>& B) {
    // A single column may report any outer stride; its leading dimension is then its length.
    const Eigen::Index ld = B.cols() == 1 ? B.rows() : std::max(B.rows(), B.outerStride());
    return detail::to_lapack_int(std::max<Eigen::Index>(1, ld), "loft::LapackeCholesky", "ldb");
  }

  Matrix m_L;
  Info m_info = Info::NotComputed;
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_LAPACKE_CHOLESKY_HPP
