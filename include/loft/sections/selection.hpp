/// \file
/// \brief `loft::CandidateSelection`: one candidate per arrangement cell such that every
/// constrained label's bounding surfaces have the asked number and genera, with the largest
/// total score (dissertation 2.4.2, the known-volume dynamic program of Zou et al. extended to
/// many labels; pins of 2.5). Exact for the candidates it is given. See docs/sections.md,
/// part 3, for the model (state, gluing, growth order, prunings, distance).
#ifndef LOFT_SECTIONS_SELECTION_HPP
#define LOFT_SECTIONS_SELECTION_HPP

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "loft/core/detail/union_find.hpp"
#include "loft/core/error.hpp"
#include "loft/curves/topology_constraints.hpp"
#include "loft/sections/cell_candidates.hpp"

namespace loft {

/// A pin (2.5): the cell must take its candidate of this rank.
struct CellPin {
  int cell = -1;  ///< the arrangement cell id (`CellCandidates::cell`)
  int rank = 0;   ///< the rank of the candidate it must take
};

/// Parameters of `CandidateSelection::solve`.
struct SelectionParams {
  /// Memory guard: when a step has more states, only the best-scoring `max_states` are kept and
  /// the result says `truncated` (it is then no longer exact). 0 = keep all (the default).
  std::size_t max_states = 0;
  /// How many of the closest topologies to report when the constraints cannot be met.
  int max_closest = 8;
  /// The search for the closest topologies stops at this distance (then `closest` is empty).
  int max_distance = 256;
};
/// Old name of `SelectionParams` (docs/concepts.md §2).
using SelectionOptions [[deprecated("use loft::SelectionParams")]] = SelectionParams;

/// The bounding surfaces of one label: one entry per connected closed surface.
struct LabelSurfaces {
  int label = 0;            ///< the global label
  std::vector<int> genera;  ///< the genus of each surface, ascending
  /// The Euler characteristic of each surface (same order as `genera`); genus = ⌈(2 − χ)/2⌉
  /// (χ is even for a closed orientable surface).
  std::vector<int> euler;
};

/// A reachable topology of the constrained labels, reported when the constraints are not met.
struct ClosestTopology {
  int distance = 0;        ///< its distance to the constraints (docs/sections.md, part 3)
  double score = 0;        ///< the best total score that reaches it
  std::vector<int> picks;  ///< a choice reaching it with that score (per input cell)
  std::vector<LabelSurfaces> labels;  ///< the constrained labels' surfaces, ascending label
};

/// The result of `CandidateSelection::solve`.
struct SelectionResult {
  std::vector<int> cells;  ///< the cell id of every input entry, in input order
  /// The picked rank per input entry; -1 for a cell with a single label (no candidates).
  std::vector<int> picks;
  double score = 0;                   ///< the total score of the picks
  bool constraints_met = false;       ///< whether the picks meet every constraint
  int distance = 0;                   ///< the distance of the picks to the constraints (0 when met)
  std::vector<LabelSurfaces> labels;  ///< the achieved surfaces of every label 0..n−1
  std::vector<ClosestTopology> closest;  ///< when not met: the closest reachable topologies
  std::vector<int> fallback_cells;       ///< cells whose picked candidate is a fallback
  std::vector<int> order;                ///< the growth order of the dynamic program (cell ids)
  std::size_t dp_states_max = 0;         ///< the most states kept after one step
  std::size_t dp_states_total = 0;       ///< all states created, over all steps and rounds
  std::size_t dp_front_max = 0;          ///< the largest front (anchors of the constrained labels)
  int dp_rounds = 0;                     ///< dynamic-program runs (1 + the closest-search rounds)
  bool truncated = false;                ///< whether the memory guard dropped states
};

/// The selection of one candidate per cell under per-label topology constraints and pins.
///
/// Construct it once from the frontier network and every cell's candidates (validated, and the
/// per-label incidence derived from the loops: which cells share a segment or a point, and the
/// wedge cycles around every point); `solve` may then be called with any constraints and pins,
/// and `set_candidates` replaces one cell's candidates, without recomputing the rest.
class CandidateSelection {
 public:
  /// \param network the frontier network (segments with labels and end points)
  /// \param cells one entry per arrangement cell (unique cell ids), each with its loops and
  ///        candidates (`CellCandidates`)
  /// \throws loft::InvalidInput naming the cell, loop, candidate or segment if the data is
  ///         inconsistent (see docs/sections.md, part 3, "Input")
  CandidateSelection(const FrontierNetwork& network, std::vector<CellCandidates> cells)
      : m_cells(std::move(cells)) {
    const int ns = static_cast<int>(network.segments.size());
    m_seg_labels.resize(static_cast<std::size_t>(ns));
    m_seg_ends.resize(static_cast<std::size_t>(ns));
    m_seg_closed.resize(static_cast<std::size_t>(ns));
    for (int s = 0; s < ns; ++s) {
      const FrontierSegment& seg = network.segments[std::size_t(s)];
      m_seg_labels[std::size_t(s)] = seg.labels;
      m_seg_closed[std::size_t(s)] = seg.closed;
      m_seg_ends[std::size_t(s)] = {{seg.start, seg.end}};
      if (seg.labels[0] == seg.labels[1] || seg.labels[0] < 0)
        throw InvalidInput("CandidateSelection: segment " + std::to_string(s),
                           "its two labels must differ and be >= 0");
      if (!seg.closed &&
          (seg.start < 0 || seg.end < 0 || seg.start >= static_cast<int>(network.points.size()) ||
           seg.end >= static_cast<int>(network.points.size())))
        throw InvalidInput("CandidateSelection: segment " + std::to_string(s),
                           "an open segment needs two valid end points");
    }
    m_num_points = static_cast<int>(network.points.size());
    build();
  }

  /// Replaces the candidates of one cell (e.g. re-enumerated after scribbles, 2.5). The cell's
  /// labels and loops must be unchanged; nothing else is recomputed.
  /// \throws loft::InvalidInput if the cell is unknown, its labels or loops differ, or the new
  ///         candidates are inconsistent
  void set_candidates(const CellCandidates& cell) {
    const int c = position(cell.cell);
    if (c < 0)
      throw InvalidInput("CandidateSelection::set_candidates",
                         "cell " + std::to_string(cell.cell) + " is not in the input");
    const CellCandidates& old = m_cells[std::size_t(c)];
    bool same = old.labels == cell.labels && old.loops.size() == cell.loops.size();
    for (std::size_t i = 0; same && i < cell.loops.size(); ++i)
      same = old.loops[i].label == cell.loops[i].label &&
             old.loops[i].segments == cell.loops[i].segments;
    if (!same)
      throw InvalidInput("CandidateSelection::set_candidates: cell " + std::to_string(cell.cell),
                         "its labels or loops differ from the ones given at construction");
    check_candidates(cell);
    m_cells[std::size_t(c)] = cell;
  }

  /// The cells as given (with any replaced candidates).
  const std::vector<CellCandidates>& cells() const { return m_cells; }
  /// The number of labels of the data (largest label on any cell + 1).
  int num_labels() const { return m_num_labels; }
  /// Whether label `l`'s surface is a manifold at every point whatever the choice (one wedge
  /// cycle around every point); the open-genus bound of the second pruning needs it.
  /// \throws loft::InvalidInput for a label that does not exist
  bool label_manifold(int l) const {
    if (l < 0 || l >= int(m_inc.size()))
      throw InvalidInput(
          "loft::CandidateSelection::label_manifold",
          "no label " + std::to_string(l) + " (" + std::to_string(m_inc.size()) + " labels)");
    return m_inc[std::size_t(l)].manifold;
  }

  /// The surfaces of every label for a choice of one candidate per cell (`picks` per input
  /// entry: a rank, -1 for single-label cells).
  /// \throws loft::InvalidInput if `picks` has the wrong size or a rank out of range
  std::vector<LabelSurfaces> topology(const std::vector<int>& picks) const {
    check_picks(picks);
    std::vector<LabelSurfaces> out;
    for (int l = 0; l < m_num_labels; ++l) out.push_back(label_topology(l, picks));
    return out;
  }

  /// The distance of achieved surfaces to a label's constraint (docs/sections.md, part 3): pad
  /// both multisets with absent surfaces of genus −1 and take the cheapest perfect matching with
  /// cost |g − t|; a `kAnyGenus` entry costs 0 against a present surface, 1 against an absent
  /// one. 0 exactly when the constraint is met.
  static int distance(const std::vector<int>& genera, const LabelConstraint& c) {
    std::vector<Elem> e;
    for (int g : genera) e.push_back({g, false});
    return match_cost(e, c.genera, false);
  }

  /// Selects one candidate per cell.
  /// \param constraints the constrained labels (labels must exist in the data; if
  ///        `constraints.num_labels >= 0` it must equal `num_labels()`; at most 16 surfaces per
  ///        label)
  /// \param pins hard choices (cell id, rank)
  /// \param options see `SelectionParams`
  /// \return the picks with the largest total score among those meeting the constraints, or,
  ///         when none does, `constraints_met = false`, the closest reachable topologies and the
  ///         best-scoring of them as picks
  /// \throws loft::InvalidInput for a label or pin that does not exist, a pin on a cell without
  ///         candidates, two different pins on one cell
  SelectionResult solve(const TopologyConstraints& constraints,
                        const std::vector<CellPin>& pins = {},
                        const SelectionParams& options = {}) const;

 private:
  // ---- incidence, per label -------------------------------------------------------------
  struct Wedge {
    int cell = -1, loop = -1, g0 = -1, g1 = -1;  // cell position, cell loop id, two germs
  };
  struct LabelInc {
    std::vector<int> segs;                      // global segment ids of the label
    std::vector<std::array<int, 2>> seg_cells;  // per local segment: its two cell positions
    std::vector<std::array<int, 2>> seg_loops;  // ... and the loop in each of them
    std::vector<char> seg_closed;
    std::vector<int> points;  // global point ids touched by the label
    std::vector<Wedge> wedges;
    // per local point: its wedge cycles, each as germs g_0.. and wedges w_0.. (w_j joins g_j
    // and g_{j+1})
    std::vector<std::vector<std::vector<int>>> cycle_germs, cycle_wedges;
    std::vector<std::vector<int>> point_wedges;  // per local point
    bool manifold = true;
    int seg_of(int germ) const { return germ >> 1; }
  };
  struct LoopInfo {
    int label = 0;          // global
    std::vector<int> segs;  // local segment ids (of the label)
    std::vector<int> pts;   // distinct local point ids passed
  };

  struct Elem {
    int genus;
    bool at_least;
  };

  // Min-cost matching of elements (genus exact or "at least") to targets (genus or kAnyGenus).
  // Unmatched element: 1 + genus. Unmatched target: 1 + max(target, 0), or 0 when `absorb`.
  static int match_cost(const std::vector<Elem>& el, const std::vector<int>& t, bool absorb) {
    const int nt = static_cast<int>(t.size());
    const std::size_t full = std::size_t(1) << nt;
    const int inf = std::numeric_limits<int>::max() / 4;
    std::vector<int> dp(full, inf), nx(full);
    dp[0] = 0;
    for (const Elem& e : el) {
      std::fill(nx.begin(), nx.end(), inf);
      for (std::size_t m = 0; m < full; ++m) {
        if (dp[m] >= inf) continue;
        nx[m] = std::min(nx[m], dp[m] + 1 + e.genus);
        for (int j = 0; j < nt; ++j) {
          if (m >> j & 1) continue;
          const int y = t[std::size_t(j)];
          const int c = y == kAnyGenus ? 0
                        : e.at_least   ? std::max(0, e.genus - y)
                                       : std::abs(e.genus - y);
          const std::size_t m2 = m | (std::size_t(1) << j);
          nx[m2] = std::min(nx[m2], dp[m] + c);
        }
      }
      dp.swap(nx);
    }
    int best = inf;
    for (std::size_t m = 0; m < full; ++m) {
      if (dp[m] >= inf) continue;
      int c = dp[m];
      if (!absorb)
        for (int j = 0; j < nt; ++j)
          if (!(m >> j & 1)) c += 1 + std::max(t[std::size_t(j)], 0);
      best = std::min(best, c);
    }
    return best;
  }

  // ⌈(2 − χ)/2⌉, at least 0
  static int genus_of(int chi) { return std::max(0, (3 - chi) / 2); }

  int position(int cell_id) const {
    for (std::size_t i = 0; i < m_cells.size(); ++i)
      if (m_cells[i].cell == cell_id) return static_cast<int>(i);
    return -1;
  }

  void check_candidates(const CellCandidates& cc) const {
    const std::string where = "CandidateSelection: cell " + std::to_string(cc.cell);
    const int K = cc.num_labels();
    if (cc.single_label()) {
      if (!cc.candidates.empty() || !cc.loops.empty())
        throw InvalidInput(where, "a single-label cell has no loops and no candidates");
      return;
    }
    if (cc.candidates.empty())
      throw InvalidInput(
          where, "a cell with " + std::to_string(K) + " labels needs at least one candidate");
    for (std::size_t r = 0; r < cc.candidates.size(); ++r) {
      const CellCandidate& cand = cc.candidates[r];
      const std::string w = where + " candidate " + std::to_string(r);
      if (cand.rank != static_cast<int>(r))
        throw InvalidInput(
            w, "rank " + std::to_string(cand.rank) + " at position " + std::to_string(r));
      if (static_cast<int>(cand.patches.size()) != K)
        throw InvalidInput(w, "patches for " + std::to_string(cand.patches.size()) +
                                  " labels, the cell has " + std::to_string(K));
      std::vector<int> seen(cc.loops.size(), 0);
      for (int k = 0; k < K; ++k)
        for (const CandidatePatch& p : cand.patches[std::size_t(k)]) {
          if (p.loops.empty()) throw InvalidInput(w, "a patch without loops");
          for (int l : p.loops) {
            if (l < 0 || l >= static_cast<int>(cc.loops.size()))
              throw InvalidInput(w, "patch loop " + std::to_string(l) + " does not exist");
            if (cc.loops[std::size_t(l)].label != k)
              throw InvalidInput(w, "loop " + std::to_string(l) + " in a patch of local label " +
                                        std::to_string(k) + " is a loop of local label " +
                                        std::to_string(cc.loops[std::size_t(l)].label));
            ++seen[std::size_t(l)];
          }
          const int b = static_cast<int>(p.loops.size());
          if (p.euler > 2 - b || ((p.euler + b) % 2 + 2) % 2 != 0)
            throw InvalidInput(w, "a patch with " + std::to_string(b) + " loops cannot have " +
                                      "Euler characteristic " + std::to_string(p.euler) +
                                      " (2 - 2 genus - loops)");
        }
      if (!cand.closed_genera.empty() && static_cast<int>(cand.closed_genera.size()) != K)
        throw InvalidInput(w, "closed genera for " + std::to_string(cand.closed_genera.size()) +
                                  " labels, the cell has " + std::to_string(K));
      for (const auto& cl : cand.closed_genera)
        for (int g : cl)
          if (g < 0) throw InvalidInput(w, "a closed component of genus " + std::to_string(g));
      for (std::size_t l = 0; l < seen.size(); ++l)
        if (seen[l] != 1)
          throw InvalidInput(w, "loop " + std::to_string(l) + " is in " + std::to_string(seen[l]) +
                                    " patches (must be 1)");
    }
  }

  void check_picks(const std::vector<int>& picks) const {
    if (picks.size() != m_cells.size())
      throw InvalidInput(
          "CandidateSelection::topology",
          std::to_string(picks.size()) + " picks for " + std::to_string(m_cells.size()) + " cells");
    for (std::size_t c = 0; c < picks.size(); ++c) {
      const CellCandidates& cc = m_cells[c];
      const bool ok = cc.single_label()
                          ? picks[c] == -1
                          : picks[c] >= 0 && picks[c] < static_cast<int>(cc.candidates.size());
      if (!ok)
        throw InvalidInput("CandidateSelection::topology: cell " + std::to_string(cc.cell),
                           "pick " + std::to_string(picks[c]) + " is out of range");
    }
  }

  // The patch (index among the label's patches) of every loop of global label l in cell c for
  // candidate r, and the patches' Euler characteristics.
  void patch_of_loops(int c, int r, int l, std::vector<int>& loop_patch,
                      std::vector<int>& euler) const {
    const CellCandidates& cc = m_cells[std::size_t(c)];
    loop_patch.assign(cc.loops.size(), -1);
    euler.clear();
    const int k = cc.local_label(l);
    if (k < 0 || r < 0) return;
    for (const CandidatePatch& p : cc.candidates[std::size_t(r)].patches[std::size_t(k)]) {
      for (int lp : p.loops) loop_patch[std::size_t(lp)] = static_cast<int>(euler.size());
      euler.push_back(p.euler);
    }
  }

  LabelSurfaces label_topology(int l, const std::vector<int>& picks) const {
    const LabelInc& inc = m_inc[std::size_t(l)];
    // node per (cell, loop) → its patch node
    std::vector<int> base(m_cells.size() + 1, 0);
    std::vector<std::vector<int>> node_of_loop(m_cells.size());
    std::vector<int> chi;
    std::vector<int> lp, eu;
    for (std::size_t c = 0; c < m_cells.size(); ++c) {
      patch_of_loops(static_cast<int>(c), picks[c], l, lp, eu);
      node_of_loop[c].assign(lp.size(), -1);
      const int off = static_cast<int>(chi.size());
      for (std::size_t i = 0; i < lp.size(); ++i)
        if (lp[i] >= 0) node_of_loop[c][i] = off + lp[i];
      chi.insert(chi.end(), eu.begin(), eu.end());
    }
    Dsu d(static_cast<int>(chi.size()));
    for (std::size_t s = 0; s < inc.segs.size(); ++s)
      d.unite_to_smaller(
          node_of_loop[std::size_t(inc.seg_cells[s][0])][std::size_t(inc.seg_loops[s][0])],
          node_of_loop[std::size_t(inc.seg_cells[s][1])][std::size_t(inc.seg_loops[s][1])]);
    for (std::size_t p = 0; p < inc.points.size(); ++p) {
      const auto& ws = inc.point_wedges[p];
      for (std::size_t i = 1; i < ws.size(); ++i)
        d.unite_to_smaller(node_of_loop[std::size_t(inc.wedges[std::size_t(ws[0])].cell)]
                                       [std::size_t(inc.wedges[std::size_t(ws[0])].loop)],
                           node_of_loop[std::size_t(inc.wedges[std::size_t(ws[i])].cell)]
                                       [std::size_t(inc.wedges[std::size_t(ws[i])].loop)]);
    }
    std::vector<int> sum(chi.size(), 0);
    for (std::size_t i = 0; i < chi.size(); ++i) sum[std::size_t(d.find(int(i)))] += chi[i];
    for (std::size_t s = 0; s < inc.segs.size(); ++s)
      if (!inc.seg_closed[s])
        --sum[std::size_t(d.find(
            node_of_loop[std::size_t(inc.seg_cells[s][0])][std::size_t(inc.seg_loops[s][0])]))];
    for (std::size_t p = 0; p < inc.points.size(); ++p) {
      const Wedge& w = inc.wedges[std::size_t(inc.point_wedges[p][0])];
      ++sum[std::size_t(d.find(node_of_loop[std::size_t(w.cell)][std::size_t(w.loop)]))];
    }
    std::vector<std::pair<int, int>> comps;  // (genus, chi)
    for (std::size_t i = 0; i < chi.size(); ++i)
      if (d.find(int(i)) == int(i)) comps.emplace_back(genus_of(sum[i]), sum[i]);
    for (std::size_t c = 0; c < m_cells.size(); ++c) {  // closed components inside one cell
      const CellCandidates& cc = m_cells[c];
      const int k = cc.local_label(l);
      if (k < 0 || picks[c] < 0) continue;
      for (int g : cc.candidates[std::size_t(picks[c])].closed_of(k))
        comps.emplace_back(g, 2 - 2 * g);
    }
    std::sort(comps.begin(), comps.end());
    LabelSurfaces ls;
    ls.label = l;
    for (const auto& gc : comps) {
      ls.genera.push_back(gc.first);
      ls.euler.push_back(gc.second);
    }
    return ls;
  }

  // the core union-find; a set is represented by its smallest element (unite_to_smaller)
  using Dsu = ::loft::detail::UnionFind;

  void build();
  // Adds loop li of cell position c to its label's incidence (segments, points, wedges);
  // seg_local and pt_local: the local segment and point ids per label.
  void add_loop(std::size_t c, std::size_t li, std::vector<std::vector<int>>& seg_local,
                std::vector<std::vector<int>>& pt_local);
  // The direction of every segment of an open loop along it (1: from start to end).
  std::vector<char> loop_directions(const CellLoop& loop, const std::string& w) const;
  // Checks label l's incidence (two cells per segment, two wedges per germ) and finds the
  // wedge cycles around its points.
  void build_cycles(int l);

  // ---- front of a label for a set of processed cells -------------------------------------
  struct Front {
    int num_loops = 0;
    int num_anchors = 0;
    std::vector<int> seg_anchor;    // per local segment (front ones), else -1
    std::vector<int> point_anchor;  // per local point on the front, else -1
    std::vector<char> point_in;     // per local point: some wedge processed
    std::vector<int> rep_seg;       // per loop anchor: a segment of it
    std::vector<int> rep_point;     // per pinch anchor (index - num_loops): its point
  };
  Front compute_front(int l, const std::vector<char>& done) const;

  // ---- solve: the dynamic program over the cells of the constrained labels ---------------
  // The step table of one option of one cell for one constrained label.
  struct LabelStep {
    int groups = 0;
    std::vector<int> chi;                 // per group
    std::vector<std::vector<int>> touch;  // per group: old anchors
    std::vector<int> src;                 // per new anchor: old anchor (>= 0) or -1 - group
    std::vector<int> closed;              // χ of the candidate's closed components (2 − 2g)
  };
  // A state's part of one label; the key per label: n_open, comp per anchor, chi per open
  // comp, n_closed, closed chi (sorted)
  struct Part {
    int n_open = 0;
    std::vector<int> comp, chi, closed;
  };
  // The states after one step: key, best score, the state and the option it came from.
  struct Layer {
    std::vector<std::vector<int>> keys;
    std::vector<double> score;
    std::vector<int> parent, option;
  };
  // What one `solve` call prepares before the dynamic program runs.
  struct SolvePlan {
    std::vector<const LabelConstraint*> cons;  // the constrained labels, ascending
    int nc = 0;                                // their number
    int ncell = 0;                             // the number of cells
    std::vector<int> pin;                      // per cell position: the pinned rank, or -1
    std::vector<int> slot_of;                  // per label: its index in cons, or -1
    std::vector<int> dp_cells;  // the cells with a constrained label (the dynamic program's)
    int n = 0;                  // their number
    std::vector<int> picks;     // per cell: the pick outside the dynamic program, else -1
    std::vector<std::vector<int>> options_of;  // per dp cell: the ranks it may take
    std::vector<int> order;                    // the growth order (indices into dp_cells)
    std::vector<std::vector<Front>> fronts;    // per step 0..n, per constrained label
    std::vector<std::vector<char>> later;      // per step, per constrained label: in a later cell
    std::vector<std::vector<std::vector<LabelStep>>> table;  // per step, option, label
  };
  // Buffers of the transitions of one dynamic-program run.
  struct StepScratch {
    Dsu d{0};
    std::vector<int> sum, newid;
  };

  // The constrained labels of `constraints`, checked, ascending by label.
  std::vector<const LabelConstraint*> solve_constraints(
      const TopologyConstraints& constraints) const;
  // The pinned rank per cell position (-1: none), checked.
  std::vector<int> solve_pins(const std::vector<CellPin>& pins) const;
  // The cell ids in `res`, the best (or pinned) pick of every cell without a constrained label
  // in `plan.picks`, the cells with one in `plan.dp_cells`.
  void split_cells(SolvePlan& plan, SelectionResult& res) const;
  // The ranks dp cell i may take: the best-scoring of the candidates equal on the constrained
  // labels' patches (or the pinned one).
  std::vector<int> dp_options(const SolvePlan& plan, int i) const;
  // The growth order (indices into dp_cells): greedy fewest front segments, from every start
  // (up to 64 cells), the smallest largest front.
  std::vector<int> growth_order(const SolvePlan& plan) const;
  // The fronts of the constrained labels after every step, and which labels occur later.
  void plan_fronts(SolvePlan& plan, SelectionResult& res) const;
  // The step tables of every step, option and constrained label.
  void step_tables(SolvePlan& plan) const;
  // The step tables of step k for constrained label si (`done`: the cells before step k).
  void label_steps(SolvePlan& plan, int k, int si, const std::vector<char>& done) const;
  // The per-label parts of a state key after step k.
  static void decode(const SolvePlan& plan, const std::vector<int>& key, int k,
                     std::vector<Part>& parts);
  // Lower bound of the distance (D > 0) or feasibility (D == 0) of a label part after step k.
  bool part_ok(const SolvePlan& plan, const Part& p, int k, int si, int D, int& lb) const;
  // The key after option j of step k from a state with `parts`; false if pruned.
  bool transition(const SolvePlan& plan, const std::vector<Part>& parts, int k, std::size_t j,
                  int D, StepScratch& s, std::vector<int>& key) const;
  // Keeps the best-scoring `max_states` states of a layer (in their order).
  static void truncate_layer(Layer& next, std::size_t max_states);
  // One run of the dynamic program with distance bound D (0: the constraints met).
  void run_dp(const SolvePlan& plan, int D, std::size_t max_states, std::vector<Layer>& layers,
              SelectionResult& res) const;
  // The picks of final state st (the picks outside the dynamic program included).
  static std::vector<int> trace(const SolvePlan& plan, const std::vector<Layer>& layers, int st);
  // The constrained labels' surfaces of a final key, and their total distance.
  static std::vector<LabelSurfaces> final_labels(const SolvePlan& plan, const std::vector<int>& key,
                                                 int& dist);
  // Doubling distance bounds until some topology is reached: `res.closest`, and its best picks.
  void search_closest(const SolvePlan& plan, const SelectionParams& options,
                      std::vector<Layer>& layers, SelectionResult& res,
                      std::vector<int>& picks) const;
  // The remaining picks (best or pinned), the score, fallback cells, topology and distance.
  void finish(const SolvePlan& plan, std::vector<int> picks, SelectionResult& res) const;

  std::vector<CellCandidates> m_cells;
  std::vector<std::array<int, 2>> m_seg_labels;
  std::vector<std::array<int, 2>> m_seg_ends;
  std::vector<char> m_seg_closed;
  int m_num_points = 0;
  int m_num_labels = 0;
  std::vector<LabelInc> m_inc;                      // per global label
  std::vector<std::vector<LoopInfo>> m_cell_loops;  // per cell position, per cell loop
};

// ---------------------------------------------------------------------------------------------

inline void CandidateSelection::build() {
  const std::string where = "CandidateSelection";
  m_num_labels = 0;
  for (std::size_t c = 0; c < m_cells.size(); ++c) {
    const CellCandidates& cc = m_cells[c];
    const std::string w = where + ": cell " + std::to_string(cc.cell);
    if (cc.labels.empty()) throw InvalidInput(w, "no labels");
    for (std::size_t i = 0; i < cc.labels.size(); ++i)
      if (cc.labels[i] < 0 || (i > 0 && cc.labels[i] <= cc.labels[i - 1]))
        throw InvalidInput(w, "labels must be >= 0 and strictly ascending");
    m_num_labels = std::max(m_num_labels, cc.labels.back() + 1);
    for (std::size_t d = 0; d < c; ++d)
      if (m_cells[d].cell == cc.cell) throw InvalidInput(w, "appears twice");
  }
  for (const auto& lab : m_seg_labels) m_num_labels = std::max(m_num_labels, lab[1] + 1);
  m_inc.assign(std::size_t(m_num_labels), LabelInc{});
  // local segment / point ids per label
  std::vector<std::vector<int>> seg_local(static_cast<std::size_t>(m_num_labels));
  std::vector<std::vector<int>> pt_local(static_cast<std::size_t>(m_num_labels));
  m_cell_loops.assign(m_cells.size(), {});
  for (std::size_t c = 0; c < m_cells.size(); ++c) {
    const CellCandidates& cc = m_cells[c];
    check_candidates(cc);
    m_cell_loops[c].resize(cc.loops.size());
    for (std::size_t li = 0; li < cc.loops.size(); ++li) add_loop(c, li, seg_local, pt_local);
  }
  // every segment in exactly two cells; germs in exactly two wedges; cycles per point
  for (int l = 0; l < m_num_labels; ++l) build_cycles(l);
}

inline void CandidateSelection::add_loop(std::size_t c, std::size_t li,
                                         std::vector<std::vector<int>>& seg_local,
                                         std::vector<std::vector<int>>& pt_local) {
  const std::string where = "CandidateSelection";
  const int ns = static_cast<int>(m_seg_labels.size());
  const CellCandidates& cc = m_cells[c];
  const CellLoop& loop = cc.loops[li];
  const std::string w = where + ": cell " + std::to_string(cc.cell) + " loop " + std::to_string(li);
  if (loop.label < 0 || loop.label >= cc.num_labels())
    throw InvalidInput(w, "local label " + std::to_string(loop.label) + " out of range");
  if (loop.segments.empty()) throw InvalidInput(w, "no segments");
  const int l = cc.labels[std::size_t(loop.label)];
  LabelInc& inc = m_inc[std::size_t(l)];
  auto& sl = seg_local[std::size_t(l)];
  auto& pl = pt_local[std::size_t(l)];
  if (sl.empty()) sl.assign(std::size_t(ns), -1);
  if (pl.empty()) pl.assign(std::size_t(m_num_points), -1);
  LoopInfo& info = m_cell_loops[c][li];
  info.label = l;
  const int m = static_cast<int>(loop.segments.size());
  for (int s : loop.segments) {
    if (s < 0 || s >= ns) throw InvalidInput(w, "segment " + std::to_string(s) + " does not exist");
    if (m_seg_labels[std::size_t(s)][0] != l && m_seg_labels[std::size_t(s)][1] != l)
      throw InvalidInput(
          w, "segment " + std::to_string(s) + " does not carry label " + std::to_string(l));
    if (m_seg_closed[std::size_t(s)] && m != 1)
      throw InvalidInput(w, "closed segment " + std::to_string(s) + " must be a loop of its own");
  }
  // local segments and their cells
  for (int s : loop.segments) {
    int& ls = sl[std::size_t(s)];
    if (ls < 0) {
      ls = static_cast<int>(inc.segs.size());
      inc.segs.push_back(s);
      inc.seg_cells.push_back({{-1, -1}});
      inc.seg_loops.push_back({{-1, -1}});
      inc.seg_closed.push_back(m_seg_closed[std::size_t(s)]);
    }
    auto& sc = inc.seg_cells[std::size_t(ls)];
    auto& slp = inc.seg_loops[std::size_t(ls)];
    if (sc[0] == static_cast<int>(c) || sc[1] == static_cast<int>(c))
      throw InvalidInput(w, "segment " + std::to_string(s) + " is twice in the loops of label " +
                                std::to_string(l) + " of this cell");
    if (sc[1] >= 0)
      throw InvalidInput(w, "segment " + std::to_string(s) + " is in loops of label " +
                                std::to_string(l) + " of more than two cells");
    const int slot = sc[0] < 0 ? 0 : 1;
    sc[std::size_t(slot)] = static_cast<int>(c);
    slp[std::size_t(slot)] = static_cast<int>(li);
    info.segs.push_back(ls);
  }
  if (m_seg_closed[std::size_t(loop.segments[0])]) return;
  // junction points and wedges along the loop
  const std::vector<char> fwd = loop_directions(loop, w);
  for (int i = 0; i < m; ++i) {
    const int j = (i + 1) % m;
    const int si = loop.segments[std::size_t(i)], sj = loop.segments[std::size_t(j)];
    const int p =
        fwd[std::size_t(i)] ? m_seg_ends[std::size_t(si)][1] : m_seg_ends[std::size_t(si)][0];
    int& lp = pl[std::size_t(p)];
    if (lp < 0) {
      lp = static_cast<int>(inc.points.size());
      inc.points.push_back(p);
      inc.point_wedges.emplace_back();
    }
    Wedge wdg;
    wdg.cell = static_cast<int>(c);
    wdg.loop = static_cast<int>(li);
    wdg.g0 = 2 * sl[std::size_t(si)] + (fwd[std::size_t(i)] ? 1 : 0);
    wdg.g1 = 2 * sl[std::size_t(sj)] + (fwd[std::size_t(j)] ? 0 : 1);
    inc.point_wedges[std::size_t(lp)].push_back(static_cast<int>(inc.wedges.size()));
    inc.wedges.push_back(wdg);
    if (std::find(info.pts.begin(), info.pts.end(), lp) == info.pts.end()) info.pts.push_back(lp);
  }
}

inline std::vector<char> CandidateSelection::loop_directions(const CellLoop& loop,
                                                             const std::string& w) const {
  const int m = static_cast<int>(loop.segments.size());
  const auto try_dir = [&](bool first_fwd, std::vector<char>& fwd) {
    fwd.assign(std::size_t(m), 0);
    fwd[0] = first_fwd;
    const auto exit_pt = [&](int i) {
      const auto& e = m_seg_ends[std::size_t(loop.segments[std::size_t(i)])];
      return fwd[std::size_t(i)] ? e[1] : e[0];
    };
    const auto entry_pt = [&](int i) {
      const auto& e = m_seg_ends[std::size_t(loop.segments[std::size_t(i)])];
      return fwd[std::size_t(i)] ? e[0] : e[1];
    };
    for (int i = 1; i < m; ++i) {
      const int p = exit_pt(i - 1);
      const auto& e = m_seg_ends[std::size_t(loop.segments[std::size_t(i)])];
      if (e[0] == p)
        fwd[std::size_t(i)] = 1;
      else if (e[1] == p)
        fwd[std::size_t(i)] = 0;
      else
        return false;
    }
    return exit_pt(m - 1) == entry_pt(0);
  };
  std::vector<char> fwd;
  if (!try_dir(true, fwd) && !try_dir(false, fwd))
    throw InvalidInput(w, "consecutive segments do not share end points (not a closed loop)");
  return fwd;
}

inline void CandidateSelection::build_cycles(int l) {
  const std::string where = "CandidateSelection";
  LabelInc& inc = m_inc[std::size_t(l)];
  for (std::size_t s = 0; s < inc.segs.size(); ++s)
    if (inc.seg_cells[s][1] < 0)
      throw InvalidInput(where + ": segment " + std::to_string(inc.segs[s]),
                         "in the loops of label " + std::to_string(l) + " of cell " +
                             std::to_string(m_cells[std::size_t(inc.seg_cells[s][0])].cell) +
                             " only (a segment lies between two cells)");
  std::vector<std::array<int, 2>> germ_w(2 * inc.segs.size(), {{-1, -1}});
  for (std::size_t wi = 0; wi < inc.wedges.size(); ++wi)
    for (int g : {inc.wedges[wi].g0, inc.wedges[wi].g1}) {
      auto& gw = germ_w[std::size_t(g)];
      if (gw[1] >= 0)
        throw InvalidInput(where + ": segment " + std::to_string(inc.segs[std::size_t(g >> 1)]),
                           "an end is passed by more than two loops of label " + std::to_string(l));
      gw[gw[0] < 0 ? 0 : 1] = static_cast<int>(wi);
    }
  inc.cycle_germs.assign(inc.points.size(), {});
  inc.cycle_wedges.assign(inc.points.size(), {});
  std::vector<char> visited(germ_w.size(), 0);
  for (std::size_t p = 0; p < inc.points.size(); ++p) {
    for (int w0 : inc.point_wedges[p]) {
      const int gstart = inc.wedges[std::size_t(w0)].g0;
      if (visited[std::size_t(gstart)]) continue;
      std::vector<int> gs, ws;
      int g = gstart, w = w0;
      while (true) {
        visited[std::size_t(g)] = 1;
        gs.push_back(g);
        ws.push_back(w);
        const Wedge& wd = inc.wedges[std::size_t(w)];
        const int g2 = wd.g0 == g ? wd.g1 : wd.g0;
        if (g2 == gstart) break;
        const auto& gw = germ_w[std::size_t(g2)];
        if (gw[1] < 0)
          throw InvalidInput(where + ": segment " + std::to_string(inc.segs[std::size_t(g2 >> 1)]),
                             "an end is passed by only one loop of label " + std::to_string(l));
        w = gw[0] == w ? gw[1] : gw[0];
        g = g2;
        if (visited[std::size_t(g)])
          throw InvalidInput(where + ": point " + std::to_string(inc.points[p]),
                             "inconsistent loops of label " + std::to_string(l));
      }
      inc.cycle_germs[p].push_back(std::move(gs));
      inc.cycle_wedges[p].push_back(std::move(ws));
    }
    if (inc.cycle_germs[p].size() > 1) inc.manifold = false;
  }
  for (std::size_t g = 0; g < germ_w.size(); ++g)
    if (!inc.seg_closed[g >> 1] && !visited[g])
      throw InvalidInput(where + ": segment " + std::to_string(inc.segs[g >> 1]),
                         "an end is not passed by the loops of label " + std::to_string(l));
}

inline CandidateSelection::Front CandidateSelection::compute_front(
    int l, const std::vector<char>& done) const {
  const LabelInc& inc = m_inc[std::size_t(l)];
  Front f;
  const int ns = static_cast<int>(inc.segs.size());
  std::vector<char> front(std::size_t(ns), 0);
  for (int s = 0; s < ns; ++s)
    front[std::size_t(s)] = done[std::size_t(inc.seg_cells[std::size_t(s)][0])] !=
                            done[std::size_t(inc.seg_cells[std::size_t(s)][1])];
  Dsu d(ns);
  const std::size_t np = inc.points.size();
  f.point_anchor.assign(np, -1);
  f.point_in.assign(np, 0);
  std::vector<int> mixed_germ(np, -1);
  std::vector<char> pinch(np, 0);
  std::vector<char> present;
  for (std::size_t p = 0; p < np; ++p) {
    bool any_in = false, any_out = false;
    for (std::size_t cy = 0; cy < inc.cycle_germs[p].size(); ++cy) {
      const auto& gs = inc.cycle_germs[p][cy];
      const auto& ws = inc.cycle_wedges[p][cy];
      const int m = static_cast<int>(ws.size());
      present.assign(std::size_t(m), 0);
      int cnt = 0;
      for (int j = 0; j < m; ++j) {
        present[std::size_t(j)] =
            done[std::size_t(inc.wedges[std::size_t(ws[std::size_t(j)])].cell)];
        cnt += present[std::size_t(j)];
      }
      any_in |= cnt > 0;
      any_out |= cnt < m;
      if (cnt == 0 || cnt == m) continue;
      for (int j = 0; j < m; ++j) {
        if (!present[std::size_t(j)] || present[std::size_t((j + 1) % m)]) continue;
        const int a = (j + 1) % m;  // g_a between present w_j and absent w_a
        int k = a;
        while (!present[std::size_t(k)]) k = (k + 1) % m;
        d.unite_to_smaller(gs[std::size_t(a)] >> 1, gs[std::size_t(k)] >> 1);
        mixed_germ[p] = gs[std::size_t(a)];
      }
    }
    f.point_in[p] = any_in;
    pinch[p] = any_in && any_out && mixed_germ[p] < 0;
  }
  f.seg_anchor.assign(std::size_t(ns), -1);
  std::vector<int> root_id(std::size_t(ns), -1);
  for (int s = 0; s < ns; ++s) {
    if (!front[std::size_t(s)]) continue;
    const int r = d.find(s);
    if (root_id[std::size_t(r)] < 0) {
      root_id[std::size_t(r)] = f.num_loops++;
      f.rep_seg.push_back(s);
    }
    f.seg_anchor[std::size_t(s)] = root_id[std::size_t(r)];
  }
  f.num_anchors = f.num_loops;
  for (std::size_t p = 0; p < np; ++p) {
    if (mixed_germ[p] >= 0) {
      f.point_anchor[p] = f.seg_anchor[std::size_t(mixed_germ[p] >> 1)];
    } else if (pinch[p]) {
      f.point_anchor[p] = f.num_anchors++;
      f.rep_point.push_back(static_cast<int>(p));
    }
  }
  return f;
}

namespace detail {
// Hash of a vector of ints (FNV-1a over the values).
struct SelectionKeyHash {
  std::size_t operator()(const std::vector<int>& v) const noexcept {
    std::uint64_t h = 1469598103934665603ull;
    for (int x : v) {
      h ^= static_cast<std::uint32_t>(x);
      h *= 1099511628211ull;
    }
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};
}  // namespace detail

inline std::vector<const LabelConstraint*> CandidateSelection::solve_constraints(
    const TopologyConstraints& constraints) const {
  const std::string where = "CandidateSelection::solve";
  if (constraints.num_labels >= 0 && constraints.num_labels != m_num_labels)
    throw InvalidInput(where, "the constraints are for " + std::to_string(constraints.num_labels) +
                                  " labels, the data has " + std::to_string(m_num_labels));
  std::vector<const LabelConstraint*> cons;  // constrained labels, ascending
  for (const LabelConstraint& c : constraints.labels) {
    if (c.free()) continue;
    if (c.label < 0 || c.label >= m_num_labels)
      throw InvalidInput(where, "constrained label " + std::to_string(c.label) +
                                    " is not in the data (labels 0.." +
                                    std::to_string(m_num_labels - 1) + ")");
    if (c.genera.size() > 16)
      throw InvalidInput(where, "label " + std::to_string(c.label) + ": more than 16 surfaces");
    for (int g : c.genera)
      if (g < kAnyGenus)
        throw InvalidInput(where, "label " + std::to_string(c.label) + ": genus " +
                                      std::to_string(g) + " is below -1");
    cons.push_back(&c);
  }
  std::sort(cons.begin(), cons.end(),
            [](const LabelConstraint* a, const LabelConstraint* b) { return a->label < b->label; });
  for (std::size_t i = 1; i < cons.size(); ++i)
    if (cons[i]->label == cons[i - 1]->label)
      throw InvalidInput(where,
                         "label " + std::to_string(cons[i]->label) + " is constrained twice");
  return cons;
}

inline std::vector<int> CandidateSelection::solve_pins(const std::vector<CellPin>& pins) const {
  const std::string where = "CandidateSelection::solve";
  std::vector<int> pin(m_cells.size(), -1);
  for (const CellPin& p : pins) {
    const int c = position(p.cell);
    if (c < 0)
      throw InvalidInput(where, "pin on cell " + std::to_string(p.cell) + ": no such cell");
    const CellCandidates& cc = m_cells[std::size_t(c)];
    if (cc.candidates.empty())
      throw InvalidInput(where, "pin on cell " + std::to_string(p.cell) +
                                    ": the cell has no candidates (a single label)");
    if (p.rank < 0 || p.rank >= static_cast<int>(cc.candidates.size()))
      throw InvalidInput(where, "pin on cell " + std::to_string(p.cell) + ": rank " +
                                    std::to_string(p.rank) + " out of range (the cell has " +
                                    std::to_string(cc.candidates.size()) + " candidates)");
    if (pin[std::size_t(c)] >= 0 && pin[std::size_t(c)] != p.rank)
      throw InvalidInput(where, "cell " + std::to_string(p.cell) + " is pinned twice");
    pin[std::size_t(c)] = p.rank;
  }
  return pin;
}

inline void CandidateSelection::split_cells(SolvePlan& plan, SelectionResult& res) const {
  const int ncell = plan.ncell;
  res.cells.resize(static_cast<std::size_t>(ncell));
  plan.picks.assign(std::size_t(ncell), -1);
  // cells outside the dynamic program: best (or pinned) candidate
  plan.slot_of.assign(std::size_t(m_num_labels), -1);
  for (int i = 0; i < plan.nc; ++i) plan.slot_of[std::size_t(plan.cons[std::size_t(i)]->label)] = i;
  for (int c = 0; c < ncell; ++c) {
    const CellCandidates& cc = m_cells[std::size_t(c)];
    res.cells[std::size_t(c)] = cc.cell;
    if (cc.single_label()) continue;
    bool constrained = false;
    for (int l : cc.labels) constrained |= plan.slot_of[std::size_t(l)] >= 0;
    if (constrained) {
      plan.dp_cells.push_back(c);
      continue;
    }
    if (plan.pin[std::size_t(c)] >= 0) {
      plan.picks[std::size_t(c)] = plan.pin[std::size_t(c)];
    } else {
      int best = 0;
      for (int r = 1; r < static_cast<int>(cc.candidates.size()); ++r)
        if (cc.candidates[std::size_t(r)].score > cc.candidates[std::size_t(best)].score) best = r;
      plan.picks[std::size_t(c)] = best;
    }
  }
  plan.n = static_cast<int>(plan.dp_cells.size());
}

inline std::vector<int> CandidateSelection::dp_options(const SolvePlan& plan, int i) const {
  const int c = plan.dp_cells[std::size_t(i)];
  const CellCandidates& cc = m_cells[std::size_t(c)];
  if (plan.pin[std::size_t(c)] >= 0) return std::vector<int>(1, plan.pin[std::size_t(c)]);
  std::vector<std::pair<std::vector<int>, int>> keyed;
  for (int r = 0; r < static_cast<int>(cc.candidates.size()); ++r) {
    std::vector<int> key;
    for (int k = 0; k < cc.num_labels(); ++k) {
      if (plan.slot_of[std::size_t(cc.labels[std::size_t(k)])] < 0) continue;
      std::vector<std::vector<int>> ps;
      for (const CandidatePatch& p : cc.candidates[std::size_t(r)].patches[std::size_t(k)]) {
        std::vector<int> e = p.loops;
        std::sort(e.begin(), e.end());
        e.push_back(p.euler);
        ps.push_back(std::move(e));
      }
      std::sort(ps.begin(), ps.end());
      key.push_back(-1000000 - k);
      for (auto& e : ps) {
        key.insert(key.end(), e.begin(), e.end());
        key.push_back(-2000000);
      }
      const auto& cl = cc.candidates[std::size_t(r)].closed_of(k);
      key.push_back(-3000000);
      key.insert(key.end(), cl.begin(), cl.end());
    }
    keyed.emplace_back(std::move(key), r);
  }
  std::vector<int> out;
  std::vector<char> used(keyed.size(), 0);
  for (std::size_t a = 0; a < keyed.size(); ++a) {
    if (used[a]) continue;
    int best = keyed[a].second;
    for (std::size_t b = a + 1; b < keyed.size(); ++b)
      if (!used[b] && keyed[b].first == keyed[a].first) {
        used[b] = 1;
        if (cc.candidates[std::size_t(keyed[b].second)].score >
            cc.candidates[std::size_t(best)].score)
          best = keyed[b].second;
      }
    out.push_back(best);
  }
  return out;
}

inline std::vector<int> CandidateSelection::growth_order(const SolvePlan& plan) const {
  const int n = plan.n;
  std::vector<int> order;  // indices into dp_cells
  std::vector<int> dp_index(std::size_t(plan.ncell), -1);
  for (int i = 0; i < n; ++i) dp_index[std::size_t(plan.dp_cells[std::size_t(i)])] = i;
  std::vector<std::vector<std::pair<int, int>>> nbr(
      static_cast<std::size_t>(n));  // (dp index, shared)
  std::vector<int> total(std::size_t(n), 0);
  for (int si = 0; si < plan.nc; ++si) {
    const LabelInc& inc = m_inc[std::size_t(plan.cons[std::size_t(si)]->label)];
    for (std::size_t s = 0; s < inc.segs.size(); ++s) {
      const int a = dp_index[std::size_t(inc.seg_cells[s][0])];
      const int b = dp_index[std::size_t(inc.seg_cells[s][1])];
      if (a < 0 || b < 0) continue;
      ++total[std::size_t(a)];
      ++total[std::size_t(b)];
      nbr[std::size_t(a)].emplace_back(b, 1);
      nbr[std::size_t(b)].emplace_back(a, 1);
    }
  }
  std::vector<int> starts;
  if (n <= 64) {
    for (int i = 0; i < n; ++i) starts.push_back(i);
  } else if (n > 0) {
    starts.push_back(
        static_cast<int>(std::min_element(total.begin(), total.end()) - total.begin()));
  }
  long best_max = -1, best_sum = -1;
  for (int s0 : starts) {
    std::vector<int> shared(std::size_t(n), 0), ord;
    std::vector<char> in(std::size_t(n), 0);
    long front = 0, fmax = 0, fsum = 0;
    int next = s0;
    while (true) {
      in[std::size_t(next)] = 1;
      ord.push_back(next);
      front += total[std::size_t(next)] - 2 * shared[std::size_t(next)];
      fmax = std::max(fmax, front);
      fsum += front;
      for (const auto& e : nbr[std::size_t(next)]) shared[std::size_t(e.first)] += e.second;
      if (static_cast<int>(ord.size()) == n) break;
      next = -1;
      long bd = 0;
      for (int i = 0; i < n; ++i) {
        if (in[std::size_t(i)]) continue;
        const long dlt = total[std::size_t(i)] - 2L * shared[std::size_t(i)];
        if (next < 0 || dlt < bd ||
            (dlt == bd && shared[std::size_t(i)] > shared[std::size_t(next)])) {
          next = i;
          bd = dlt;
        }
      }
    }
    if (best_max < 0 || fmax < best_max || (fmax == best_max && fsum < best_sum)) {
      best_max = fmax;
      best_sum = fsum;
      order = ord;
    }
  }
  return order;
}

inline void CandidateSelection::plan_fronts(SolvePlan& plan, SelectionResult& res) const {
  const int n = plan.n, nc = plan.nc;
  // fronts after each step, per constrained label
  plan.fronts.assign(std::size_t(n + 1), std::vector<Front>(std::size_t(nc)));
  std::vector<char> done(std::size_t(plan.ncell), 0);
  for (int k = 0; k <= n; ++k) {
    if (k > 0) done[std::size_t(plan.dp_cells[std::size_t(plan.order[std::size_t(k - 1)])])] = 1;
    std::size_t anchors = 0;
    for (int si = 0; si < nc; ++si) {
      plan.fronts[std::size_t(k)][std::size_t(si)] =
          compute_front(plan.cons[std::size_t(si)]->label, done);
      anchors += std::size_t(plan.fronts[std::size_t(k)][std::size_t(si)].num_anchors);
    }
    res.dp_front_max = std::max(res.dp_front_max, anchors);
  }
  // whether a constrained label occurs in a cell after step k
  plan.later.assign(std::size_t(n + 1), std::vector<char>(std::size_t(nc), 0));
  for (int k = n - 1; k >= 0; --k) {
    plan.later[std::size_t(k)] = plan.later[std::size_t(k + 1)];
    const CellCandidates& cc =
        m_cells[std::size_t(plan.dp_cells[std::size_t(plan.order[std::size_t(k)])])];
    for (int l : cc.labels)
      if (plan.slot_of[std::size_t(l)] >= 0)
        plan.later[std::size_t(k)][std::size_t(plan.slot_of[std::size_t(l)])] = 1;
  }
}

inline void CandidateSelection::step_tables(SolvePlan& plan) const {
  plan.table.assign(static_cast<std::size_t>(plan.n), {});
  std::vector<char> done(std::size_t(plan.ncell), 0);
  for (int k = 0; k < plan.n; ++k) {
    const int c = plan.dp_cells[std::size_t(plan.order[std::size_t(k)])];
    const auto& opts = plan.options_of[std::size_t(plan.order[std::size_t(k)])];
    plan.table[std::size_t(k)].assign(opts.size(), std::vector<LabelStep>(std::size_t(plan.nc)));
    for (int si = 0; si < plan.nc; ++si) label_steps(plan, k, si, done);
    done[std::size_t(c)] = 1;
  }
}

inline void CandidateSelection::label_steps(SolvePlan& plan, int k, int si,
                                            const std::vector<char>& done) const {
  const int c = plan.dp_cells[std::size_t(plan.order[std::size_t(k)])];
  const CellCandidates& cc = m_cells[std::size_t(c)];
  const auto& opts = plan.options_of[std::size_t(plan.order[std::size_t(k)])];
  std::vector<int> lp, eu;
  const int l = plan.cons[std::size_t(si)]->label;
  const LabelInc& inc = m_inc[std::size_t(l)];
  const Front& f0 = plan.fronts[std::size_t(k)][std::size_t(si)];
  const Front& f1 = plan.fronts[std::size_t(k + 1)][std::size_t(si)];
  const int nl = static_cast<int>(cc.loops.size());
  // per loop of l: touched old anchors, new open segments, new points
  std::vector<std::vector<int>> touch(static_cast<std::size_t>(nl));
  std::vector<int> newsegs(std::size_t(nl), 0);
  std::vector<std::vector<int>> newpt_loops(inc.points.size());
  std::vector<int> newpts;
  for (int li = 0; li < nl; ++li) {
    const LoopInfo& info = m_cell_loops[std::size_t(c)][std::size_t(li)];
    if (info.label != l) continue;
    for (int s : info.segs) {
      const auto& sc = inc.seg_cells[std::size_t(s)];
      const int other = sc[0] == c ? sc[1] : sc[0];
      if (done[std::size_t(other)])
        touch[std::size_t(li)].push_back(f0.seg_anchor[std::size_t(s)]);
      else if (!inc.seg_closed[std::size_t(s)])
        ++newsegs[std::size_t(li)];
    }
    for (int p : info.pts) {
      if (f0.point_in[std::size_t(p)]) {
        touch[std::size_t(li)].push_back(f0.point_anchor[std::size_t(p)]);
      } else {
        if (newpt_loops[std::size_t(p)].empty()) newpts.push_back(p);
        newpt_loops[std::size_t(p)].push_back(li);
      }
    }
  }
  // sources of the new anchors: a loop of c (-1 - loop) or an old anchor
  std::vector<int> src_loop(static_cast<std::size_t>(f1.num_anchors));
  for (int a = 0; a < f1.num_anchors; ++a) {
    if (a < f1.num_loops) {
      const int s = f1.rep_seg[std::size_t(a)];
      const auto& sc = inc.seg_cells[std::size_t(s)];
      if (sc[0] == c || sc[1] == c)
        src_loop[std::size_t(a)] = -1 - inc.seg_loops[std::size_t(s)][sc[0] == c ? 0 : 1];
      else
        src_loop[std::size_t(a)] = f0.seg_anchor[std::size_t(s)];
    } else {
      const int p = f1.rep_point[std::size_t(a - f1.num_loops)];
      int from = -1;
      for (int li = 0; li < nl && from < 0; ++li) {
        const LoopInfo& info = m_cell_loops[std::size_t(c)][std::size_t(li)];
        if (info.label == l && std::find(info.pts.begin(), info.pts.end(), p) != info.pts.end())
          from = li;
      }
      src_loop[std::size_t(a)] = from >= 0 ? -1 - from : f0.point_anchor[std::size_t(p)];
    }
  }
  for (std::size_t j = 0; j < opts.size(); ++j) {
    LabelStep& ls = plan.table[std::size_t(k)][j][std::size_t(si)];
    patch_of_loops(c, opts[j], l, lp, eu);
    for (int g : cc.candidates[std::size_t(opts[j])].closed_of(cc.local_label(l)))
      ls.closed.push_back(2 - 2 * g);
    const int np = static_cast<int>(eu.size());
    Dsu d(np);
    for (int p : newpts) {
      const auto& ll = newpt_loops[std::size_t(p)];
      for (std::size_t t = 1; t < ll.size(); ++t)
        d.unite_to_smaller(lp[std::size_t(ll[0])], lp[std::size_t(ll[t])]);
    }
    std::vector<int> gid(std::size_t(np), -1);
    for (int q = 0; q < np; ++q)
      if (d.find(q) == q) gid[std::size_t(q)] = ls.groups++;
    ls.chi.assign(std::size_t(ls.groups), 0);
    ls.touch.assign(std::size_t(ls.groups), {});
    for (int q = 0; q < np; ++q)
      ls.chi[std::size_t(gid[std::size_t(d.find(q))])] += eu[std::size_t(q)];
    for (int li = 0; li < nl; ++li) {
      if (lp[std::size_t(li)] < 0) continue;
      const int g = gid[std::size_t(d.find(lp[std::size_t(li)]))];
      ls.chi[std::size_t(g)] -= newsegs[std::size_t(li)];
      auto& t = ls.touch[std::size_t(g)];
      t.insert(t.end(), touch[std::size_t(li)].begin(), touch[std::size_t(li)].end());
    }
    for (int p : newpts)
      ++ls.chi[std::size_t(
          gid[std::size_t(d.find(lp[std::size_t(newpt_loops[std::size_t(p)][0])]))])];
    for (auto& t : ls.touch) {
      std::sort(t.begin(), t.end());
      t.erase(std::unique(t.begin(), t.end()), t.end());
    }
    ls.src.resize(src_loop.size());
    for (std::size_t a = 0; a < src_loop.size(); ++a) {
      const int sl = src_loop[a];
      ls.src[a] = sl >= 0 ? sl : -1 - gid[std::size_t(d.find(lp[std::size_t(-1 - sl)]))];
    }
  }
}

inline void CandidateSelection::decode(const SolvePlan& plan, const std::vector<int>& key, int k,
                                       std::vector<Part>& parts) {
  parts.resize(static_cast<std::size_t>(plan.nc));
  std::size_t at = 0;
  for (int si = 0; si < plan.nc; ++si) {
    Part& p = parts[std::size_t(si)];
    p.n_open = key[at++];
    const int na = plan.fronts[std::size_t(k)][std::size_t(si)].num_anchors;
    p.comp.assign(key.begin() + long(at), key.begin() + long(at) + na);
    at += std::size_t(na);
    p.chi.assign(key.begin() + long(at), key.begin() + long(at) + p.n_open);
    at += std::size_t(p.n_open);
    const int ncl = key[at++];
    p.closed.assign(key.begin() + long(at), key.begin() + long(at) + ncl);
    at += std::size_t(ncl);
  }
}

inline bool CandidateSelection::part_ok(const SolvePlan& plan, const Part& p, int k, int si, int D,
                                        int& lb) const {
  const LabelConstraint& c = *plan.cons[std::size_t(si)];
  const Front& f = plan.fronts[std::size_t(k)][std::size_t(si)];
  const bool manifold = m_inc[std::size_t(c.label)].manifold;
  std::vector<int> gopen(std::size_t(p.n_open), 0);
  if (manifold) {
    std::vector<int> b(std::size_t(p.n_open), 0);
    for (int a = 0; a < f.num_loops; ++a) ++b[std::size_t(p.comp[std::size_t(a)])];
    for (int i = 0; i < p.n_open; ++i)
      gopen[std::size_t(i)] = std::max(0, (2 - p.chi[std::size_t(i)] - b[std::size_t(i)]) / 2);
  }
  const bool more = p.n_open > 0 || plan.later[std::size_t(k)][std::size_t(si)];
  if (D == 0) {
    std::vector<int> fixed;
    int any = 0;
    for (int g : c.genera) {
      if (g == kAnyGenus)
        ++any;
      else
        fixed.push_back(g);
    }
    for (int x : p.closed) {
      const int g = genus_of(x);
      auto it = std::find(fixed.begin(), fixed.end(), g);
      if (it != fixed.end())
        fixed.erase(it);
      else if (any > 0)
        --any;
      else
        return false;
    }
    const int rem = static_cast<int>(fixed.size()) + any;
    if (!more) return rem == 0;
    if (rem == 0) return false;
    if (any == 0 && p.n_open > 0) {
      const int mx = *std::max_element(fixed.begin(), fixed.end());
      const int sum = std::accumulate(fixed.begin(), fixed.end(), 0);
      int gs = 0;
      for (int g : gopen) {
        if (g > mx) return false;
        gs += g;
      }
      if (gs > sum) return false;
    }
    return true;
  }
  std::vector<Elem> el;
  for (int x : p.closed) el.push_back({genus_of(x), false});
  if (more) {
    int gm = 0;
    for (int g : gopen) gm = std::max(gm, g);
    el.push_back({gm, true});
    lb += match_cost(el, c.genera, true);
  } else {
    lb += match_cost(el, c.genera, false);
  }
  return lb <= D;
}

inline bool CandidateSelection::transition(const SolvePlan& plan, const std::vector<Part>& parts,
                                           int k, std::size_t j, int D, StepScratch& s,
                                           std::vector<int>& key) const {
  Dsu& d = s.d;
  std::vector<int>& sum = s.sum;
  std::vector<int>& newid = s.newid;
  int lb = 0;
  bool ok = true;
  Part np;
  for (int si = 0; si < plan.nc && ok; ++si) {
    const Part& p = parts[std::size_t(si)];
    const LabelStep& ls = plan.table[std::size_t(k)][j][std::size_t(si)];
    const int nn = p.n_open + ls.groups;
    d.reset(nn);
    for (int g = 0; g < ls.groups; ++g)
      for (int a : ls.touch[std::size_t(g)])
        d.unite_to_smaller(p.n_open + g, p.comp[std::size_t(a)]);
    sum.assign(std::size_t(nn), 0);
    for (int i = 0; i < p.n_open; ++i) sum[std::size_t(d.find(i))] += p.chi[std::size_t(i)];
    for (int g = 0; g < ls.groups; ++g)
      sum[std::size_t(d.find(p.n_open + g))] += ls.chi[std::size_t(g)];
    newid.assign(std::size_t(nn), -1);
    np.n_open = 0;
    np.comp.resize(ls.src.size());
    np.chi.clear();
    for (std::size_t a = 0; a < ls.src.size(); ++a) {
      const int sa = ls.src[a];
      const int node = sa >= 0 ? p.comp[std::size_t(sa)] : p.n_open + (-1 - sa);
      const int r = d.find(node);
      if (newid[std::size_t(r)] < 0) {
        newid[std::size_t(r)] = np.n_open++;
        np.chi.push_back(sum[std::size_t(r)]);
      }
      np.comp[a] = newid[std::size_t(r)];
    }
    np.closed = p.closed;
    np.closed.insert(np.closed.end(), ls.closed.begin(), ls.closed.end());
    for (int i = 0; i < nn; ++i)
      if (d.find(i) == i && newid[std::size_t(i)] < 0) np.closed.push_back(sum[std::size_t(i)]);
    std::sort(np.closed.begin(), np.closed.end());
    ok = part_ok(plan, np, k + 1, si, D, lb);
    key.push_back(np.n_open);
    key.insert(key.end(), np.comp.begin(), np.comp.end());
    key.insert(key.end(), np.chi.begin(), np.chi.end());
    key.push_back(static_cast<int>(np.closed.size()));
    key.insert(key.end(), np.closed.begin(), np.closed.end());
  }
  return ok;
}

inline void CandidateSelection::truncate_layer(Layer& next, std::size_t max_states) {
  std::vector<std::size_t> idx(next.keys.size());
  std::iota(idx.begin(), idx.end(), std::size_t(0));
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return next.score[a] > next.score[b]; });
  idx.resize(max_states);
  std::sort(idx.begin(), idx.end());
  Layer t;
  for (std::size_t i : idx) {
    t.keys.push_back(std::move(next.keys[i]));
    t.score.push_back(next.score[i]);
    t.parent.push_back(next.parent[i]);
    t.option.push_back(next.option[i]);
  }
  next = std::move(t);
}

inline void CandidateSelection::run_dp(const SolvePlan& plan, int D, std::size_t max_states,
                                       std::vector<Layer>& layers, SelectionResult& res) const {
  const int n = plan.n;
  layers.assign(std::size_t(n + 1), Layer{});
  std::vector<int> k0;
  for (int si = 0; si < plan.nc; ++si) {
    k0.push_back(0);  // no open component; the empty front has no anchor
    k0.push_back(0);  // no closed component
  }
  layers[0].keys.push_back(k0);
  layers[0].score.push_back(0);
  layers[0].parent.push_back(-1);
  layers[0].option.push_back(-1);
  std::vector<Part> parts;
  StepScratch scratch;
  for (int k = 0; k < n; ++k) {
    const int c = plan.dp_cells[std::size_t(plan.order[std::size_t(k)])];
    const auto& opts = plan.options_of[std::size_t(plan.order[std::size_t(k)])];
    Layer& prev = layers[std::size_t(k)];
    Layer& next = layers[std::size_t(k + 1)];
    std::unordered_map<std::vector<int>, int, detail::SelectionKeyHash> index;
    for (std::size_t st = 0; st < prev.keys.size(); ++st) {
      decode(plan, prev.keys[st], k, parts);
      for (std::size_t j = 0; j < opts.size(); ++j) {
        std::vector<int> key;
        if (!transition(plan, parts, k, j, D, scratch, key)) continue;
        const double sc =
            prev.score[st] + m_cells[std::size_t(c)].candidates[std::size_t(opts[j])].score;
        ++res.dp_states_total;
        auto it = index.find(key);
        if (it == index.end()) {
          index.emplace(key, static_cast<int>(next.keys.size()));
          next.keys.push_back(std::move(key));
          next.score.push_back(sc);
          next.parent.push_back(static_cast<int>(st));
          next.option.push_back(static_cast<int>(j));
        } else if (sc > next.score[std::size_t(it->second)]) {
          next.score[std::size_t(it->second)] = sc;
          next.parent[std::size_t(it->second)] = static_cast<int>(st);
          next.option[std::size_t(it->second)] = static_cast<int>(j);
        }
      }
    }
    if (max_states > 0 && next.keys.size() > max_states) {
      truncate_layer(next, max_states);
      res.truncated = true;
    }
    res.dp_states_max = std::max(res.dp_states_max, next.keys.size());
  }
  ++res.dp_rounds;
}

inline std::vector<int> CandidateSelection::trace(const SolvePlan& plan,
                                                  const std::vector<Layer>& layers, int st) {
  std::vector<int> pk = plan.picks;
  for (int k = plan.n; k > 0; --k) {
    const Layer& L = layers[std::size_t(k)];
    const int i = plan.order[std::size_t(k - 1)];
    pk[std::size_t(plan.dp_cells[std::size_t(i)])] =
        plan.options_of[std::size_t(i)][std::size_t(L.option[std::size_t(st)])];
    st = L.parent[std::size_t(st)];
  }
  return pk;
}

inline std::vector<LabelSurfaces> CandidateSelection::final_labels(const SolvePlan& plan,
                                                                   const std::vector<int>& key,
                                                                   int& dist) {
  std::vector<Part> parts;
  decode(plan, key, plan.n, parts);
  std::vector<LabelSurfaces> out;
  dist = 0;
  for (int si = 0; si < plan.nc; ++si) {
    std::vector<std::pair<int, int>> gc;
    for (int x : parts[std::size_t(si)].closed) gc.emplace_back(genus_of(x), x);
    std::sort(gc.begin(), gc.end());
    LabelSurfaces ls;
    ls.label = plan.cons[std::size_t(si)]->label;
    for (const auto& e : gc) {
      ls.genera.push_back(e.first);
      ls.euler.push_back(e.second);
    }
    dist += distance(ls.genera, *plan.cons[std::size_t(si)]);
    out.push_back(std::move(ls));
  }
  return out;
}

inline void CandidateSelection::search_closest(const SolvePlan& plan,
                                               const SelectionParams& options,
                                               std::vector<Layer>& layers, SelectionResult& res,
                                               std::vector<int>& picks) const {
  const int n = plan.n;
  for (int D = 1; D <= std::max(1, options.max_distance); D *= 2) {
    run_dp(plan, D, options.max_states, layers, res);
    std::vector<std::pair<int, std::size_t>> fin;  // (distance, state)
    for (std::size_t st = 0; st < layers[std::size_t(n)].keys.size(); ++st) {
      int dist = 0;
      final_labels(plan, layers[std::size_t(n)].keys[st], dist);
      if (dist <= D) fin.emplace_back(dist, st);
    }
    if (fin.empty()) {
      if (D >= options.max_distance) break;
      continue;
    }
    const Layer& last = layers[std::size_t(n)];
    std::stable_sort(fin.begin(), fin.end(), [&](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : last.score[a.second] > last.score[b.second];
    });
    for (std::size_t i = 0; i < fin.size() && static_cast<int>(i) < options.max_closest; ++i) {
      ClosestTopology ct;
      ct.labels = final_labels(plan, last.keys[fin[i].second], ct.distance);
      ct.picks = trace(plan, layers, static_cast<int>(fin[i].second));
      ct.score = 0;
      for (int c = 0; c < plan.ncell; ++c)
        if (ct.picks[std::size_t(c)] >= 0)
          ct.score +=
              m_cells[std::size_t(c)].candidates[std::size_t(ct.picks[std::size_t(c)])].score;
      res.closest.push_back(std::move(ct));
    }
    picks = res.closest.front().picks;
    break;
  }
}

inline void CandidateSelection::finish(const SolvePlan& plan, std::vector<int> picks,
                                       SelectionResult& res) const {
  for (int i = 0; i < plan.n; ++i) {  // nothing found within max_distance: the best (or pinned)
    const int c = plan.dp_cells[std::size_t(i)];
    if (picks[std::size_t(c)] >= 0) continue;
    const auto& opts = plan.options_of[std::size_t(i)];
    int b = opts[0];
    for (int r : opts)
      if (m_cells[std::size_t(c)].candidates[std::size_t(r)].score >
          m_cells[std::size_t(c)].candidates[std::size_t(b)].score)
        b = r;
    picks[std::size_t(c)] = b;
  }
  res.picks = picks;
  res.score = 0;
  for (int c = 0; c < plan.ncell; ++c) {
    if (picks[std::size_t(c)] < 0) continue;
    const CellCandidate& cand =
        m_cells[std::size_t(c)].candidates[std::size_t(picks[std::size_t(c)])];
    res.score += cand.score;
    if (cand.fallback) res.fallback_cells.push_back(m_cells[std::size_t(c)].cell);
  }
  res.labels = topology(picks);
  res.distance = 0;
  for (const LabelConstraint* c : plan.cons)
    res.distance += distance(res.labels[std::size_t(c->label)].genera, *c);
  if (res.constraints_met && res.distance != 0)
    throw LogicError("CandidateSelection::solve",
                     "internal: the dynamic program's topology differs from the picks'");
}

inline SelectionResult CandidateSelection::solve(const TopologyConstraints& constraints,
                                                 const std::vector<CellPin>& pins,
                                                 const SelectionParams& options) const {
  SolvePlan plan;
  plan.cons = solve_constraints(constraints);
  plan.nc = static_cast<int>(plan.cons.size());
  plan.ncell = static_cast<int>(m_cells.size());
  plan.pin = solve_pins(pins);
  SelectionResult res;
  split_cells(plan, res);
  const int n = plan.n;
  // options per dp cell: candidates distinct on the constrained labels' patches, best of each
  plan.options_of.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) plan.options_of[std::size_t(i)] = dp_options(plan, i);
  plan.order = growth_order(plan);
  for (int i : plan.order)
    res.order.push_back(m_cells[std::size_t(plan.dp_cells[std::size_t(i)])].cell);
  plan_fronts(plan, res);
  step_tables(plan);

  // the dynamic program: the best state meeting the constraints, else the closest ones
  std::vector<Layer> layers;
  run_dp(plan, 0, options.max_states, layers, res);
  int best = -1;
  for (std::size_t st = 0; st < layers[std::size_t(n)].keys.size(); ++st) {
    int dist = 0;
    final_labels(plan, layers[std::size_t(n)].keys[st], dist);
    if (dist == 0 && (best < 0 || layers[std::size_t(n)].score[st] >
                                      layers[std::size_t(n)].score[std::size_t(best)]))
      best = static_cast<int>(st);
  }
  std::vector<int> picks = plan.picks;
  if (best >= 0) {
    picks = trace(plan, layers, best);
    res.constraints_met = true;
  } else {
    search_closest(plan, options, layers, res, picks);
  }
  finish(plan, std::move(picks), res);
  return res;
}

}  // namespace loft

#endif  // LOFT_SECTIONS_SELECTION_HPP
