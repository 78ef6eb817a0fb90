/// \file
/// \brief `loft::detail::single_label_topology`: the topology of one label of a labelling from
/// the label's own vertices, in time proportional to its region (K = 2) or bounding surface
/// (K = 3). Used by `loft::enumerate_topologies` and its incremental updates. Not public API.
#ifndef LOFT_TOPOLOGY_DETAIL_SINGLE_LABEL_TOPOLOGY_HPP
#define LOFT_TOPOLOGY_DETAIL_SINGLE_LABEL_TOPOLOGY_HPP

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "loft/core/detail/union_find.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/topology/label_topology.hpp"

namespace loft {
namespace detail {
/// Per-thread state for computing the topology of one label from its vertex list only, in time
/// proportional to the label's region (stamps avoid clearing mesh-sized arrays).
struct SingleLabelScratch {
  std::vector<int> tet_stamp, edge_stamp, edge_local, face_stamp;
  int stamp = 0;
  std::vector<int> tets, vertex_local;
  UnionFind parent, bparent;  // region and boundary union-finds over local ids
  std::vector<char> on_boundary;
  std::vector<std::array<int, 2>> sedges;
  void init(const SimplicialComplex& cx) {
    tet_stamp.assign(static_cast<std::size_t>(cx.num_simplices()), 0);
    edge_stamp.assign(static_cast<std::size_t>(cx.num_edges()), 0);
    edge_local.assign(static_cast<std::size_t>(cx.num_edges()), -1);
    face_stamp.assign(static_cast<std::size_t>(cx.simplex_dimension() == 3 ? cx.num_faces() : 0),
                      0);
    stamp = 0;
  }
};

/// Topology of `label` (components sorted). For K = 2, `members` must list every vertex that
/// carries `label`; for K = 3 it suffices to list those with a neighbour of another label (the
/// marching-tetrahedra surface lies in their stars), in time proportional to the surface.
///
/// If `node_comp` is not null (K = 3 only), the components are returned unsorted and
/// `node_comp[2e + s]` is set to the index of the component through the surface vertex on edge
/// `e` of the complex, for every such vertex of `label` (`s` = 0 if the edge's first endpoint
/// carries `label`, else 1); other entries are left alone.
inline std::vector<TopologyComponent> single_label_topology(const SimplicialComplex& cx,
                                                            const int* L, int label,
                                                            const std::vector<int>& members,
                                                            SingleLabelScratch& sc,
                                                            int* node_comp = nullptr) {
  ++sc.stamp;
  const int st = sc.stamp;
  std::vector<TopologyComponent> comps;
  if (cx.simplex_dimension() == 2) {
    // Region components: union-find over member vertices (local ids via edge_local reuse).
    sc.parent.reset(members.size());
    // Vertex -> local id (valid for members only; every member is written before use).
    if (sc.vertex_local.size() < static_cast<std::size_t>(cx.num_vertices()))
      sc.vertex_local.assign(static_cast<std::size_t>(cx.num_vertices()), -1);
    for (std::size_t k = 0; k < members.size(); ++k)
      sc.vertex_local[static_cast<std::size_t>(members[k])] = static_cast<int>(k);
    auto local = [&](int v) { return sc.vertex_local[static_cast<std::size_t>(v)]; };
    sc.sedges.clear();
    for (int u : members) {
      const auto star = cx.star(u);
      for (const int* p = star.first; p != star.second; ++p) {
        const int s = *p;
        for (int l = 0; l < 3; ++l) {
          const int e = cx.simplex_edge(s, l);
          if (sc.edge_stamp[static_cast<std::size_t>(e)] == st) continue;
          const int a = cx.edge(e)[0], b = cx.edge(e)[1];
          if (a != u && b != u) continue;
          if (L[a] != label || L[b] != label) continue;
          sc.edge_stamp[static_cast<std::size_t>(e)] = st;
          sc.sedges.push_back({local(a), local(b)});
          sc.parent.unite(local(a), local(b));
        }
      }
    }
    // Count per root.
    std::vector<int> root_comp(members.size(), -1);
    for (std::size_t k = 0; k < members.size(); ++k) {
      const int r = sc.parent.find(static_cast<int>(k));
      if (root_comp[static_cast<std::size_t>(r)] < 0) {
        root_comp[static_cast<std::size_t>(r)] = static_cast<int>(comps.size());
        comps.emplace_back();
      }
      ++comps[static_cast<std::size_t>(root_comp[static_cast<std::size_t>(r)])].vertices;
    }
    for (const auto& e : sc.sedges)
      ++comps[static_cast<std::size_t>(root_comp[static_cast<std::size_t>(sc.parent.find(e[0]))])]
            .edges;
    for (int u : members) {
      const auto star = cx.star(u);
      for (const int* p = star.first; p != star.second; ++p) {
        const int s = *p;
        int mine = 0, minv = u;
        for (int k = 0; k < 3; ++k) {
          const int x = cx.vertex(s, k);
          mine += L[x] == label;
          minv = std::min(minv, x);
        }
        if (mine == 3 && minv == u)
          ++comps[static_cast<std::size_t>(
                      root_comp[static_cast<std::size_t>(sc.parent.find(local(u)))])]
                .faces;
      }
    }
    for (auto& k : comps) {
      k.euler = k.vertices - k.edges + k.faces;
      k.holes = 1 - k.euler;
      k.boundary_loops = k.holes + 1;
    }
    std::sort(comps.begin(), comps.end());
    return comps;
  }
  // K = 3: the marching-tetrahedra surface of the label's indicator, inside the mixed tets.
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
  std::vector<int> tet_node(sc.tets.size());
  for (std::size_t q = 0; q < sc.tets.size(); ++q) {
    const int s = sc.tets[q];
    bool in[4];
    for (int k = 0; k < 4; ++k) in[k] = L[cx.vertex(s, k)] == label;
    int any = -1;
    for (int le = 0; le < 6; ++le) {
      const auto ab = SimplicialComplex::local_edge(3, le);
      if (in[ab[0]] != in[ab[1]]) {
        const int nd = node_of(cx.simplex_edge(s, le));
        if (any < 0) any = nd;
      }
    }
    tet_node[q] = any;
    for (int k = 0; k < 4; ++k) {
      const int f = cx.simplex_face(s, k);
      if (sc.face_stamp[static_cast<std::size_t>(f)] == st) continue;
      int lv[3], m = 0, cnt = 0;
      for (int j = 0; j < 4; ++j)
        if (j != k) {
          lv[m++] = j;
          cnt += in[j];
        }
      sc.face_stamp[static_cast<std::size_t>(f)] = st;
      if (cnt == 0 || cnt == 3) continue;
      int sep[2], ns = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
          if (in[lv[a]] != in[lv[b]])
            sep[ns++] =
                node_of(cx.simplex_edge(s, SimplicialComplex::local_edge_index3(lv[a], lv[b])));
      sc.sedges.push_back({sep[0], sep[1]});
      sc.parent.unite(sep[0], sep[1]);
      if (cx.face_simplex_count(f) == 1) {
        sc.on_boundary[static_cast<std::size_t>(sep[0])] = 1;
        sc.on_boundary[static_cast<std::size_t>(sep[1])] = 1;
        sc.bparent.unite(sep[0], sep[1]);
      }
    }
  }
  std::vector<int> root_comp(static_cast<std::size_t>(nodes), -1);
  auto comp_of = [&](int nd) -> TopologyComponent& {
    const int r = sc.parent.find(nd);
    if (root_comp[static_cast<std::size_t>(r)] < 0) {
      root_comp[static_cast<std::size_t>(r)] = static_cast<int>(comps.size());
      comps.emplace_back();
    }
    return comps[static_cast<std::size_t>(root_comp[static_cast<std::size_t>(r)])];
  };
  for (int nd = 0; nd < nodes; ++nd) ++comp_of(nd).vertices;
  for (const auto& e : sc.sedges) ++comp_of(e[0]).edges;
  for (int nd : tet_node) ++comp_of(nd).faces;
  std::vector<char> seen(static_cast<std::size_t>(nodes), 0);
  for (int nd = 0; nd < nodes; ++nd) {
    if (!sc.on_boundary[static_cast<std::size_t>(nd)]) continue;
    const int r = sc.bparent.find(nd);
    if (seen[static_cast<std::size_t>(r)]) continue;
    seen[static_cast<std::size_t>(r)] = 1;
    ++comp_of(nd).boundary_loops;
  }
  for (auto& k : comps) {
    k.euler = k.vertices - k.edges + k.faces;
    k.genus = (2 - k.euler - k.boundary_loops) / 2;
  }
  if (node_comp) {
    for (std::size_t q = 0; q < sc.tets.size(); ++q) {
      const int s = sc.tets[q];
      for (int le = 0; le < 6; ++le) {
        const int e = cx.simplex_edge(s, le);
        const int a = cx.edge(e)[0], b = cx.edge(e)[1];
        if ((L[a] == label) == (L[b] == label)) continue;
        const int r = sc.parent.find(sc.edge_local[static_cast<std::size_t>(e)]);
        node_comp[2 * static_cast<std::size_t>(e) + (L[a] == label ? 0 : 1)] =
            root_comp[static_cast<std::size_t>(r)];
      }
    }
    return comps;
  }
  std::sort(comps.begin(), comps.end());
  return comps;
}

}  // namespace detail
}  // namespace loft

#endif  // LOFT_TOPOLOGY_DETAIL_SINGLE_LABEL_TOPOLOGY_HPP
