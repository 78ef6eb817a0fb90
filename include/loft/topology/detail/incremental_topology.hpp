/// \file
/// \brief `loft::detail::IncrementalTopology`: updates the per-label topology of a labelling when
/// one vertex changes label, from the star of the vertex and the surface components through it
/// (used by `loft::enumerate_topologies`). Not public API.
#ifndef LOFT_TOPOLOGY_DETAIL_INCREMENTAL_TOPOLOGY_HPP
#define LOFT_TOPOLOGY_DETAIL_INCREMENTAL_TOPOLOGY_HPP

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "loft/core/detail/union_find.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/topology/detail/single_label_topology.hpp"
#include "loft/topology/label_topology.hpp"

namespace loft {
namespace detail {

/// Vertex adjacency (CSR) of a complex, from its edges: the neighbours of `v` are
/// `list[offsets[v] .. offsets[v+1])`, joined to `v` by the edges `edges[...]` at the same places.
struct VertexNeighbours {
  std::vector<int> offsets, list, edges;
  explicit VertexNeighbours(const SimplicialComplex& cx)
      : offsets(static_cast<std::size_t>(cx.num_vertices()) + 1, 0) {
    for (int e = 0; e < cx.num_edges(); ++e) {
      ++offsets[static_cast<std::size_t>(cx.edge(e)[0]) + 1];
      ++offsets[static_cast<std::size_t>(cx.edge(e)[1]) + 1];
    }
    for (int v = 0; v < cx.num_vertices(); ++v)
      offsets[static_cast<std::size_t>(v) + 1] += offsets[static_cast<std::size_t>(v)];
    list.resize(static_cast<std::size_t>(offsets.back()));
    edges.resize(list.size());
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (int e = 0; e < cx.num_edges(); ++e) {
      const int a = cx.edge(e)[0], b = cx.edge(e)[1];
      edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)])] = e;
      list[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = b;
      edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)])] = e;
      list[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = a;
    }
  }
};

/// Counters of the incremental updates (for benchmarks and tests).
struct IncrementalStats {
  long long local = 0;        ///< updates done from the star alone (Euler characteristic delta)
  long long flooded = 0;      ///< updates done by flooding the components through the star
  long long overflow = 0;     ///< updates given up (label re-analysed later): all reasons
  long long over_budget = 0;  ///< ... because two growing components exceeded the budget
  long long at_boundary = 0;  ///< ... because v is on the boundary and a component stayed open
  long long ambiguous = 0;    ///< ... because the open component was not identified
  /// open-component updates at a boundary vertex (boundary curves through v traced)
  long long at_boundary_traced = 0;
  /// tracked updates that merged named components into the open one
  long long merges = 0;
};

/// Incremental per-label topology (the definitions of `loft::TopologyComponent`).
///
/// When vertex v flips from label a to label b, only the surface (K = 3) or region (K = 2)
/// components of a and b that meet the star of v can change; every other component keeps its
/// cells. `update` replaces them, for a label `i` whose side of the flip is critical:
///
/// - **local** (K = 3, v interior): if the marching-tetrahedra pieces of label i inside the star
///   of v form one connected piece both before and after the flip, the component C through the
///   star neither splits nor merges (every part of C outside the star reaches the star through a
///   link face, whose surface segment and tetrahedron polygon exist on both sides), and its
///   boundary curves lie on boundary faces, none of which contains the interior vertex v. So
///   only \f$\chi(C)\f$ changes, by \f$\Delta(\#V - \#E + \#F)\f$ of the cells on the edges,
///   faces and tetrahedra that contain v. C is identified when all components of label i have
///   the same (χ, boundary loops) — always when the label has one component.
/// - **flood**: otherwise the components meeting the star (those through an edge at v that
///   separates label i: every piece of i in the star has one) are flooded before and after the
///   flip and swapped; a flood that exceeds `budget` surface vertices gives up and returns false
///   (the caller re-analyses the label from scratch).
class IncrementalTopology {
 public:
  IncrementalStats stats;  ///< what the updates did

  /// Allocates the stamps for `cx`.
  explicit IncrementalTopology(const SimplicialComplex& cx)
      : m_cx(&cx),
        m_edge_stamp(static_cast<std::size_t>(cx.num_edges()), 0),
        m_edge_local(static_cast<std::size_t>(cx.num_edges()), -1),
        m_tet_stamp(static_cast<std::size_t>(cx.num_simplices()), 0),
        m_face_stamp(static_cast<std::size_t>(cx.simplex_dimension() == 3 ? cx.num_faces() : 0), 0),
        m_vertex_stamp(static_cast<std::size_t>(cx.num_vertices()), 0),
        m_nb(cx) {
    if (cx.simplex_dimension() == 3) build_boundary_faces();
  }

  /// Updates `comps` (the sorted components of label `i` for the labelling `L` with `L[v] ==
  /// old_label`) to the labelling with `L[v] == new_label`. `L` is restored on return (it is
  /// modified temporarily). \return false if the update could not be decided within `budget`
  /// (or the open component could not be identified); `comps` is then unchanged but stale.
  bool update(int* L, int v, int old_label, int new_label, int i,
              std::vector<TopologyComponent>& comps, int budget) {
    return update_open(L, v, old_label, new_label, i, comps, budget);
  }

 private:
  bool update_open(int* L, int v, int old_label, int new_label, int i,
                   std::vector<TopologyComponent>& comps, int budget) {
    std::vector<TopologyComponent>& gone = m_gone;
    std::vector<TopologyComponent>& born = m_born;
    L[v] = old_label;
    bool open_before = false, open_after = false;
    const bool ok_before = flood_open(L, v, i, budget, gone, open_before);
    L[v] = new_label;
    const bool ok_after = ok_before && flood_open(L, v, i, budget, born, open_after);
    LocalStar after, before;
    if (ok_after && (open_before || open_after)) local_star(L, v, i, after);
    L[v] = old_label;
    if (ok_after && (open_before || open_after)) local_star(L, v, i, before);
    if (!ok_after) {
      ++stats.over_budget;
      return fail();
    }
    // Remove the finished components of the old state (matched by signature; the stored counts
    // may be stale, the invariants are not).
    m_rest = comps;
    for (const auto& g : gone) {
      auto it = std::find_if(m_rest.begin(), m_rest.end(), [&](const TopologyComponent& c) {
        return c.genus == g.genus && c.boundary_loops == g.boundary_loops && c.holes == g.holes &&
               c.euler == g.euler;
      });
      if (it == m_rest.end()) return fail();  // cannot happen when comps matched L
      m_rest.erase(it);
    }
    if (open_before || open_after) {
      // One large component U (before) / U' (after) was not flooded to its end. Its cells
      // outside the finished components change only inside the star of v, so
      // chi(U') = chi(U) + sum chi(finished before) - sum chi(finished after) + local delta,
      // and likewise for the cell counts and the boundary curves (those through v traced).
      int dloops = 0;
      if (!loops_delta(L, v, old_label, new_label, i, dloops)) {
        ++stats.at_boundary;
        return fail();
      }
      TopologyComponent u;
      if (open_before) {
        bool same = !m_rest.empty();
        for (const auto& c : m_rest)
          same = same && c.euler == m_rest[0].euler && c.boundary_loops == m_rest[0].boundary_loops;
        if (!same) {  // U is not identified by its invariants
          ++stats.ambiguous;
          return fail();
        }
        u = m_rest[0];
        m_rest.erase(m_rest.begin());
      }
      if (!accumulate_open(u, before, after, dloops, open_after)) return fail();
      if (open_after) m_rest.push_back(u);
      ++stats.local;
    } else {
      ++stats.flooded;
    }
    m_rest.insert(m_rest.end(), born.begin(), born.end());
    std::sort(m_rest.begin(), m_rest.end());
    comps.swap(m_rest);
    return true;
  }

 public:
  // ---------------------------------------------------------------------------------------
  // Tracked mode (K = 3): every surface vertex of every label carries the identity of its
  // component, so the one large component an update leaves open is known by name, whatever the
  // other components of the label look like.

  /// Per label, the components by identity (slots; `alive[id]` marks the used ones).
  struct TrackedLabel {
    std::vector<TopologyComponent> slots;  ///< component `id` (χ, boundary loops, genus exact)
    std::vector<char> alive;               ///< slot `id` is a live component
    std::vector<int> alias;                ///< merged components: `alias[id]` leads to the live one
    std::vector<int> free;                 ///< reusable slots
    /// A new live slot holding `c`.
    int add(const TopologyComponent& c) {
      int id;
      if (!free.empty()) {
        id = free.back();
        free.pop_back();
        slots[static_cast<std::size_t>(id)] = c;
        alive[static_cast<std::size_t>(id)] = 1;
        alias[static_cast<std::size_t>(id)] = id;
      } else {
        id = static_cast<int>(slots.size());
        slots.push_back(c);
        alive.push_back(1);
        alias.push_back(id);
      }
      return id;
    }
    /// Component `id` ended (no surface vertex names it any more): its slot may be reused.
    void remove(int id) {
      alive[static_cast<std::size_t>(id)] = 0;
      free.push_back(id);
    }
    /// Component `id` merged into `into`: surface vertices naming `id` now mean `into`.
    void merge(int id, int into) {
      alive[static_cast<std::size_t>(id)] = 0;
      alias[static_cast<std::size_t>(id)] = into;
    }
    /// The live component that identity `id` stands for (-1 if none).
    int canon(int id) {
      if (id < 0 || id >= static_cast<int>(slots.size())) return -1;
      int r = id;
      while (alias[static_cast<std::size_t>(r)] != r) r = alias[static_cast<std::size_t>(r)];
      while (alias[static_cast<std::size_t>(id)] != r) {
        const int up = alias[static_cast<std::size_t>(id)];
        alias[static_cast<std::size_t>(id)] = r;
        id = up;
      }
      return alive[static_cast<std::size_t>(r)] ? r : -1;
    }
    /// Whether `id` is a live component itself.
    bool valid(int id) const {
      return id >= 0 && id < static_cast<int>(slots.size()) && alive[static_cast<std::size_t>(id)];
    }
    /// The live components, sorted (a `LabelTopology` entry).
    void sorted(std::vector<TopologyComponent>& out) const {
      out.clear();
      for (std::size_t k = 0; k < slots.size(); ++k)
        if (alive[k]) out.push_back(slots[k]);
      std::sort(out.begin(), out.end());
    }
  };

  /// The tracked state of a whole labelling: components per label and the component of every
  /// surface vertex (`node_comp[2e + s]`, see `single_label_topology`).
  struct TrackedState {
    std::vector<TrackedLabel> labels;  ///< per label
    std::vector<int> node_comp;        ///< per surface vertex: its component's id in its label
  };

  /// The tracked state; `track_build` fills it.
  TrackedState tracked;

  /// Surface vertex of label `i` on edge `e` (one endpoint of `e` carries `i`, the other not).
  int node(const int* L, int e, int i) const { return 2 * e + (L[m_cx->edge(e)[0]] == i ? 0 : 1); }

  /// Rebuilds the tracked components of label `i` of the labelling `L` from scratch;
  /// `border` lists the vertices of label `i` with a neighbour of another label.
  void track_rebuild(const int* L, int i, const std::vector<int>& border, SingleLabelScratch& sc) {
    tracked.node_comp.resize(2 * static_cast<std::size_t>(m_cx->num_edges()), -1);
    TrackedLabel& T = tracked.labels[static_cast<std::size_t>(i)];
    T.slots = single_label_topology(*m_cx, L, i, border, sc, tracked.node_comp.data());
    T.alive.assign(T.slots.size(), 1);
    T.alias.resize(T.slots.size());
    for (std::size_t k = 0; k < T.alias.size(); ++k) T.alias[k] = static_cast<int>(k);
    T.free.clear();
  }

  /// Critical side: label `i` (`old_label` or `new_label`) may change topology when `v` flips
  /// from `old_label` to `new_label`. Updates `tracked`: the components that meet the star of
  /// `v` before the flip are known by the identities of their surface vertices on the edges at
  /// `v`; after the flip the star is flooded (`flood_open`), finished components are new, and
  /// the one left open (if any) is the union of the old ones minus the finished plus the change
  /// in the star — it keeps the first old identity, the others are merged into it.
  /// `L[v] == old_label` on entry and on return. \return false if the update was given up (the
  /// caller must `track_rebuild` label `i` once the labelling has been updated).
  bool track_update(int* L, int v, int old_label, int new_label, int i, int budget) {
    const SimplicialComplex& cx = *m_cx;
    TrackedLabel& T = tracked.labels[static_cast<std::size_t>(i)];
    std::vector<int>& nc = tracked.node_comp;
    // The old components through the star: named by the surface vertices on the edges at v.
    L[v] = old_label;
    m_gone_id.clear();
    {
      const auto star = cx.star(v);
      const bool vin = L[v] == i;
      for (const int* p = star.first; p != star.second; ++p) {
        int lv = 0;
        for (int k = 0; k < 4; ++k)
          if (cx.vertex(*p, k) == v) lv = k;
        for (int k = 0; k < 4; ++k) {
          if (k == lv || (L[cx.vertex(*p, k)] == i) == vin) continue;
          const int e = cx.simplex_edge(*p, SimplicialComplex::local_edge_index3(lv, k));
          const int id = T.canon(nc[static_cast<std::size_t>(node(L, e, i))]);
          if (id < 0) {  // stale identities: cannot happen when `tracked` matched L
            ++stats.ambiguous;
            return fail();
          }
          if (std::find(m_gone_id.begin(), m_gone_id.end(), id) == m_gone_id.end())
            m_gone_id.push_back(id);
        }
      }
    }
    bool open_after = false;
    L[v] = new_label;
    // A lone growing group needs no identification here (the old components are named), so
    // the flood stops as soon as at most one group grows.
    m_min_open = 0;
    const bool ok = flood_open(L, v, i, budget, m_born, open_after);
    m_min_open = 64;
    m_anodes.clear();
    m_acomp.clear();
    LocalStar after, before;
    if (ok) {
      for (std::size_t x = 0; x < m_nodes.size(); ++x) {
        m_anodes.push_back(node(L, m_nodes[x], i));
        m_acomp.push_back(m_local_comp[x]);
      }
      if (open_after) local_star(L, v, i, after);
    }
    L[v] = old_label;
    if (!ok) {
      ++stats.over_budget;
      return fail();
    }
    int u_id = -1;
    if (open_after) {
      local_star(L, v, i, before);
      int dloops = 0;
      if (!loops_delta(L, v, old_label, new_label, i, dloops)) {
        ++stats.at_boundary;
        return fail();
      }
      TopologyComponent u;
      for (int id : m_gone_id) {
        const TopologyComponent& g = T.slots[static_cast<std::size_t>(id)];
        u.vertices += g.vertices;
        u.edges += g.edges;
        u.faces += g.faces;
        u.boundary_loops += g.boundary_loops;
      }
      m_gone.clear();  // the old components are already in u
      if (!accumulate_open(u, before, after, dloops, true)) return fail();
      ++stats.local;
      if (m_gone_id.empty()) {
        u_id = T.add(u);
      } else {
        u_id = m_gone_id[0];
        T.slots[static_cast<std::size_t>(u_id)] = u;
        for (std::size_t k = 1; k < m_gone_id.size(); ++k) T.merge(m_gone_id[k], u_id);
        stats.merges += static_cast<long long>(m_gone_id.size()) - 1;
      }
      for (std::size_t x = 0; x < m_anodes.size(); ++x)
        if (m_acomp[x] < 0) nc[static_cast<std::size_t>(m_anodes[x])] = u_id;
    } else {
      ++stats.flooded;
      for (int id : m_gone_id) T.remove(id);
    }
    m_born_id.resize(m_born.size());
    for (std::size_t k = 0; k < m_born.size(); ++k) m_born_id[k] = T.add(m_born[k]);
    for (std::size_t x = 0; x < m_anodes.size(); ++x)
      if (m_acomp[x] >= 0)
        nc[static_cast<std::size_t>(m_anodes[x])] = m_born_id[static_cast<std::size_t>(m_acomp[x])];
    return true;
  }

  /// Non-critical side: after `v` changed label (`L[v]` is the new label) without changing the
  /// topology of label `i`, names the surface vertices of `i` on the edges at `v` after the
  /// component through the star of `v` (the one component of `i` there). \return false if no
  /// named surface vertex of `i` was found in the star (the caller re-analyses the label).
  bool track_assign(const int* L, int v, int i) {
    const SimplicialComplex& cx = *m_cx;
    std::vector<int>& nc = tracked.node_comp;
    TrackedLabel& T = tracked.labels[static_cast<std::size_t>(i)];
    // A named surface vertex of i on the link of v (an edge of a face opposite v).
    const auto star = cx.star(v);
    int src = -1;
    for (const int* p = star.first; p != star.second && src < 0; ++p) {
      const int s = *p;
      int lv = 0;
      for (int k = 0; k < 4; ++k)
        if (cx.vertex(s, k) == v) lv = k;
      for (int le = 0; le < 6 && src < 0; ++le) {
        const auto ab = SimplicialComplex::local_edge(3, le);
        if (ab[0] == lv || ab[1] == lv) continue;
        if ((L[cx.vertex(s, ab[0])] == i) == (L[cx.vertex(s, ab[1])] == i)) continue;
        src = T.canon(nc[static_cast<std::size_t>(node(L, cx.simplex_edge(s, le), i))]);
      }
    }
    // The surface vertices of i on the edges at v take its identity.
    bool need = false;
    const bool vin = L[v] == i;
    for (int q = m_nb.offsets[static_cast<std::size_t>(v)];
         q < m_nb.offsets[static_cast<std::size_t>(v) + 1]; ++q) {
      const int e = m_nb.edges[static_cast<std::size_t>(q)];
      const int u = m_nb.list[static_cast<std::size_t>(q)];
      if ((L[u] == i) == vin) continue;
      need = true;
      if (src < 0) return false;
      nc[static_cast<std::size_t>(node(L, e, i))] = src;
    }
    return src >= 0 || !need;
  }

  /// The components of label `i` that meet the star of `v` (K = 3: surface components through
  /// an edge at v that separates i; K = 2: region components containing v or a neighbour), with
  /// fresh counts. \return false if more than `budget` vertices were visited.
  bool flood(const int* L, int v, int i, int budget, std::vector<TopologyComponent>& out) {
    bool open = false;
    out.clear();
    return m_cx->simplex_dimension() == 3 ? flood3(L, v, i, budget, out, open, false)
                                          : flood2(L, v, i, budget, out);
  }

  /// As `flood`, but for K = 3 the components are flooded side by side and the flood stops when
  /// at most one of them is still growing: `open` then says that one component (large, all the
  /// unfinished pieces joined) was left out of `out`. \return false if two or more were still
  /// growing after `budget` surface vertices.
  bool flood_open(const int* L, int v, int i, int budget, std::vector<TopologyComponent>& out,
                  bool& open) {
    out.clear();
    open = false;
    return m_cx->simplex_dimension() == 3 ? flood3(L, v, i, budget, out, open, true)
                                          : flood2(L, v, i, budget, out);
  }

 private:
  struct LocalStar {
    int nodes = 0, segments = 0, pieces = 0, components = 0;
  };

  // Cells of label i's marching-tetrahedra surface that contain v (nodes on edges at v,
  // segments on faces at v, polygons in tets at v) and the connected pieces in the star.
  void local_star(const int* L, int v, int i, LocalStar& out) {
    const SimplicialComplex& cx = *m_cx;
    const int st = ++m_stamp;
    m_parent.reset(0);
    auto local = [&](int e) {
      if (m_edge_stamp[static_cast<std::size_t>(e)] != st) {
        m_edge_stamp[static_cast<std::size_t>(e)] = st;
        m_edge_local[static_cast<std::size_t>(e)] = m_parent.add();
      }
      return m_edge_local[static_cast<std::size_t>(e)];
    };
    const auto star = cx.star(v);
    for (const int* p = star.first; p != star.second; ++p) {
      const int s = *p;
      bool in[4];
      int lv = -1, cnt = 0;
      for (int k = 0; k < 4; ++k) {
        in[k] = L[cx.vertex(s, k)] == i;
        cnt += in[k];
        if (cx.vertex(s, k) == v) lv = k;
      }
      if (cnt == 0 || cnt == 4) continue;
      ++out.pieces;
      int first = -1;
      for (int le = 0; le < 6; ++le) {
        const auto ab = SimplicialComplex::local_edge(3, le);
        if (in[ab[0]] == in[ab[1]]) continue;
        const int e = cx.simplex_edge(s, le);
        const bool at_v = ab[0] == lv || ab[1] == lv;
        const bool fresh = m_edge_stamp[static_cast<std::size_t>(e)] != st;
        const int id = local(e);
        if (fresh && at_v) ++out.nodes;
        if (first < 0)
          first = id;
        else
          unite(first, id);
      }
      // Faces at v (the three faces of s other than the one opposite v): one segment each when
      // mixed; each interior face is seen from its two tetrahedra, count it on the one with the
      // smaller index among those in the star (the face stamp dedupes).
      for (int k = 0; k < 4; ++k) {
        if (k == lv) continue;
        const int f = cx.simplex_face(s, k);
        if (m_face_stamp[static_cast<std::size_t>(f)] == st) continue;
        m_face_stamp[static_cast<std::size_t>(f)] = st;
        int c = 0;
        for (int j = 0; j < 4; ++j)
          if (j != k) c += in[j];
        if (c == 1 || c == 2) ++out.segments;
      }
    }
    int roots = 0;
    for (std::size_t x = 0; x < m_parent.size(); ++x)
      if (find(static_cast<int>(x)) == static_cast<int>(x)) ++roots;
    out.components = roots;
  }

  // The open component after the flip (see the class comment): `u` holds U (zero if none)
  // and receives U'; `loops_delta` is the change in the number of boundary curves through v.
  bool accumulate_open(TopologyComponent& u, const LocalStar& before, const LocalStar& after,
                       int loops_delta, bool open_after) const {
    for (const auto& g : m_gone) {
      u.vertices += g.vertices;
      u.edges += g.edges;
      u.faces += g.faces;
      u.boundary_loops += g.boundary_loops;
    }
    for (const auto& g : m_born) {
      u.vertices -= g.vertices;
      u.edges -= g.edges;
      u.faces -= g.faces;
      u.boundary_loops -= g.boundary_loops;
    }
    u.vertices += after.nodes - before.nodes;
    u.edges += after.segments - before.segments;
    u.faces += after.pieces - before.pieces;
    u.boundary_loops += loops_delta;
    u.euler = u.vertices - u.edges + u.faces;
    const int twice_genus = 2 - u.euler - u.boundary_loops;
    if (open_after && (twice_genus < 0 || twice_genus % 2 != 0 || u.boundary_loops < 0))
      return false;
    u.genus = twice_genus / 2;
    return true;
  }

  // For each boundary edge, the two boundary faces through it, each as the two other edges
  // (the one at the edge's first vertex, then the one at its second); m_bface_ok is false
  // when the boundary of the complex is not a 2-manifold (an edge not on exactly 2 faces).
  void build_boundary_faces() {
    const SimplicialComplex& cx = *m_cx;
    m_bnext.assign(4 * static_cast<std::size_t>(cx.num_edges()), -1);
    std::vector<int> count(static_cast<std::size_t>(cx.num_edges()), 0);
    m_bface_ok = true;
    for (int s = 0; s < cx.num_simplices(); ++s)
      for (int k = 0; k < 4; ++k) {
        if (cx.face_simplex_count(cx.simplex_face(s, k)) != 1) continue;
        int lv[3], m = 0;
        for (int j = 0; j < 4; ++j)
          if (j != k) lv[m++] = j;
        for (int a = 0; a < 3; ++a) {
          const int p = lv[a], q = lv[(a + 1) % 3], r = lv[(a + 2) % 3];
          const int e = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(p, q));
          int& c = count[static_cast<std::size_t>(e)];
          if (c >= 2) {
            m_bface_ok = false;
            continue;
          }
          const bool p_first = cx.edge(e)[0] == cx.vertex(s, p);
          const int ep = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(p, r));
          const int eq = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(q, r));
          m_bnext[4 * static_cast<std::size_t>(e) + 2 * c] = p_first ? ep : eq;
          m_bnext[4 * static_cast<std::size_t>(e) + 2 * c + 1] = p_first ? eq : ep;
          ++c;
        }
      }
    for (int e = 0; e < cx.num_edges(); ++e)
      if (cx.is_boundary_edge(e) && count[static_cast<std::size_t>(e)] != 2) m_bface_ok = false;
  }

  // Number of boundary curves of label i's surface that pass through a boundary edge at v
  // (each traced to its end: time proportional to their length).
  int loops_at(const int* L, int v, int i) {
    const SimplicialComplex& cx = *m_cx;
    const int st = ++m_stamp;
    int loops = 0;
    auto separates = [&](int e) { return (L[cx.edge(e)[0]] == i) != (L[cx.edge(e)[1]] == i); };
    const auto star = cx.star(v);
    for (const int* p = star.first; p != star.second; ++p)
      for (int le = 0; le < 6; ++le) {
        const int e0 = cx.simplex_edge(*p, le);
        if (!cx.is_boundary_edge(e0) || !separates(e0) ||
            m_edge_stamp[static_cast<std::size_t>(e0)] == st)
          continue;
        const int a0 = cx.edge(e0)[0], b0 = cx.edge(e0)[1];
        if (a0 != v && b0 != v) continue;
        ++loops;
        int cur = e0;
        m_edge_stamp[static_cast<std::size_t>(cur)] = st;
        for (;;) {
          int next = -1;
          for (int j = 0; j < 2 && next < 0; ++j) {
            const int ep = m_bnext[4 * static_cast<std::size_t>(cur) + 2 * j];
            const int eq = m_bnext[4 * static_cast<std::size_t>(cur) + 2 * j + 1];
            const int cand = separates(ep) ? ep : eq;  // the face's other separating edge
            if (m_edge_stamp[static_cast<std::size_t>(cand)] != st) next = cand;
          }
          if (next < 0) break;
          m_edge_stamp[static_cast<std::size_t>(next)] = st;
          cur = next;
        }
      }
    return loops;
  }

  // Change in the number of boundary curves of label i through v when v flips (0 for an
  // interior v). L[v] == old_label on entry and on return. \return false if not countable.
  bool loops_delta(int* L, int v, int old_label, int new_label, int i, int& delta) {
    delta = 0;
    if (!m_cx->is_boundary_vertex(v)) return true;
    if (!m_bface_ok) return false;
    ++stats.at_boundary_traced;
    const int before = loops_at(L, v, i);
    L[v] = new_label;
    const int after = loops_at(L, v, i);
    L[v] = old_label;
    delta = after - before;
    return true;
  }

  bool fail() {
    ++stats.overflow;
    return false;
  }

  // Side-by-side flood of the surface components of label i through the star of v. Nodes are
  // the edges separating i; group g grows from one start node; groups that meet are joined.
  bool flood3(const int* L, int v, int i, int budget, std::vector<TopologyComponent>& out,
              bool& open, bool allow_open) {
    const SimplicialComplex& cx = *m_cx;
    const int st = ++m_stamp;
    m_parent.reset(0);   // boundary union-find over local node ids
    m_boundary.clear();  // per local node: on a boundary face
    m_owner.clear();     // per local node: group
    m_nodes.clear();     // per local node: edge id
    m_gparent.clear();
    m_gqueue.clear();
    m_ghead.clear();
    m_tet_owner.clear();
    m_face_owner.clear();
    auto groot = [&](int g) {
      while (m_gparent[static_cast<std::size_t>(g)] != g) {
        m_gparent[static_cast<std::size_t>(g)] =
            m_gparent[static_cast<std::size_t>(m_gparent[static_cast<std::size_t>(g)])];
        g = m_gparent[static_cast<std::size_t>(g)];
      }
      return g;
    };
    auto add_node = [&](int e, int g) {
      if (m_edge_stamp[static_cast<std::size_t>(e)] == st) {
        const int a = groot(
                      m_owner[static_cast<std::size_t>(m_edge_local[static_cast<std::size_t>(e)])]),
                  b = groot(g);
        if (a != b) m_gparent[static_cast<std::size_t>(a)] = b;
        return;
      }
      m_edge_stamp[static_cast<std::size_t>(e)] = st;
      m_edge_local[static_cast<std::size_t>(e)] = m_parent.add();
      m_boundary.push_back(0);
      m_owner.push_back(g);
      m_nodes.push_back(e);
      m_gqueue[static_cast<std::size_t>(g)].push_back(e);
    };
    const bool vin = L[v] == i;
    const auto star = cx.star(v);
    for (const int* p = star.first; p != star.second; ++p) {
      int lv = 0;
      for (int j = 0; j < 4; ++j)
        if (cx.vertex(*p, j) == v) lv = j;
      for (int k = 0; k < 4; ++k) {
        const int u = cx.vertex(*p, k);
        if (u == v || (L[u] == i) == vin) continue;
        const int e = cx.simplex_edge(*p, SimplicialComplex::local_edge_index3(lv, k));
        if (m_edge_stamp[static_cast<std::size_t>(e)] == st) continue;
        const int g = static_cast<int>(m_gparent.size());
        m_gparent.push_back(g);
        if (m_gqueue.size() <= static_cast<std::size_t>(g)) m_gqueue.resize(g + 1);
        m_gqueue[static_cast<std::size_t>(g)].clear();
        m_ghead.push_back(0);
        add_node(e, g);
      }
    }
    const int groups = static_cast<int>(m_gparent.size());
    if (m_gqueue.size() < static_cast<std::size_t>(groups)) m_gqueue.resize(groups);
    auto expand = [&](int e, int g) {
      const int a = cx.edge(e)[0], b = cx.edge(e)[1];
      const auto sa = cx.star(a);
      for (const int* p = sa.first; p != sa.second; ++p) {
        const int s = *p;
        int la = -1, lb = -1;
        for (int k = 0; k < 4; ++k) {
          if (cx.vertex(s, k) == a) la = k;
          if (cx.vertex(s, k) == b) lb = k;
        }
        if (lb < 0) continue;
        if (m_tet_stamp[static_cast<std::size_t>(s)] != st) {
          m_tet_stamp[static_cast<std::size_t>(s)] = st;
          m_tet_owner.push_back(g);
        }
        for (int k = 0; k < 4; ++k) {
          if (k == la || k == lb) continue;
          const int f = cx.simplex_face(s, k);
          if (m_face_stamp[static_cast<std::size_t>(f)] == st) continue;
          m_face_stamp[static_cast<std::size_t>(f)] = st;
          m_face_owner.push_back(g);
          int m = 0;
          for (int j = 0; j < 4; ++j)
            if (j != k && j != la && j != lb) m = j;
          // m matches exactly one of a, b (which differ): the other separating edge joins m to
          // the one it differs from.
          const bool m_in = L[cx.vertex(s, m)] == i;
          const int other = (L[a] == i) != m_in ? la : lb;
          const int e2 = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(m, other));
          add_node(e2, g);
          if (cx.face_simplex_count(f) == 1) {
            const int x = m_edge_local[static_cast<std::size_t>(e)],
                      y = m_edge_local[static_cast<std::size_t>(e2)];
            m_boundary[static_cast<std::size_t>(x)] = 1;
            m_boundary[static_cast<std::size_t>(y)] = 1;
            unite(x, y);
          }
        }
      }
    };
    // Rounds: every group with work expands one node, until at most one joined group grows.
    m_active.assign(static_cast<std::size_t>(groups), 0);
    for (;;) {
      std::fill(m_active.begin(), m_active.end(), 0);
      int active = 0;
      for (int g = 0; g < groups; ++g)
        if (m_ghead[static_cast<std::size_t>(g)] <
            static_cast<int>(m_gqueue[static_cast<std::size_t>(g)].size())) {
          char& a = m_active[static_cast<std::size_t>(groot(g))];
          if (!a) ++active;
          a = 1;
        }
      const int visited = static_cast<int>(m_nodes.size());
      // A lone growing component is flooded on while it is small (then it is known exactly and
      // needs no identification), else left open.
      if (active == 0 || (allow_open && active == 1 && visited >= std::min(budget, m_min_open))) {
        open = active == 1;
        break;
      }
      if (visited > budget) return false;
      for (int g = 0; g < groups; ++g) {
        auto& q = m_gqueue[static_cast<std::size_t>(g)];
        int& h = m_ghead[static_cast<std::size_t>(g)];
        if (h < static_cast<int>(q.size())) expand(q[static_cast<std::size_t>(h++)], g);
      }
    }
    // Tally the finished (inactive) joined groups.
    m_gcomp.assign(static_cast<std::size_t>(groups), -1);
    auto comp_of = [&](int g) -> TopologyComponent* {
      const int r = groot(g);
      if (m_active[static_cast<std::size_t>(r)]) return nullptr;
      int& c = m_gcomp[static_cast<std::size_t>(r)];
      if (c < 0) {
        c = static_cast<int>(out.size());
        out.emplace_back();
      }
      return &out[static_cast<std::size_t>(c)];
    };
    m_local_comp.resize(m_nodes.size());
    for (std::size_t x = 0; x < m_nodes.size(); ++x) {
      m_local_comp[x] = -1;
      if (auto* c = comp_of(m_owner[x])) {
        m_local_comp[x] = static_cast<int>(c - out.data());
        ++c->vertices;
        if (m_boundary[x] && find(static_cast<int>(x)) == static_cast<int>(x)) ++c->boundary_loops;
      }
    }
    for (int g : m_face_owner)
      if (auto* c = comp_of(g)) ++c->edges;
    for (int g : m_tet_owner)
      if (auto* c = comp_of(g)) ++c->faces;
    for (auto& c : out) {
      c.euler = c.vertices - c.edges + c.faces;
      c.genus = (2 - c.euler - c.boundary_loops) / 2;
    }
    return true;
  }

  bool flood2(const int* L, int v, int i, int budget, std::vector<TopologyComponent>& out) {
    const SimplicialComplex& cx = *m_cx;
    const int st = ++m_stamp;
    int visited = 0;
    std::vector<int>& starts = m_starts;
    starts.clear();
    if (L[v] == i) starts.push_back(v);
    const auto star = cx.star(v);
    for (const int* p = star.first; p != star.second; ++p)
      for (int k = 0; k < 3; ++k) {
        const int u = cx.vertex(*p, k);
        if (u != v && L[u] == i) starts.push_back(u);
      }
    for (int u0 : starts) {
      if (m_vertex_stamp[static_cast<std::size_t>(u0)] == st) continue;
      TopologyComponent comp;
      m_queue.clear();
      m_queue.push_back(u0);
      m_vertex_stamp[static_cast<std::size_t>(u0)] = st;
      int twice_edges = 0;
      for (std::size_t q = 0; q < m_queue.size(); ++q) {
        if (++visited > budget) return false;
        const int u = m_queue[q];
        ++comp.vertices;
        const auto su = cx.star(u);
        for (const int* p = su.first; p != su.second; ++p) {
          const int s = *p;
          int mine = 0, minv = u;
          for (int k = 0; k < 3; ++k) {
            const int x = cx.vertex(s, k);
            mine += L[x] == i;
            minv = std::min(minv, x);
          }
          if (mine == 3 && minv == u) ++comp.faces;
          for (int l = 0; l < 3; ++l) {
            const int e = cx.simplex_edge(s, l);
            const int a = cx.edge(e)[0], b = cx.edge(e)[1];
            if (a != u && b != u) continue;
            const int w = a == u ? b : a;
            if (L[w] != i) continue;
            // Each edge at u is seen from one or two triangles: count it once per endpoint.
            if (m_edge_stamp[static_cast<std::size_t>(e)] != st) {
              m_edge_stamp[static_cast<std::size_t>(e)] = st;
              m_edge_local[static_cast<std::size_t>(e)] = 0;
            }
            if (m_edge_local[static_cast<std::size_t>(e)] & (a == u ? 1 : 2)) continue;
            m_edge_local[static_cast<std::size_t>(e)] |= a == u ? 1 : 2;
            ++twice_edges;
            if (m_vertex_stamp[static_cast<std::size_t>(w)] != st) {
              m_vertex_stamp[static_cast<std::size_t>(w)] = st;
              m_queue.push_back(w);
            }
          }
        }
      }
      comp.edges = twice_edges / 2;
      comp.euler = comp.vertices - comp.edges + comp.faces;
      comp.holes = 1 - comp.euler;
      comp.boundary_loops = comp.holes + 1;
      out.push_back(comp);
    }
    return true;
  }

  int find(int x) { return m_parent.find(x); }
  void unite(int a, int b) { m_parent.unite(a, b); }

  const SimplicialComplex* m_cx;
  std::vector<int> m_edge_stamp, m_edge_local, m_tet_stamp, m_face_stamp, m_vertex_stamp;
  int m_stamp = 0;
  UnionFind m_parent;  // region / boundary union-find over local node ids
  std::vector<int> m_queue, m_starts, m_owner, m_nodes, m_gparent, m_ghead, m_tet_owner,
      m_face_owner, m_gcomp, m_local_comp, m_anodes, m_acomp, m_gone_id, m_born_id;
  std::vector<std::vector<int>> m_gqueue;
  std::vector<char> m_active;
  std::vector<TopologyComponent> m_gone, m_born, m_rest;
  std::vector<char> m_boundary;
  std::vector<int> m_bnext;
  bool m_bface_ok = false;
  VertexNeighbours m_nb;
  int m_min_open = 64;  // flood3: a lone group is flooded on until it has this many vertices
};

}  // namespace detail
}  // namespace loft

#endif  // LOFT_TOPOLOGY_DETAIL_INCREMENTAL_TOPOLOGY_HPP
