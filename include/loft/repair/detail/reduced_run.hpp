/// \file
/// \brief `loft::detail::ReducedRun`: one run of the repair's reduced label problem (dissertation
/// 3.5): the reduced problem of a set of shared vertices and fixed labels (a Schur reduction per
/// plane, eqs. 3.7–3.8), its solution by `GreedyLabelSolver`, the extension of the changes to
/// every vertex, and the shared vertices a re-run adds. `CurveNetworkRepair::compute` and
/// `TopologySiteAnalysis` (`compute`, `counterfactual`, `keep_cost`) run their problems with it.
#ifndef LOFT_REPAIR_DETAIL_REDUCED_RUN_HPP
#define LOFT_REPAIR_DETAIL_REDUCED_RUN_HPP

#include <algorithm>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "loft/core/parallel.hpp"
#include "loft/repair/discretize_planes.hpp"
#include "loft/repair/greedy_label_solver.hpp"
#include "loft/repair/initial_labels.hpp"
#include "loft/repair/label_problem.hpp"
#include "loft/repair/schur_reduction.hpp"

namespace loft {

/// A label fixed at a mesh vertex off the intersection lines (`CurveNetworkRepair::compute`).
struct FixedLabel {
  int plane = -1;   ///< the plane
  int vertex = -1;  ///< a vertex of `discretization().planes[plane]` that is not shared
  int label = -1;   ///< the label it must keep (present on the plane)
};

namespace detail {

/// The per-plane data that the reduced problems of a repair are built from (references to the
/// owner's data, valid while the view is used).
template <class Scalar>
struct ReducedPlanes {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Sparse = Eigen::SparseMatrix<Scalar>;                            ///< sparse matrix
  const Discretization<Scalar>& disc;                                    ///< the discretisation
  const std::vector<Matrix>& F;            ///< initial function per plane (`#V × n`)
  const std::vector<Sparse>& W;            ///< eq. 3.4 mass matrix per plane
  const std::vector<Sparse>& L;            ///< eq. 3.4 Laplacian per plane
  const std::vector<std::vector<int>>& R;  ///< labels present per plane (ascending)
  Scalar lambda;                           ///< λ of eq. 3.2
  Scalar epsilon;                          ///< margin ε of eq. 3.6
};

/// The reduced problem of one run and the Schur reductions behind it. The reductions are kept
/// across runs: a plane whose kept vertices did not change keeps its reduced block and inverse.
template <class Scalar>
class ReducedRun {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector

  /// Sets the problem's vertices: the shared vertices `S` (in this order), then `fixed`. Per
  /// plane the kept vertices are the holders of `S` on it, then its fixed vertices; the planes
  /// whose kept vertices changed since the last call are reduced again (parallel tasks, largest
  /// first).
  /// \return the number of planes reduced
  /// \throws loft::NumericalError if a reduction fails
  int set_vertices(const ReducedPlanes<Scalar>& d, const std::vector<int>& S,
                   const std::vector<FixedLabel>& fixed, int threads) {
    const int np = int(d.disc.planes.size());
    if (int(m_red.size()) != np) {
      m_red.clear();
      m_red.resize(std::size_t(np));
      m_red_kept.assign(std::size_t(np), {});
      m_N.assign(std::size_t(np), Matrix());
      m_Ninv.assign(std::size_t(np), Matrix());
    }
    m_kept.assign(std::size_t(np), {});
    m_index.assign(std::size_t(np), {});
    for (std::size_t s = 0; s < S.size(); ++s)
      for (const auto& h : d.disc.holders[std::size_t(S[s])]) {
        m_kept[std::size_t(h.first)].push_back(h.second);
        m_index[std::size_t(h.first)].push_back(int(s));
      }
    for (std::size_t k = 0; k < fixed.size(); ++k) {
      m_kept[std::size_t(fixed[k].plane)].push_back(fixed[k].vertex);
      m_index[std::size_t(fixed[k].plane)].push_back(int(S.size() + k));
    }
    m_vertices = S.size() + fixed.size();
    m_block.assign(std::size_t(np), -1);
    for (int p = 0, b = 0; p < np; ++p)
      if (!m_kept[std::size_t(p)].empty()) m_block[std::size_t(p)] = b++;
    std::vector<int> todo;
    for (int p = 0; p < np; ++p)
      if (!m_kept[std::size_t(p)].empty() && m_kept[std::size_t(p)] != m_red_kept[std::size_t(p)])
        todo.push_back(p);
    std::stable_sort(todo.begin(), todo.end(), [&](int a, int b) {
      return m_kept[std::size_t(a)].size() * d.R[std::size_t(a)].size() >
             m_kept[std::size_t(b)].size() * d.R[std::size_t(b)].size();
    });
    parallel_tasks(
        int(todo.size()),
        [&](int t) {
          const auto p = std::size_t(todo[std::size_t(t)]);
          if (!m_red[p]) m_red[p] = std::make_unique<SchurReduction<Scalar>>();
          m_red[p]->compute(d.W[p], d.L[p], int(d.R[p].size()), d.lambda, m_kept[p]);
          m_N[p] = m_red[p]->reduced();
          m_Ninv[p] = m_red[p]->reduced_inverse();
        },
        std::max(1, std::min(threads, int(todo.size()))));
    for (int p : todo) m_red_kept[std::size_t(p)] = m_kept[std::size_t(p)];
    return int(todo.size());
  }

  /// The reduced problem of the vertices of the last `set_vertices`: a block per plane with
  /// kept vertices, the candidates `allowed[g]` of a shared vertex `g` (only `(*pin)[g]` if
  /// `pin` is given and `(*pin)[g] >= 0`) and the label of a fixed vertex.
  LabelProblem<Scalar> problem(const ReducedPlanes<Scalar>& d, const std::vector<int>& S,
                               const std::vector<FixedLabel>& fixed,
                               const std::vector<std::vector<int>>& allowed,
                               const std::vector<int>* pin = nullptr) const {
    LabelProblem<Scalar> lp;
    lp.epsilon = d.epsilon;
    lp.entries.assign(m_vertices, {});
    lp.candidates.assign(m_vertices, {});
    int offset = 0;
    for (std::size_t p = 0; p < m_kept.size(); ++p) {
      if (m_kept[p].empty()) continue;
      const int m = int(d.R[p].size());
      lp.blocks.push_back(m_N[p]);
      lp.block_inverses.push_back(m_Ninv[p]);
      lp.block_offset.push_back(offset);
      lp.block_labels.push_back(d.R[p]);
      for (std::size_t k = 0; k < m_kept[p].size(); ++k) {
        typename LabelProblem<Scalar>::Entry e;
        e.block = m_block[p];
        e.offset = offset + int(k) * m;
        for (int i : d.R[p]) e.f.push_back(d.F[p](m_kept[p][k], i));
        lp.entries[std::size_t(m_index[p][k])].push_back(std::move(e));
      }
      offset += int(m_kept[p].size()) * m;
    }
    for (std::size_t s = 0; s < S.size(); ++s) {
      const auto g = std::size_t(S[s]);
      if (pin && (*pin)[g] >= 0)
        lp.candidates[s] = {(*pin)[g]};
      else
        lp.candidates[s] = allowed[g];
    }
    for (std::size_t k = 0; k < fixed.size(); ++k) lp.candidates[S.size() + k] = {fixed[k].label};
    return lp;
  }

  /// The change `g` (`#V × n`, 0 for absent labels and on planes without kept vertices) of
  /// plane `p` from the solution `x` of `lp` (a problem with the blocks of this run).
  void extend(const ReducedPlanes<Scalar>& d, const Vector& x, const LabelProblem<Scalar>& lp,
              int p, Matrix& G) const {
    const auto q = std::size_t(p);
    G.setZero(d.F[q].rows(), d.F[q].cols());
    if (m_block[q] < 0) return;
    const int m = int(d.R[q].size());
    const int o = lp.block_offset[std::size_t(m_block[q])];
    Matrix gK(Eigen::Index(m_kept[q].size()), m);
    for (Eigen::Index k = 0; k < gK.rows(); ++k)
      for (int i = 0; i < m; ++i) gK(k, i) = x(o + int(k) * m + i);
    const Matrix full = m_red[q]->extend(gK);
    for (int i = 0; i < m; ++i) G.col(d.R[q][std::size_t(i)]) = full.col(i);
  }

  /// The kept vertices of plane `p` (holders of the shared vertices, then fixed vertices).
  const std::vector<int>& kept(int p) const { return m_kept.at(std::size_t(p)); }
  /// The block of plane `p` in `problem()` (-1: no kept vertex).
  int block_of(int p) const { return m_block.at(std::size_t(p)); }

 private:
  std::vector<std::vector<int>> m_kept, m_index;  // per plane: kept vertices, problem vertex
  std::vector<int> m_block;                       // per plane: its block (-1: none)
  std::size_t m_vertices = 0;                     // vertices of the problem
  std::vector<std::unique_ptr<SchurReduction<Scalar>>> m_red;  // SimplicialLDLT is not movable
  std::vector<std::vector<int>> m_red_kept;                    // the kept vertices of m_red
  std::vector<Matrix> m_N, m_Ninv;                             // reduced block and inverse
};

/// The greedy parameters of a reduced run.
inline GreedyParams reduced_greedy_params(int max_iterations, int threads, bool region_moves,
                                          LabelQpMethod qp_method) {
  GreedyParams gp;
  gp.max_iterations = max_iterations;
  gp.threads = threads;
  gp.region_moves = region_moves;
  gp.qp_method = qp_method;
  return gp;
}

/// The re-run's additions: every shared vertex `g` with `bad[g]`, not `member(g)` and some
/// allowed label, ascending, each with the allowed label of the largest sum of the modified
/// functions `Fm` over the planes holding it.
template <class Scalar, class Matrix, class Member>
std::vector<std::pair<int, int>> rerun_additions(const Discretization<Scalar>& disc,
                                                 const std::vector<std::vector<int>>& allowed,
                                                 const std::vector<Matrix>& Fm,
                                                 const std::vector<char>& bad, Member member) {
  std::vector<std::pair<int, int>> out;
  for (std::size_t g = 0; g < disc.holders.size(); ++g) {
    if (!bad[g] || member(int(g)) || allowed[g].empty()) continue;
    out.push_back({int(g), argmax_label(allowed[g], [&](int i) {
                     Scalar sum = 0;
                     for (const auto& h : disc.holders[g])
                       sum += Fm[std::size_t(h.first)](h.second, i);
                     return sum;
                   })});
  }
  return out;
}

}  // namespace detail
}  // namespace loft

#endif  // LOFT_REPAIR_DETAIL_REDUCED_RUN_HPP
