/// \file
/// \brief `loft::enumerate_loop_topologies`: the enumeration of 2.4.1 for a complex whose
/// boundary labels are fixed (a cell of the reconstruction from cross-sections), with the
/// candidate identity of 2.4.2: per label, which boundary loops each surface component
/// contains, and its Euler characteristic; the first pruning of 2.4.2 (no genus, no closed
/// component) and the zero-offset sample.
#ifndef LOFT_TOPOLOGY_LOOP_TOPOLOGIES_HPP
#define LOFT_TOPOLOGY_LOOP_TOPOLOGIES_HPP

#include <algorithm>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/labels.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/topology/detail/incremental_topology.hpp"
#include "loft/topology/enumerate_topologies.hpp"

namespace loft {

/// A boundary loop of one label: a closed curve on the boundary of the complex where the
/// label's region meets another label, named by one edge of the complex that it crosses.
struct BoundaryLoop {
  int label = 0;  ///< the label whose region it bounds
  /// An edge of the complex on the boundary that the loop crosses: one endpoint has `label`,
  /// the other another label.
  int edge = -1;
};

/// One surface component of one label in a loop candidate.
struct LoopPatch {
  std::vector<int> loops;  ///< its boundary loops (indices into the loop list), ascending
  int euler = 0;           ///< its Euler characteristic (V − E + F of the marching surface)
  /// Equal loop sets and Euler characteristic.
  bool operator==(const LoopPatch& o) const { return loops == o.loops && euler == o.euler; }
};

/// One candidate of `enumerate_loop_topologies`: a distinct grouping of the loops.
struct LoopTopologyCandidate {
  /// Per label, its components that meet the boundary, ordered by their smallest loop.
  std::vector<std::vector<LoopPatch>> patches;
  /// Per label, the genera of its closed components (those that touch no boundary loop: an
  /// island or a cavity), ascending. Empty lists for an admissible candidate; only a fallback
  /// (`admissible == false`) can have entries.
  std::vector<std::vector<int>> closed_genera;
  /// No component of positive genus and none without a boundary loop (2.4.2, first pruning).
  bool admissible = true;
  Eigen::VectorXd offset;  ///< the offset it was sampled at (zero for the zero-offset sample)
  double score = 0;        ///< eq. 2.4 at that offset
  int ray = -1;            ///< the ray it came from (-1: the zero-offset sample)
  int interval = -1;       ///< the interval on that ray (-1: the zero-offset sample)
  int samples = 0;         ///< how many samples had this identity
};

/// Parameters of `enumerate_loop_topologies`.
struct LoopEnumerationParams {
  /// Rays, box (must satisfy `box_max − box_min ≤ 1`, so that one-hot rows never change
  /// label), threads, progress, min_value. `skip_zero_interval` is forced on: the first
  /// interval of every ray is replaced by one sample at the zero offset (ties to the lowest
  /// label), as 2.4.1 says and the published program does.
  EnumerationParams enumeration;
  /// Keep the zero-offset sample, marked not admissible, when no sample is admissible (so a
  /// cell never ends without a candidate).
  bool keep_fallback = true;
};
/// Old name of `LoopEnumerationParams` (docs/concepts.md §2); its `samples`/`dropped` pointers
/// are now `LoopEnumerationStats`, the last argument of `enumerate_loop_topologies`.
using LoopEnumerationOptions [[deprecated("use loft::LoopEnumerationParams")]] =
    LoopEnumerationParams;

/// What `enumerate_loop_topologies` did.
struct LoopEnumerationStats {
  EnumerationStats rays;  ///< the counters of the ray sweeps
  long long samples = 0;  ///< sampled labellings (the intervals, plus the zero offset)
  long long dropped = 0;  ///< of those, dropped by the first pruning (not admissible)
};

namespace detail {

/// The identity of the current labelling from the tracked components (K = 3): per label, the
/// loops grouped by the component their node belongs to, with its χ; `admissible` false if a
/// live component has positive genus or no boundary loop, or its loop count disagrees.
inline bool loop_identity(IncrementalTopology& inc, const std::vector<BoundaryLoop>& loops,
                          const std::vector<int>& loop_node, int n,
                          std::vector<std::vector<LoopPatch>>& patches, std::vector<int>& scratch) {
  bool ok = true;
  patches.assign(static_cast<std::size_t>(n), {});
  for (int i = 0; i < n; ++i) {
    auto& T = inc.tracked.labels[static_cast<std::size_t>(i)];
    // live components: all must touch a loop and have genus 0
    scratch.assign(T.slots.size(), -1);
    for (std::size_t k = 0; k < T.slots.size(); ++k)
      if (T.alive[k] && (T.slots[k].genus != 0 || T.slots[k].boundary_loops == 0)) ok = false;
    auto& P = patches[static_cast<std::size_t>(i)];
    for (std::size_t l = 0; l < loops.size(); ++l) {
      if (loops[l].label != i) continue;
      const int id = T.canon(inc.tracked.node_comp[static_cast<std::size_t>(loop_node[l])]);
      if (id < 0) return false;
      int& p = scratch[static_cast<std::size_t>(id)];
      if (p < 0) {
        p = static_cast<int>(P.size());
        P.push_back({{}, T.slots[static_cast<std::size_t>(id)].euler});
      }
      P[static_cast<std::size_t>(p)].loops.push_back(static_cast<int>(l));
    }
    for (std::size_t k = 0; k < T.slots.size(); ++k)
      if (T.alive[k] && scratch[k] >= 0 &&
          static_cast<int>(P[static_cast<std::size_t>(scratch[k])].loops.size()) !=
              T.slots[k].boundary_loops)
        ok = false;
  }
  return ok;  // loops are visited in ascending order: patches are ordered by their first loop
}

/// The full identity of the current labelling for a fallback (any K): per label every live
/// component, those with a boundary loop as patches (χ as tracked, so a patch of genus > 0 keeps
/// it) and the others as closed genera. A loop whose node has no live component is left out.
inline void fallback_identity(IncrementalTopology& inc, const std::vector<BoundaryLoop>& loops,
                              const std::vector<int>& loop_node, int n,
                              std::vector<std::vector<LoopPatch>>& patches,
                              std::vector<std::vector<int>>& closed, std::vector<int>& scratch) {
  patches.assign(static_cast<std::size_t>(n), {});
  closed.assign(static_cast<std::size_t>(n), {});
  for (int i = 0; i < n; ++i) {
    auto& T = inc.tracked.labels[static_cast<std::size_t>(i)];
    scratch.assign(T.slots.size(), -1);
    auto& P = patches[static_cast<std::size_t>(i)];
    for (std::size_t l = 0; l < loops.size(); ++l) {
      if (loops[l].label != i) continue;
      const int id = T.canon(inc.tracked.node_comp[static_cast<std::size_t>(loop_node[l])]);
      if (id < 0) continue;
      int& p = scratch[static_cast<std::size_t>(id)];
      if (p < 0) {
        p = static_cast<int>(P.size());
        P.push_back({{}, T.slots[static_cast<std::size_t>(id)].euler});
      }
      P[static_cast<std::size_t>(p)].loops.push_back(static_cast<int>(l));
    }
    auto& C = closed[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < T.slots.size(); ++k)
      if (T.alive[k] && scratch[k] < 0 && T.slots[k].boundary_loops == 0)
        C.push_back(std::max(0, (2 - T.slots[k].euler) / 2));
    std::sort(C.begin(), C.end());
  }
}

/// Flattened identity (per label: #patches, then per patch euler, #loops, loops).
inline void flat_identity(const std::vector<std::vector<LoopPatch>>& patches,
                          std::vector<int>& key) {
  key.clear();
  for (const auto& P : patches) {
    key.push_back(static_cast<int>(P.size()));
    for (const auto& p : P) {
      key.push_back(p.euler);
      key.push_back(static_cast<int>(p.loops.size()));
      key.insert(key.end(), p.loops.begin(), p.loops.end());
    }
  }
}

/// The best sample of one identity.
struct BestLoopSample {
  std::vector<std::vector<LoopPatch>> patches;
  BestSample best;
};
using BestLoopMap = std::unordered_map<std::vector<int>, BestLoopSample, SignatureHash>;

}  // namespace detail

/// Enumerates the candidates of a complex whose boundary vertices have fixed labels (one-hot
/// rows of `F`), identified by how each label's surface components group the boundary loops
/// (2.4.2: two groupings with the same counts glue into different shapes, so counts are not
/// enough). Samples: the midpoint of every interval of every ray except the first interval of
/// each ray, and the zero offset once. For K = 3 the enumeration tracks component identities
/// (`IncrementalTopology`), so the grouping of a sample costs O(\#loops + \#components). Samples
/// with a component of genus > 0 or without a boundary loop are dropped (admissible only);
/// when all are, the zero-offset sample is returned alone, `admissible = false` (if
/// `keep_fallback`). One candidate per identity, the best score (ties: the zero sample, then
/// the earlier ray and interval), ranked by decreasing score with the same tie rule, so the
/// result does not depend on the thread count.
///
/// \param cx the complex (K = 3)
/// \param F `#V × n`, n ≥ 2; the rows of boundary vertices one-hot
/// \param w `#V` weights of eq. 2.4
/// \param loops the boundary loops (each label's loops; a loop's index is its id)
/// \param lopts the parameters
/// \param stats optional: the counters of the run
/// \throws loft::InvalidInput on bad sizes, K ≠ 3, a box wider than 1, a loop edge that is not
///         on the boundary or does not separate its label
template <class DerivedF>
std::vector<LoopTopologyCandidate> enumerate_loop_topologies(
    const SimplicialComplex& cx, const Eigen::MatrixBase<DerivedF>& F, const Eigen::VectorXd& w,
    const std::vector<BoundaryLoop>& loops, const LoopEnumerationParams& lopts = {},
    LoopEnumerationStats* stats = nullptr) {
  const char* where = "loft::enumerate_loop_topologies";
  EnumerationParams opts = lopts.enumeration;
  opts.skip_zero_interval = true;
  opts.labelled = 0;
  opts.check();
  if (cx.simplex_dimension() != 3) throw InvalidInput(where, "the complex must be K = 3");
  if (w.size() != cx.num_vertices()) throw InvalidInput(where, "weights and complex differ");
  detail::check_ray_input(cx, F, where);
  if (!(opts.rays.box_max - opts.rays.box_min <= 1.0))
    throw InvalidInput(where, "the offset box must be at most 1 wide (one-hot rows stay fixed)");
  const int n = static_cast<int>(F.cols());
  // the labelling at the zero offset (ties to the lowest label)
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXi L0 = labels(F, zero);
  std::vector<int> loop_node(loops.size());
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const int e = loops[l].edge, i = loops[l].label;
    if (e < 0 || e >= cx.num_edges() || i < 0 || i >= n || !cx.is_boundary_edge(e))
      throw InvalidInput(where, "loop " + std::to_string(l) + " has no boundary edge");
    const int a = cx.edge(e)[0], b = cx.edge(e)[1];
    if ((L0(a) == i) == (L0(b) == i))
      throw InvalidInput(where, "the edge of loop " + std::to_string(l) +
                                    " does not separate its label " + std::to_string(i));
    loop_node[l] = 2 * e + (L0(a) == i ? 0 : 1);
  }
  // the zero-offset sample
  detail::BestLoopMap best;
  long long samples = 1, dropped = 0;
  std::vector<std::vector<LoopPatch>> zero_patches;
  std::vector<std::vector<int>> zero_closed;
  bool zero_ok = false;
  double zero_score = 0;
  const auto dirs = detail::sweep_directions(n, opts.rays);
  detail::SweepStart start;  // the rays' start; it is the zero-offset labelling unless ties
  {
    detail::IncrementalTopology inc(cx);
    detail::SingleLabelScratch sc;
    sc.init(cx);
    const detail::VertexNeighbours nb(cx);
    if (!dirs.empty()) start = detail::make_sweep_start(cx, nb, F, dirs[0], sc);
    bool same = !dirs.empty();
    for (int v = 0; same && v < cx.num_vertices(); ++v)
      same = start.labels[static_cast<std::size_t>(v)] == L0(v);
    if (same) {
      inc.tracked = start.tracked;
    } else {
      inc.tracked.labels.assign(static_cast<std::size_t>(n), {});
      std::vector<std::vector<int>> border(static_cast<std::size_t>(n));
      for (int v = 0; v < cx.num_vertices(); ++v)
        for (int k = nb.offsets[static_cast<std::size_t>(v)];
             k < nb.offsets[static_cast<std::size_t>(v) + 1]; ++k)
          if (L0(nb.list[static_cast<std::size_t>(k)]) != L0(v)) {
            border[static_cast<std::size_t>(L0(v))].push_back(v);
            break;
          }
      for (int i = 0; i < n; ++i)
        inc.track_rebuild(L0.data(), i, border[static_cast<std::size_t>(i)], sc);
    }
    std::vector<int> scratch, key;
    zero_ok = detail::loop_identity(inc, loops, loop_node, n, zero_patches, scratch);
    if (!zero_ok)
      detail::fallback_identity(inc, loops, loop_node, n, zero_patches, zero_closed, scratch);
    zero_score = labelling_score(F, L0, w, opts.min_value);
    if (zero_ok) {
      detail::flat_identity(zero_patches, key);
      best.emplace(key, detail::BestLoopSample{zero_patches, {{}, zero_score, -1, -1, 1}});
    } else {
      ++dropped;
    }
  }
  // the rays
  struct Local {
    detail::BestLoopMap mine;
    std::vector<std::vector<LoopPatch>> patches;
    std::vector<int> scratch, key;
    long long samples = 0, dropped = 0;
  };
  std::vector<Ray> rays;
  const EnumerationStats st = detail::sweep_rays(
      cx, F, w, dirs, opts, rays, Local{},
      [&](Local& loc, detail::IncrementalTopology& inc, const LabelTopology&, double score, int r,
          int k) {
        ++loc.samples;
        if (!detail::loop_identity(inc, loops, loop_node, n, loc.patches, loc.scratch)) {
          ++loc.dropped;
          return;
        }
        detail::flat_identity(loc.patches, loc.key);
        auto it = loc.mine.find(loc.key);
        if (it == loc.mine.end())
          loc.mine.emplace(loc.key, detail::BestLoopSample{loc.patches, {{}, score, r, k, 1}});
        else
          it->second.best.absorb(score, r, k, 1);
      },
      [&](Local& loc) {
        samples += loc.samples;
        dropped += loc.dropped;
        for (auto& kv : loc.mine) {
          auto it = best.find(kv.first);
          if (it == best.end()) {
            best.emplace(kv.first, std::move(kv.second));
          } else {
            const detail::BestSample& b = kv.second.best;
            // the zero sample (ray -1) wins ties: absorb compares (ray, interval)
            it->second.best.absorb(b.score, b.ray, b.interval, b.samples);
          }
        }
      },
      dirs.empty() ? nullptr : &start);
  if (stats) {
    stats->rays = st;
    stats->samples = samples;
    stats->dropped = dropped;
  }
  std::vector<LoopTopologyCandidate> out;
  for (auto& kv : best) {
    LoopTopologyCandidate c;
    c.patches = std::move(kv.second.patches);
    c.closed_genera.assign(static_cast<std::size_t>(n), {});
    c.score = kv.second.best.score;
    c.ray = kv.second.best.ray;
    c.interval = kv.second.best.interval;
    c.samples = kv.second.best.samples;
    c.offset = c.ray < 0 ? zero
                         : rays[static_cast<std::size_t>(c.ray)]
                               .intervals[static_cast<std::size_t>(c.interval)]
                               .offset;
    out.push_back(std::move(c));
  }
  std::sort(out.begin(), out.end(),
            [](const LoopTopologyCandidate& a, const LoopTopologyCandidate& b) {
              if (a.score != b.score) return a.score > b.score;
              return a.ray != b.ray ? a.ray < b.ray : a.interval < b.interval;
            });
  if (out.empty() && lopts.keep_fallback) {
    LoopTopologyCandidate c;
    c.patches = std::move(zero_patches);
    c.closed_genera = std::move(zero_closed);
    c.admissible = false;
    c.offset = zero;
    c.score = zero_score;
    c.samples = 1;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace loft

#endif  // LOFT_TOPOLOGY_LOOP_TOPOLOGIES_HPP
