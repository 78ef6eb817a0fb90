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
#include "loft/core/error.hpp"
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
/// cells. For a label `i` whose side of the flip is critical:
///
/// - **K = 2** (`update`): the region components of i through the star of v are flooded before
///   and after the flip and swapped in the label's sorted list (matched by their invariants); a
///   flood that exceeds `budget` vertices gives up and returns false (the caller re-analyses the
///   label from scratch).
/// - **K = 3, tracked** (`track_rebuild`, `track_update`, `track_assign`): every surface vertex
///   of every label carries the identity of its component, so the components meeting the star
///   before the flip are known by name. After the flip the components through the star are
///   flooded side by side (`flood_open`) until at most one still grows; the finished ones are
///   new, and the one left open U' is the union U of the old ones minus the finished plus the
///   change in the star (`open_component`): its cells outside the finished components change
///   only on the edges, faces and tetrahedra that contain v (`star_cells`), and its boundary
///   curves only through v (`loops_delta`). So \f$\chi(U') = \chi(U) - \sum\chi(\text{finished})
///   + \Delta(\#V - \#E + \#F)\f$ of the star, and likewise for the curves.
///
/// The floods count their cells with the rules of `single_label_topology.hpp` (the one count of
/// the per-label topology) and finish them the same way.
class IncrementalTopology {
 public:
  IncrementalStats stats;  ///< what the updates did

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

  /// The tracked state (K = 3); `track_rebuild` fills it.
  TrackedState tracked;

  /// Cells of a label's marching-tetrahedra surface that contain a vertex v (K = 3).
  struct StarCells {
    int nodes = 0;     ///< surface vertices on the edges at v
    int segments = 0;  ///< segments on the faces at v
    int pieces = 0;    ///< polygons in the tetrahedra at v
  };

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

  /// K = 2: updates `comps` (the sorted region components of label `i` for the labelling `L`
  /// with `L[v] == old_label`) to the labelling with `L[v] == new_label`. `L` is restored on
  /// return (it is modified temporarily). \return false if a flood exceeded `budget` vertices;
  /// `comps` is then unchanged but stale. \throws loft::LogicError for K = 3 (tracked mode).
  bool update(int* L, int v, int old_label, int new_label, int i,
              std::vector<TopologyComponent>& comps, int budget) {
    if (m_cx->simplex_dimension() != 2)
      throw LogicError("IncrementalTopology::update", "K = 3 uses the tracked updates");
    L[v] = old_label;
    const bool ok_before = flood2(L, v, i, budget, m_gone);
    L[v] = new_label;
    const bool ok_after = ok_before && flood2(L, v, i, budget, m_born);
    L[v] = old_label;
    if (!ok_after) {
      ++stats.over_budget;
      return fail();
    }
    if (!remove_matching(comps, m_gone, m_rest))
      return fail();  // cannot happen when comps matched L
    ++stats.flooded;
    m_rest.insert(m_rest.end(), m_born.begin(), m_born.end());
    std::sort(m_rest.begin(), m_rest.end());
    comps.swap(m_rest);
    return true;
  }

  /// Surface vertex of label `i` on edge `e` (`surface_node`).
  int node(const int* L, int e, int i) const { return surface_node(*m_cx, L, e, i); }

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
    // the flood stops as soon as at most one group grows (min_open 0).
    const bool ok = flood_open(L, v, i, budget, 0, m_born, open_after);
    m_anodes.clear();
    m_acomp.clear();
    StarCells after, before;
    if (ok) {
      for (std::size_t x = 0; x < m_nodes.size(); ++x) {
        m_anodes.push_back(node(L, m_nodes[x], i));
        m_acomp.push_back(m_local_comp[x]);
      }
      if (open_after) star_cells(L, v, i, after);
    }
    L[v] = old_label;
    if (!ok) {
      ++stats.over_budget;
      return fail();
    }
    int u_id = -1;
    if (open_after) {
      star_cells(L, v, i, before);
      int dloops = 0;
      if (!loops_delta(L, v, old_label, new_label, i, dloops)) {
        ++stats.at_boundary;
        return fail();
      }
      m_gone.clear();  // U: the old components through the star, by name
      for (int id : m_gone_id) m_gone.push_back(T.slots[static_cast<std::size_t>(id)]);
      TopologyComponent u;
      if (!open_component(u, m_gone, m_born, before, after, dloops, true)) return fail();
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
    return m_cx->simplex_dimension() == 3 ? flood3(L, v, i, budget, -1, out, open)
                                          : flood2(L, v, i, budget, out);
  }

  /// As `flood`, but for K = 3 the components are flooded side by side and the flood stops when
  /// at most one of them is still growing and has at least `min(budget, min_open)` surface
  /// vertices visited: `open` then says that one component (large, all the unfinished pieces
  /// joined) was left out of `out`. With `min_open` = 0 the flood stops as soon as at most one
  /// component grows (the tracked updates, which know the open component by name); a larger
  /// `min_open` floods a lone small component to its end, so that it is known exactly (for an
  /// update that must identify the open component by its invariants). \return false if two or
  /// more were still growing after `budget` surface vertices.
  /// \throws loft::InvalidInput if `min_open` < 0
  bool flood_open(const int* L, int v, int i, int budget, int min_open,
                  std::vector<TopologyComponent>& out, bool& open) {
    if (min_open < 0)
      throw InvalidInput("IncrementalTopology::flood_open",
                         "min_open is " + std::to_string(min_open) + ", must be >= 0");
    out.clear();
    open = false;
    return m_cx->simplex_dimension() == 3 ? flood3(L, v, i, budget, min_open, out, open)
                                          : flood2(L, v, i, budget, out);
  }

  /// K = 3: the cells of label `i`'s marching-tetrahedra surface that contain `v` (surface
  /// vertices on edges at v, segments on faces at v, polygons in tetrahedra at v).
  void star_cells(const int* L, int v, int i, StarCells& out) {
    const SimplicialComplex& cx = *m_cx;
    const int st = ++m_stamp;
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
      for (int le = 0; le < 6; ++le) {
        const auto ab = SimplicialComplex::local_edge(3, le);
        if (in[ab[0]] == in[ab[1]] || (ab[0] != lv && ab[1] != lv)) continue;
        const int e = cx.simplex_edge(s, le);
        if (m_edge_stamp[static_cast<std::size_t>(e)] == st) continue;
        m_edge_stamp[static_cast<std::size_t>(e)] = st;
        ++out.nodes;
      }
      // Faces at v (the three faces of s other than the one opposite v): one segment each when
      // mixed; an interior face is seen from its two tetrahedra (the face stamp dedupes).
      for (int k = 0; k < 4; ++k) {
        if (k == lv) continue;
        const int f = cx.simplex_face(s, k);
        if (m_face_stamp[static_cast<std::size_t>(f)] == st) continue;
        m_face_stamp[static_cast<std::size_t>(f)] = st;
        int e0, e1;
        if (face_segment(cx, s, k, in, e0, e1)) ++out.segments;
      }
    }
  }

  /// K = 3: the change in the number of boundary curves of label `i` through `v` when `v`
  /// flips from `old_label` to `new_label` (0 for an interior v), tracing the curves through
  /// the boundary edges at v. `L[v] == old_label` on entry and on return. \return false if not
  /// countable (the boundary of the complex is not a 2-manifold).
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

  /// K = 3, the open component after a flip (see the class comment): `u` holds U (zero if the
  /// flip opened a new one) and receives U' = U + `gone` − `born` + (`after` − `before`), the
  /// boundary curves changed by `loops_delta`; `gone` are the finished components through the
  /// star before the flip that U does not already contain, `born` those after. \return false
  /// if `open_after` and U' is not a surface (negative or odd 2g, or negative curves).
  static bool open_component(TopologyComponent& u, const std::vector<TopologyComponent>& gone,
                             const std::vector<TopologyComponent>& born, const StarCells& before,
                             const StarCells& after, int loops_delta, bool open_after) {
    for (const auto& g : gone) {
      u.vertices += g.vertices;
      u.edges += g.edges;
      u.faces += g.faces;
      u.boundary_loops += g.boundary_loops;
    }
    for (const auto& g : born) {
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

  /// `rest` = `comps` without one component of the same invariants (genus, boundary loops,
  /// holes, χ) for each of `gone` (the stored cell counts may be stale, the invariants are
  /// not). \return false if one of `gone` has no match.
  static bool remove_matching(const std::vector<TopologyComponent>& comps,
                              const std::vector<TopologyComponent>& gone,
                              std::vector<TopologyComponent>& rest) {
    rest = comps;
    for (const auto& g : gone) {
      auto it = std::find_if(rest.begin(), rest.end(), [&](const TopologyComponent& c) {
        return c.genus == g.genus && c.boundary_loops == g.boundary_loops && c.holes == g.holes &&
               c.euler == g.euler;
      });
      if (it == rest.end()) return false;
      rest.erase(it);
    }
    return true;
  }

 private:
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

  bool fail() {
    ++stats.overflow;
    return false;
  }

  // flood3: the joined group of group g (union-find with path halving over m_gparent).
  int group_root(int g) {
    while (m_gparent[static_cast<std::size_t>(g)] != g) {
      m_gparent[static_cast<std::size_t>(g)] =
          m_gparent[static_cast<std::size_t>(m_gparent[static_cast<std::size_t>(g)])];
      g = m_gparent[static_cast<std::size_t>(g)];
    }
    return g;
  }

  // flood3: group g reaches the surface vertex on edge e (a new local node queued for g, or the
  // groups are joined if another group reached it first).
  void add_node(int e, int g) {
    const int st = m_flood_stamp;
    if (m_edge_stamp[static_cast<std::size_t>(e)] == st) {
      const int a = group_root(
                    m_owner[static_cast<std::size_t>(m_edge_local[static_cast<std::size_t>(e)])]),
                b = group_root(g);
      if (a != b) m_gparent[static_cast<std::size_t>(a)] = b;
      return;
    }
    m_edge_stamp[static_cast<std::size_t>(e)] = st;
    m_edge_local[static_cast<std::size_t>(e)] = m_parent.add();
    m_boundary.push_back(0);
    m_owner.push_back(g);
    m_nodes.push_back(e);
    m_gqueue[static_cast<std::size_t>(g)].push_back(e);
  }

  // flood3: one group per surface vertex of label i on an edge at v.
  void seed_groups(const int* L, int v, int i) {
    const SimplicialComplex& cx = *m_cx;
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
        if (m_edge_stamp[static_cast<std::size_t>(e)] == m_flood_stamp) continue;
        const int g = static_cast<int>(m_gparent.size());
        m_gparent.push_back(g);
        if (m_gqueue.size() <= static_cast<std::size_t>(g)) m_gqueue.resize(g + 1);
        m_gqueue[static_cast<std::size_t>(g)].clear();
        m_ghead.push_back(0);
        add_node(e, g);
      }
    }
  }

  // flood3: group g expands its node on edge e = (a, b): the polygons of the tets around e and
  // the segments of their faces through e (`segment_other_edge`), each cell owned by the group
  // that reaches it first; a segment on a boundary face joins its two nodes' boundary curve.
  void expand(const int* L, int i, int e, int g) {
    const SimplicialComplex& cx = *m_cx;
    const int st = m_flood_stamp;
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
        const int e2 = segment_other_edge(cx, L, i, s, la, lb, k);
        add_node(e2, g);
        if (cx.face_simplex_count(f) == 1) {
          const int x = m_edge_local[static_cast<std::size_t>(e)],
                    y = m_edge_local[static_cast<std::size_t>(e2)];
          m_boundary[static_cast<std::size_t>(x)] = 1;
          m_boundary[static_cast<std::size_t>(y)] = 1;
          m_parent.unite(x, y);
        }
      }
    }
  }

  // flood3: the finished (inactive) joined groups as components in `out`, and per local node
  // its component in `out` (m_local_comp, -1 in the open one).
  void tally_finished(std::vector<TopologyComponent>& out) {
    m_gtally.reset(m_gparent.size());
    auto comp_of = [&](int g) -> TopologyComponent* {
      const int r = group_root(g);
      return m_active[static_cast<std::size_t>(r)] ? nullptr : &m_gtally.at(r, out);
    };
    m_local_comp.resize(m_nodes.size());
    for (std::size_t x = 0; x < m_nodes.size(); ++x) {
      m_local_comp[x] = -1;
      if (auto* c = comp_of(m_owner[x])) {
        m_local_comp[x] = static_cast<int>(c - out.data());
        ++c->vertices;
      }
    }
    count_boundary_loops(m_parent, m_boundary,
                         [&](int x) { return comp_of(m_owner[static_cast<std::size_t>(x)]); });
    for (int g : m_face_owner)
      if (auto* c = comp_of(g)) ++c->edges;
    for (int g : m_tet_owner)
      if (auto* c = comp_of(g)) ++c->faces;
    for (auto& c : out) finish_surface_component(c);
  }

  // Side-by-side flood of the surface components of label i through the star of v. Nodes are
  // the edges separating i; group g grows from one start node; groups that meet are joined.
  // Rounds: every group with work expands one node, until no group grows, or (min_open >= 0)
  // one joined group grows and min(budget, min_open) nodes were visited: that one is left open.
  bool flood3(const int* L, int v, int i, int budget, int min_open,
              std::vector<TopologyComponent>& out, bool& open) {
    m_flood_stamp = ++m_stamp;
    m_parent.reset(0);   // boundary union-find over local node ids
    m_boundary.clear();  // per local node: on a boundary face
    m_owner.clear();     // per local node: group
    m_nodes.clear();     // per local node: edge id
    m_gparent.clear();
    m_gqueue.clear();
    m_ghead.clear();
    m_tet_owner.clear();
    m_face_owner.clear();
    seed_groups(L, v, i);
    const int groups = static_cast<int>(m_gparent.size());
    if (m_gqueue.size() < static_cast<std::size_t>(groups)) m_gqueue.resize(groups);
    m_active.assign(static_cast<std::size_t>(groups), 0);
    for (;;) {
      std::fill(m_active.begin(), m_active.end(), 0);
      int active = 0;
      for (int g = 0; g < groups; ++g)
        if (m_ghead[static_cast<std::size_t>(g)] <
            static_cast<int>(m_gqueue[static_cast<std::size_t>(g)].size())) {
          char& a = m_active[static_cast<std::size_t>(group_root(g))];
          if (!a) ++active;
          a = 1;
        }
      const int visited = static_cast<int>(m_nodes.size());
      if (active == 0 || (min_open >= 0 && active == 1 && visited >= std::min(budget, min_open))) {
        open = active == 1;
        break;
      }
      if (visited > budget) return false;
      for (int g = 0; g < groups; ++g) {
        auto& q = m_gqueue[static_cast<std::size_t>(g)];
        int& h = m_ghead[static_cast<std::size_t>(g)];
        if (h < static_cast<int>(q.size())) expand(L, i, q[static_cast<std::size_t>(h++)], g);
      }
    }
    tally_finished(out);
    return true;
  }

  // K = 2: the region components of label i containing v or a vertex of its star, by BFS
  // (cells by `region_cells_at`). \return false after more than `budget` vertices.
  bool flood2(const int* L, int v, int i, int budget, std::vector<TopologyComponent>& out) {
    const SimplicialComplex& cx = *m_cx;
    out.clear();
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
      for (std::size_t q = 0; q < m_queue.size(); ++q) {
        if (++visited > budget) return false;
        ++comp.vertices;
        comp.faces += region_cells_at(cx, L, m_queue[q], i, m_edge_stamp, st, [&](int, int w) {
          ++comp.edges;
          if (m_vertex_stamp[static_cast<std::size_t>(w)] != st) {
            m_vertex_stamp[static_cast<std::size_t>(w)] = st;
            m_queue.push_back(w);
          }
        });
      }
      finish_region_component(comp);
      out.push_back(comp);
    }
    return true;
  }

  const SimplicialComplex* m_cx;
  std::vector<int> m_edge_stamp, m_edge_local, m_tet_stamp, m_face_stamp, m_vertex_stamp;
  int m_stamp = 0;
  int m_flood_stamp = 0;  // flood3: the stamp of the current flood
  UnionFind m_parent;     // flood3: boundary union-find over local node ids
  std::vector<int> m_queue, m_starts, m_owner, m_nodes, m_gparent, m_ghead, m_tet_owner,
      m_face_owner, m_local_comp, m_anodes, m_acomp, m_gone_id, m_born_id;
  std::vector<std::vector<int>> m_gqueue;
  std::vector<char> m_active;
  ComponentTally m_gtally;  // flood3: finished joined groups -> components
  std::vector<TopologyComponent> m_gone, m_born, m_rest;
  std::vector<char> m_boundary;
  std::vector<int> m_bnext;
  bool m_bface_ok = false;
  VertexNeighbours m_nb;
};

}  // namespace detail
}  // namespace loft

#endif  // LOFT_TOPOLOGY_DETAIL_INCREMENTAL_TOPOLOGY_HPP
