/// \file
/// \brief `loft::LabelProblem`: the reduced mixed-integer problem of the repair (dissertation
/// eqs. 3.6 and 3.8) and the QP it becomes once the labels are fixed.
#ifndef LOFT_REPAIR_LABEL_PROBLEM_HPP
#define LOFT_REPAIR_LABEL_PROBLEM_HPP

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/repair/qp/qp_problem.hpp"

namespace loft {

/// The reduced repair problem over a vertex set `I` (eq. 3.8 with the constraints 3.6).
///
/// The unknowns are the changes `g_p(v, i)` of the vector function of each plane `p` at the
/// vertices `v ∈ I` on `p`, for the labels `i ∈ R_p` present on `p`, stacked plane by plane
/// (`blocks`). The energy is \f$ \sum_p g_p^T N_p g_p \f$ with the reduced matrices `N_p`
/// (`loft::SchurReduction`). For a labelling `L` (one label `L(v) ∈ R_v` per vertex) the
/// constraints are, for every plane `p ∋ v` and `i ∈ R_p \setminus L(v)`,
/// \f$ g_p(v, L(v)) + f_p(v, L(v)) \ge g_p(v, i) + f_p(v, i) + \varepsilon \f$.
template <class Scalar = double>
struct LabelProblem {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector

  /// One plane holding a vertex of `I`.
  struct Entry {
    int block = -1;         ///< the plane's block
    int offset = -1;        ///< index in `x` of `g_p(v, R_p[0])`; label `R_p[k]` is at `offset + k`
    std::vector<Scalar> f;  ///< `|R_p|` initial values `f_p(v, R_p[k])`
  };

  std::vector<Matrix> blocks;  ///< `N_p`, `(|I_p| |R_p|)²` each
  /// Optional `N_p^{-1}` per block (e.g. `SchurReduction::reduced_inverse`); when empty the
  /// solvers invert the blocks themselves.
  std::vector<Matrix> block_inverses;
  std::vector<int> block_offset;               ///< first index of each block in `x`
  std::vector<std::vector<int>> block_labels;  ///< `R_p`, increasing, per block
  std::vector<std::vector<Entry>> entries;     ///< per vertex of `I`: the planes `P_v`
  std::vector<std::vector<int>> candidates;    ///< per vertex: the labels `R_v` allowed
  Scalar epsilon = Scalar(1e-4);               ///< the margin ε of eq. 3.6

  /// `|I|`.
  int num_vertices() const { return static_cast<int>(entries.size()); }
  /// Total number of unknowns.
  int num_variables() const {
    return blocks.empty() ? 0 : block_offset.back() + static_cast<int>(blocks.back().rows());
  }

  /// Local index of `label` in the block's label list, or -1.
  int local_label(int block, int label) const {
    const auto& r = block_labels[std::size_t(block)];
    const auto it = std::lower_bound(r.begin(), r.end(), label);
    return it != r.end() && *it == label ? int(it - r.begin()) : -1;
  }

  /// The label-fixed QP: `H = 2 blockdiag(N_p)`, `g = 0`, one row per constraint of eq. 3.6.
  /// \param labels `|I|` labels, `labels[v] ∈ candidates[v]`
  /// \param rows if not null, receives for each row its (vertex, entry, label)
  /// \throws loft::InvalidInput if a label is not allowed at its vertex
  QpProblem<Scalar> qp(const std::vector<int>& labels,
                       std::vector<std::array<int, 3>>* rows = nullptr) const {
    QpProblem<Scalar> q;
    const int n = num_variables();
    q.H = Matrix::Zero(n, n);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const int o = block_offset[b];
      const int s = int(blocks[b].rows());
      q.H.block(o, o, s, s) = 2 * blocks[b];
    }
    q.g = Vector::Zero(n);
    fill_constraints(labels, q, rows);
    return q;
  }

  /// First row of each vertex's constraints in `qp()` (size `|I| + 1`; the last entry is `m`).
  std::vector<int> row_starts() const {
    std::vector<int> st(entries.size() + 1, 0);
    for (std::size_t v = 0; v < entries.size(); ++v) {
      int c = 0;
      for (const auto& e : entries[v]) c += int(e.f.size()) - 1;
      st[v + 1] = st[v] + c;
    }
    return st;
  }

  /// Replaces the constraints of `q` (built by `qp`) by those of another labelling.
  /// \throws loft::InvalidInput if a label is not allowed at its vertex
  void fill_constraints(const std::vector<int>& labels, QpProblem<Scalar>& q,
                        std::vector<std::array<int, 3>>* rows = nullptr) const {
    if (int(labels.size()) != num_vertices())
      throw InvalidInput("loft::LabelProblem::qp", "expected one label per vertex");
    const auto st = row_starts();
    const int n = num_variables();
    q.A = Matrix::Zero(st.back(), n);
    q.b = Vector::Zero(st.back());
    if (rows) rows->clear();
    for (std::size_t v = 0; v < entries.size(); ++v) {
      set_vertex_constraints(int(v), labels[v], q, st[v]);
      if (rows)
        for (std::size_t k = 0; k < entries[v].size(); ++k) {
          const auto& e = entries[v][k];
          const int li = local_label(e.block, labels[v]);
          for (int i = 0; i < int(e.f.size()); ++i)
            if (i != li)
              rows->push_back({int(v), int(k), block_labels[std::size_t(e.block)][std::size_t(i)]});
        }
    }
  }

  /// Writes the constraints of vertex `v` with label `label` into rows `row0...` of `q`.
  /// \throws loft::InvalidInput if `label` is not present on a plane of `v`
  void set_vertex_constraints(int v, int label, QpProblem<Scalar>& q, int row0) const {
    int r = row0;
    for (const auto& e : entries[std::size_t(v)]) {
      const int li = local_label(e.block, label);
      if (li < 0)
        throw InvalidInput("loft::LabelProblem::qp", "label " + std::to_string(label) +
                                                         " is not present on a plane of vertex " +
                                                         std::to_string(v));
      const int o = e.offset;
      const int m = int(e.f.size());
      for (int i = 0; i < m; ++i) {
        if (i == li) continue;
        q.A.row(r).segment(o, m).setZero();
        q.A(r, o + li) = 1;
        q.A(r, o + i) = -1;
        q.b(r) = e.f[std::size_t(i)] - e.f[std::size_t(li)] + epsilon;
        ++r;
      }
    }
  }

  /// The energy \f$ \sum_p g_p^T N_p g_p \f$ of `x`.
  Scalar energy(const Vector& x) const {
    Scalar e = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const auto xb = x.segment(block_offset[b], blocks[b].rows());
      e += xb.dot(blocks[b] * xb);
    }
    return e;
  }

  /// The label each plane gives vertex `v` with the changes `x` (argmax over `R_p` of
  /// `f + g`, lowest label on ties), per entry.
  std::vector<int> plane_labels(int v, const Vector& x) const {
    std::vector<int> out;
    for (const auto& e : entries[std::size_t(v)]) {
      int best = 0;
      for (int i = 1; i < int(e.f.size()); ++i)
        if (e.f[std::size_t(i)] + x(e.offset + i) > e.f[std::size_t(best)] + x(e.offset + best))
          best = i;
      out.push_back(block_labels[std::size_t(e.block)][std::size_t(best)]);
    }
    return out;
  }
};

}  // namespace loft

#endif  // LOFT_REPAIR_LABEL_PROBLEM_HPP
