/// \file
/// \brief Assembly of the kernel blocks \f$M_{00},M_{01},M_{11}\f$ of eq. 4.6 (internal).
#ifndef LOFT_VIPSS_DETAIL_KERNEL_BLOCKS_HPP
#define LOFT_VIPSS_DETAIL_KERNEL_BLOCKS_HPP

#include <cmath>

#include <Eigen/Core>

#include "loft/core/parallel.hpp"

namespace loft::detail {

/// Fills `M00` (n×n), `M01` (n×dn) and `M11` (dn×dn) for the `n × d` points `X`; gradient
/// unknowns are point-major (index `j*d + c`). Any output may be skipped with a null pointer.
template <class Kernel, class Scalar, class PointsT>
void kernel_blocks(const PointsT& X, Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* M00,
                   Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* M01,
                   Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* M11, int threads) {
  using Index = Eigen::Index;
  const Index n = X.rows(), d = X.cols();
  if (M00) M00->resize(n, n);
  if (M01) M01->resize(n, d * n);
  if (M11) M11->resize(d * n, d * n);
  parallel_for(
      0, n,
      [&](std::ptrdiff_t jb, std::ptrdiff_t je) {
        Eigen::Matrix<Scalar, Eigen::Dynamic, 1> r(d);
        for (Index j = jb; j < je; ++j)
          for (Index i = 0; i < n; ++i) {
            r = (X.row(i) - X.row(j)).transpose();
            const Scalar rho = r.norm();
            const Scalar rinv = rho > Scalar(0) ? Scalar(1) / rho : Scalar(0);
            const Scalar k1 = Kernel::d1(rho);
            if (M00) (*M00)(i, j) = Kernel::phi(rho);
            // D^{0,1}phi(x_i, x_j) = -grad psi(x_i - x_j)
            if (M01)
              for (Index c = 0; c < d; ++c) (*M01)(i, j * d + c) = -k1 * r(c);
            // D^{1,1}phi(x_i, x_j) = -Hess psi(x_i - x_j)
            if (M11) {
              const Scalar k2 = Kernel::d2(rho, rinv);
              for (Index c = 0; c < d; ++c)
                for (Index q = 0; q < d; ++q)
                  (*M11)(i * d + q, j * d + c) = -(k2 * r(q) * r(c) + (q == c ? k1 : Scalar(0)));
            }
          }
      },
      threads, 8);
}

}  // namespace loft::detail

#endif  // LOFT_VIPSS_DETAIL_KERNEL_BLOCKS_HPP
