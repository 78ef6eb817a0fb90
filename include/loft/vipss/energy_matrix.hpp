/// \file
/// \brief `loft::energy_matrix` (H of eq. 4.10) and `loft::hermite_values` (s of eq. 4.11) for a
/// point set in its own coordinates, by the null-space route that `loft::Vipss` uses.
#ifndef LOFT_VIPSS_ENERGY_MATRIX_HPP
#define LOFT_VIPSS_ENERGY_MATRIX_HPP

#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/validate.hpp"
#include "loft/vipss/cholesky_solver.hpp"
#include "loft/vipss/detail/schur_system.hpp"
#include "loft/vipss/triharmonic_kernel.hpp"

namespace loft {

/// \f$H(\lambda)=J_{11}-\lambda J_{01}^T(I+\lambda J_{00})^{-1}J_{01}\f$ (eq. 4.10) for the points
/// `X`, without normalisation, computed as \f$S_\lambda^{-1}\f$ (null-space elimination of the
/// polynomial block and Cholesky; see docs/vipss.md). Dense, \f$O((dn)^3)\f$.
/// \param X `n × d` points, not all on one hyperplane, pairwise distinct
/// \param lambda \f$\lambda\ge0\f$
/// \return the `dn × dn` matrix, point-major (entry `(i*d + r, j*d + c)`)
/// \throws loft::InvalidInput on non-finite input, `n < d + 1` or \f$\lambda<0\f$;
///   loft::NumericalError if a factorisation fails (e.g. duplicate points, a hyperplane)
template <class Kernel = TriharmonicKernel, class Derived>
Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, Eigen::Dynamic> energy_matrix(
    const Eigen::MatrixBase<Derived>& X, typename Derived::Scalar lambda = 0) {
  using Scalar = typename Derived::Scalar;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  check_finite(X, "loft::energy_matrix", "point");
  if (X.rows() < X.cols() + 1 || X.cols() < 1)
    throw InvalidInput("loft::energy_matrix", "need at least d + 1 points");
  if (!(lambda >= Scalar(0))) throw InvalidInput("loft::energy_matrix", "lambda must be >= 0");
  const Matrix P = X;
  detail::SchurSystem<Kernel, Scalar, CholeskySolver<Scalar>> sys(P, CholeskySolver<Scalar>(), 0);
  const auto g = sys.factor_g(lambda);
  const Matrix S = sys.dense_s(lambda, g);
  Eigen::LLT<Matrix> llt(S);
  if (llt.info() != Eigen::Success)
    throw NumericalError("loft::energy_matrix", "S is not positive definite");
  return llt.solve(Matrix::Identity(S.rows(), S.cols()));
}

/// \f$s=-\lambda(I+\lambda J_{00})^{-1}J_{01}g\f$ (eq. 4.11) for the points `X` and gradients `g`.
/// \param X `n × d` points (as for `energy_matrix`)
/// \param g `dn` gradients, point-major
/// \param lambda \f$\lambda\ge0\f$
/// \return the `n` values \f$s\f$
/// \throws as `energy_matrix`, and loft::InvalidInput if `g` has the wrong size
template <class Kernel = TriharmonicKernel, class Derived, class DerivedG>
Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, 1> hermite_values(
    const Eigen::MatrixBase<Derived>& X, const Eigen::MatrixBase<DerivedG>& g,
    typename Derived::Scalar lambda) {
  using Scalar = typename Derived::Scalar;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const Eigen::Index n = X.rows(), d = X.cols();
  if (g.size() != n * d)
    throw InvalidInput("loft::hermite_values", "g has size " + std::to_string(g.size()) +
                                                   ", expected " + std::to_string(n * d));
  const Matrix H = energy_matrix<Kernel>(X, lambda);
  const Vector b = H * g;  // b = H g: the gradient coefficients of f
  const Matrix P = X;
  detail::SchurSystem<Kernel, Scalar, CholeskySolver<Scalar>> sys(P, CholeskySolver<Scalar>(), 0);
  const auto gf = sys.factor_g(lambda);
  Vector v2 = Vector::Zero(d + 1);
  for (Eigen::Index i = 0; i < n; ++i) v2.head(d) += b.segment(i * d, d);
  Vector x, y;
  sys.solve_p(sys.m01_times(b), v2, lambda, gf, x, y);
  return lambda * x;
}

}  // namespace loft

#endif  // LOFT_VIPSS_ENERGY_MATRIX_HPP
