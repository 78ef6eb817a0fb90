/// \file
/// \brief The null-space / Schur-complement route to \f$H(\lambda)\f$ (eq. 4.10) (internal).
///
/// With the polynomial block eliminated through an orthonormal basis \f$Z_0\f$ of the null space
/// of \f$N_0^T\f$ (Householder QR of \f$N_0=(X\ 1)=YR\f$), the gradient block of the inverse of
/// \f$A_\lambda\f$ (\f$A\f$ with \f$M_{00}+\lambda I\f$) is \f$H(\lambda)=S_\lambda^{-1}\f$ with
/// \f[S_\lambda=C_0+\lambda\,\Theta-W^T(G_0+\lambda I)^{-1}W,\f]
/// \f$X_p=YR^{-T}N_1^T\f$, \f$C_0=M_{11}-M_{01}^TX_p-X_p^TM_{01}+X_p^TM_{00}X_p\f$,
/// \f$\Theta=X_p^TX_p\f$, \f$W=Z_0^T(M_{01}-M_{00}X_p)\f$ and \f$G_0=Z_0^TM_{00}Z_0\f$
/// (positive definite: the kernel is conditionally positive definite of order 2).
#ifndef LOFT_VIPSS_DETAIL_SCHUR_SYSTEM_HPP
#define LOFT_VIPSS_DETAIL_SCHUR_SYSTEM_HPP

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

#include "loft/core/error.hpp"
#include "loft/core/parallel.hpp"
#include "loft/vipss/detail/kernel_blocks.hpp"

namespace loft::detail {

/// `Y = A X` (`add = false`) or `Y += sign A X` for a thin `X`, the rows of `A` split over threads
/// (Eigen does not parallelise products with fewer than a few columns; this reads `A` once).
template <class MatA, class MatX, class MatY>
void parallel_product(const MatA& A, const MatX& X, MatY& Y, int threads, int sign = 0) {
  parallel_for(
      0, A.rows(),
      [&](std::ptrdiff_t b, std::ptrdiff_t e) {
        auto Yb = Y.middleRows(b, e - b);
        if (sign == 0)
          Yb.noalias() = A.middleRows(b, e - b) * X;
        else if (sign > 0)
          Yb.noalias() += A.middleRows(b, e - b) * X;
        else
          Yb.noalias() -= A.middleRows(b, e - b) * X;
      },
      threads, 256);
}

/// `Y += sign A^T X` for a thin `X`, the columns of `A` (rows of `Y`) split over threads.
template <class MatA, class MatX, class MatY>
void parallel_product_t(const MatA& A, const MatX& X, MatY& Y, int threads, int sign) {
  parallel_for(
      0, A.cols(),
      [&](std::ptrdiff_t b, std::ptrdiff_t e) {
        auto Yb = Y.middleRows(b, e - b);
        if (sign > 0)
          Yb.noalias() += A.middleCols(b, e - b).transpose() * X;
        else
          Yb.noalias() -= A.middleCols(b, e - b).transpose() * X;
      },
      threads, 256);
}

template <class Kernel, class Scalar, class LinearSolver>
class SchurSystem {
 public:
  using Index = Eigen::Index;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// Builds \f$C_0\f$, \f$W\f$, \f$G_0\f$ for the `n × d` points `X` (not on a hyperplane).
  SchurSystem(const Matrix& X, const LinearSolver& proto, int threads)
      : m_X(X), m_proto(proto), m_threads(threads), m_n(X.rows()), m_d(X.cols()), m_k(m_d + 1) {
    const Index n = m_n, d = m_d, k = m_k, dn = d * n;
    Matrix M00;
    kernel_blocks<Kernel, Scalar>(X, &M00, &m_W, &m_C, threads);
    m_M00 = M00;
    Matrix N0(n, k);
    N0.leftCols(d) = X;
    N0.col(d).setOnes();
    m_qr.compute(N0);
    const Matrix R = m_qr.matrixQR().topLeftCorner(k, k).template triangularView<Eigen::Upper>();
    m_R = R;
    const Matrix Y = m_qr.householderQ() * Matrix::Identity(n, k);
    m_Y = Y;
    m_Yhat = R.template triangularView<Eigen::Upper>().solve(Y.transpose()).transpose();
    const Matrix Yd = m_Yhat.leftCols(d);
    const Matrix U = M00 * Yd;                // n × d
    const Matrix V = m_W.transpose() * Yd;    // dn × d   (m_W holds M01 here)
    const Matrix Omega = Yd.transpose() * U;  // d × d
    m_Theta = Yd.transpose() * Yd;            // d × d
    // C0 = M11 - V_ext - V_ext^T + Omega_ext, in place.
    parallel_for(
        0, dn,
        [&](std::ptrdiff_t b, std::ptrdiff_t e) {
          for (Index q = b; q < e; ++q) {
            const Index s = q % d;
            for (Index p = 0; p < dn; ++p) m_C(p, q) -= V(p, s) + V(q, p % d) - Omega(p % d, s);
          }
        },
        threads, 16);
    // W = Z0^T (M01 - U_ext): stored as the bottom n-k rows of m_W.
    for (Index i = 0; i < n; ++i) m_W.middleCols(i * d, d) -= U;
    m_W.applyOnTheLeft(m_qr.householderQ().transpose());
    M00.applyOnTheLeft(m_qr.householderQ().transpose());
    M00.applyOnTheRight(m_qr.householderQ());
    m_G0 = M00.bottomRightCorner(n - k, n - k);
  }

  Index n() const { return m_n; }
  Index d() const { return m_d; }
  Index rows() const { return m_d * m_n; }
  auto W() const { return m_W.bottomRows(m_n - m_k); }
  auto W() { return m_W.bottomRows(m_n - m_k); }
  const Matrix& C() const { return m_C; }
  int threads() const { return m_threads; }

  /// A fresh factor of \f$G_0+\lambda I\f$.
  LinearSolver factor_g(Scalar lambda) const {
    LinearSolver s = m_proto;
    Matrix G = m_G0;
    G.diagonal().array() += lambda;
    if (s.compute(std::move(G)) != Info::Success)
      throw NumericalError("loft::Vipss", "Z0^T (M00 + lambda I) Z0 is not positive definite");
    return s;
  }

  /// Y += lambda * Theta_ext * X, column by column with per-column lambdas.
  template <class XT, class YT>
  void add_theta(const XT& X, YT& Y, const std::vector<Scalar>& lambdas) const {
    const Index d = m_d, n = m_n;
    for (Index j = 0; j < X.cols(); ++j) {
      const Scalar lam = lambdas[static_cast<std::size_t>(j)];
      if (lam == Scalar(0)) continue;
      Vector s = Vector::Zero(d);
      for (Index i = 0; i < n; ++i) s += X.col(j).segment(i * d, d);
      const Vector t = lam * (m_Theta * s);
      for (Index i = 0; i < n; ++i) Y.col(j).segment(i * d, d) += t;
    }
  }

  /// \f$S_\lambda\f$ as a dense matrix (uses \f$C_0\f$, keeps the system intact).
  Matrix dense_s(Scalar lambda, const LinearSolver& g) const {
    const Index dn = rows();
    Matrix S = m_C;
    Matrix I = Matrix::Identity(dn, dn);
    add_theta(I, S, std::vector<Scalar>(static_cast<std::size_t>(dn), lambda));
    Matrix LW = W();
    g.solve_lower_in_place(LW);
    S.noalias() -= LW.transpose() * LW;
    return S;
  }

  /// Turns \f$C_0\f$ into the lower triangle of \f$S_\lambda\f$ in place and factors it;
  /// destroys \f$W\f$ and \f$C_0\f$.
  LinearSolver factor_s_in_place(Scalar lambda, const LinearSolver& g) {
    const Index dn = rows();
    if (lambda != Scalar(0)) {
      // C += lambda * Theta_ext: entry (p, q) += lambda Theta(p%d, q%d)
      parallel_for(
          0, dn,
          [&](std::ptrdiff_t b, std::ptrdiff_t e) {
            for (Index q = b; q < e; ++q)
              for (Index p = q; p < dn; ++p) m_C(p, q) += lambda * m_Theta(p % m_d, q % m_d);
          },
          m_threads, 16);
    }
    auto LW = W();
    {
      Eigen::Ref<Matrix> ref(LW);
      g.solve_lower_in_place(ref);
    }
    // Lower triangle of C -= LW^T LW, in column strips.
    const Index strip = std::max<Index>(256, (dn + 7) / 8);
    for (Index j = 0; j < dn; j += strip) {
      const Index jb = std::min(strip, dn - j);
      m_C.block(j, j, dn - j, jb).noalias() -=
          LW.rightCols(dn - j).transpose() * LW.middleCols(j, jb);
    }
    LinearSolver s = m_proto;
    if (s.compute(std::move(m_C)) != Info::Success)
      throw NumericalError("loft::Vipss", "the Schur complement S (H^-1) is not positive definite");
    return s;
  }

  /// \f$M_{01}b\f$ from the kernel, without the stored matrix.
  Vector m01_times(const Vector& b) const {
    const Index n = m_n, d = m_d;
    Vector out(n);
    parallel_for(
        0, n,
        [&](std::ptrdiff_t ib, std::ptrdiff_t ie) {
          Vector r(d);
          for (Index i = ib; i < ie; ++i) {
            Scalar acc = 0;
            for (Index j = 0; j < n; ++j) {
              r = (m_X.row(i) - m_X.row(j)).transpose();
              acc -= Kernel::d1(r.norm()) * r.dot(b.segment(j * d, d));
            }
            out(i) = acc;
          }
        },
        m_threads, 64);
    return out;
  }

  /// Solves \f$P_\lambda(x;y)=(v_1;v_2)\f$, \f$P_\lambda=\begin{pmatrix}M_{00}+\lambda
  /// I&N_0\\N_0^T&0 \end{pmatrix}\f$, with the factor `g` of \f$G_0+\lambda I\f$.
  void solve_p(const Vector& v1, const Vector& v2, Scalar lambda, const LinearSolver& g, Vector& x,
               Vector& y) const {
    const Index n = m_n, k = m_k;
    const Vector xp = m_Yhat * v2;
    Vector rhs = v1 - m_M00 * xp - lambda * xp;
    rhs.applyOnTheLeft(m_qr.householderQ().transpose());
    Matrix z = rhs.tail(n - k);
    g.solve_in_place(z);
    Vector full = Vector::Zero(n);
    full.tail(n - k) = z.col(0);
    full.applyOnTheLeft(m_qr.householderQ());
    x = xp + full;
    const Vector rest = v1 - m_M00 * x - lambda * x;
    y = m_R.template triangularView<Eigen::Upper>().solve(m_Y.transpose() * rest);
  }

 private:
  Matrix m_X;
  LinearSolver m_proto;
  int m_threads;
  Index m_n, m_d, m_k;
  Matrix m_C, m_W, m_M00, m_G0, m_R, m_Y, m_Yhat, m_Theta;
  Eigen::HouseholderQR<Matrix> m_qr;
};

}  // namespace loft::detail

#endif  // LOFT_VIPSS_DETAIL_SCHUR_SYSTEM_HPP
