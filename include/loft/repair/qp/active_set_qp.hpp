/// \file
/// \brief `loft::ActiveSetQp`: the default QP backend, a dense dual active-set method
/// (Goldfarb–Idnani) for strictly convex QPs with warm starts.
#ifndef LOFT_REPAIR_QP_ACTIVE_SET_QP_HPP
#define LOFT_REPAIR_QP_ACTIVE_SET_QP_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/repair/qp/qp_backend.hpp"
#include "loft/repair/qp/qp_problem.hpp"

namespace loft {

/// Where `loft::ActiveSetQp::solve(qp, x)` takes its initial active set from.
enum class WarmStart {
  None,  ///< Cold start from the unconstrained minimiser \f$-H^{-1}g\f$; the hint `x` is ignored.
  FromHint  ///< The rows of `A x >= b` that are tight at the hint `x` form the initial active set.
};

/// Parameters of `loft::ActiveSetQp` (plain struct with defaults).
/// \tparam Scalar floating-point type
template <class Scalar>
struct ActiveSetQpParams {
  /// Relative feasibility tolerance: row `i` counts as satisfied when
  /// \f$a_i^T x - b_i \ge -\tau (1 + |b_i| + \|a_i\|_\infty \|x\|_\infty)\f$. Must be in (0, 1).
  Scalar feasibility_tolerance = Scalar(1e-10);
  /// Relative tolerance under which a row counts as tight at the warm-start hint (same scaling
  /// as `feasibility_tolerance`). Must be in (0, 1).
  Scalar hint_tolerance = Scalar(1e-7);
  /// Maximum number of add/drop steps; 0 means `10 (n + m) + 100`. Must be >= 0.
  int max_iterations = 0;
  /// How `solve(qp, x)` warm starts (the overload with an explicit active set ignores this).
  WarmStart warm_start = WarmStart::FromHint;

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(feasibility_tolerance > 0 && feasibility_tolerance < 1))
      throw InvalidInput("loft::ActiveSetQpParams::feasibility_tolerance", "must be in (0, 1)");
    if (!(hint_tolerance > 0 && hint_tolerance < 1))
      throw InvalidInput("loft::ActiveSetQpParams::hint_tolerance", "must be in (0, 1)");
    if (max_iterations < 0)
      throw InvalidInput("loft::ActiveSetQpParams::max_iterations", "must be >= 0");
  }
};

/// Dense dual active-set solver for strictly convex QPs (Goldfarb & Idnani 1983), the default
/// `QpBackend` of the curve-network repair (dissertation 3.4.2: the QP (3.8, 3.6) for a fixed
/// labelling, and the 1D QPs 3.12–3.13 of 3.4.1).
///
/// The method keeps a dual-feasible pair (the minimiser of the objective on the active rows,
/// with non-negative multipliers) and adds the most violated row, dropping rows whose multiplier
/// would turn negative, until the iterate is primal feasible. It maintains
/// \f$J = L^{-T} Q\f$ and \f$R\f$ with \f$H = L L^T\f$ and \f$L^{-1} A_W^T = Q R\f$, updated by
/// Givens rotations, so a step costs \f$O(n^2)\f$ and one Cholesky factorisation is done per
/// solve.
///
/// **Warm start.** A set of rows `W` (given, or the rows tight at the hint `x`) is loaded first:
/// linearly dependent rows are skipped, the equality-constrained minimiser on `W` is computed,
/// and rows with negative multipliers are dropped until the pair is dual feasible. The dual
/// iteration then continues from there, so the answer is the same as from a cold start (the
/// optimum of a strictly convex QP is unique) while a good guess saves most of the steps. The
/// rows a warm start uses need not be feasible or correct: a wrong guess only costs time.
///
/// \tparam Scalar_ floating-point type
template <class Scalar_ = double>
class ActiveSetQp {
 public:
  using Scalar = Scalar_;                                                ///< Scalar type.
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< Dense vector.
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< Dense matrix.
  using Params = ActiveSetQpParams<Scalar>;                              ///< Parameter struct.

  /// A solver with default parameters.
  ActiveSetQp() = default;
  /// \param params the parameters (copied)
  /// \throws loft::InvalidInput if `params.check()` fails
  explicit ActiveSetQp(const Params& params) : m_params(params) { m_params.check(); }

  /// The parameters.
  const Params& params() const noexcept { return m_params; }
  /// Replaces the parameters. \throws loft::InvalidInput if `params.check()` fails
  void set_params(const Params& params) {
    params.check();
    m_params = params;
  }

  /// Solves `qp`, warm-started according to `params().warm_start`.
  /// \param qp the problem (`n` variables, `m` rows); `H` must be positive definite
  /// \param x `n`: on entry the warm-start hint (ignored for `WarmStart::None`, and when it is
  ///        not finite); on exit the solution (or the last iterate when the status is not
  ///        `Success`)
  /// \return `Info::Success`; `Info::InvalidInput` when the constraints are infeasible;
  ///         `Info::NumericalIssue` when `H` is not (numerically) positive definite;
  ///         `Info::NoConvergence` when `max_iterations` was reached
  /// \throws loft::InvalidInput when `qp.check()` fails or `x` has the wrong size
  Info solve(const QpProblem<Scalar>& qp, Eigen::Ref<Vector> x) {
    m_info = Info::NotComputed;  // until this solve returns
    check_inputs(qp, x);
    std::vector<int> warm;
    if (m_params.warm_start == WarmStart::FromHint && x.allFinite()) {
      const Scalar xn = x.size() > 0 ? x.cwiseAbs().maxCoeff() : Scalar(0);
      const Vector slack = qp.A * x - qp.b;
      for (Eigen::Index i = 0; i < qp.b.size(); ++i) {
        const Scalar s = slack(i);
        if (std::abs(s) <= m_params.hint_tolerance * scale(qp, i, xn))
          warm.push_back(static_cast<int>(i));
      }
    }
    return run(qp, x, warm);
  }

  /// Solves `qp` warm-started from the given rows.
  /// \param qp the problem; `H` must be positive definite
  /// \param x `n`: the solution on exit (its entry value is ignored)
  /// \param active indices of rows of `A` guessed active at the solution (any order; a wrong
  ///        guess costs time, never correctness)
  /// \return as `solve(qp, x)`
  /// \throws loft::InvalidInput when `qp.check()` fails, `x` has the wrong size or an index is
  ///         outside `[0, m)`
  Info solve(const QpProblem<Scalar>& qp, Eigen::Ref<Vector> x, const std::vector<int>& active) {
    m_info = Info::NotComputed;  // until this solve returns
    check_inputs(qp, x);
    for (int i : active)
      if (i < 0 || i >= qp.b.size())
        throw InvalidInput("loft::ActiveSetQp::solve", "warm-start row " + std::to_string(i) +
                                                           " is outside [0, " +
                                                           std::to_string(qp.b.size()) + ")");
    return run(qp, x, active);
  }

  /// The optional `QpBackend` capability (qp_backend.hpp): under `LabelQpMethod::Auto` the
  /// repair's label-fixed duals are solved by `LabelQpSolver`'s own method, the fast path.
  static constexpr bool direct_label_dual = true;

  /// Status of the last solve (`Info::NotComputed` before the first, or when it threw).
  Info info() const noexcept { return m_info; }
  /// Add and drop steps of the dual iteration in the last solve (not counting the loading of
  /// the warm-start rows, see `warm_start_rows()`). \throws loft::LogicError before a solve
  int iterations() const { return solved(m_iterations); }
  /// Rows loaded from the warm start in the last solve (after dropping dependent rows and rows
  /// with negative multipliers). \throws loft::LogicError before a solve
  int warm_start_rows() const { return solved(m_warm_rows); }
  /// Rows of `A` active at the solution of the last solve, in the order they were added.
  /// \throws loft::LogicError before a solve
  const std::vector<int>& active_set() const { return solved(m_active); }
  /// `m` Lagrange multipliers of the last solve: \f$\lambda \ge 0\f$, zero off the active set,
  /// \f$H x + g = A^T \lambda\f$. \throws loft::LogicError before a solve
  const Vector& multipliers() const { return solved(m_multipliers); }
  /// The objective \f$\tfrac12 x^T H x + g^T x\f$ at the returned `x`.
  /// \throws loft::LogicError before a solve
  Scalar objective() const { return solved(m_objective); }

 private:
  // `value` once a solve returned (docs/concepts.md, section 1)
  template <class T>
  const T& solved(const T& value) const {
    if (m_info == Info::NotComputed) throw LogicError("loft::ActiveSetQp", "no solve has run");
    return value;
  }

  static Scalar scale(const QpProblem<Scalar>& qp, Eigen::Index i, Scalar xn) {
    const Scalar an = qp.A.cols() > 0 ? qp.A.row(i).cwiseAbs().maxCoeff() : Scalar(0);
    return Scalar(1) + std::abs(qp.b(i)) + an * xn;
  }

  void check_inputs(const QpProblem<Scalar>& qp, const Eigen::Ref<Vector>& x) const {
    qp.check();
    if (x.size() != qp.g.size())
      throw InvalidInput("loft::ActiveSetQp::solve",
                         "x has size " + std::to_string(x.size()) +
                             ", expected n = " + std::to_string(qp.g.size()));
  }

  // Appends row p whose transformed normal is d = J^T a_p; zeroes d(q+1..n-1) by rotations.
  void add_row(int p, Vector& d) {
    const Eigen::Index n = m_J.rows();
    for (Eigen::Index j = n - 1; j > m_q; --j) {
      const Scalar a = d(j - 1), bb = d(j);
      if (bb == Scalar(0)) continue;
      const Scalar h = std::hypot(a, bb), c = a / h, s = bb / h;
      d(j - 1) = h;
      d(j) = Scalar(0);
      rotate_columns(j - 1, j, c, s);
    }
    m_R.col(m_q).head(m_q + 1) = d.head(m_q + 1);
    m_R.col(m_q).tail(n - m_q - 1).setZero();
    m_work_active.push_back(p);
    ++m_q;
  }

  // Removes the k-th active row and restores the triangular R.
  void drop_row(Eigen::Index k) {
    const Eigen::Index q = m_q;
    m_work_active.erase(m_work_active.begin() + k);
    for (Eigen::Index c = k; c + 1 < q; ++c) m_R.col(c).head(q) = m_R.col(c + 1).head(q);
    m_R.col(q - 1).setZero();
    for (Eigen::Index j = k; j + 1 < q; ++j) {
      const Scalar a = m_R(j, j), bb = m_R(j + 1, j);
      if (bb == Scalar(0)) continue;
      const Scalar h = std::hypot(a, bb), c = a / h, s = bb / h;
      for (Eigen::Index col = j; col + 1 < q; ++col) {
        const Scalar r0 = m_R(j, col), r1 = m_R(j + 1, col);
        m_R(j, col) = c * r0 + s * r1;
        m_R(j + 1, col) = -s * r0 + c * r1;
      }
      m_R(j + 1, j) = Scalar(0);
      rotate_columns(j, j + 1, c, s);
    }
    --m_q;
  }

  // J <- J G^T on columns (i, j) with G = [c s; -s c].
  void rotate_columns(Eigen::Index i, Eigen::Index j, Scalar c, Scalar s) {
    Scalar* ci = m_J.col(i).data();
    Scalar* cj = m_J.col(j).data();
    const Eigen::Index n = m_J.rows();
    for (Eigen::Index r = 0; r < n; ++r) {
      const Scalar a = ci[r], bb = cj[r];
      ci[r] = c * a + s * bb;
      cj[r] = -s * a + c * bb;
    }
  }

  bool dependent(const Vector& d) const {
    const Eigen::Index n = d.size();
    if (m_q >= n) return true;
    const Scalar dn = d.norm();
    return !(d.tail(n - m_q).norm() > Scalar(100) * std::numeric_limits<Scalar>::epsilon() * dn);
  }

  Info finish(const QpProblem<Scalar>& qp, Eigen::Ref<Vector> x, const Vector& xv,
              const std::vector<Scalar>& u, Info info) {
    x = xv;
    m_active = m_work_active;
    m_multipliers.setZero(qp.b.size());
    for (std::size_t k = 0; k < m_active.size(); ++k)
      m_multipliers(m_active[k]) = std::max(Scalar(0), u[k]);
    m_objective = qp.objective(xv);
    m_info = info;
    return info;
  }

  Info run(const QpProblem<Scalar>& qp, Eigen::Ref<Vector> x, const std::vector<int>& warm) {
    const Eigen::Index n = qp.g.size(), m = qp.b.size();
    m_iterations = 0;
    m_warm_rows = 0;
    m_q = 0;
    m_work_active.clear();
    std::vector<Scalar> u;
    Vector xv = Vector::Zero(n);
    if (n == 0) {
      for (Eigen::Index i = 0; i < m; ++i)
        if (qp.b(i) > m_params.feasibility_tolerance * (Scalar(1) + std::abs(qp.b(i))))
          return finish(qp, x, xv, u, Info::InvalidInput);
      return finish(qp, x, xv, u, Info::Success);
    }
    // H = L L^T; J = L^{-T}.
    Eigen::LLT<Matrix> llt(qp.H);
    if (llt.info() != Eigen::Success) return finish(qp, x, xv, u, Info::NumericalIssue);
    {
      const auto diag = llt.matrixLLT().diagonal();
      const Scalar dmax = diag.cwiseAbs().maxCoeff(), dmin = diag.cwiseAbs().minCoeff();
      if (!(dmin > std::sqrt(std::numeric_limits<Scalar>::epsilon()) * Scalar(1e-4) * dmax))
        return finish(qp, x, xv, u, Info::NumericalIssue);
    }
    m_J = llt.matrixU().solve(Matrix::Identity(n, n));
    m_R.setZero(n, n);
    const Vector x0 = -llt.solve(qp.g);
    xv = x0;
    std::vector<char> is_active(static_cast<std::size_t>(m), 0);
    Vector d(n);

    // Load the warm-start rows.
    if (!warm.empty()) {
      for (int p : warm) {
        if (is_active[static_cast<std::size_t>(p)]) continue;
        d.noalias() = m_J.transpose() * qp.A.row(p).transpose();
        if (dependent(d)) continue;
        add_row(p, d);
        is_active[static_cast<std::size_t>(p)] = 1;
      }
      while (m_q > 0) {
        Vector rhs(m_q);
        for (Eigen::Index k = 0; k < m_q; ++k) {
          const int p = m_work_active[static_cast<std::size_t>(k)];
          rhs(k) = qp.b(p) - qp.A.row(p).dot(x0);
        }
        const auto R = m_R.topLeftCorner(m_q, m_q).template triangularView<Eigen::Upper>();
        const Vector w = R.transpose().solve(rhs);
        const Vector uu = R.solve(w);
        Eigen::Index kmin = 0;
        if (uu.minCoeff(&kmin) >= Scalar(0)) {
          xv = x0 + m_J.leftCols(m_q) * w;
          u.assign(uu.data(), uu.data() + m_q);
          break;
        }
        is_active[static_cast<std::size_t>(m_work_active[static_cast<std::size_t>(kmin)])] = 0;
        drop_row(kmin);
      }
      m_warm_rows = static_cast<int>(m_q);
    }

    const int max_it = m_params.max_iterations > 0 ? m_params.max_iterations
                                                   : static_cast<int>(10 * (n + m) + 100);
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    Vector rownorm(m), rowinf(m), slack(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      rownorm(i) = std::max(qp.A.row(i).norm(), Scalar(1e-300));
      rowinf(i) = qp.A.row(i).cwiseAbs().maxCoeff();
    }
    Vector z(n), r, ap(n);
    for (;;) {
      // Step 1: the most violated row (normalised by its norm).
      const Scalar xn = xv.cwiseAbs().maxCoeff();
      int p = -1;
      Scalar worst = 0, sp = 0;
      slack.noalias() = qp.A * xv;
      slack -= qp.b;
      for (Eigen::Index i = 0; i < m; ++i) {
        if (is_active[static_cast<std::size_t>(i)]) continue;
        const Scalar s = slack(i);
        if (s >= -m_params.feasibility_tolerance * (Scalar(1) + std::abs(qp.b(i)) + rowinf(i) * xn))
          continue;
        const Scalar v = -s / rownorm(i);
        if (v > worst) {
          worst = v;
          p = static_cast<int>(i);
          sp = s;
        }
      }
      if (p < 0) return finish(qp, x, xv, u, Info::Success);
      ap = qp.A.row(p).transpose();
      u.push_back(Scalar(0));  // u+ = (u, 0)
      // Step 2: move towards satisfying row p.
      for (;;) {
        if (++m_iterations > max_it) {
          u.pop_back();
          return finish(qp, x, xv, u, Info::NoConvergence);
        }
        d.noalias() = m_J.transpose() * ap;
        const bool dep = dependent(d);
        if (!dep)
          z.noalias() = m_J.rightCols(n - m_q) * d.tail(n - m_q);
        else
          z.setZero();
        r = m_R.topLeftCorner(m_q, m_q).template triangularView<Eigen::Upper>().solve(d.head(m_q));
        Scalar t1 = inf;
        Eigen::Index k = -1;
        for (Eigen::Index j = 0; j < m_q; ++j)
          if (r(j) > Scalar(0)) {
            const Scalar ratio = u[static_cast<std::size_t>(j)] / r(j);
            if (ratio < t1) {
              t1 = ratio;
              k = j;
            }
          }
        const Scalar zn = z.dot(ap);
        const Scalar t2 = (dep || !(zn > Scalar(0))) ? inf : std::max(Scalar(0), -sp / zn);
        if (t1 == inf && t2 == inf) {
          u.pop_back();
          return finish(qp, x, xv, u, Info::InvalidInput);  // infeasible
        }
        const Scalar t = std::min(t1, t2);
        if (t2 < inf) xv.noalias() += t * z;
        for (Eigen::Index j = 0; j < m_q; ++j) u[static_cast<std::size_t>(j)] -= t * r(j);
        u.back() += t;
        if (t2 <= t1) {  // full step: row p joins the active set
          add_row(p, d);
          is_active[static_cast<std::size_t>(p)] = 1;
          break;
        }
        // partial step: drop the blocking row k and try again
        is_active[static_cast<std::size_t>(m_work_active[static_cast<std::size_t>(k)])] = 0;
        u.erase(u.begin() + k);
        drop_row(k);
        sp = ap.dot(xv) - qp.b(p);
      }
    }
  }

  Params m_params;
  Info m_info = Info::NotComputed;
  int m_iterations = 0;
  int m_warm_rows = 0;
  Scalar m_objective = Scalar(0);
  std::vector<int> m_active;
  std::vector<int> m_work_active;
  Vector m_multipliers;
  Matrix m_J, m_R;
  Eigen::Index m_q = 0;
};

LOFT_ASSERT_QP_BACKEND(ActiveSetQp<double>);

}  // namespace loft

#endif  // LOFT_REPAIR_QP_ACTIVE_SET_QP_HPP
