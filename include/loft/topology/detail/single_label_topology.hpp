/// \file
/// \brief The one count of the per-label topology (the definitions of `loft::TopologyComponent`):
/// the cells of one label (K = 2: its region's vertices, edges and triangles; K = 3: the
/// marching-tetrahedra surface of its indicator), their Euler characteristic, boundary curves
/// and genus. `loft::detail::single_label_topology` counts one label from the label's own
/// vertices, in time proportional to its region (K = 2) or bounding surface (K = 3); it is what
/// `loft::label_topology` computes for every label, and the incremental updates of
/// `loft::enumerate_topologies` (`incremental_topology.hpp`) count their floods with the same
/// cell rules and the same finishing. Not public API.
#ifndef LOFT_TOPOLOGY_DETAIL_SINGLE_LABEL_TOPOLOGY_HPP
#define LOFT_TOPOLOGY_DETAIL_SINGLE_LABEL_TOPOLOGY_HPP

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "loft/core/detail/union_find.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/topology/topology_component.hpp"

namespace loft {
namespace detail {

// ---------------------------------------------------------------------------------------------
// Finishing: the invariants from the cell counts (appendix A), for every counter.

/// K = 3: \f$\chi = V - E + F\f$ and \f$g = (2 - \chi - b)/2\f$ of a surface component whose
/// cells and boundary curves `b` are counted.
inline void finish_surface_component(TopologyComponent& c) {
  c.euler = c.vertices - c.edges + c.faces;
  c.genus = (2 - c.euler - c.boundary_loops) / 2;
  c.holes = 0;
}

/// K = 2: \f$\chi = V - E + F\f$ of a region component whose cells are counted, `holes = 1 − χ`
/// and `boundary_loops = holes + 1` (a planar region), genus 0.
inline void finish_region_component(TopologyComponent& c) {
  c.euler = c.vertices - c.edges + c.faces;
  c.holes = 1 - c.euler;
  c.boundary_loops = c.holes + 1;
  c.genus = 0;
}

// ---------------------------------------------------------------------------------------------
// The cell rules.

/// K = 3: edge `e` carries a surface vertex of label `i` (one endpoint has `i`, the other not).
inline bool separates(const SimplicialComplex& cx, const int* L, int e, int i) {
  return (L[cx.edge(e)[0]] == i) != (L[cx.edge(e)[1]] == i);
}

/// K = 3: the id `2e + s` of the surface vertex of label `i` on a separating edge `e` (`s` = 0
/// if the edge's first endpoint carries `i`, else 1); the two labels of an edge get two ids.
inline int surface_node(const SimplicialComplex& cx, const int* L, int e, int i) {
  return 2 * e + (L[cx.edge(e)[0]] == i ? 0 : 1);
}

/// K = 3: the surface segment of a label in the face of tetrahedron `s` opposite its local
/// vertex `k`, where `in[j]` says whether local vertex `j` carries the label: a face with one or
/// two of its vertices in the label has one segment, joining the surface vertices on its two
/// separating edges, returned in `e0`, `e1`. \return false if the face is not mixed.
inline bool face_segment(const SimplicialComplex& cx, int s, int k, const bool in[4], int& e0,
                         int& e1) {
  int lv[3], m = 0, cnt = 0;
  for (int j = 0; j < 4; ++j)
    if (j != k) {
      lv[m++] = j;
      cnt += in[j];
    }
  if (cnt == 0 || cnt == 3) return false;
  int sep[2], ns = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      if (in[lv[a]] != in[lv[b]])
        sep[ns++] = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(lv[a], lv[b]));
  e0 = sep[0];
  e1 = sep[1];
  return true;
}

/// K = 3, the same segment walked from one end: the local edge `(la, lb)` of tetrahedron `s`
/// separates label `i` (so exactly one of its endpoints has `i`); the face of `s` opposite its
/// local vertex `k` (`k` not `la`, `lb`) contains it, and its segment of `i` leads to the edge
/// returned (the face's third vertex `m` matches one endpoint; the edge joins `m` to the other).
inline int segment_other_edge(const SimplicialComplex& cx, const int* L, int i, int s, int la,
                              int lb, int k) {
  int m = 0;
  for (int j = 0; j < 4; ++j)
    if (j != k && j != la && j != lb) m = j;
  const bool m_in = L[cx.vertex(s, m)] == i;
  const int other = (L[cx.vertex(s, la)] == i) != m_in ? la : lb;
  return cx.simplex_edge(s, SimplicialComplex::local_edge_index3(m, other));
}

/// K = 2: the region cells of label `i` at its vertex `u`. Calls `on_edge(e, w)` for every edge
/// `e` at `u` whose other endpoint `w` has label `i` and whose stamp is not yet `st` (then sets
/// it, so an edge is reported once per stamp, from whichever endpoint is visited first).
/// \return the number of triangles at `u` whose three vertices have label `i` and whose
/// smallest vertex is `u` (each triangle of the region is counted at exactly one vertex).
template <class OnEdge>
int region_cells_at(const SimplicialComplex& cx, const int* L, int u, int i,
                    std::vector<int>& edge_stamp, int st, OnEdge&& on_edge) {
  int triangles = 0;
  const auto star = cx.star(u);
  for (const int* p = star.first; p != star.second; ++p) {
    const int s = *p;
    int mine = 0, minv = u;
    for (int k = 0; k < 3; ++k) {
      const int x = cx.vertex(s, k);
      mine += L[x] == i;
      minv = std::min(minv, x);
    }
    if (mine == 3 && minv == u) ++triangles;
    for (int l = 0; l < 3; ++l) {
      const int e = cx.simplex_edge(s, l);
      if (edge_stamp[static_cast<std::size_t>(e)] == st) continue;
      const int a = cx.edge(e)[0], b = cx.edge(e)[1];
      if (a != u && b != u) continue;
      const int w = a == u ? b : a;
      if (L[w] != i) continue;
      edge_stamp[static_cast<std::size_t>(e)] = st;
      on_edge(e, w);
    }
  }
  return triangles;
}

// ---------------------------------------------------------------------------------------------
// The tally of cells into components.

/// Numbers components in the order their union-find representatives are first met, and holds
/// their counts: every counter attributes each cell to the component of one of its nodes.
struct ComponentTally {
  std::vector<int> of_root;  ///< per element: the component it represents, or -1
  /// Forgets the numbering, for `n` elements.
  void reset(std::size_t n) { of_root.assign(n, -1); }
  /// The component represented by `root` in `comps` (appended when first met).
  TopologyComponent& at(int root, std::vector<TopologyComponent>& comps) {
    int& c = of_root[static_cast<std::size_t>(root)];
    if (c < 0) {
      c = static_cast<int>(comps.size());
      comps.emplace_back();
    }
    return comps[static_cast<std::size_t>(c)];
  }
};

/// Boundary curves: `bparent` joins the surface vertices that share a segment on a boundary face
/// of the complex; each of its classes among the `on_boundary` vertices is one closed curve,
/// counted in the component that `comp_of(node)` returns (or skipped if it returns null).
template <class CompOf>
void count_boundary_loops(UnionFind& bparent, const std::vector<char>& on_boundary,
                          CompOf&& comp_of) {
  for (std::size_t x = 0; x < on_boundary.size(); ++x)
    if (on_boundary[x] && bparent.find(static_cast<int>(x)) == static_cast<int>(x))
      if (TopologyComponent* c = comp_of(static_cast<int>(x))) ++c->boundary_loops;
}

// ---------------------------------------------------------------------------------------------
// One label from its vertices.

/// Per-thread state for computing the topology of one label from its vertex list only, in time
/// proportional to the label's region (stamps avoid clearing mesh-sized arrays).
struct SingleLabelScratch {
  std::vector<int> tet_stamp, edge_stamp, edge_local, face_stamp;
  int stamp = 0;
  std::vector<int> tets, vertex_local, tet_node;
  UnionFind parent, bparent;  // region and boundary union-finds over local ids
  std::vector<char> on_boundary;
  std::vector<std::array<int, 2>> sedges;
  ComponentTally tally;
  void init(const SimplicialComplex& cx) {
    tet_stamp.assign(static_cast<std::size_t>(cx.num_simplices()), 0);
    edge_stamp.assign(static_cast<std::size_t>(cx.num_edges()), 0);
    edge_local.assign(static_cast<std::size_t>(cx.num_edges()), -1);
    face_stamp.assign(static_cast<std::size_t>(cx.simplex_dimension() == 3 ? cx.num_faces() : 0),
                      0);
    stamp = 0;
  }
};

/// K = 2 part of `single_label_topology`: the region components of `label`, `members` all its
/// vertices (unsorted).
inline std::vector<TopologyComponent> region_components(const SimplicialComplex& cx, const int* L,
                                                        int label, const std::vector<int>& members,
                                                        SingleLabelScratch& sc) {
  const int st = ++sc.stamp;
  std::vector<TopologyComponent> comps;
  sc.parent.reset(members.size());
  // Vertex -> local id (valid for members only; every member is written before use).
  if (sc.vertex_local.size() < static_cast<std::size_t>(cx.num_vertices()))
    sc.vertex_local.assign(static_cast<std::size_t>(cx.num_vertices()), -1);
  for (std::size_t k = 0; k < members.size(); ++k)
    sc.vertex_local[static_cast<std::size_t>(members[k])] = static_cast<int>(k);
  auto local = [&](int v) { return sc.vertex_local[static_cast<std::size_t>(v)]; };
  sc.sedges.clear();
  sc.tet_node.assign(members.size(), 0);  // triangles counted at each member
  for (std::size_t k = 0; k < members.size(); ++k) {
    const int u = members[k];
    sc.tet_node[k] = region_cells_at(cx, L, u, label, sc.edge_stamp, st, [&](int, int w) {
      sc.sedges.push_back({local(u), local(w)});
      sc.parent.unite(local(u), local(w));
    });
  }
  sc.tally.reset(members.size());
  auto comp_of = [&](int x) -> TopologyComponent& { return sc.tally.at(sc.parent.find(x), comps); };
  for (std::size_t k = 0; k < members.size(); ++k) {
    TopologyComponent& c = comp_of(static_cast<int>(k));
    ++c.vertices;
    c.faces += sc.tet_node[k];
  }
  for (const auto& e : sc.sedges) ++comp_of(e[0]).edges;
  for (auto& k : comps) finish_region_component(k);
  return comps;
}

/// K = 3 part of `single_label_topology` (unsorted components; `node_comp` as there).
inline std::vector<TopologyComponent> surface_components(const SimplicialComplex& cx, const int* L,
                                                         int label, const std::vector<int>& members,
                                                         SingleLabelScratch& sc, int* node_comp) {
  const int st = ++sc.stamp;
  std::vector<TopologyComponent> comps;
  // The marching-tetrahedra surface of the label's indicator lies in the mixed tets.
  sc.tets.clear();
  for (int u : members) {
    const auto star = cx.star(u);
    for (const int* p = star.first; p != star.second; ++p) {
      const int s = *p;
      if (sc.tet_stamp[static_cast<std::size_t>(s)] == st) continue;
      sc.tet_stamp[static_cast<std::size_t>(s)] = st;
      bool mixed = false;
      for (int k = 0; k < 4; ++k) mixed = mixed || L[cx.vertex(s, k)] != label;
      if (mixed) sc.tets.push_back(s);
    }
  }
  int nodes = 0;
  sc.parent.reset(0);
  sc.bparent.reset(0);
  sc.on_boundary.clear();
  sc.sedges.clear();
  auto node_of = [&](int e) {
    if (sc.edge_stamp[static_cast<std::size_t>(e)] != st) {
      sc.edge_stamp[static_cast<std::size_t>(e)] = st;
      sc.edge_local[static_cast<std::size_t>(e)] = nodes++;
      sc.parent.add();
      sc.bparent.add();
      sc.on_boundary.push_back(0);
    }
    return sc.edge_local[static_cast<std::size_t>(e)];
  };
  sc.tet_node.resize(sc.tets.size());
  for (std::size_t q = 0; q < sc.tets.size(); ++q) {
    const int s = sc.tets[q];
    bool in[4];
    for (int k = 0; k < 4; ++k) in[k] = L[cx.vertex(s, k)] == label;
    int any = -1;  // the tet's polygon is counted at its first surface vertex
    for (int le = 0; le < 6; ++le) {
      const auto ab = SimplicialComplex::local_edge(3, le);
      if (in[ab[0]] != in[ab[1]]) {
        const int nd = node_of(cx.simplex_edge(s, le));
        if (any < 0) any = nd;
      }
    }
    sc.tet_node[q] = any;
    for (int k = 0; k < 4; ++k) {
      const int f = cx.simplex_face(s, k);
      if (sc.face_stamp[static_cast<std::size_t>(f)] == st) continue;
      sc.face_stamp[static_cast<std::size_t>(f)] = st;
      int e0, e1;
      if (!face_segment(cx, s, k, in, e0, e1)) continue;
      const int n0 = node_of(e0), n1 = node_of(e1);
      sc.sedges.push_back({n0, n1});
      sc.parent.unite(n0, n1);
      if (cx.face_simplex_count(f) == 1) {
        sc.on_boundary[static_cast<std::size_t>(n0)] = 1;
        sc.on_boundary[static_cast<std::size_t>(n1)] = 1;
        sc.bparent.unite(n0, n1);
      }
    }
  }
  sc.tally.reset(static_cast<std::size_t>(nodes));
  auto comp_of = [&](int nd) -> TopologyComponent& {
    return sc.tally.at(sc.parent.find(nd), comps);
  };
  for (int nd = 0; nd < nodes; ++nd) ++comp_of(nd).vertices;
  for (const auto& e : sc.sedges) ++comp_of(e[0]).edges;
  for (std::size_t q = 0; q < sc.tets.size(); ++q) ++comp_of(sc.tet_node[q]).faces;
  count_boundary_loops(sc.bparent, sc.on_boundary, [&](int nd) { return &comp_of(nd); });
  for (auto& k : comps) finish_surface_component(k);
  if (node_comp) {
    for (int s : sc.tets)
      for (int le = 0; le < 6; ++le) {
        const int e = cx.simplex_edge(s, le);
        if (!separates(cx, L, e, label)) continue;
        node_comp[static_cast<std::size_t>(surface_node(cx, L, e, label))] =
            sc.tally.of_root[static_cast<std::size_t>(
                sc.parent.find(sc.edge_local[static_cast<std::size_t>(e)]))];
      }
  }
  return comps;
}

/// Topology of `label` (components sorted). For K = 2, `members` must list every vertex that
/// carries `label`; for K = 3 it suffices to list those with a neighbour of another label (the
/// marching-tetrahedra surface lies in their stars), in time proportional to the surface.
/// `sc` must have been `init`ed for `cx`.
///
/// If `node_comp` is not null (K = 3 only), the components are returned unsorted and
/// `node_comp[2e + s]` is set to the index of the component through the surface vertex on edge
/// `e` of the complex, for every such vertex of `label` (`surface_node`); other entries are left
/// alone.
inline std::vector<TopologyComponent> single_label_topology(const SimplicialComplex& cx,
                                                            const int* L, int label,
                                                            const std::vector<int>& members,
                                                            SingleLabelScratch& sc,
                                                            int* node_comp = nullptr) {
  std::vector<TopologyComponent> comps =
      cx.simplex_dimension() == 2 ? region_components(cx, L, label, members, sc)
                                  : surface_components(cx, L, label, members, sc, node_comp);
  if (!node_comp || cx.simplex_dimension() == 2) std::sort(comps.begin(), comps.end());
  return comps;
}

}  // namespace detail
}  // namespace loft

#endif  // LOFT_TOPOLOGY_DETAIL_SINGLE_LABEL_TOPOLOGY_HPP
