/// \file
/// \brief `loft::AdmmQp`: an OSQP-style ADMM backend with solution polishing, independent of
/// `loft::ActiveSetQp` so that the two check each other.
#ifndef LOFT_REPAIR_QP_ADMM_QP_HPP
#define LOFT_REPAIR_QP_ADMM_QP_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/repair/qp/qp_backend.hpp"
#include "loft/repair/qp/qp_problem.hpp"

namespace loft {

/// How `loft::AdmmQp` stores the matrices and factorises \f$H + \sigma I + \rho A^T A\f$.
enum class AdmmLinearSystem {
  Dense,   ///< Dense matrices, dense Cholesky (`Eigen::LLT`).
  Sparse,  ///< Sparse copies of `H` and `A`, sparse Cholesky (`Eigen::SimplicialLLT`).
  Auto     ///< Sparse when at most 10 % of the entries of `H` and `A` are non-zero.
};

/// Parameters of `loft::AdmmQp` (plain struct with defaults; the names follow OSQP).
/// \tparam Scalar floating-point type
template <class Scalar>
struct AdmmQpParams {
  Scalar rho = Scalar(0.1);              ///< Initial ADMM penalty \f$\rho > 0\f$.
  Scalar sigma = Scalar(1e-6);           ///< Proximal regularisation \f$\sigma > 0\f$ of `x`.
  Scalar alpha = Scalar(1.6);            ///< Over-relaxation, in (0, 2).
  Scalar eps_abs = Scalar(1e-7);         ///< Absolute residual tolerance, > 0.
  Scalar eps_rel = Scalar(1e-7);         ///< Relative residual tolerance, >= 0.
  Scalar eps_infeasible = Scalar(1e-6);  ///< Tolerance of the infeasibility certificate, > 0.
  int max_iterations = 20000;            ///< ADMM iteration limit, >= 1.
  int check_interval = 5;          ///< Residuals are checked every this many iterations, >= 1.
  bool adaptive_rho = true;        ///< Rebalance \f$\rho\f$ from the residual ratio.
  int adaptive_rho_interval = 25;  ///< Iterations between \f$\rho\f$ updates, >= 1.
  bool polish = true;              ///< Solve the KKT system of the guessed active set at the end.
  /// Polishing is also tried during the iteration, once each time the relative residual
  /// drops a decade below this value (in (0, 1]); a success ends the solve early.
  Scalar polish_trigger = Scalar(1e-3);
  Scalar polish_delta = Scalar(1e-9);  ///< Regularisation of the polishing system, > 0.
  int polish_refine_iterations = 5;    ///< Iterative-refinement steps of polishing, >= 0.
  bool warm_start = true;  ///< Start from the hint `x` (when finite) and the last dual (same `m`).
  AdmmLinearSystem linear_system = AdmmLinearSystem::Auto;  ///< Dense or sparse linear algebra.

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(rho > 0) || !std::isfinite(static_cast<double>(rho)))
      throw InvalidInput("loft::AdmmQpParams::rho", "must be > 0");
    if (!(sigma > 0)) throw InvalidInput("loft::AdmmQpParams::sigma", "must be > 0");
    if (!(alpha > 0 && alpha < 2))
      throw InvalidInput("loft::AdmmQpParams::alpha", "must be in (0, 2)");
    if (!(eps_abs > 0)) throw InvalidInput("loft::AdmmQpParams::eps_abs", "must be > 0");
    if (!(eps_rel >= 0)) throw InvalidInput("loft::AdmmQpParams::eps_rel", "must be >= 0");
    if (!(eps_infeasible > 0))
      throw InvalidInput("loft::AdmmQpParams::eps_infeasible", "must be > 0");
    if (max_iterations < 1)
      throw InvalidInput("loft::AdmmQpParams::max_iterations", "must be >= 1");
    if (check_interval < 1)
      throw InvalidInput("loft::AdmmQpParams::check_interval", "must be >= 1");
    if (adaptive_rho_interval < 1)
      throw InvalidInput("loft::AdmmQpParams::adaptive_rho_interval", "must be >= 1");
    if (!(polish_trigger > 0 && polish_trigger <= 1))
      throw InvalidInput("loft::AdmmQpParams::polish_trigger", "must be in (0, 1]");
    if (!(polish_delta > 0)) throw InvalidInput("loft::AdmmQpParams::polish_delta", "must be > 0");
    if (polish_refine_iterations < 0)
      throw InvalidInput("loft::AdmmQpParams::polish_refine_iterations", "must be >= 0");
  }
};

/// OSQP-style ADMM solver for strictly convex QPs \f$\min \tfrac12 x^T H x + g^T x\f$,
/// \f$A x \ge b\f$ (Stellato et al., "OSQP: an operator splitting solver for quadratic
/// programs", 2020), a second `QpBackend` for the repair QPs of dissertation 3.4 (eqs. 3.6, 3.8).
///
/// With \f$z = A x\f$ the iteration is
/// \f$(H + \sigma I + \rho A^T A)\tilde x = \sigma x - g + A^T(\rho z - y)\f$, relaxation by
/// `alpha`, \f$z \leftarrow \max(\alpha A\tilde x + (1-\alpha) z + y/\rho,\ b)\f$ and the dual
/// update of `y` (OSQP's sign: \f$y \le 0\f$; the multipliers reported are \f$\lambda = -y\f$).
/// Rows of `A` are scaled to unit norm first; \f$\rho\f$ is rebalanced from the ratio of primal
/// to dual residual (one refactorisation each time it changes by more than 5×). Primal
/// infeasibility is detected by the Farkas certificate \f$\delta y \le 0\f$, \f$A^T\delta y
/// \approx 0\f$, \f$b^T \delta y < 0\f$. After convergence, *polishing* guesses the active set
/// from \f$(z, y)\f$, solves its KKT system with regularisation and iterative refinement, and
/// keeps the result when it is primal and dual feasible: the answer is then as accurate as a
/// direct method. Only matrix–vector products and one factorisation are needed, so the sparse
/// mode suits large sparse problems.
///
/// \tparam Scalar_ floating-point type
template <class Scalar_ = double>
class AdmmQp {
 public:
  using Scalar = Scalar_;                                                ///< Scalar type.
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< Dense vector.
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< Dense matrix.
  using SparseMatrix = Eigen::SparseMatrix<Scalar>;                      ///< Sparse matrix.
  using Params = AdmmQpParams<Scalar>;                                   ///< Parameter struct.

  /// A solver with default parameters.
  AdmmQp() = default;
  /// \param params the parameters (copied) \throws loft::InvalidInput if `params.check()` fails
  explicit AdmmQp(const Params& params) : m_params(params) { m_params.check(); }

  /// The parameters.
  const Params& params() const noexcept { return m_params; }
  /// Replaces the parameters. \throws loft::InvalidInput if `params.check()` fails
  void set_params(const Params& params) {
    params.check();
    m_params = params;
  }

  /// Solves `qp`.
  /// \param qp the problem; `H` must be positive definite
  /// \param x `n`: on entry the warm-start hint (used when `params().warm_start` and finite);
  ///        on exit the solution, or the last iterate when the status is not `Success`
  /// \return `Info::Success` (residuals below tolerance, or polished); `Info::InvalidInput`
  ///         when the constraints are infeasible (certificate found); `Info::NumericalIssue`
  ///         when the factorisation fails (`H` not positive definite); `Info::NoConvergence`
  ///         at the iteration limit
  /// \throws loft::InvalidInput when `qp.check()` fails or `x` has the wrong size
  Info solve(const QpProblem<Scalar>& qp, Eigen::Ref<Vector> x) {
    m_info = Info::NotComputed;  // until this solve returns
    qp.check();
    const Eigen::Index n = qp.g.size(), m = qp.b.size();
    if (x.size() != n)
      throw InvalidInput("loft::AdmmQp::solve", "x has size " + std::to_string(x.size()) +
                                                    ", expected n = " + std::to_string(n));
    m_iterations = 0;
    m_polished = false;
    m_active.clear();
    m_multipliers.setZero(m);
    // Positive definiteness (the ADMM system is regularised by sigma, so check H itself).
    Workspace ws;
    ws.h.compute(qp.H);
    if (n > 0 && ws.h.info() != Eigen::Success) return set(qp, x, Vector(x), Info::NumericalIssue);
    if (n == 0) {
      for (Eigen::Index i = 0; i < m; ++i)
        if (qp.b(i) > m_params.eps_abs) return set(qp, x, Vector(x), Info::InvalidInput);
      return set(qp, x, Vector(x), Info::Success);
    }
    // Row scaling: A_s = D A, b_s = D b with unit rows (zero rows are kept as they are).
    Vector D(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Scalar nr = qp.A.row(i).norm();
      D(i) = nr > Scalar(0) ? Scalar(1) / nr : Scalar(1);
    }
    const Matrix As = D.asDiagonal() * qp.A;
    const Vector bs = D.cwiseProduct(qp.b);
    for (Eigen::Index i = 0; i < m; ++i)  // a zero row that asks 0 >= b_i > 0
      if (qp.A.row(i).norm() == Scalar(0) && bs(i) > m_params.eps_abs)
        return set(qp, x, Vector(x), Info::InvalidInput);

    m_sparse = m_params.linear_system == AdmmLinearSystem::Sparse;
    if (m_params.linear_system == AdmmLinearSystem::Auto) {
      const double nnz = static_cast<double>((qp.H.array() != Scalar(0)).count() +
                                             (As.array() != Scalar(0)).count());
      m_sparse = nnz <= 0.1 * static_cast<double>(n * n + m * n);
    }
    if (m_sparse) {
      ws.Hs = qp.H.sparseView();
      ws.As = As.sparseView();
      ws.Ats = ws.As.transpose();
    }
    auto Amul = [&](const Vector& v) -> Vector {
      return m_sparse ? Vector(ws.As * v) : Vector(As * v);
    };
    auto Atmul = [&](const Vector& v) -> Vector {
      return m_sparse ? Vector(ws.Ats * v) : Vector(As.transpose() * v);
    };
    auto Hmul = [&](const Vector& v) -> Vector {
      return m_sparse ? Vector(ws.Hs * v) : Vector(qp.H * v);
    };

    Scalar rho = m_params.rho;
    const Scalar sigma = m_params.sigma, alpha = m_params.alpha;
    if (!factor(ws, qp, As, rho)) return set(qp, x, Vector(x), Info::NumericalIssue);

    Vector xk = Vector::Zero(n), yk = Vector::Zero(m);
    if (m_params.warm_start && x.allFinite()) xk = x;
    if (m_params.warm_start && m_last_y.size() == m) yk = m_last_y;
    Vector zk = Amul(xk).cwiseMax(bs);
    Vector xt, zt, zhat, ynew, dy, Ax, Hx, Aty;
    Info status = Info::NoConvergence;
    Scalar next_polish = m_params.polish_trigger;
    Vector xsol, lambda;
    for (int it = 1; it <= m_params.max_iterations; ++it) {
      m_iterations = it;
      const Vector rhs = sigma * xk - qp.g + Atmul(rho * zk - yk);
      xt = solve_kkt(ws, rhs);
      zt = Amul(xt);
      xk = alpha * xt + (Scalar(1) - alpha) * xk;
      zhat = alpha * zt + (Scalar(1) - alpha) * zk;
      const Vector znew = (zhat + yk / rho).cwiseMax(bs);
      ynew = yk + rho * (zhat - znew);
      dy = ynew - yk;
      yk = ynew;
      zk = znew;
      const bool check = it % m_params.check_interval == 0 || it == m_params.max_iterations;
      const bool adapt = m_params.adaptive_rho && it % m_params.adaptive_rho_interval == 0;
      if (!check && !adapt) continue;
      Ax = Amul(xk);
      Hx = Hmul(xk);
      Aty = Atmul(yk);
      const Scalar rp = m > 0 ? (Ax - zk).cwiseAbs().maxCoeff() : Scalar(0);
      const Scalar rd = (Hx + qp.g + Aty).cwiseAbs().maxCoeff();
      const Scalar np =
          m > 0 ? std::max(Ax.cwiseAbs().maxCoeff(), zk.cwiseAbs().maxCoeff()) : Scalar(0);
      const Scalar nd =
          std::max({Hx.cwiseAbs().maxCoeff(), m > 0 ? Aty.cwiseAbs().maxCoeff() : Scalar(0),
                    qp.g.cwiseAbs().maxCoeff()});
      if (check) {
        if (rp <= m_params.eps_abs + m_params.eps_rel * np &&
            rd <= m_params.eps_abs + m_params.eps_rel * nd) {
          status = Info::Success;
          break;
        }
        // Early polishing: once per decade of the relative residual below polish_trigger.
        const Scalar rel = std::max(rp / std::max(np, Scalar(1)), rd / std::max(nd, Scalar(1)));
        if (m_params.polish && m > 0 && rel <= next_polish) {
          while (rel <= next_polish) next_polish /= Scalar(10);
          if (try_polish(ws, qp, As, bs, D, zk, yk, xsol, lambda)) {
            status = Info::Success;
            break;
          }
        }
        if (m > 0 && infeasible(ws, As, bs, dy)) {
          m_last_y.resize(0);
          return set(qp, x, xk, Info::InvalidInput);
        }
      }
      if (adapt && rp > 0 && rd > 0) {
        const Scalar ratio =
            (rp / std::max(np, Scalar(1e-30))) / (rd / std::max(nd, Scalar(1e-30)));
        const Scalar rnew = std::clamp(rho * std::sqrt(ratio), Scalar(1e-6), Scalar(1e6));
        if (rnew > Scalar(5) * rho || rnew < rho / Scalar(5)) {
          rho = rnew;
          if (!factor(ws, qp, As, rho)) return set(qp, x, xk, Info::NumericalIssue);
        }
      }
    }
    m_rho = rho;
    m_last_y = yk;
    if (!m_polished) {
      // Multipliers of the original rows: lambda = -D y.
      lambda = (-D.cwiseProduct(yk)).cwiseMax(Scalar(0));
      xsol = xk;
      if (m_params.polish && (status == Info::Success || status == Info::NoConvergence) &&
          try_polish(ws, qp, As, bs, D, zk, yk, xsol, lambda))
        status = Info::Success;
    }
    m_multipliers = lambda;
    for (Eigen::Index i = 0; i < m; ++i)
      if (lambda(i) > Scalar(0)) m_active.push_back(static_cast<int>(i));
    return set(qp, x, xsol, status);
  }

  /// Status of the last solve (`Info::NotComputed` before the first, or when it threw).
  Info info() const noexcept { return m_info; }
  /// ADMM iterations of the last solve. \throws loft::LogicError before a solve
  int iterations() const { return solved(m_iterations); }
  /// Whether the last solution was polished (then it is accurate to the KKT solve).
  /// \throws loft::LogicError before a solve
  bool polished() const { return solved(m_polished); }
  /// The final \f$\rho\f$ of the last solve. \throws loft::LogicError before a solve
  Scalar rho() const { return solved(m_rho); }
  /// Whether the last solve used the sparse linear algebra.
  /// \throws loft::LogicError before a solve
  bool used_sparse() const { return solved(m_sparse); }
  /// Rows with a positive multiplier at the last solution.
  /// \throws loft::LogicError before a solve
  const std::vector<int>& active_set() const { return solved(m_active); }
  /// `m` multipliers \f$\lambda \ge 0\f$ of the last solve (\f$H x + g \approx A^T \lambda\f$).
  /// \throws loft::LogicError before a solve
  const Vector& multipliers() const { return solved(m_multipliers); }
  /// The objective \f$\tfrac12 x^T H x + g^T x\f$ at the returned `x`.
  /// \throws loft::LogicError before a solve
  Scalar objective() const { return solved(m_objective); }

 private:
  // `value` once a solve returned (docs/concepts.md, section 1)
  template <class T>
  const T& solved(const T& value) const {
    if (m_info == Info::NotComputed) throw LogicError("loft::AdmmQp", "no solve has run");
    return value;
  }

  // Per-solve linear algebra (kept out of the members so that the solver stays copyable).
  struct Workspace {
    SparseMatrix Hs, As, Ats;
    Eigen::LLT<Matrix> dense;
    Eigen::SimplicialLLT<SparseMatrix> sparse;
    Eigen::LLT<Matrix> h;  // H itself, for polishing
  };

  Info set(const QpProblem<Scalar>& qp, Eigen::Ref<Vector> x, const Vector& xv, Info info) {
    x = xv;
    m_objective = xv.allFinite() ? qp.objective(xv) : std::numeric_limits<Scalar>::quiet_NaN();
    m_info = info;
    return info;
  }

  bool factor(Workspace& ws, const QpProblem<Scalar>& qp, const Matrix& As, Scalar rho) {
    const Eigen::Index n = qp.g.size();
    if (m_sparse) {
      SparseMatrix K = ws.Hs + SparseMatrix(rho * (ws.Ats * ws.As));
      for (Eigen::Index i = 0; i < n; ++i) K.coeffRef(i, i) += m_params.sigma;
      ws.sparse.compute(K);
      return ws.sparse.info() == Eigen::Success;
    }
    Matrix K = qp.H;
    K.noalias() += rho * As.transpose() * As;
    K.diagonal().array() += m_params.sigma;
    ws.dense.compute(K);
    return ws.dense.info() == Eigen::Success;
  }

  Vector solve_kkt(const Workspace& ws, const Vector& rhs) const {
    return m_sparse ? Vector(ws.sparse.solve(rhs)) : Vector(ws.dense.solve(rhs));
  }

  bool infeasible(const Workspace& ws, const Matrix& As, const Vector& bs, const Vector& dy) const {
    const Scalar dn = dy.cwiseAbs().maxCoeff();
    if (!(dn > Scalar(0))) return false;
    const Scalar e = m_params.eps_infeasible * dn;
    if (dy.maxCoeff() > e) return false;
    const Vector Atdy = m_sparse ? Vector(ws.Ats * dy) : Vector(As.transpose() * dy);
    if (Atdy.cwiseAbs().maxCoeff() > e) return false;
    return bs.dot(dy.cwiseMin(Scalar(0))) < -e;
  }

  // Guesses the active rows from (z, y) (OSQP's rule z_i - b_i < -y_i) and polishes; on
  // success writes the solution and the multipliers of the original rows.
  bool try_polish(const Workspace& ws, const QpProblem<Scalar>& qp, const Matrix& As,
                  const Vector& bs, const Vector& D, const Vector& zk, const Vector& yk,
                  Vector& xsol, Vector& lambda) {
    std::vector<int> act;
    for (Eigen::Index i = 0; i < bs.size(); ++i)
      if (zk(i) - bs(i) < -yk(i)) act.push_back(static_cast<int>(i));
    Vector xp, lp;
    if (!polish(ws, qp, As, bs, act, xp, lp)) return false;
    xsol = xp;
    lambda.setZero(bs.size());
    for (std::size_t k = 0; k < act.size(); ++k) lambda(act[k]) = D(act[k]) * lp(k);
    m_polished = true;
    return true;
  }

  // The equality-constrained problem on the rows `act` in reduced form: with H = L L^T,
  // x = x0 + H^{-1} A_W^T lambda and (A_W H^{-1} A_W^T + delta I) lambda = b_W - A_W x0,
  // iteratively refined against the unregularised system. Accepted when lambda >= 0 and every
  // row holds (to ~1e-9 relative).
  bool polish(const Workspace& ws, const QpProblem<Scalar>& qp, const Matrix& As, const Vector& bs,
              const std::vector<int>& act, Vector& xp, Vector& lp) const {
    const Eigen::Index n = qp.g.size(), q = static_cast<Eigen::Index>(act.size());
    const Vector x0 = -ws.h.solve(qp.g);
    Matrix AW(q, n);
    Vector bW(q);
    for (Eigen::Index k = 0; k < q; ++k) {
      AW.row(k) = As.row(act[static_cast<std::size_t>(k)]);
      bW(k) = bs(act[static_cast<std::size_t>(k)]);
    }
    xp = x0;
    lp = Vector::Zero(q);
    if (q > 0) {
      const Matrix Y = ws.h.solve(AW.transpose());  // n × q
      Matrix S = AW * Y;
      S.diagonal().array() += m_params.polish_delta;
      Eigen::LLT<Matrix> sl(S);
      if (sl.info() != Eigen::Success) return false;
      for (int r = 0; r <= m_params.polish_refine_iterations; ++r) {
        lp += sl.solve(bW - AW * xp);
        xp = x0 + Y * lp;
      }
    }
    if (!xp.allFinite() || !lp.allFinite()) return false;
    const Scalar scale = Scalar(1) + qp.g.cwiseAbs().maxCoeff() +
                         (bs.size() > 0 ? bs.cwiseAbs().maxCoeff() : Scalar(0));
    const Scalar tol = Scalar(0.1) * std::sqrt(std::numeric_limits<Scalar>::epsilon()) * scale;
    if (q > 0 && lp.minCoeff() < -tol) return false;
    if (bs.size() > 0 && (bs - As * xp).maxCoeff() > tol) return false;
    const Scalar stat = (qp.H * xp + qp.g - AW.transpose() * lp).cwiseAbs().maxCoeff();
    return stat <= tol;
  }

  Params m_params;
  Info m_info = Info::NotComputed;
  int m_iterations = 0;
  bool m_polished = false;
  bool m_sparse = false;
  Scalar m_rho = Scalar(0);
  Scalar m_objective = Scalar(0);
  std::vector<int> m_active;
  Vector m_multipliers, m_last_y;
};

LOFT_ASSERT_QP_BACKEND(AdmmQp<double>);

}  // namespace loft

#endif  // LOFT_REPAIR_QP_ADMM_QP_HPP
