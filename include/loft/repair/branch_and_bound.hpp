/// \file
/// \brief `loft::BranchAndBoundLabels`: the exact reference of the label optimisation of the
/// curve-network repair on small instances (dissertation 3.4, table 3.2).
#ifndef LOFT_REPAIR_BRANCH_AND_BOUND_HPP
#define LOFT_REPAIR_BRANCH_AND_BOUND_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/core/progress.hpp"
#include "loft/repair/label_problem.hpp"
#include "loft/repair/label_qp.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/qp_backend.hpp"
#include "loft/repair/qp/qp_problem.hpp"

namespace loft {

/// Parameters of `loft::BranchAndBoundLabels` (plain struct with defaults).
/// \tparam Scalar floating-point type
template <class Scalar>
struct BranchAndBoundParams {
  /// A node is pruned when its bound is at least `incumbent - max(absolute_gap, relative_gap ·
  /// |incumbent|)`; the optimum is proven to within this gap. Both must be >= 0.
  Scalar absolute_gap = Scalar(1e-10);
  /// See `absolute_gap`.
  Scalar relative_gap = Scalar(1e-9);
  /// Stop after this many QP solves (the result is then the best labelling found, not proven
  /// optimal, and the status is `Info::NoConvergence`). Must be >= 1.
  long max_qp_solves = 1000000;
  /// Optional progress callback (stage `"repair.branch_and_bound"`, fraction of the search tree
  /// closed); may cancel, which throws `loft::Cancelled`.
  ProgressCallback progress;

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(absolute_gap >= 0))
      throw InvalidInput("loft::BranchAndBoundParams::absolute_gap", "must be >= 0");
    if (!(relative_gap >= 0))
      throw InvalidInput("loft::BranchAndBoundParams::relative_gap", "must be >= 0");
    if (max_qp_solves < 1)
      throw InvalidInput("loft::BranchAndBoundParams::max_qp_solves", "must be >= 1");
  }
};

/// Exact minimisation of \f$E(L)\f$, the optimal value of the label-fixed QP, over all labellings
/// \f$L\f$ of a vertex set \f$I\f$ (the mixed-integer problem of eqs. 3.6 and 3.8, which the
/// dissertation hands to a MIP solver for table 3.2), by depth-first branch and bound.
///
/// The problem is given generically by a *builder*: a callable that, for a partial assignment
/// `a` (`a[k]` is a label of `candidates[k]`, or -1 for "not yet decided"), returns the
/// `QpProblem` in which assigned vertices carry the constraints of their label and unassigned
/// ones carry a **relaxation** (for the repair: none of their constraints). Two signatures are
/// accepted:
/// - `QpProblem<Scalar> build(const std::vector<int>& a)`, or
/// - `void build(const std::vector<int>& a, QpProblem<Scalar>& qp)` (reuse the storage).
///
/// Correctness needs only that the relaxation's feasible set contains those of all its
/// completions, so that its optimum is a lower bound; for a full assignment the QP is the exact
/// \f$E(L)\f$ (as \f$\tfrac12 x^T H x + g^T x\f$; the repair's `H = 2N`, `g = 0` makes it the
/// energy \f$g^T N g\f$). Vertices are branched in index order; children are explored in order of
/// their bounds, each QP warm-started from its parent's solution. A labelling whose QP is
/// infeasible is skipped.
///
/// \tparam Scalar floating-point type
/// \tparam QpBackend a model of the `QpBackend` concept (qp/qp_backend.hpp)
template <class Scalar = double, class QpBackend = ActiveSetQp<Scalar>>
class BranchAndBoundLabels {
  LOFT_ASSERT_QP_BACKEND(QpBackend);
  static_assert(std::is_same_v<typename QpBackend::Scalar, Scalar>,
                "loft::BranchAndBoundLabels: QpBackend::Scalar must equal Scalar");

 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< Dense vector.
  using Params = BranchAndBoundParams<Scalar>;              ///< Parameter struct.

  /// Uses a default-constructed backend.
  BranchAndBoundLabels() = default;
  /// \param backend the QP backend (copied)
  explicit BranchAndBoundLabels(QpBackend backend) : m_backend(std::move(backend)) {}

  /// Runs the search.
  /// \param candidates `|I|` lists: the labels allowed at each vertex (\f$R_v\f$), non-empty
  /// \param build the builder (see the class documentation)
  /// \param params the parameters
  /// \param initial optional `|I|` labels (e.g. the greedy result of 3.4.2) whose energy is
  ///        the first incumbent; empty for none
  /// \return `*this`; `info()` is `Success` when the optimum is proven, `NoConvergence` when
  ///         `max_qp_solves` was reached, `InvalidInput` when no labelling is feasible,
  ///         `NumericalIssue` when the backend failed
  /// \throws loft::InvalidInput for an empty candidate list, a bad `initial`, a builder whose QP
  ///         fails `check()`, or bad `params`; loft::Cancelled if the progress callback cancels
  template <class Builder>
  BranchAndBoundLabels& compute(const std::vector<std::vector<int>>& candidates, Builder&& build,
                                const Params& params = Params(),
                                const std::vector<int>& initial = {}) {
    start(candidates, params, initial);
    const std::size_t N = candidates.size();

    std::vector<int> assign(N, -1);
    Vector x;
    Scalar root = 0;
    if (!evaluate(build, assign, Vector(), root, x)) {
      m_info =
          m_failed ? Info::NumericalIssue : (m_stopped ? Info::NoConvergence : Info::InvalidInput);
      return *this;
    }
    m_root_bound = root;
    if (!initial.empty()) {
      Vector xi;
      Scalar e = 0;
      if (evaluate(build, initial, x, e, xi)) {
        m_best = e;
        m_labels = initial;
        m_solution = xi;
      }
    }
    if (N == 0) {
      m_best = root;
      m_solution = x;
    } else if (!m_failed && !m_stopped) {
      search(build, assign, 0, x, 1.0);
    }
    finish();
    return *this;
  }

  /// Runs the search on the repair's own problem (the fast path used by the tests): the QPs
  /// are solved in their dual by `loft::LabelQpSolver` (block inverses factorised once, each
  /// child warm-started from its parent's working set), and the branching is dynamic: a node
  /// whose relaxed solution already satisfies, for every undecided vertex, all constraints of
  /// one of its candidate labels is solved (that labelling is feasible at the bound, so its
  /// energy is re-computed exactly and the subtree is closed); otherwise the search branches on
  /// the undecided vertex whose constraints are violated most. Children are explored depth
  /// first in order of their bounds. Same results, statuses and statistics as the generic
  /// `compute`.
  /// \param problem the reduced repair problem (`CurveNetworkRepair::label_problem()`)
  /// \param params the parameters
  /// \param initial optional `|I|` labels (e.g. the greedy result) giving the first incumbent
  /// \return `*this`
  /// \throws loft::InvalidInput for a vertex without candidates, a bad `initial` or bad
  ///         `params`; loft::NumericalError if a block is not positive definite;
  ///         loft::Cancelled if the progress callback cancels
  BranchAndBoundLabels& compute(const LabelProblem<Scalar>& problem,
                                const Params& params = Params(),
                                const std::vector<int>& initial = {}) {
    start(problem.candidates, params, initial);
    const std::size_t N = problem.candidates.size();
    m_lqp.set_tolerance(Scalar(1e-7));
    m_lqp.prepare(problem);
    std::vector<int> assign(N, -1);
    Result root;
    if (!lsolve(problem, assign, {}, root)) {
      finish();
      return *this;
    }
    m_root_bound = root.energy;
    if (!initial.empty()) {
      Result r;
      if (lsolve(problem, initial, root.working, r) && r.energy < m_best) {
        m_best = r.energy;
        m_labels = initial;
        m_solution = r.x;
      }
    }
    if (!m_failed && !m_stopped) lsearch(problem, assign, root, 1.0);
    finish();
    return *this;
  }

  /// Status of the last `compute`.
  Info info() const noexcept { return m_info; }
  /// True when the last search closed the whole tree (the result is optimal within the gap).
  bool proven_optimal() const noexcept { return m_info == Info::Success; }
  /// The best labelling found, `|I|` labels (empty if none was found).
  /// \throws loft::LogicError before `compute`
  const std::vector<int>& labels() const { return solved(m_labels); }
  /// Its QP optimum \f$\tfrac12 x^T H x + g^T x\f$ (\f$+\infty\f$ if none was found).
  /// \throws loft::LogicError before `compute`
  Scalar objective() const { return solved(m_best); }
  /// The QP solution of the best labelling (size `n`).
  /// \throws loft::LogicError before `compute`
  const Vector& solution() const { return solved(m_solution); }
  /// The bound at the root (all vertices unassigned).
  /// \throws loft::LogicError before `compute`
  Scalar root_bound() const { return solved(m_root_bound); }
  /// Search-tree nodes expanded (vertices branched on).
  /// \throws loft::LogicError before `compute`
  long nodes() const { return solved(m_nodes); }
  /// QP solves made.
  /// \throws loft::LogicError before `compute`
  long qp_solves() const { return solved(m_qp_solves); }
  /// The backend (for its statistics).
  const QpBackend& backend() const noexcept { return m_backend; }

 private:
  // `value` once `compute` returned (docs/concepts.md, section 1)
  template <class T>
  const T& solved(const T& value) const {
    if (m_info == Info::NotComputed)
      throw LogicError("loft::BranchAndBoundLabels", "compute() has not run");
    return value;
  }

  template <class Builder>
  QpProblem<Scalar> make(Builder& build, const std::vector<int>& a) {
    if constexpr (std::is_invocable_r_v<QpProblem<Scalar>, Builder&, const std::vector<int>&>) {
      return build(a);
    } else {
      static_assert(std::is_invocable_v<Builder&, const std::vector<int>&, QpProblem<Scalar>&>,
                    "loft::BranchAndBoundLabels: the builder must be callable as "
                    "QpProblem<Scalar>(const std::vector<int>&) or "
                    "void(const std::vector<int>&, QpProblem<Scalar>&)");
      build(a, m_qp);
      return std::move(m_qp);
    }
  }

  // Solves the QP of assignment `a`; false if infeasible, failed or over the solve budget.
  template <class Builder>
  bool evaluate(Builder& build, const std::vector<int>& a, const Vector& hint, Scalar& value,
                Vector& x) {
    if (m_qp_solves >= m_params.max_qp_solves) {
      m_stopped = true;
      return false;
    }
    ++m_qp_solves;
    QpProblem<Scalar> qp = make(build, a);
    const Eigen::Index n = qp.g.size();
    x = hint.size() == n ? hint : Vector(Vector::Zero(n));
    const Info st = m_backend.solve(qp, x);
    if (st == Info::Success) value = qp.objective(x);
    if constexpr (!std::is_invocable_r_v<QpProblem<Scalar>, Builder&, const std::vector<int>&>)
      m_qp = std::move(qp);  // give the storage back to the builder
    if (st == Info::InvalidInput) return false;
    if (st != Info::Success) {
      m_failed = true;
      return false;
    }
    return true;
  }

  bool pruned(Scalar bound) const {
    if (!std::isfinite(static_cast<double>(m_best))) return false;
    const Scalar gap = std::max(m_params.absolute_gap, m_params.relative_gap * std::abs(m_best));
    return bound >= m_best - gap;
  }

  template <class Builder>
  void search(Builder& build, std::vector<int>& assign, std::size_t depth, const Vector& xparent,
              double weight) {
    ++m_nodes;
    const auto& cand = m_candidates[depth];
    struct Child {
      Scalar value;
      int label;
      Vector x;
    };
    std::vector<Child> children;
    children.reserve(cand.size());
    for (int label : cand) {
      assign[depth] = label;
      Child c{Scalar(0), label, Vector()};
      const bool ok = evaluate(build, assign, xparent, c.value, c.x);
      if (m_failed || m_stopped) {
        assign[depth] = -1;
        return;
      }
      if (ok) children.push_back(std::move(c));
    }
    std::stable_sort(children.begin(), children.end(),
                     [](const Child& a, const Child& b) { return a.value < b.value; });
    const double w = weight / static_cast<double>(std::max<std::size_t>(1, cand.size()));
    const bool leaf = depth + 1 == assign.size();
    m_closed += w * static_cast<double>(cand.size() - children.size());  // infeasible children
    for (std::size_t i = 0; i < children.size(); ++i) {
      Child& c = children[i];
      if (pruned(c.value)) {  // sorted: the remaining children are pruned too
        m_closed += w * static_cast<double>(children.size() - i);
        break;
      }
      assign[depth] = c.label;
      if (leaf) {
        m_best = c.value;
        m_labels = assign;
        m_solution = c.x;
        m_closed += w;
      } else {
        search(build, assign, depth + 1, c.x, w);  // closes weight w when it returns normally
        if (m_failed || m_stopped) break;
      }
    }
    assign[depth] = -1;
    report_progress(m_params.progress, "repair.branch_and_bound", std::min(1.0, m_closed));
  }

  using Result = typename LabelQpSolver<Scalar, QpBackend>::Result;

  void start(const std::vector<std::vector<int>>& candidates, const Params& params,
             const std::vector<int>& initial) {
    m_info = Info::NotComputed;  // until this compute returns
    params.check();
    const char* where = "loft::BranchAndBoundLabels::compute";
    const std::size_t N = candidates.size();
    for (std::size_t k = 0; k < N; ++k)
      if (candidates[k].empty())
        throw InvalidInput(where, "vertex " + std::to_string(k) + " has no candidate label");
    if (!initial.empty()) {
      if (initial.size() != N)
        throw InvalidInput(where, "initial has " + std::to_string(initial.size()) +
                                      " labels, expected " + std::to_string(N));
      for (std::size_t k = 0; k < N; ++k)
        if (std::find(candidates[k].begin(), candidates[k].end(), initial[k]) ==
            candidates[k].end())
          throw InvalidInput(where, "initial label " + std::to_string(initial[k]) + " of vertex " +
                                        std::to_string(k) + " is not one of its candidates");
    }
    m_params = params;
    m_candidates = candidates;
    m_info = Info::NotComputed;
    m_nodes = 0;
    m_qp_solves = 0;
    m_stopped = false;
    m_failed = false;
    m_best = std::numeric_limits<Scalar>::infinity();
    m_labels.clear();
    m_solution.resize(0);
    m_closed = 0.0;
    m_root_bound = Scalar(0);
  }

  void finish() {
    if (m_failed)
      m_info = Info::NumericalIssue;
    else if (m_stopped)
      m_info = Info::NoConvergence;
    else
      m_info = std::isfinite(static_cast<double>(m_best)) ? Info::Success : Info::InvalidInput;
  }

  // the label QP of a partial assignment; false if failed or over the solve budget
  bool lsolve(const LabelProblem<Scalar>& pb, const std::vector<int>& a,
              const std::vector<long>& warm, Result& r) {
    if (m_qp_solves >= m_params.max_qp_solves) {
      m_stopped = true;
      return false;
    }
    ++m_qp_solves;
    if (m_lqp.solve(pb, a, warm, m_backend, r) != Info::Success) {
      m_failed = true;
      return false;
    }
    return true;
  }

  // Largest violation, at x, of the constraints of `label` at vertex v (<= 0: all satisfied
  // within the tolerance).
  Scalar violation(const LabelProblem<Scalar>& pb, int v, int label, const Vector& x) const {
    Scalar worst = -std::numeric_limits<Scalar>::infinity();
    for (const auto& e : pb.entries[std::size_t(v)]) {
      const int li = pb.local_label(e.block, label);
      if (li < 0) return std::numeric_limits<Scalar>::infinity();
      const Scalar top = e.f[std::size_t(li)] + x(e.offset + li);
      for (int i = 0; i < int(e.f.size()); ++i) {
        if (i == li) continue;
        const Scalar b = e.f[std::size_t(i)] - e.f[std::size_t(li)] + pb.epsilon;
        const Scalar viol = e.f[std::size_t(i)] + x(e.offset + i) + pb.epsilon - top -
                            m_lqp.tolerance() * (1 + std::abs(b));
        worst = std::max(worst, viol);
      }
    }
    return worst;
  }

  void lsearch(const LabelProblem<Scalar>& pb, std::vector<int>& assign, const Result& node,
               double weight) {
    ++m_nodes;
    // complete the undecided vertices whose constraints the relaxed solution already meets
    std::vector<int> full = assign;
    int branch = -1;
    Scalar branch_viol = 0;
    for (std::size_t v = 0; v < assign.size(); ++v) {
      if (assign[v] >= 0) continue;
      Scalar least = std::numeric_limits<Scalar>::infinity();
      int arg = -1;
      for (int l : m_candidates[v]) {
        const Scalar viol = violation(pb, int(v), l, node.x);
        if (viol < least) {
          least = viol;
          arg = l;
        }
      }
      if (least <= 0) {
        full[v] = arg;
      } else if (branch < 0 || least > branch_viol) {
        branch = int(v);
        branch_viol = least;
      }
    }
    if (branch < 0) {  // feasible at the bound: the subtree's optimum is this labelling
      Result r;
      const bool done = full == assign;
      if (done || lsolve(pb, full, node.working, r)) {
        const Result& leaf = done ? node : r;
        if (leaf.energy < m_best) {
          m_best = leaf.energy;
          m_labels = full;
          m_solution = leaf.x;
        }
      }
      m_closed += weight;
      report_progress(m_params.progress, "repair.branch_and_bound", std::min(1.0, m_closed));
      return;
    }
    const auto& cand = m_candidates[std::size_t(branch)];
    std::vector<std::pair<Result, int>> children(cand.size());
    for (std::size_t c = 0; c < cand.size(); ++c) {
      assign[std::size_t(branch)] = cand[c];
      children[c].second = cand[c];
      if (!lsolve(pb, assign, node.working, children[c].first)) {
        assign[std::size_t(branch)] = -1;
        return;
      }
    }
    std::stable_sort(children.begin(), children.end(),
                     [](const auto& a, const auto& b) { return a.first.energy < b.first.energy; });
    const double w = weight / static_cast<double>(cand.size());
    for (std::size_t i = 0; i < children.size(); ++i) {
      if (pruned(children[i].first.energy)) {
        m_closed += w * static_cast<double>(children.size() - i);
        break;
      }
      assign[std::size_t(branch)] = children[i].second;
      lsearch(pb, assign, children[i].first, w);
      if (m_failed || m_stopped) break;
    }
    assign[std::size_t(branch)] = -1;
    report_progress(m_params.progress, "repair.branch_and_bound", std::min(1.0, m_closed));
  }

  QpBackend m_backend;
  Params m_params;
  LabelQpSolver<Scalar, QpBackend> m_lqp;
  std::vector<std::vector<int>> m_candidates;
  QpProblem<Scalar> m_qp;
  Info m_info = Info::NotComputed;
  std::vector<int> m_labels;
  Vector m_solution;
  Scalar m_best = std::numeric_limits<Scalar>::infinity();
  Scalar m_root_bound = Scalar(0);
  long m_nodes = 0;
  long m_qp_solves = 0;
  bool m_stopped = false;
  bool m_failed = false;
  double m_closed = 0.0;
};

}  // namespace loft

#endif  // LOFT_REPAIR_BRANCH_AND_BOUND_HPP
