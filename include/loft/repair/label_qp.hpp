/// \file
/// \brief `loft::LabelQpSolver`: the label-fixed QP of the repair (dissertation eq. 3.8 with the
/// constraints 3.6) solved in its dual by constraint generation; shared by the greedy label
/// updates (3.4.2) and the exact branch and bound.
#ifndef LOFT_REPAIR_LABEL_QP_HPP
#define LOFT_REPAIR_LABEL_QP_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/repair/label_problem.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/qp_backend.hpp"
#include "loft/repair/qp/qp_problem.hpp"

namespace loft {

/// How `loft::LabelQpSolver` solves the bound-constrained dual of a label-fixed QP.
enum class LabelQpMethod {
  /// `Direct` when the backend declares the capability `direct_label_dual = true`
  /// (`loft::has_direct_label_dual_v`, as `loft::ActiveSetQp` does), else `Backend`.
  Auto,
  /// A built-in active-set method on the dual itself (Lawson–Hanson steps on
  /// \f$\min_{\mu \ge 0} \tfrac12 \mu^T Q \mu - b^T \mu\f$ over all rows, rows priced by the
  /// primal slacks): the Cholesky factor of \f$Q_{PP}\f$ over the positive multipliers is
  /// bordered when a row enters and updated by a rank-one update when one leaves, so no dense
  /// QP is refactorised. The backend is not called; if this path breaks down numerically the
  /// solve falls back to `Backend`.
  Direct,
  /// Constraint generation with the backend solving each working-set dual (the reference path).
  Backend
};

/// Solves \f$E(L) = \min_x x^T N x\f$ s.t. the constraints (3.6) of a (partial) labelling `L`
/// of a `loft::LabelProblem`, where `N = blockdiag(N_p)`.
///
/// Every constraint row has the form \f$x_{+} - x_{-} \ge b\f$ inside one block, so the dual
/// \f$\min_{\mu \ge 0} \tfrac12 \mu^T Q \mu - b_W^T \mu\f$ with
/// \f$Q = \tfrac12 A_W N^{-1} A_W^T\f$ over a working set `W` of rows is small (only rows that
/// can become active enter it) and needs only entries of the block inverses
/// \f$N_p^{-1}\f$, factorised once by `prepare`. The backend (a `QpBackend`) solves this
/// bound-constrained dual; \f$x = \tfrac12 N^{-1} A_W^T \mu\f$; violated rows are added (the
/// most violated half each round) until none is left, so the final `x` is the exact minimiser
/// of the full QP (KKT with zero multipliers off `W`). A warm start is a list of row keys
/// (`Result::working` of a related solve) that seed `W`.
///
/// `solve` is `const` and takes the backend by reference, so one prepared solver serves several
/// threads, each with its own backend.
///
/// **Fast path** (`LabelQpMethod::Direct`, the default with a backend that declares
/// `direct_label_dual`, as `loft::ActiveSetQp` does): instead of
/// handing every working-set dual to the backend (one dense factorisation per round), the dual
/// over all rows is solved by a primal active-set (Lawson–Hanson) iteration on the multipliers:
/// the positive set `P` starts from the warm keys, the upper Cholesky factor of \f$Q_{PP}\f$ is
/// bordered (\f$O(|P|^2)\f$) when the most violated rows enter and re-triangularised by Givens
/// rotations (\f$O(|P|^2)\f$) when a multiplier hits zero. The minimiser is the same (the QP is
/// strictly convex); only the route differs. Every dual iterate with \f$\mu \ge 0\f$ gives the
/// lower bound \f$b^T\mu - \tfrac12 \mu^T Q \mu \le E(L)\f$ (weak duality), and the bound
/// increases monotonically, so `solve(..., cutoff)` stops as soon as it exceeds `cutoff`.
///
/// \tparam Scalar floating-point type
/// \tparam QpBackend a model of the `QpBackend` concept (qp/qp_backend.hpp)
template <class Scalar, class QpBackend>
class LabelQpSolver {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< Dense vector.
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< Dense matrix.

  /// The outcome of one `solve`.
  struct Result {
    Info info = Info::NotComputed;                            ///< status of the solve
    Vector x;                                                 ///< the minimiser (`n`)
    Scalar energy = std::numeric_limits<Scalar>::infinity();  ///< \f$x^T N x\f$
    std::vector<long> working;  ///< keys of the rows with positive multipliers (a warm start)
    /// True when `solve(..., cutoff)` stopped early because the dual lower bound exceeded the
    /// cutoff: `energy` is then that bound (\f$\le E(L)\f$), `x` and `working` are not final.
    bool cut_off = false;
    int iterations = 0;   ///< dual steps (Direct: rows added or dropped; Backend: rounds)
    bool direct = false;  ///< whether the fast path (`LabelQpMethod::Direct`) produced it
  };

  /// A constraint row \f$x_{plus} - x_{minus} \ge b\f$ of eq. 3.6.
  struct Row {
    int plus = 0;   ///< column with coefficient +1 (the vertex's label on the plane)
    int minus = 0;  ///< column with coefficient -1 (the competing label)
    Scalar b = 0;   ///< right-hand side \f$f_i - f_{L(v)} + \varepsilon\f$
    long key = 0;   ///< identifies (vertex, plane entry, competing label) across labellings
  };

  /// \param tight_tolerance a row counts as satisfied when its slack is at least
  ///        `-tight_tolerance · (1 + |b|)` (> 0 and finite)
  /// \throws loft::InvalidInput if it is not
  explicit LabelQpSolver(Scalar tight_tolerance = Scalar(1e-7))
      : m_tol(checked_tolerance(tight_tolerance)) {}

  /// The feasibility tolerance (see the constructor).
  Scalar tolerance() const noexcept { return m_tol; }
  /// Sets the feasibility tolerance (> 0 and finite).
  /// \throws loft::InvalidInput if it is not (the tolerance is then unchanged)
  void set_tolerance(Scalar t) { m_tol = checked_tolerance(t); }
  /// How the dual is solved (default `LabelQpMethod::Auto`).
  LabelQpMethod method() const noexcept { return m_method; }
  /// Chooses how the dual is solved (all methods give the same minimiser to the tolerance).
  void set_method(LabelQpMethod method) noexcept { m_method = method; }
  /// Whether `solve` takes the fast path (`Direct`, or `Auto` with a backend that declares
  /// `direct_label_dual = true`; the capability is read from that member, never from the type).
  bool uses_direct() const noexcept {
    return m_method == LabelQpMethod::Direct ||
           (m_method == LabelQpMethod::Auto && has_direct_label_dual_v<QpBackend>);
  }

  /// Inverts the blocks of `problem` (using `problem.block_inverses` when it holds one inverse
  /// of the right size per block, else a Cholesky factorisation of each block).
  /// \throws loft::NumericalError if a block is not positive definite
  void prepare(const LabelProblem<Scalar>& problem) {
    m_ninv.clear();
    const bool given = problem.block_inverses.size() == problem.blocks.size();
    for (std::size_t b = 0; b < problem.blocks.size(); ++b) {
      const Matrix& B = problem.blocks[b];
      if (given && problem.block_inverses[b].rows() == B.rows() &&
          problem.block_inverses[b].cols() == B.cols()) {
        m_ninv.push_back(problem.block_inverses[b]);
        continue;
      }
      Eigen::LLT<Matrix> llt(B);
      if (llt.info() != Eigen::Success)
        throw NumericalError("loft::LabelQpSolver", "reduced energy block " + std::to_string(b) +
                                                        " is not positive definite");
      m_ninv.push_back(llt.solve(Matrix::Identity(B.rows(), B.cols())));
    }
    m_block_of.assign(std::size_t(problem.num_variables()), -1);
    for (std::size_t b = 0; b < problem.blocks.size(); ++b)
      for (Eigen::Index k = 0; k < problem.blocks[b].rows(); ++k)
        m_block_of[std::size_t(problem.block_offset[b] + k)] = int(b);
    m_off = problem.block_offset;
  }

  /// The key of the row (vertex `v`, entry `k` of `v`, competing label `label`).
  static long row_key(int v, int k, int label) { return (long(v) * 64 + k) * 4096 + label; }

  /// Calls `fn(v, entry, label, plus, minus, b)` for every constraint row of `labels`; vertices
  /// with a negative label have no rows (they are unconstrained).
  /// \throws loft::InvalidInput if a label is not present on a plane of its vertex
  template <class Fn>
  static void for_each_row(const LabelProblem<Scalar>& pb, const std::vector<int>& labels,
                           Fn&& fn) {
    for (int v = 0; v < pb.num_vertices(); ++v) {
      if (labels[std::size_t(v)] < 0) continue;
      const auto& ents = pb.entries[std::size_t(v)];
      for (int k = 0; k < int(ents.size()); ++k) {
        const auto& e = ents[std::size_t(k)];
        const int li = pb.local_label(e.block, labels[std::size_t(v)]);
        if (li < 0)
          throw InvalidInput("loft::LabelQpSolver",
                             "label " + std::to_string(labels[std::size_t(v)]) +
                                 " is not present on a plane of vertex " + std::to_string(v));
        for (int i = 0; i < int(e.f.size()); ++i) {
          if (i == li) continue;
          fn(v, k, pb.block_labels[std::size_t(e.block)][std::size_t(i)], e.offset + li,
             e.offset + i, e.f[std::size_t(i)] - e.f[std::size_t(li)] + pb.epsilon);
        }
      }
    }
  }

  /// Solves the QP of `labels` (`|I|` entries; a negative entry leaves its vertex
  /// unconstrained, which gives the relaxation used by the branch and bound).
  /// \param pb the problem passed to `prepare`
  /// \param labels the (partial) labelling
  /// \param warm row keys seeding the working set (may be empty)
  /// \param backend the QP backend for the dual
  /// \param out receives the result (its storage is reused)
  /// \return `out.info`: `Success`, or the backend's failure status
  Info solve(const LabelProblem<Scalar>& pb, const std::vector<int>& labels,
             const std::vector<long>& warm, QpBackend& backend, Result& out) const {
    return solve(pb, labels, warm, backend, out, std::numeric_limits<Scalar>::infinity());
  }

  /// As `solve(pb, labels, warm, backend, out)`, but on the fast path the solve stops as soon
  /// as the dual lower bound of the iterate exceeds `cutoff` (`out.cut_off` is then set and
  /// `out.energy` is the bound, so \f$E(L) \ge\f$ `out.energy` \f$>\f$ `cutoff`). A candidate
  /// that cannot beat an energy already found is thus abandoned early; the backend path ignores
  /// the cutoff. `cutoff = +inf` gives the full solve.
  Info solve(const LabelProblem<Scalar>& pb, const std::vector<int>& labels,
             const std::vector<long>& warm, QpBackend& backend, Result& out, Scalar cutoff) const {
    out.info = Info::NotComputed;
    out.working.clear();
    out.cut_off = false;
    out.direct = false;
    out.iterations = 0;
    std::vector<Row> rows;
    for_each_row(pb, labels, [&](int v, int k, int i, int plus, int minus, Scalar b) {
      rows.push_back({plus, minus, b, row_key(v, k, i)});
    });
    std::vector<int> W;
    if (!warm.empty()) {
      std::vector<long> keys(warm);
      std::sort(keys.begin(), keys.end());
      for (int r = 0; r < int(rows.size()); ++r)
        if (std::binary_search(keys.begin(), keys.end(), rows[std::size_t(r)].key)) W.push_back(r);
    }
    if (uses_direct() && solve_direct(pb, rows, W, cutoff, out)) return out.info;
    out.working.clear();
    out.cut_off = false;
    out.direct = false;
    return solve_backend(pb, rows, std::move(W), backend, out);
  }

 private:
  static Scalar checked_tolerance(Scalar t) {
    if (!(t > 0) || !std::isfinite(double(t)))
      throw InvalidInput("loft::LabelQpSolver", "the tolerance must be > 0 and finite");
    return t;
  }
  // The reference path: constraint generation, the backend solving each working-set dual.
  Info solve_backend(const LabelProblem<Scalar>& pb, const std::vector<Row>& rows,
                     std::vector<int> W, QpBackend& backend, Result& out) const {
    const int n = pb.num_variables();
    out.iterations = 0;
    Vector& x = out.x;
    x.setZero(n);
    Vector mu;
    std::vector<std::pair<Scalar, int>> viol;
    std::vector<char> inW(rows.size(), 0);
    QpProblem<Scalar> dual;
    for (int round = 0; round < 4 * int(rows.size()) + 10; ++round) {
      viol.clear();
      for (int r = 0; r < int(rows.size()); ++r) {
        const Row& rw = rows[std::size_t(r)];
        const Scalar s = x(rw.plus) - x(rw.minus) - rw.b;
        if (s < -m_tol * (1 + std::abs(rw.b))) viol.push_back({s, r});
      }
      if (viol.empty() && round > 0) break;
      if (viol.empty() && W.empty()) break;
      std::sort(viol.begin(), viol.end());
      std::fill(inW.begin(), inW.end(), char(0));
      for (int r : W) inW[std::size_t(r)] = 1;
      const std::size_t add = std::max<std::size_t>(1, viol.size() / 2 + 1);
      for (std::size_t k = 0; k < viol.size() && k < add; ++k)
        if (!inW[std::size_t(viol[k].second)]) W.push_back(viol[k].second);
      const int nw = int(W.size());
      dual.H.resize(nw, nw);
      dual.g.resize(nw);
      for (int a = 0; a < nw; ++a) {
        const Row& ra = rows[std::size_t(W[std::size_t(a)])];
        dual.g(a) = -ra.b;
        for (int c = 0; c <= a; ++c) {
          const Row& rc = rows[std::size_t(W[std::size_t(c)])];
          const Scalar q = (ninv(ra.plus, rc.plus) - ninv(ra.plus, rc.minus) -
                            ninv(ra.minus, rc.plus) + ninv(ra.minus, rc.minus)) /
                           2;
          dual.H(a, c) = dual.H(c, a) = q;
        }
      }
      dual.A.setIdentity(nw, nw);
      dual.b.setZero(nw);
      Vector m0 = Vector::Zero(nw);
      for (int a = 0; a < std::min<int>(nw, int(mu.size())); ++a) m0(a) = mu(a);
      const Info st = backend.solve(dual, m0);
      ++out.iterations;
      if (st != Info::Success) {
        out.info = st;
        return st;
      }
      mu = m0;
      x.setZero();
      for (int a = 0; a < nw; ++a) {
        const Scalar w = std::max(Scalar(0), mu(a)) / 2;
        if (w == 0) continue;
        const Row& ra = rows[std::size_t(W[std::size_t(a)])];
        const int b = m_block_of[std::size_t(ra.plus)];
        const int o = m_off[std::size_t(b)];
        x.segment(o, m_ninv[std::size_t(b)].rows()) +=
            w *
            (m_ninv[std::size_t(b)].col(ra.plus - o) - m_ninv[std::size_t(b)].col(ra.minus - o));
      }
    }
    out.info = Info::Success;
    out.energy = pb.energy(x);
    for (int a = 0; a < int(W.size()); ++a)
      if (a < mu.size() && mu(a) > 0)
        out.working.push_back(rows[std::size_t(W[std::size_t(a)])].key);
    return out.info;
  }

  // The entry of Q = 1/2 A N^{-1} A^T for rows a and c.
  Scalar qentry(const Row& ra, const Row& rc) const {
    return (ninv(ra.plus, rc.plus) - ninv(ra.plus, rc.minus) - ninv(ra.minus, rc.plus) +
            ninv(ra.minus, rc.minus)) /
           2;
  }

  // The factor of the fast path: the rows P in the factor (in factor order), Q_PP = R^T R
  // (top-left k x k), the multipliers mu and the subspace minimiser z (factor order).
  struct DirectFactor {
    std::vector<int> P;     // rows in the factor, in factor order
    std::vector<char> inP;  // per row: in P?
    Matrix R;               // upper factor: Q_PP = R^T R (top-left k x k)
    Vector mu, z, col;      // multipliers (factor order), subspace minimiser, work
    int k = 0;

    explicit DirectFactor(int m) : inP(std::size_t(m), 0) {}

    void reserve(int need) {
      if (R.rows() >= need) return;
      const int cap = std::max(need, std::max(16, 2 * int(R.rows())));
      Matrix t = Matrix::Zero(cap, cap);
      t.topLeftCorner(k, k) = R.topLeftCorner(k, k);
      R.swap(t);
      Vector a = Vector::Zero(cap);
      a.head(k) = mu.head(k);
      mu.swap(a);
      z.resize(cap);
      col.resize(cap);
    }
    // borders the factor with row r (multiplier 0); false if r is numerically dependent
    bool border(const LabelQpSolver& qp, const std::vector<Row>& rows, int r) {
      reserve(k + 1);
      const Row& rr = rows[std::size_t(r)];
      for (int i = 0; i < k; ++i) col(i) = qp.qentry(rows[std::size_t(P[std::size_t(i)])], rr);
      const Scalar qrr = qp.qentry(rr, rr);
      if (k > 0)
        R.topLeftCorner(k, k).template triangularView<Eigen::Upper>().transpose().solveInPlace(
            col.head(k));
      const Scalar d2 = qrr - (k > 0 ? col.head(k).squaredNorm() : Scalar(0));
      if (!(d2 > Scalar(1e-12) * qrr)) return false;
      R.col(k).head(k) = col.head(k);
      R(k, k) = std::sqrt(d2);
      mu(k) = 0;
      P.push_back(r);
      inP[std::size_t(r)] = 1;
      ++k;
      return true;
    }
    // removes position j from the factor: shift the columns, re-triangularise by rotations
    void remove(int j) {
      for (int c = j; c + 1 < k; ++c) {
        R.col(c).head(c + 2) = R.col(c + 1).head(c + 2);
        mu(c) = mu(c + 1);
        z(c) = z(c + 1);
      }
      for (int i = j; i + 1 < k; ++i) {
        const Scalar a = R(i, i), b = R(i + 1, i);
        if (b != Scalar(0)) {
          const Scalar h = std::hypot(a, b), c = a / h, sn = b / h;
          for (int cc = i; cc + 1 < k; ++cc) {
            const Scalar r0 = R(i, cc), r1 = R(i + 1, cc);
            R(i, cc) = c * r0 + sn * r1;
            R(i + 1, cc) = -sn * r0 + c * r1;
          }
        }
        R(i + 1, i) = 0;
      }
      R.col(k - 1).setZero();
      R.row(k - 1).head(k).setZero();
      inP[std::size_t(P[std::size_t(j)])] = 0;
      P.erase(P.begin() + j);
      --k;
    }
  };

  // The inner loop of the fast path: the minimiser on P, with Lawson–Hanson steps back to
  // mu >= 0 (rows whose multiplier reaches 0 leave P). `stepped`: some step was not zero.
  // Returns false when the iteration count `it` passes `max_it`.
  bool minimise_on_factor(DirectFactor& f, const std::vector<Row>& rows, int& it, int max_it,
                          bool& stepped) const {
    const int& k = f.k;
    Vector &mu = f.mu, &z = f.z;
    for (;;) {
      if (++it > max_it) return false;
      for (int i = 0; i < k; ++i) z(i) = rows[std::size_t(f.P[std::size_t(i)])].b;
      if (k > 0) {
        const auto U = f.R.topLeftCorner(k, k).template triangularView<Eigen::Upper>();
        U.transpose().solveInPlace(z.head(k));
        U.solveInPlace(z.head(k));
      }
      Scalar alpha = 1;
      int jmin = -1;
      for (int i = 0; i < k; ++i)
        if (z(i) <= 0) {
          const Scalar ratio = mu(i) / (mu(i) - z(i));
          if (jmin < 0 || ratio < alpha) {
            alpha = ratio;
            jmin = i;
          }
        }
      if (jmin < 0) {
        for (int i = 0; i < k; ++i) mu(i) = z(i);
        return true;
      }
      if (alpha > 0) stepped = true;
      for (int i = 0; i < k; ++i) mu(i) += alpha * (z(i) - mu(i));
      mu(jmin) = 0;
      const Scalar mmax = k > 0 ? mu.head(k).cwiseAbs().maxCoeff() : Scalar(0);
      for (int i = k - 1; i >= 0; --i)
        if (z(i) <= 0 && mu(i) <= Scalar(16) * std::numeric_limits<Scalar>::epsilon() * mmax)
          f.remove(i);
    }
  }

  // The primal iterate x = 1/2 N^{-1} A_P^T mu of the factor's rows and multipliers.
  void direct_primal(const DirectFactor& f, const std::vector<Row>& rows, Vector& x) const {
    x.setZero();
    for (int i = 0; i < f.k; ++i) {
      const Scalar w = f.mu(i) / 2;
      if (w == 0) continue;
      const Row& ra = rows[std::size_t(f.P[std::size_t(i)])];
      const int b = m_block_of[std::size_t(ra.plus)];
      const int o = m_off[std::size_t(b)];
      const Matrix& Ni = m_ninv[std::size_t(b)];
      x.segment(o, Ni.rows()) += w * (Ni.col(ra.plus - o) - Ni.col(ra.minus - o));
    }
  }

  // The rows outside P that x violates, most violated first.
  void violated_rows(const DirectFactor& f, const std::vector<Row>& rows, const Vector& x,
                     std::vector<std::pair<Scalar, int>>& viol) const {
    viol.clear();
    for (int r = 0; r < int(rows.size()); ++r) {
      if (f.inP[std::size_t(r)]) continue;
      const Row& rw = rows[std::size_t(r)];
      const Scalar s = x(rw.plus) - x(rw.minus) - rw.b;
      if (s < -m_tol * (1 + std::abs(rw.b))) viol.push_back({s, r});
    }
    std::sort(viol.begin(), viol.end());
  }

  // The fast path (see the class comment). Returns false on a numerical breakdown (a row that
  // cannot be bordered, no progress, the iteration limit); the caller then takes the backend
  // path, so the fast path can only cost time.
  bool solve_direct(const LabelProblem<Scalar>& pb, const std::vector<Row>& rows,
                    const std::vector<int>& warm_rows, Scalar cutoff, Result& out) const {
    const int n = pb.num_variables();
    const int m = int(rows.size());
    out.direct = true;
    DirectFactor f(m);
    const int& k = f.k;
    for (int r : warm_rows)
      if (!f.inP[std::size_t(r)]) f.border(*this, rows, r);  // a dependent warm row is skipped
    f.reserve(1);
    Vector& x = out.x;
    x.setZero(n);
    std::vector<std::pair<Scalar, int>> viol;
    std::vector<int> batch;  // rows added by the last pricing step
    const int max_it = 4 * m + 50;
    int it = 0;
    for (;;) {
      bool stepped = false;
      if (!minimise_on_factor(f, rows, it, max_it, stepped)) return false;
      if (!batch.empty() && !stepped &&
          std::none_of(batch.begin(), batch.end(), [&](int r) { return f.inP[std::size_t(r)]; }))
        return false;  // the rows just added all left again at a zero step: no progress
      out.iterations = it;
      Scalar bound = 0;
      for (int i = 0; i < k; ++i) bound += rows[std::size_t(f.P[std::size_t(i)])].b * f.mu(i);
      bound /= 2;
      direct_primal(f, rows, x);
      if (bound > cutoff) {
        out.cut_off = true;
        out.energy = bound;
        out.info = Info::Success;
        for (int i = 0; i < k; ++i)
          out.working.push_back(rows[std::size_t(f.P[std::size_t(i)])].key);
        return true;
      }
      violated_rows(f, rows, x, viol);
      if (viol.empty()) break;
      const std::size_t add = std::max<std::size_t>(1, viol.size() / 2 + 1);
      batch.clear();
      for (std::size_t q = 0; q < viol.size() && q < add; ++q)
        if (f.border(*this, rows, viol[q].second)) batch.push_back(viol[q].second);
      if (batch.empty()) return false;
    }
    out.info = Info::Success;
    // x^T N x = 1/2 mu^T A_P x, since N x = 1/2 A_P^T mu: O(|P|) instead of O(sum |N_p|^2)
    Scalar e = 0;
    for (int i = 0; i < k; ++i) {
      const Row& ra = rows[std::size_t(f.P[std::size_t(i)])];
      e += f.mu(i) * (x(ra.plus) - x(ra.minus));
    }
    out.energy = e / 2;
    for (int i = 0; i < k; ++i)
      if (f.mu(i) > 0) out.working.push_back(rows[std::size_t(f.P[std::size_t(i)])].key);
    return true;
  }

  Scalar ninv(int r, int c) const {
    const int b = m_block_of[std::size_t(r)];
    if (b != m_block_of[std::size_t(c)]) return Scalar(0);
    const int o = m_off[std::size_t(b)];
    return m_ninv[std::size_t(b)](r - o, c - o);
  }

  Scalar m_tol;
  LabelQpMethod m_method = LabelQpMethod::Auto;
  std::vector<Matrix> m_ninv;
  std::vector<int> m_block_of, m_off;
};

}  // namespace loft

#endif  // LOFT_REPAIR_LABEL_QP_HPP
