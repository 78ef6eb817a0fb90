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

#include "loft/topology/label_topology.hpp"
#include "loft/topology/simplicial_complex.hpp"

namespace loft {
namespace detail {

/// Counters of the incremental updates (for benchmarks and tests).
struct IncrementalStats {
  long long local = 0;        ///< updates done from the star alone (Euler characteristic delta)
  long long flooded = 0;      ///< updates done by flooding the components through the star
  long long overflow = 0;     ///< updates given up (label re-analysed later): all reasons
  long long over_budget = 0;  ///< ... because two growing components exceeded the budget
  long long at_boundary = 0;  ///< ... because v is on the boundary and a component stayed open
  long long ambiguous = 0;    ///< ... because the open component was not identified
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
        m_vertex_stamp(static_cast<std::size_t>(cx.num_vertices()), 0) {}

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
      // and likewise for the cell counts; boundary loops are conserved when v is interior (no
      // boundary face contains v).
      if (m_cx->is_boundary_vertex(v)) {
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
      u.euler = u.vertices - u.edges + u.faces;
      const int twice_genus = 2 - u.euler - u.boundary_loops;
      if (open_after) {
        if (twice_genus < 0 || twice_genus % 2 != 0 || u.boundary_loops < 0) return fail();
        u.genus = twice_genus / 2;
        m_rest.push_back(u);
      }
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
    m_parent.clear();
    auto local = [&](int e) {
      if (m_edge_stamp[static_cast<std::size_t>(e)] != st) {
        m_edge_stamp[static_cast<std::size_t>(e)] = st;
        m_edge_local[static_cast<std::size_t>(e)] = static_cast<int>(m_parent.size());
        m_parent.push_back(static_cast<int>(m_parent.size()));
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
    m_parent.clear();    // boundary union-find over local node ids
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
      m_edge_local[static_cast<std::size_t>(e)] = static_cast<int>(m_parent.size());
      m_parent.push_back(static_cast<int>(m_parent.size()));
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
      if (active == 0 || (allow_open && active == 1 && visited >= std::min(budget, 64))) {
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
    for (std::size_t x = 0; x < m_nodes.size(); ++x)
      if (auto* c = comp_of(m_owner[x])) {
        ++c->vertices;
        if (m_boundary[x] && find(static_cast<int>(x)) == static_cast<int>(x)) ++c->boundary_loops;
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

  int find(int x) {
    while (m_parent[static_cast<std::size_t>(x)] != x) {
      m_parent[static_cast<std::size_t>(x)] =
          m_parent[static_cast<std::size_t>(m_parent[static_cast<std::size_t>(x)])];
      x = m_parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) m_parent[static_cast<std::size_t>(a)] = b;
  }

  const SimplicialComplex* m_cx;
  std::vector<int> m_edge_stamp, m_edge_local, m_tet_stamp, m_face_stamp, m_vertex_stamp;
  int m_stamp = 0;
  std::vector<int> m_parent, m_queue, m_starts, m_owner, m_nodes, m_gparent, m_ghead, m_tet_owner,
      m_face_owner, m_gcomp;
  std::vector<std::vector<int>> m_gqueue;
  std::vector<char> m_active;
  std::vector<TopologyComponent> m_gone, m_born, m_rest;
  std::vector<char> m_boundary;
};

}  // namespace detail
}  // namespace loft

#endif  // LOFT_TOPOLOGY_DETAIL_INCREMENTAL_TOPOLOGY_HPP
