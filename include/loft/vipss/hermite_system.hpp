/// \file
/// \brief `loft::hermite_system_matrix`: the literal interpolation matrix \f$A\f$ of eqs. 4.5–4.6.
#ifndef LOFT_VIPSS_HERMITE_SYSTEM_HPP
#define LOFT_VIPSS_HERMITE_SYSTEM_HPP

#include <Eigen/Core>

#include "loft/vipss/detail/kernel_blocks.hpp"
#include "loft/vipss/triharmonic_kernel.hpp"

namespace loft {

/// The interpolation matrix \f$A=\begin{pmatrix}M&N\\N^T&0\end{pmatrix}\f$ of eqs. 4.5–4.6 for the
/// points `X`, unknowns ordered \f$(a_1..a_n,\ b_1..b_n,\ c,\ d)\f$ with each \f$b_i\in\mathbb
/// R^d\f$ contiguous (point-major; the dissertation's \f$b\f$ is the same vector, permuted).
/// \f$M_{00}(i,j)=\varphi(x_i,x_j)\f$, \f$M_{01}\f$ block \f$=D^{0,1}\varphi(x_i,x_j)\f$,
/// \f$M_{11}\f$ block \f$=D^{1,1}\varphi(x_i,x_j)\f$; \f$N_0\f$ rows \f$(x_i^T, 1)\f$ and
/// \f$N_1\f$ stacked \f$(I_d, 0)\f$. Dense \f$O(n^2d^2)\f$; used as the literal reference in tests
/// (\f$A^{-1}\f$ gives the \f$J\f$ blocks of eq. 4.8).
/// \param X `n × d` points
/// \return the `((d+1)n + d+1)`-square symmetric matrix \f$A\f$
template <class Kernel = TriharmonicKernel, class Derived>
Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, Eigen::Dynamic> hermite_system_matrix(
    const Eigen::MatrixBase<Derived>& X) {
  using Scalar = typename Derived::Scalar;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::Index n = X.rows(), d = X.cols(), m = (d + 1) * n, size = m + d + 1;
  const Matrix P = X.template cast<Scalar>();
  Matrix M00, M01, M11;
  detail::kernel_blocks<Kernel, Scalar>(P, &M00, &M01, &M11, 1);
  Matrix A = Matrix::Zero(size, size);
  A.topLeftCorner(n, n) = M00;
  A.block(0, n, n, d * n) = M01;
  A.block(n, 0, d * n, n) = M01.transpose();
  A.block(n, n, d * n, d * n) = M11;
  for (Eigen::Index i = 0; i < n; ++i) {
    A.block(i, m, 1, d) = P.row(i);
    A(i, m + d) = 1;
    for (Eigen::Index c = 0; c < d; ++c) A(n + i * d + c, m + c) = 1;
  }
  A.bottomLeftCorner(d + 1, m) = A.topRightCorner(m, d + 1).transpose();
  return A;
}

}  // namespace loft

#endif  // LOFT_VIPSS_HERMITE_SYSTEM_HPP
