/// \file
/// \brief `loft::LapackeEigen`: an *eigen policy* of `loft::Vipss` (section 4.4.1) on LAPACK's
/// selected-eigenvalue routine `dsyevr` (through LAPACKE) with `il = iu = 1`. Needs the CMake
/// target `loft::lapacke`.
#ifndef LOFT_ADAPTERS_LAPACKE_EIGEN_HPP
#define LOFT_ADAPTERS_LAPACKE_EIGEN_HPP

#include <cmath>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "loft/adapters/lapacke_config.hpp"
#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/vipss/vipss_params.hpp"

namespace loft {

/// Smallest eigenvector of every offset matrix \f$H_j\f$ by `LAPACKE_dsyevr(jobz = 'V',
/// range = 'I', il = iu = 1)` on the dense \f$H_j\f$.
///
/// **This policy forms \f$H_j\f$**: it calls `family.dense(j)` for every offset, which costs an
/// \f$N\times N\f$ inverse (\f$O(N^3)\f$, \f$N=\mathrm{Dim}\cdot n\f$) and \f$8N^2\f$ bytes per
/// offset, then a tridiagonalisation (\f$O(N^3)\f$) and MRRR for the one eigenpair. It is a robust,
/// iteration-free reference — faster than the full decomposition of `loft::DenseEigen` (deps.md
/// measured 0.27 s against 8.5 s at \f$N=2000\f$) — but slower than the matrix-free
/// `loft::LanczosEigen` for large `n`.
///
/// Models the **eigen policy concept** documented at `loft::LanczosEigen`; `params` is unused
/// (there is no iteration to control).
///
/// \tparam Scalar_ must be `double` (LAPACK's `d` routines)
template <class Scalar_ = double>
class LapackeEigen {
  static_assert(std::is_same<Scalar_, double>::value,
                "loft::LapackeEigen: only Scalar = double is supported (dsyevr)");

 public:
  using Scalar = Scalar_;                                                ///< floating-point type
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix

  /// Fills column `j` of the `N × family.count()` matrix `V` with a unit eigenvector of the
  /// smallest eigenvalue of `family.dense(j)`.
  /// \return `Success`, or `NumericalIssue` if `dsyevr` reports an internal failure
  /// \throws loft::InvalidInput if `V` is not `family.rows() × family.count()`, or a dense
  ///   \f$H_j\f$ is not `N × N` or holds NaN/Inf (the offset named)
  template <class Family>
  Info compute(const Family& family, Eigen::Ref<Matrix> V, const VipssParams<Scalar>& /*params*/) {
    const std::string where = "loft::LapackeEigen::compute";
    const Eigen::Index N = family.rows(), J = family.count();
    if (V.rows() != N || V.cols() != J)
      throw InvalidInput(
          where, "V is " + std::to_string(V.rows()) + " x " + std::to_string(V.cols()) +
                     ", expected family.rows() x family.count() = " + std::to_string(N) + " x " +
                     std::to_string(J));
    const lapack_int n = detail::to_lapack_int(N, where, "rows");
    if (n == 0) return Info::Success;
    Matrix w(N, 1), z(N, 1);
    lapack_int isuppz[2] = {0, 0};
    for (Eigen::Index j = 0; j < J; ++j) {
      Matrix H = family.dense(j);
      if (H.rows() != N || H.cols() != N)
        throw InvalidInput(where, "dense(" + std::to_string(j) + ") is " +
                                      std::to_string(H.rows()) + " x " + std::to_string(H.cols()) +
                                      ", expected " + std::to_string(N) + " x " +
                                      std::to_string(N));
      if (!H.allFinite())
        throw InvalidInput(where, "dense(" + std::to_string(j) + ") holds NaN or Inf");
      lapack_int found = 0;
      const lapack_int info = LAPACKE_dsyevr(LAPACK_COL_MAJOR, 'V', 'I', 'L', n, H.data(), n, 0.0,
                                             0.0, 1, 1, 0.0, &found, w.data(), z.data(), n, isuppz);
      if (info != 0 || found != 1) return Info::NumericalIssue;
      V.col(j) = z.col(0).normalized();
    }
    return Info::Success;
  }
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_LAPACKE_EIGEN_HPP
