// Test oracle for the incremental per-label topology (K = 3): the untracked update, which keeps
// only the sorted components of a label (no identities of the surface vertices) and identifies
// the component a flip leaves open by its invariants, giving up when the label's components do
// not all look alike. Built on the public steps of loft::detail::IncrementalTopology (the same
// floods, star cells and boundary-curve deltas as the tracked updates), it reaches a different
// bookkeeping of the same answer, and is used to check the tracked path and label_topology.
#ifndef LOFT_TESTS_TOPOLOGY_UNTRACKED_TOPOLOGY_HPP
#define LOFT_TESTS_TOPOLOGY_UNTRACKED_TOPOLOGY_HPP

#include <algorithm>
#include <vector>

#include "loft/topology/detail/incremental_topology.hpp"

namespace oracle {

// A lone growing component is flooded on until it has this many surface vertices: a small one
// is then known exactly, and only a large one is left open (and must be identified).
constexpr int kMinOpen = 64;

// Updates `comps` (the sorted components of label i for L with L[v] == old_label) to the
// labelling with L[v] == new_label, counting in inc.stats as the tracked updates do. L is
// restored on return. Returns false if the update was given up (comps unchanged but stale).
inline bool untracked_update(loft::detail::IncrementalTopology& inc, int* L, int v, int old_label,
                             int new_label, int i, std::vector<loft::TopologyComponent>& comps,
                             int budget) {
  using loft::TopologyComponent;
  using loft::detail::IncrementalTopology;
  auto fail = [&] {
    ++inc.stats.overflow;
    return false;
  };
  std::vector<TopologyComponent> gone, born, rest;
  L[v] = old_label;
  bool open_before = false, open_after = false;
  const bool ok_before = inc.flood_open(L, v, i, budget, kMinOpen, gone, open_before);
  L[v] = new_label;
  const bool ok_after = ok_before && inc.flood_open(L, v, i, budget, kMinOpen, born, open_after);
  IncrementalTopology::StarCells after, before;
  if (ok_after && (open_before || open_after)) inc.star_cells(L, v, i, after);
  L[v] = old_label;
  if (ok_after && (open_before || open_after)) inc.star_cells(L, v, i, before);
  if (!ok_after) {
    ++inc.stats.over_budget;
    return fail();
  }
  // The finished components of the old state go (matched by their invariants).
  if (!IncrementalTopology::remove_matching(comps, gone, rest)) return fail();
  if (open_before || open_after) {
    // U (before) / U' (after) was not flooded to its end: U' = U + gone - born + star change.
    int dloops = 0;
    if (!inc.loops_delta(L, v, old_label, new_label, i, dloops)) {
      ++inc.stats.at_boundary;
      return fail();
    }
    TopologyComponent u;
    if (open_before) {
      bool same = !rest.empty();
      for (const auto& c : rest)
        same = same && c.euler == rest[0].euler && c.boundary_loops == rest[0].boundary_loops;
      if (!same) {  // U is not identified by its invariants
        ++inc.stats.ambiguous;
        return fail();
      }
      u = rest[0];
      rest.erase(rest.begin());
    }
    if (!IncrementalTopology::open_component(u, gone, born, before, after, dloops, open_after))
      return fail();
    if (open_after) rest.push_back(u);
    ++inc.stats.local;
  } else {
    ++inc.stats.flooded;
  }
  rest.insert(rest.end(), born.begin(), born.end());
  std::sort(rest.begin(), rest.end());
  comps.swap(rest);
  return true;
}

}  // namespace oracle

#endif  // LOFT_TESTS_TOPOLOGY_UNTRACKED_TOPOLOGY_HPP
