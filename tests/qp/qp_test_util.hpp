// Shared helpers of the qp tests: random problems, KKT checks and a brute-force mock backend.
#ifndef LOFT_TESTS_QP_QP_TEST_UTIL_HPP
#define LOFT_TESTS_QP_QP_TEST_UTIL_HPP

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "loft/core/info.hpp"
#include "loft/repair/qp/qp_problem.hpp"

namespace qptest {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

/// A random strictly convex QP with m rows that is feasible by construction (x_feas satisfies
/// every row, a third of them with equality) and whose unconstrained minimiser violates rows.
inline loft::QpProblem<double> random_qp(int n, int m, unsigned seed, double cond_shift = 0.1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  loft::QpProblem<double> qp;
  Mat B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = N(rng);
  qp.H = B * B.transpose() / n + cond_shift * Mat::Identity(n, n);
  qp.H = 0.5 * (qp.H + qp.H.transpose()).eval();
  qp.g.resize(n);
  for (int i = 0; i < n; ++i) qp.g(i) = 3.0 * N(rng);
  qp.A.resize(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) qp.A(i, j) = N(rng);
  Vec xf(n);
  for (int i = 0; i < n; ++i) xf(i) = N(rng);
  qp.b = qp.A * xf;
  for (int i = 0; i < m; ++i)
    if (i % 3 != 0) qp.b(i) -= U(rng);
  return qp;
}

/// min 1/2 |x|^2 s.t. x0 + x1 >= 2 (the origin projected onto a half-plane): x = (1, 1),
/// lambda = 1, objective 1.
template <class T = double>
loft::QpProblem<T> half_plane_qp() {
  using M = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using V = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  loft::QpProblem<T> qp;
  qp.H = M::Identity(2, 2);
  qp.g = V::Zero(2);
  qp.A = M::Ones(1, 2);
  qp.b = V::Constant(1, T(2));
  return qp;
}

/// min 1/2 |x|^2 s.t. x0 >= 0.5, x1 >= 0.5, -x0 - x1 >= 0: infeasible (the rows sum to 0 >= 1),
/// every pair of rows feasible.
inline loft::QpProblem<double> three_rows_infeasible_qp() {
  loft::QpProblem<double> qp;
  qp.H = Mat::Identity(2, 2);
  qp.g = Vec::Zero(2);
  qp.A.resize(3, 2);
  qp.A << 1, 0, 0, 1, -1, -1;
  qp.b.resize(3);
  qp.b << 0.5, 0.5, 0.0;
  return qp;
}

struct Kkt {
  double stationarity, primal, dual, complementarity;
};

/// KKT residuals of (x, lambda): ||Hx + g - A^T lambda||_inf, max violation, max(-lambda),
/// max |lambda_i (a_i x - b_i)|.
inline Kkt kkt(const loft::QpProblem<double>& qp, const Vec& x, const Vec& lambda) {
  Kkt k{};
  const Vec grad = qp.H * x + qp.g - qp.A.transpose() * lambda;
  k.stationarity = grad.size() ? grad.cwiseAbs().maxCoeff() : 0.0;
  k.primal = qp.max_violation(x);
  k.dual = lambda.size() ? std::max(0.0, -lambda.minCoeff()) : 0.0;
  const Vec s = qp.A * x - qp.b;
  k.complementarity = lambda.size() ? lambda.cwiseProduct(s).cwiseAbs().maxCoeff() : 0.0;
  return k;
}

/// Hand-written mock backend: enumerates every subset of rows (|W| <= n) as the active set,
/// solves the equality-constrained KKT system and keeps the KKT point. Only `using Scalar` and
/// `solve`: proves that the QpBackend concept is minimal. Exponential: small problems only.
struct BruteForceQp {
  using Scalar = double;
  int solves = 0;

  loft::Info solve(const loft::QpProblem<double>& qp, Eigen::Ref<Eigen::VectorXd> x) {
    ++solves;
    const int n = static_cast<int>(qp.g.size()), m = static_cast<int>(qp.b.size());
    double best = std::numeric_limits<double>::infinity();
    Vec bestx;
    for (long mask = 0; mask < (1L << m); ++mask) {
      std::vector<int> W;
      for (int i = 0; i < m; ++i)
        if (mask & (1L << i)) W.push_back(i);
      const int q = static_cast<int>(W.size());
      if (q > n) continue;
      Mat K = Mat::Zero(n + q, n + q);
      Vec rhs(n + q);
      K.topLeftCorner(n, n) = qp.H;
      rhs.head(n) = -qp.g;
      for (int k = 0; k < q; ++k) {
        K.block(0, n + k, n, 1) = -qp.A.row(W[k]).transpose();
        K.block(n + k, 0, 1, n) = qp.A.row(W[k]);
        rhs(n + k) = qp.b(W[k]);
      }
      Eigen::FullPivLU<Mat> lu(K);
      if (lu.rank() < n + q) continue;
      const Vec sol = lu.solve(rhs);
      const Vec xc = sol.head(n);
      if (q > 0 && sol.tail(q).minCoeff() < -1e-9) continue;
      if (qp.max_violation(xc) > 1e-9) continue;
      const double f = qp.objective(xc);
      if (f < best) {
        best = f;
        bestx = xc;
      }
    }
    if (bestx.size() == 0) return loft::Info::InvalidInput;
    x = bestx;
    return loft::Info::Success;
  }
};

}  // namespace qptest

#endif  // LOFT_TESTS_QP_QP_TEST_UTIL_HPP
