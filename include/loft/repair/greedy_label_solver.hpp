/// \file
/// \brief `loft::GreedyLabelSolver`: greedy label updates for the repair problem (dissertation
/// 3.4.2), with the QP backend as a compile-time policy.
#ifndef LOFT_REPAIR_GREEDY_LABEL_SOLVER_HPP
#define LOFT_REPAIR_GREEDY_LABEL_SOLVER_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/progress.hpp"
#include "loft/repair/label_problem.hpp"
#include "loft/repair/label_qp.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/qp_backend.hpp"

namespace loft {

/// Which single-vertex flips `loft::GreedyLabelSolver` evaluates in each step.
enum class FlipCandidates {
  /// The flips across the tight constraints of the current QP solution (dissertation 3.4.2).
  Tight,
  /// Every vertex to every other label it allows (a larger neighbourhood; more QPs per step).
  All
};

/// Parameters of `loft::GreedyLabelSolver`.
struct GreedyParams {
  int max_iterations = 30;  ///< label flips at most (`fcm -m`), >= 0
  /// A constraint is tight when its slack is at most `tight_tolerance · (1 + |b|)`.
  double tight_tolerance = 1e-7;
  /// A flip is taken only if it lowers the energy by more than this relative amount.
  double min_decrease = 1e-10;
  int threads = 0;            ///< threads for the candidate QPs (0: all cores)
  ProgressCallback progress;  ///< stage `"repair.update"`
  /// The single flips evaluated per step (default: the dissertation's tight constraints).
  FlipCandidates candidates = FlipCandidates::Tight;
  /// Optional stronger search: when no single flip lowers the energy, also evaluate every pair
  /// of single flips (at two different vertices) and take the best pair if it does; the search
  /// then continues with single flips. Off by default (it costs O(flips²) QPs per step).
  bool pair_flips = false;
  /// Optional stronger search: when no single flip lowers the energy, also evaluate *region
  /// moves*. For each plane and label: grow the label at the k vertices of the plane nearest to
  /// switching to it (smallest margin of `f + g`), or shrink it at its k labelled vertices
  /// nearest to switching away (each to its runner-up); the same for one label on all planes at
  /// once; margins with the current changes `g` and once more with `g = 0`; k = 2..64, then
  /// growing by a quarter, and the whole list, refined around the best four. The best improving
  /// move is taken; if none improves, single-flip descents start from the best `region_kicks`
  /// moves. The search then continues with single flips. These moves are the discrete
  /// counterparts of offsetting one label's function over a plane, the cheap change when the
  /// decay length of eq. 3.4 exceeds the shapes (docs/repair.md, "Optimality"). Off by default
  /// (the dissertation's 3.4.2); on, a step costs up to a few hundred QPs per plane and label.
  bool region_moves = false;
  /// With `region_moves`: when no region move lowers the energy by itself, the best this many
  /// are each followed by a single-flip descent, and the lowest end point is taken if it lowers
  /// the energy (0: no descents).
  int region_kicks = 4;
  /// How the label-fixed QPs are solved (`LabelQpSolver::set_method`): `Auto` takes the fast
  /// dual method when the backend declares `direct_label_dual` (`loft::ActiveSetQp` does).
  LabelQpMethod qp_method = LabelQpMethod::Auto;
  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (max_iterations < 0)
      throw InvalidInput("loft::GreedyParams::max_iterations", "must be >= 0");
    if (!(tight_tolerance > 0))
      throw InvalidInput("loft::GreedyParams::tight_tolerance", "must be > 0");
    if (!(min_decrease >= 0))
      throw InvalidInput("loft::GreedyParams::min_decrease", "must be >= 0");
    if (region_kicks < 0) throw InvalidInput("loft::GreedyParams::region_kicks", "must be >= 0");
  }
};

/// Greedy search over labellings (dissertation 3.4.2): solve the QP of the current labelling
/// `L_k` (eq. 3.8 with 3.6), flip one vertex to a label of one of its tight constraints, solve
/// the QP of every such candidate, and move to the best one if it lowers the energy; stop when
/// no flip does or after `max_iterations` flips.
///
/// The result is a local minimum over single flips. It is the proven optimum (checked against
/// `loft::BranchAndBoundLabels` in the tests) when the energy is local, i.e. when the decay length
/// \f$\sqrt{m / 6\lambda}\f$ of eq. 3.4 (`m` labels) is small against the shapes (e.g. Bermano at
/// its λ 0.005); when it exceeds the whole shape (λ 0.005 on shapes of size 1), the optimum can be
/// a coordinated change of many vertices on several lines that no improving single flip reaches
/// (docs/repair.md, "Optimality"). `GreedyParams::region_moves` (grow or shrink one label over a
/// plane or over all planes at once) reaches the proven optimum there on every tested instance;
/// `GreedyParams::pair_flips` is a weaker optional search.
///
/// \tparam Scalar floating-point type
/// \tparam QpBackend a model of the `QpBackend` concept (qp/qp_backend.hpp), default
///         constructible; one instance is constructed per thread (backends need not be copyable)
template <class Scalar = double, class QpBackend = ActiveSetQp<Scalar>>
class GreedyLabelSolver {
  LOFT_ASSERT_QP_BACKEND(QpBackend);
  static_assert(std::is_same_v<typename QpBackend::Scalar, Scalar>,
                "loft::GreedyLabelSolver: the backend's Scalar must match");

 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< dense vector

  GreedyLabelSolver() = default;

  /// Runs the greedy search from `initial`.
  /// \param problem the reduced problem
  /// \param initial `|I|` initial labels, each in `problem.candidates[v]`
  /// \param params parameters (checked)
  /// \return `*this`
  /// \throws loft::InvalidInput on bad labels or parameters; loft::NumericalError if the QP
  ///         of the initial labelling fails
  GreedyLabelSolver& compute(const LabelProblem<Scalar>& problem, const std::vector<int>& initial,
                             const GreedyParams& params = {}) {
    params.check();
    m_info = Info::NotComputed;
    m_labels = initial;
    m_iterations = 0;
    m_qp_solves = 0;
    m_history.clear();
    const int nI = problem.num_vertices();
    if (int(initial.size()) != nI)
      throw InvalidInput("loft::GreedyLabelSolver::compute",
                         "expected one initial label per vertex");
    for (int v = 0; v < nI; ++v) {
      const auto& c = problem.candidates[std::size_t(v)];
      if (std::find(c.begin(), c.end(), initial[std::size_t(v)]) == c.end())
        throw InvalidInput("loft::GreedyLabelSolver::compute",
                           "initial label of vertex " + std::to_string(v) + " is not allowed");
    }
    m_tol = Scalar(params.tight_tolerance);
    m_qp.set_method(params.qp_method);
    prepare(problem);
    Solution cur = solve(problem, m_labels, {});
    ++m_qp_solves;
    if (cur.info != Info::Success)
      throw NumericalError(
          "loft::GreedyLabelSolver",
          std::string("the QP of the initial labels failed: ") + to_string(cur.info), cur.info);
    m_x = cur.x;
    m_energy = cur.energy;
    m_initial_energy = m_energy;
    m_history.push_back(m_energy);
    const int threads = params.threads <= 0 ? default_thread_count() : params.threads;
    bool converged = false;  // stopped because no move lowers the energy, not at the cap
    while (m_iterations < params.max_iterations) {
      report_progress(params.progress, "repair.update",
                      double(m_iterations) / std::max(1, params.max_iterations));
      // candidate flips from the tight constraints of the current solution
      std::set<std::pair<int, int>> cand;
      if (params.candidates == FlipCandidates::Tight) {
        for_each_row(problem, m_labels, [&](int v, int, int i, int plus, int minus, Scalar b) {
          const Scalar slack = m_x(plus) - m_x(minus) - b;
          if (slack > m_tol * (1 + std::abs(b))) return;
          const auto& c = problem.candidates[std::size_t(v)];
          if (std::find(c.begin(), c.end(), i) != c.end()) cand.insert({v, i});
        });
      } else {
        for (int v = 0; v < nI; ++v)
          for (int i : problem.candidates[std::size_t(v)])
            if (i != m_labels[std::size_t(v)]) cand.insert({v, i});
      }
      if (cand.empty()) {
        converged = true;
        break;
      }
      const std::vector<std::pair<int, int>> cl(cand.begin(), cand.end());
      std::vector<std::vector<std::pair<int, int>>> moves;
      for (const auto& c : cl) moves.push_back({c});
      bool accepted = try_moves(problem, moves, cur, params, threads);
      if (!accepted && params.pair_flips) {
        moves.clear();
        for (std::size_t a = 0; a < cl.size(); ++a)
          for (std::size_t c = a + 1; c < cl.size(); ++c)
            if (cl[a].first != cl[c].first) moves.push_back({cl[a], cl[c]});
        accepted = try_moves(problem, moves, cur, params, threads);
      }
      if (!accepted && params.region_moves) {
        accepted = region_step(problem, cur, params, threads);
      }
      if (!accepted) {
        converged = true;
        break;
      }
    }
    m_info = converged ? Info::Success : Info::NoConvergence;
    return *this;
  }

  /// The minimal energy `E(L)` of a labelling (the QP of eq. 3.8 with 3.6), solved as
  /// `compute` does. `prepare` must have run (it does in `compute`).
  /// \param problem the problem passed to `prepare`
  /// \param labels `|I|` labels
  /// \param energy receives `E(labels)`
  /// \param x if not null, receives the minimiser
  /// \return the status of the solve
  Info energy_of(const LabelProblem<Scalar>& problem, const std::vector<int>& labels,
                 Scalar& energy, Vector* x = nullptr) const {
    const Solution s = solve(problem, labels, {});
    energy = s.energy;
    if (x) *x = s.x;
    return s.info;
  }

  /// Factorises the blocks of `problem` (called by `compute`).
  /// \throws loft::NumericalError if a block is not positive definite
  void prepare(const LabelProblem<Scalar>& problem) {
    m_qp.set_tolerance(m_tol);
    m_qp.prepare(problem);
  }

  /// `Info::Success` when the search stopped because no move lowers the energy,
  /// `Info::NoConvergence` when it stopped at `GreedyParams::max_iterations` flips (the results
  /// are then the labels after the last flip), `Info::NotComputed` before `compute` or after it
  /// threw.
  Info info() const noexcept { return m_info; }
  /// The final labels (`|I|`). \throws loft::LogicError before `compute`
  const std::vector<int>& labels() const { return computed(m_labels); }
  /// The changes `x` at the solution (the QP minimiser of the final labels).
  /// \throws loft::LogicError before `compute`
  const Vector& solution() const { return computed(m_x); }
  /// The final energy `E(L)`. \throws loft::LogicError before `compute`
  Scalar energy() const { return computed(m_energy); }
  /// The energy of the initial labels. \throws loft::LogicError before `compute`
  Scalar initial_energy() const { return computed(m_initial_energy); }
  /// The energy after each accepted flip (first entry: the initial labels).
  /// \throws loft::LogicError before `compute`
  const std::vector<Scalar>& history() const { return computed(m_history); }
  /// Number of accepted flips. \throws loft::LogicError before `compute`
  int iterations() const { return computed(m_iterations); }
  /// Number of QPs solved. \throws loft::LogicError before `compute`
  int qp_solves() const { return computed(m_qp_solves); }

 private:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Solution = typename LabelQpSolver<Scalar, QpBackend>::Result;

  // `value` once `compute` ran (docs/concepts.md, section 1)
  template <class T>
  const T& computed(const T& value) const {
    if (m_info == Info::NotComputed)
      throw LogicError("loft::GreedyLabelSolver", "compute() has not run");
    return value;
  }

  template <class Fn>
  static void for_each_row(const LabelProblem<Scalar>& pb, const std::vector<int>& labels,
                           Fn&& fn) {
    LabelQpSolver<Scalar, QpBackend>::for_each_row(pb, labels, std::forward<Fn>(fn));
  }

  // Evaluates each move (a list of (vertex, label) flips) from the current labels and takes the
  // best one if it lowers the energy enough; returns whether it did.
  bool try_moves(const LabelProblem<Scalar>& problem,
                 const std::vector<std::vector<std::pair<int, int>>>& moves, Solution& cur,
                 const GreedyParams& params, int threads,
                 std::vector<std::pair<Scalar, std::size_t>>* ranked = nullptr) {
    if (ranked) ranked->clear();
    if (moves.empty()) return false;
    std::vector<Solution> sols(moves.size());
    const int nt = std::max(1, std::min<int>(threads, int(moves.size())));
    // a move is taken only below `accept`; without a ranking, a candidate whose dual bound
    // passes it is abandoned (its energy is then that bound, still above `accept`)
    const Scalar accept = m_energy - Scalar(params.min_decrease) * std::max(Scalar(1), m_energy);
    const Scalar cutoff = ranked ? std::numeric_limits<Scalar>::infinity() : accept;
    parallel_for(
        0, std::ptrdiff_t(moves.size()),
        [&](std::ptrdiff_t b, std::ptrdiff_t e) {
          std::vector<int> lab;
          for (std::ptrdiff_t k = b; k < e; ++k) {
            lab = m_labels;
            for (const auto& f : moves[std::size_t(k)]) lab[std::size_t(f.first)] = f.second;
            sols[std::size_t(k)] = solve(problem, lab, cur.working, cutoff);
          }
        },
        nt, 1);
    m_qp_solves += int(moves.size());
    std::size_t best = moves.size();
    for (std::size_t k = 0; k < moves.size(); ++k)
      if (sols[k].info == Info::Success &&
          (best == moves.size() || sols[k].energy < sols[best].energy))
        best = k;
    if (ranked) {
      for (std::size_t k = 0; k < moves.size(); ++k)
        if (sols[k].info == Info::Success) ranked->push_back({sols[k].energy, k});
      std::sort(ranked->begin(), ranked->end());
    }
    if (best == moves.size() || !(sols[best].energy < accept)) return false;
    for (const auto& f : moves[best]) m_labels[std::size_t(f.first)] = f.second;
    cur = std::move(sols[best]);
    m_x = cur.x;
    m_energy = cur.energy;
    m_history.push_back(m_energy);
    ++m_iterations;
    return true;
  }

  // Single-flip descents from the labels after the best `region_kicks` moves of `ranked`; takes
  // the lowest end point if it lowers the energy enough.
  bool descend_from(const LabelProblem<Scalar>& problem,
                    const std::vector<std::vector<std::pair<int, int>>>& moves,
                    const std::vector<std::pair<Scalar, std::size_t>>& ranked, Solution& cur,
                    const GreedyParams& params) {
    GreedyParams sub = params;
    sub.region_moves = false;
    sub.pair_flips = false;
    sub.progress = {};
    sub.max_iterations = params.max_iterations - m_iterations;
    Scalar best = m_energy - Scalar(params.min_decrease) * std::max(Scalar(1), m_energy);
    std::vector<int> best_labels;
    for (std::size_t r = 0; r < std::min(ranked.size(), std::size_t(params.region_kicks)); ++r) {
      std::vector<int> lab = m_labels;
      for (const auto& f : moves[ranked[r].second]) lab[std::size_t(f.first)] = f.second;
      GreedyLabelSolver inner;
      try {
        inner.compute(problem, lab, sub);
      } catch (const NumericalError&) {
        continue;  // the QP of this start failed: skip it, the current labels stay valid
      }
      m_qp_solves += inner.qp_solves();
      if (inner.energy() < best) best = inner.energy(), best_labels = inner.labels();
    }
    if (best_labels.empty()) return false;
    m_labels = std::move(best_labels);
    cur = solve(problem, m_labels, {});
    ++m_qp_solves;
    m_x = cur.x;
    m_energy = cur.energy;
    m_history.push_back(m_energy);
    ++m_iterations;
    return true;
  }

  using Flips = std::vector<std::pair<int, int>>;  // (vertex, new label)

  // One step of GreedyParams::region_moves: the prefixes of every region list at the sizes
  // 2..64, then growing by a quarter, and the whole list; then every size between the evaluated
  // neighbours of the best four; takes the best if it lowers the energy, else descends by single
  // flips from the best `region_kicks` (descend_from).
  bool region_step(const LabelProblem<Scalar>& problem, Solution& cur, const GreedyParams& params,
                   int threads) {
    const auto lists = region_lists(problem);
    std::vector<std::pair<std::size_t, std::size_t>> at;  // (list, k) of each move
    std::vector<Flips> moves;
    std::set<Flips> seen;
    auto add = [&](std::size_t l, std::size_t k) {
      Flips m(lists[l].begin(), lists[l].begin() + std::ptrdiff_t(k));
      std::sort(m.begin(), m.end());
      if (!seen.insert(m).second) return;
      moves.push_back(std::move(m));
      at.push_back({l, k});
    };
    auto coarse = [](std::size_t k, std::size_t n) {
      return k >= n ? n + 1 : k < 64 ? k + 1 : std::min(n, k + k / 4);
    };
    for (std::size_t l = 0; l < lists.size(); ++l)
      for (std::size_t k = 2; k <= lists[l].size(); k = coarse(k, lists[l].size())) add(l, k);
    std::vector<std::pair<Scalar, std::size_t>> ranked;  // (energy, move), lowest first
    if (try_moves(problem, moves, cur, params, threads, &ranked)) return true;
    // refine around the best coarse sizes
    const std::size_t first_refined = moves.size();
    for (std::size_t r = 0; r < std::min<std::size_t>(ranked.size(), 4); ++r) {
      const auto [l, k] = at[ranked[r].second];
      std::size_t lo = 2, hi = lists[l].size();
      for (std::size_t c = 2; c <= lists[l].size(); c = coarse(c, lists[l].size())) {
        if (c < k) lo = c;
        if (c > k) {
          hi = c;
          break;
        }
      }
      for (std::size_t c = lo + 1; c < hi; ++c) add(l, c);
    }
    if (moves.size() > first_refined) {
      const std::vector<Flips> refined(moves.begin() + std::ptrdiff_t(first_refined), moves.end());
      std::vector<std::pair<Scalar, std::size_t>> ranked2;
      if (try_moves(problem, refined, cur, params, threads, &ranked2)) return true;
      // the descents start from the best moves of either round
      for (const auto& r : ranked2) ranked.push_back({r.first, first_refined + r.second});
      std::sort(ranked.begin(), ranked.end());
    }
    return descend_from(problem, moves, ranked, cur, params);
  }

  // The flip lists of the region moves from the current labels and solution, each sorted by the
  // margin to switch (nearest first). Per plane p and label l: "grow l on p" (vertices of p not
  // labelled l, margin max f+g − (f+g)(l) on p) and "shrink l on p" (vertices labelled l, to
  // their runner-up on p); per label on all planes at once: grow (largest margin over the planes
  // of the vertex) and shrink (to the runner-up of the summed values). Margins with the current
  // changes g and, a second time, of the input values f alone.
  std::vector<Flips> region_lists(const LabelProblem<Scalar>& pb) const {
    std::vector<Flips> out;
    const int nI = pb.num_vertices();
    bool with_x = true;
    auto value = [&](const typename LabelProblem<Scalar>::Entry& e, int label) {
      const int local = pb.local_label(e.block, label);
      return e.f[std::size_t(local)] + (with_x ? m_x(e.offset + local) : Scalar(0));
    };
    auto allowed = [&](int v, int label) {
      const auto& c = pb.candidates[std::size_t(v)];
      return std::find(c.begin(), c.end(), label) != c.end();
    };
    using Item = std::pair<Scalar, std::pair<int, int>>;
    auto push = [&](std::vector<Item>& list) {
      if (list.size() < 2) return;
      std::sort(list.begin(), list.end());
      Flips f;
      for (const auto& it : list) f.push_back(it.second);
      out.push_back(std::move(f));
    };
    std::set<int> all_labels;
    for (const auto& r : pb.block_labels) all_labels.insert(r.begin(), r.end());
    for (int pass = 0; pass < 2; ++pass) {
      with_x = pass == 0;
      for (std::size_t b = 0; b < pb.blocks.size(); ++b)
        for (int label : pb.block_labels[b]) {
          std::vector<Item> grow, shrink;
          for (int v = 0; v < nI; ++v)
            for (const auto& e : pb.entries[std::size_t(v)]) {
              if (e.block != int(b)) continue;
              const int cur = m_labels[std::size_t(v)];
              if (cur != label) {
                if (allowed(v, label))
                  grow.push_back({value(e, cur) - value(e, label), {v, label}});
                continue;
              }
              int best = -1;
              Scalar bv = 0;
              for (int li : pb.block_labels[b])
                if (li != label && allowed(v, li) && (best < 0 || value(e, li) > bv))
                  best = li, bv = value(e, li);
              if (best >= 0) shrink.push_back({value(e, cur) - bv, {v, best}});
            }
          push(grow);
          push(shrink);
        }
      for (int label : all_labels) {
        std::vector<Item> grow, shrink;
        for (int v = 0; v < nI; ++v) {
          if (!allowed(v, label)) continue;
          const int cur = m_labels[std::size_t(v)];
          const auto& es = pb.entries[std::size_t(v)];
          if (cur != label) {
            Scalar margin = 0;
            for (const auto& e : es) margin = std::max(margin, value(e, cur) - value(e, label));
            grow.push_back({margin, {v, label}});
            continue;
          }
          int best = -1;
          Scalar bv = 0;
          for (int li : pb.candidates[std::size_t(v)]) {
            if (li == label) continue;
            Scalar sum = 0;
            for (const auto& e : es) sum += value(e, li) - value(e, label);
            if (best < 0 || sum > bv) best = li, bv = sum;
          }
          if (best >= 0) shrink.push_back({-bv, {v, best}});
        }
        push(grow);
        push(shrink);
      }
    }
    return out;
  }

  Solution solve(const LabelProblem<Scalar>& pb, const std::vector<int>& labels,
                 const std::vector<long>& warm,
                 Scalar cutoff = std::numeric_limits<Scalar>::infinity()) const {
    Solution out;
    QpBackend backend;
    m_qp.solve(pb, labels, warm, backend, out, cutoff);
    return out;
  }

  Info m_info = Info::NotComputed;
  Scalar m_tol = Scalar(1e-7);
  LabelQpSolver<Scalar, QpBackend> m_qp;
  std::vector<int> m_labels;
  Vector m_x;
  Scalar m_energy = 0, m_initial_energy = 0;
  std::vector<Scalar> m_history;
  int m_iterations = 0, m_qp_solves = 0;
};

}  // namespace loft

#endif  // LOFT_REPAIR_GREEDY_LABEL_SOLVER_HPP
