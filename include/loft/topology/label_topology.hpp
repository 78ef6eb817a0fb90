/// \file
/// \brief `loft::label_topology`: per-label connected components and genus of a labelling
/// (dissertation 2.3.2 and 2.4: "the number of connected surface components that bound that
/// label as well as the genus for each component").
#ifndef LOFT_TOPOLOGY_LABEL_TOPOLOGY_HPP
#define LOFT_TOPOLOGY_LABEL_TOPOLOGY_HPP

#include <algorithm>
#include <array>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "loft/core/detail/union_find.hpp"
#include "loft/core/error.hpp"
#include "loft/core/simplicial_complex.hpp"

namespace loft {

/// One connected component of the topology of a label.
///
/// - K = 3: a connected component of the surface bounding the label's region, taken as the
///   marching-tetrahedra surface of the label's indicator (so non-manifold touching of the region
///   is resolved consistently). `vertices/edges/faces` count its cells (edge points, segments on
///   primal faces, one triangle or quad per primal tetrahedron), `boundary_loops` the closed
///   curves where it meets the boundary of the complex, and
///   \f$g = (2 - \chi - b)/2\f$.
/// - K = 2: a connected component of the label's region (the union of the label's vertices,
///   edges and triangles, which the region deformation-retracts onto). `euler` is its Euler
///   characteristic; for a planar complex (a triangulated polygon) the region component has
///   `holes = 1 − χ` holes and `boundary_loops = holes + 1`; `genus` is 0.
struct TopologyComponent {
  int vertices = 0;        ///< number of vertices of the component's cell complex
  int edges = 0;           ///< number of edges
  int faces = 0;           ///< number of faces (K = 3: polygons; K = 2: triangles)
  int euler = 0;           ///< Euler characteristic V − E + F
  int boundary_loops = 0;  ///< boundary curves (see above)
  int genus = 0;           ///< genus (K = 3), 0 for K = 2
  /// Holes of a planar region component (K = 2): `1 − euler`. For K = 3: 0.
  int holes = 0;
  /// Orders components by (genus, boundary_loops, holes).
  bool operator<(const TopologyComponent& o) const {
    return std::tie(genus, boundary_loops, holes) < std::tie(o.genus, o.boundary_loops, o.holes);
  }
};

/// The topology of every label of a labelling: per label, its components sorted by
/// (genus, boundary loops, holes). Two labellings have the same topology (2.4.1: "number of
/// connected components and genus for each label") iff their `LabelTopology` compare equal.
struct LabelTopology {
  /// `n` lists, one per label: the components of that label.
  std::vector<std::vector<TopologyComponent>> labels;

  /// Number of components of `label`.
  int num_components(int label) const {
    return static_cast<int>(labels.at(static_cast<std::size_t>(label)).size());
  }
  /// The canonical signature: per label, the sorted (genus, boundary_loops, holes) triples.
  std::vector<std::vector<std::array<int, 3>>> signature() const {
    std::vector<std::vector<std::array<int, 3>>> s(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i)
      for (const auto& c : labels[i]) s[i].push_back({c.genus, c.boundary_loops, c.holes});
    return s;
  }
  /// Equal signatures.
  bool operator==(const LabelTopology& o) const { return signature() == o.signature(); }
  /// Not equal signatures.
  bool operator!=(const LabelTopology& o) const { return !(*this == o); }
  /// Lexicographic order of signatures (for maps and sorting).
  bool operator<(const LabelTopology& o) const { return signature() < o.signature(); }
  /// A short text such as `"0:[g0 g1] 1:[g0]"` (K = 3) or `"0:[h0] 1:[h2]"` (K = 2).
  std::string to_string(int K = 3) const {
    std::string out;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (i) out += ' ';
      out += std::to_string(i) + ":[";
      for (std::size_t k = 0; k < labels[i].size(); ++k) {
        if (k) out += ' ';
        const auto& c = labels[i][k];
        if (K == 3) {
          out += "g" + std::to_string(c.genus);
          if (c.boundary_loops) out += "b" + std::to_string(c.boundary_loops);
        } else {
          out += "h" + std::to_string(c.holes);
        }
      }
      out += ']';
    }
    return out;
  }
};

namespace detail {

inline void finish_components(std::vector<std::vector<TopologyComponent>>& out) {
  for (auto& v : out) std::sort(v.begin(), v.end());
}

/// K = 2: components of each label's region (see `TopologyComponent`).
inline LabelTopology label_topology_2(const SimplicialComplex& cx, const int* L, int n) {
  const int nv = cx.num_vertices();
  UnionFind uf(static_cast<std::size_t>(nv));
  for (int e = 0; e < cx.num_edges(); ++e)
    if (L[cx.edge(e)[0]] == L[cx.edge(e)[1]]) uf.unite(cx.edge(e)[0], cx.edge(e)[1]);
  std::vector<int> comp(static_cast<std::size_t>(nv), -1);
  std::vector<TopologyComponent> comps;
  std::vector<int> comp_label;
  for (int v = 0; v < nv; ++v) {
    const int r = uf.find(v);
    if (comp[static_cast<std::size_t>(r)] < 0) {
      comp[static_cast<std::size_t>(r)] = static_cast<int>(comps.size());
      comps.emplace_back();
      comp_label.push_back(L[v]);
    }
    ++comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(r)])].vertices;
  }
  for (int e = 0; e < cx.num_edges(); ++e)
    if (L[cx.edge(e)[0]] == L[cx.edge(e)[1]])
      ++comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(uf.find(cx.edge(e)[0]))])]
            .edges;
  for (int s = 0; s < cx.num_simplices(); ++s) {
    const int a = cx.vertex(s, 0);
    if (L[a] == L[cx.vertex(s, 1)] && L[a] == L[cx.vertex(s, 2)])
      ++comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(uf.find(a))])].faces;
  }
  LabelTopology t;
  t.labels.resize(static_cast<std::size_t>(n));
  for (std::size_t c = 0; c < comps.size(); ++c) {
    auto& k = comps[c];
    k.euler = k.vertices - k.edges + k.faces;
    k.holes = 1 - k.euler;
    k.boundary_loops = k.holes + 1;
    k.genus = 0;
    t.labels[static_cast<std::size_t>(comp_label[c])].push_back(k);
  }
  finish_components(t.labels);
  return t;
}

/// K = 3: components of the marching-tetrahedra surfaces of each label's indicator.
inline LabelTopology label_topology_3(const SimplicialComplex& cx, const int* L, int n) {
  const int ne = cx.num_edges();
  // Node 2e: surface vertex on edge e for the label of its first endpoint; 2e+1: second.
  auto node = [&](int e, int label) { return L[cx.edge(e)[0]] == label ? 2 * e : 2 * e + 1; };
  UnionFind uf(static_cast<std::size_t>(2 * ne));
  UnionFind bf(static_cast<std::size_t>(2 * ne));
  std::vector<char> on_boundary(static_cast<std::size_t>(2 * ne), 0);
  // Surface edges: per primal face, per label with 1 or 2 of its vertices, the two edges of the
  // face that separate that label.
  std::vector<int> face_of_simplex_seen(static_cast<std::size_t>(cx.num_faces()), -1);
  std::vector<std::array<int, 3>> surface_edges;  // node a, node b, boundary flag
  surface_edges.reserve(static_cast<std::size_t>(cx.num_faces()));
  for (int s = 0; s < cx.num_simplices(); ++s)
    for (int k = 0; k < 4; ++k) {
      const int f = cx.simplex_face(s, k);
      if (face_of_simplex_seen[static_cast<std::size_t>(f)] >= 0) continue;
      face_of_simplex_seen[static_cast<std::size_t>(f)] = s;
      int lv[3], m = 0;
      for (int j = 0; j < 4; ++j)
        if (j != k) lv[m++] = j;
      const int l0 = L[cx.vertex(s, lv[0])], l1 = L[cx.vertex(s, lv[1])],
                l2 = L[cx.vertex(s, lv[2])];
      if (l0 == l1 && l1 == l2) continue;
      const bool bnd = cx.face_simplex_count(f) == 1;
      const int e01 = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(lv[0], lv[1]));
      const int e12 = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(lv[1], lv[2]));
      const int e02 = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(lv[0], lv[2]));
      // For each label present: its two separating edges.
      const int ls[3] = {l0, l1, l2};
      const int sep[3][2] = {{e01, e02}, {e01, e12}, {e02, e12}};  // edges at local vertex a
      for (int a = 0; a < 3; ++a) {
        const int p = ls[a];
        // Handle each label once: at its first local vertex.
        bool first = true;
        for (int b = 0; b < a; ++b) first = first && ls[b] != p;
        if (!first) continue;
        int cnt = 0;
        for (int b = 0; b < 3; ++b) cnt += ls[b] == p;
        int ea, eb;
        if (cnt == 1) {
          ea = sep[a][0];
          eb = sep[a][1];
        } else {
          // Two vertices carry p: the lone other vertex's two edges.
          int lone = 0;
          for (int b = 0; b < 3; ++b)
            if (ls[b] != p) lone = b;
          ea = sep[lone][0];
          eb = sep[lone][1];
        }
        const int na = node(ea, p), nb = node(eb, p);
        uf.unite(na, nb);
        surface_edges.push_back({na, nb, bnd ? 1 : 0});
        if (bnd) {
          bf.unite(na, nb);
          on_boundary[static_cast<std::size_t>(na)] = on_boundary[static_cast<std::size_t>(nb)] = 1;
        }
      }
    }
  // Components.
  std::vector<int> comp(static_cast<std::size_t>(2 * ne), -1);
  std::vector<TopologyComponent> comps;
  std::vector<int> comp_label;
  for (int e = 0; e < ne; ++e) {
    const int a = cx.edge(e)[0], b = cx.edge(e)[1];
    if (L[a] == L[b]) continue;
    for (int side = 0; side < 2; ++side) {
      const int nd = 2 * e + side;
      const int r = uf.find(nd);
      if (comp[static_cast<std::size_t>(r)] < 0) {
        comp[static_cast<std::size_t>(r)] = static_cast<int>(comps.size());
        comps.emplace_back();
        comp_label.push_back(side == 0 ? L[a] : L[b]);
      }
      ++comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(r)])].vertices;
    }
  }
  for (const auto& se : surface_edges)
    ++comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(uf.find(se[0]))])].edges;
  for (int s = 0; s < cx.num_simplices(); ++s) {
    int l[4];
    for (int k = 0; k < 4; ++k) l[k] = L[cx.vertex(s, k)];
    for (int a = 0; a < 4; ++a) {
      bool first = true;
      for (int b = 0; b < a; ++b) first = first && l[b] != l[a];
      if (!first) continue;
      // Find an edge of the tet separating label l[a].
      int other = -1;
      for (int b = 0; b < 4; ++b)
        if (l[b] != l[a]) other = b;
      if (other < 0) break;  // monochromatic tetrahedron
      const int e = cx.simplex_edge(s, SimplicialComplex::local_edge_index3(a, other));
      ++comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(uf.find(node(e, l[a])))])]
            .faces;
    }
  }
  // Boundary loops: components of the boundary graph, counted per surface component.
  std::vector<char> loop_seen(static_cast<std::size_t>(2 * ne), 0);
  for (int nd = 0; nd < 2 * ne; ++nd) {
    if (!on_boundary[static_cast<std::size_t>(nd)]) continue;
    const int r = bf.find(nd);
    if (loop_seen[static_cast<std::size_t>(r)]) continue;
    loop_seen[static_cast<std::size_t>(r)] = 1;
    ++comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(uf.find(nd))])].boundary_loops;
  }
  LabelTopology t;
  t.labels.resize(static_cast<std::size_t>(n));
  for (std::size_t c = 0; c < comps.size(); ++c) {
    auto& k = comps[c];
    k.euler = k.vertices - k.edges + k.faces;
    k.genus = (2 - k.euler - k.boundary_loops) / 2;
    k.holes = 0;
    t.labels[static_cast<std::size_t>(comp_label[c])].push_back(k);
  }
  finish_components(t.labels);
  return t;
}

inline void check_topology_args(const SimplicialComplex& cx, const Eigen::VectorXi& L, int n,
                                const char* where) {
  if (L.size() != cx.num_vertices())
    throw InvalidInput(where, "labels have " + std::to_string(L.size()) + " entries, the complex " +
                                  std::to_string(cx.num_vertices()) + " vertices");
  if (n < 1) throw InvalidInput(where, "num_labels must be >= 1");
  for (Eigen::Index v = 0; v < L.size(); ++v)
    if (L(v) < 0 || L(v) >= n)
      throw InvalidInput(where, "label of vertex " + std::to_string(v) + " is " +
                                    std::to_string(L(v)) + ", outside [0, " + std::to_string(n) +
                                    ")");
}
}  // namespace detail

/// Per-label topology of the labelling `L` of the complex `cx` (see `TopologyComponent` for
/// what is counted for K = 2 and K = 3). Genus is computed per component, never from one global
/// Euler characteristic. A label with no vertex has no component. Runs in O(\#S) time.
///
/// \param cx the complex (K = 2 or 3)
/// \param L `#V` labels in `[0, num_labels)`
/// \param num_labels n
/// \throws loft::InvalidInput if `L` has the wrong size or a label out of range
inline LabelTopology label_topology(const SimplicialComplex& cx, const Eigen::VectorXi& L,
                                    int num_labels) {
  detail::check_topology_args(cx, L, num_labels, "loft::label_topology");
  return cx.simplex_dimension() == 2 ? detail::label_topology_2(cx, L.data(), num_labels)
                                     : detail::label_topology_3(cx, L.data(), num_labels);
}

}  // namespace loft

#endif  // LOFT_TOPOLOGY_LABEL_TOPOLOGY_HPP
