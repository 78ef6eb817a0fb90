/// \file
/// \brief The i-link of a vertex and its contractibility: the per-label criterion for
/// topological events (dissertation 2.3.2, "Critical offsets").
#ifndef LOFT_TOPOLOGY_LINK_HPP
#define LOFT_TOPOLOGY_LINK_HPP

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/detail/union_find.hpp"
#include "loft/core/error.hpp"
#include "loft/core/simplicial_complex.hpp"

namespace loft {

/// A subcomplex of the link of a vertex: its vertices, edges and (K = 3) triangles, as vertex
/// indices of the primal complex. For K = 2 the link of a vertex is a circle (interior) or an arc
/// (boundary); for K = 3 a 2-sphere or a disk.
struct Link {
  std::vector<int> vertices;                  ///< link vertices
  std::vector<std::array<int, 2>> edges;      ///< link edges (sorted endpoints)
  std::vector<std::array<int, 3>> triangles;  ///< link triangles (K = 3 only)

  /// Euler characteristic `#vertices − #edges + #triangles`.
  int euler() const noexcept {
    return static_cast<int>(vertices.size()) - static_cast<int>(edges.size()) +
           static_cast<int>(triangles.size());
  }
};

namespace detail {
/// Reusable storage for link computations (no heap traffic once warmed up).
struct LinkScratch {
  std::vector<int> verts;
  UnionFind parent;
  std::vector<std::array<int, 2>> edges;
  int triangles = 0;
  void clear() {
    verts.clear();
    edges.clear();
    triangles = 0;
  }
  int add_vertex(int u) {
    for (std::size_t k = 0; k < verts.size(); ++k)
      if (verts[k] == u) return static_cast<int>(k);
    verts.push_back(u);
    return static_cast<int>(verts.size()) - 1;
  }
  void add_edge(int a, int b) {
    if (a > b) std::swap(a, b);
    for (const auto& e : edges)
      if (e[0] == a && e[1] == b) return;
    edges.push_back({a, b});
  }
  /// True if the collected complex is non-empty, connected and has Euler characteristic 1.
  bool contractible() {
    const int nv = static_cast<int>(verts.size());
    if (nv == 0) return false;
    if (nv - static_cast<int>(edges.size()) + triangles != 1) return false;
    parent.reset(static_cast<std::size_t>(nv));
    int comps = nv;
    for (const auto& e : edges)
      if (parent.unite(add_vertex(e[0]), add_vertex(e[1]))) --comps;
    return comps == 1;
  }
};

/// Collects the `label`-link of `v` (labels `L`, or the full link if `label < 0`) into `sc`.
inline void collect_link(const SimplicialComplex& cx, int v, const int* L, int label,
                         LinkScratch& sc) {
  sc.clear();
  const int K = cx.simplex_dimension();
  auto ok = [&](int u) { return label < 0 || L[u] == label; };
  const auto st = cx.star(v);
  for (const int* p = st.first; p != st.second; ++p) {
    const int s = *p;
    int o[3], n = 0;
    for (int k = 0; k <= K; ++k) {
      const int u = cx.vertex(s, k);
      if (u != v) o[n++] = u;
    }
    bool all = true;
    for (int a = 0; a < n; ++a) {
      if (ok(o[a]))
        sc.add_vertex(o[a]);
      else
        all = false;
    }
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (ok(o[a]) && ok(o[b])) sc.add_edge(o[a], o[b]);
    if (K == 3 && all) ++sc.triangles;
  }
}

/// Collects the part of the `label`-link of boundary vertex `v` that lies on the boundary of the
/// complex (K = 3: a subcomplex of the boundary circle of the link disk).
inline void collect_boundary_link(const SimplicialComplex& cx, int v, const int* L, int label,
                                  LinkScratch& sc) {
  sc.clear();
  auto ok = [&](int u) { return label < 0 || L[u] == label; };
  const auto st = cx.star(v);
  for (const int* p = st.first; p != st.second; ++p) {
    const int s = *p;
    int kv = 0;
    for (int k = 0; k < 4; ++k)
      if (cx.vertex(s, k) == v) kv = k;
    for (int k = 0; k < 4; ++k) {
      if (k == kv) continue;
      const int u = cx.vertex(s, k);
      if (ok(u) &&
          cx.is_boundary_edge(cx.simplex_edge(s, SimplicialComplex::local_edge_index3(kv, k))))
        sc.add_vertex(u);
      // Boundary faces through v: the face opposite a vertex other than v.
      if (cx.face_simplex_count(cx.simplex_face(s, k)) != 1) continue;
      int o[2], n = 0;
      for (int j = 0; j < 4; ++j)
        if (j != k && j != kv) o[n++] = cx.vertex(s, j);
      if (ok(o[0]) && ok(o[1])) sc.add_edge(o[0], o[1]);
    }
  }
}

/// The event test on raw labels; see `loft::is_topological_event`.
inline bool is_event(const SimplicialComplex& cx, int v, const int* L, int label, LinkScratch& sc) {
  collect_link(cx, v, L, label, sc);
  if (!sc.contractible()) return true;
  if (cx.simplex_dimension() == 3 && cx.is_boundary_vertex(v)) {
    collect_boundary_link(cx, v, L, label, sc);
    if (!sc.contractible()) return true;
  }
  return false;
}

/// The links of all vertices of a complex, precomputed once in local numbering, so that the
/// event test of a vertex (`is_event`) only reads the labels of its link vertices: no searching
/// and no deduplication per test. Same answers as `detail::is_event`.
class LinkTable {
 public:
  /// Collects every vertex's link (and, K = 3, the boundary part of boundary vertices' links).
  /// \param skip optional, `#V` flags: vertices that never change label (no `is_event` is asked
  ///   of them) get an empty entry, which saves the work for them
  explicit LinkTable(const SimplicialComplex& cx, const std::vector<char>* skip = nullptr)
      : m_cx(&cx), m_k3(cx.simplex_dimension() == 3) {
    LinkScratch sc;
    const int nv = cx.num_vertices();
    m_voff.assign(1, 0);
    m_eoff.assign(1, 0);
    m_toff.assign(1, 0);
    m_bvoff.assign(1, 0);
    m_beoff.assign(1, 0);
    for (int v = 0; v < nv; ++v) {
      if (skip && (*skip)[static_cast<std::size_t>(v)]) {
        m_voff.push_back(static_cast<int>(m_verts.size()));
        m_eoff.push_back(static_cast<int>(m_edges.size()));
        m_toff.push_back(static_cast<int>(m_tris.size()));
        m_bvoff.push_back(static_cast<int>(m_bverts.size()));
        m_beoff.push_back(static_cast<int>(m_bedges.size()));
        continue;
      }
      collect_link(cx, v, nullptr, -1, sc);
      const std::vector<int> verts = sc.verts;
      auto local = [&](int u) {
        return static_cast<int>(std::find(verts.begin(), verts.end(), u) - verts.begin());
      };
      m_verts.insert(m_verts.end(), verts.begin(), verts.end());
      for (const auto& e : sc.edges) m_edges.push_back({local(e[0]), local(e[1])});
      if (m_k3) {
        const auto st = cx.star(v);
        for (const int* p = st.first; p != st.second; ++p) {
          std::array<int, 3> t{};
          int n = 0;
          for (int k = 0; k < 4; ++k)
            if (cx.vertex(*p, k) != v) t[static_cast<std::size_t>(n++)] = local(cx.vertex(*p, k));
          m_tris.push_back(t);
        }
        if (cx.is_boundary_vertex(v)) {
          collect_boundary_link(cx, v, nullptr, -1, sc);
          for (int u : sc.verts) m_bverts.push_back(local(u));
          for (const auto& e : sc.edges) m_bedges.push_back({local(e[0]), local(e[1])});
        }
      }
      m_voff.push_back(static_cast<int>(m_verts.size()));
      m_eoff.push_back(static_cast<int>(m_edges.size()));
      m_toff.push_back(static_cast<int>(m_tris.size()));
      m_bvoff.push_back(static_cast<int>(m_bverts.size()));
      m_beoff.push_back(static_cast<int>(m_bedges.size()));
    }
  }

  /// `detail::is_event(cx, v, L, label, ·)`: the label-link of `v` (or, K = 3 at a boundary
  /// vertex, its boundary part) is not contractible.
  bool is_event(int v, const int* L, int label) const {
    const int b = m_voff[static_cast<std::size_t>(v)];
    const int n = m_voff[static_cast<std::size_t>(v) + 1] - b;
    if (n > kMaxLink) {  // a vertex of very high valence: the general test
      LinkScratch sc;
      return detail::is_event(*m_cx, v, L, label, sc);
    }
    char in[kMaxLink];
    for (int k = 0; k < n; ++k) in[k] = L[m_verts[static_cast<std::size_t>(b + k)]] == label;
    if (!contractible(in, n, m_eoff, m_edges, v, true)) return true;
    if (m_k3 && m_bvoff[static_cast<std::size_t>(v) + 1] > m_bvoff[static_cast<std::size_t>(v)]) {
      char bin[kMaxLink];
      for (int k = 0; k < n; ++k) bin[k] = 0;
      for (int q = m_bvoff[static_cast<std::size_t>(v)];
           q < m_bvoff[static_cast<std::size_t>(v) + 1]; ++q)
        bin[m_bverts[static_cast<std::size_t>(q)]] = in[m_bverts[static_cast<std::size_t>(q)]];
      if (!contractible(bin, n, m_beoff, m_bedges, v, false)) return true;
    }
    return false;
  }

  /// Links with more vertices than this take the general test.
  static constexpr int kMaxLink = 128;

 private:
  // Non-empty, connected, Euler characteristic 1 (the marked vertices, the edges and, with
  // `tris`, the triangles of v's link with all vertices marked).
  bool contractible(const char* in, int n, const std::vector<int>& eoff,
                    const std::vector<std::array<int, 2>>& edges, int v, bool tris) const {
    int nv = 0;
    for (int k = 0; k < n; ++k) nv += in[k];
    if (nv == 0) return false;
    int ne = 0, nt = 0;
    const int e0 = eoff[static_cast<std::size_t>(v)], e1 = eoff[static_cast<std::size_t>(v) + 1];
    for (int q = e0; q < e1; ++q) {
      const auto& e = edges[static_cast<std::size_t>(q)];
      ne += in[e[0]] && in[e[1]];
    }
    if (tris)
      for (int q = m_toff[static_cast<std::size_t>(v)]; q < m_toff[static_cast<std::size_t>(v) + 1];
           ++q) {
        const auto& t = m_tris[static_cast<std::size_t>(q)];
        nt += in[t[0]] && in[t[1]] && in[t[2]];
      }
    if (nv - ne + nt != 1) return false;
    if (nv == 1) return true;
    int parent[kMaxLink];
    for (int k = 0; k < n; ++k) parent[k] = k;
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    int comps = nv;
    for (int q = e0; q < e1; ++q) {
      const auto& e = edges[static_cast<std::size_t>(q)];
      if (!in[e[0]] || !in[e[1]]) continue;
      const int a = find(e[0]), c = find(e[1]);
      if (a != c) {
        parent[a] = c;
        --comps;
      }
    }
    return comps == 1;
  }

  const SimplicialComplex* m_cx;
  bool m_k3;
  std::vector<int> m_voff, m_verts, m_eoff, m_toff, m_bvoff, m_bverts, m_beoff;
  std::vector<std::array<int, 2>> m_edges, m_bedges;
  std::vector<std::array<int, 3>> m_tris;
};

inline void check_link_args(const SimplicialComplex& cx, int v, const Eigen::VectorXi& L,
                            const char* where) {
  if (L.size() != cx.num_vertices())
    throw InvalidInput(where, "labels have " + std::to_string(L.size()) + " entries, the complex " +
                                  std::to_string(cx.num_vertices()) + " vertices");
  if (v < 0 || v >= cx.num_vertices())
    throw InvalidInput(where, "vertex " + std::to_string(v) + " out of range");
}

inline Link to_link(const SimplicialComplex& cx, int v, const LinkScratch& sc, const int* L,
                    int label) {
  Link out;
  out.vertices = sc.verts;
  out.edges = sc.edges;
  if (cx.simplex_dimension() == 3) {
    const auto st = cx.star(v);
    for (const int* p = st.first; p != st.second; ++p) {
      std::array<int, 3> t;
      int n = 0;
      bool all = true;
      for (int k = 0; k < 4; ++k) {
        const int u = cx.vertex(*p, k);
        if (u == v) continue;
        t[static_cast<std::size_t>(n++)] = u;
        all = all && (label < 0 || L[u] == label);
      }
      if (all) {
        std::sort(t.begin(), t.end());
        out.triangles.push_back(t);
      }
    }
  }
  return out;
}
}  // namespace detail

/// The link of vertex `v`: the faces of the simplices of its star that do not contain `v`.
/// \throws loft::InvalidInput if `v` is out of range
inline Link vertex_link(const SimplicialComplex& cx, int v) {
  const Eigen::VectorXi none = Eigen::VectorXi::Zero(cx.num_vertices());
  detail::check_link_args(cx, v, none, "loft::vertex_link");
  detail::LinkScratch sc;
  detail::collect_link(cx, v, none.data(), -1, sc);
  return detail::to_link(cx, v, sc, none.data(), -1);
}

/// The `label`-link of vertex `v` (dissertation 2.3.2): the subcomplex of the link of `v` made
/// of the cells all of whose vertices carry `label` under the labelling `L`.
/// \param L `#V` vertex labels
/// \throws loft::InvalidInput if sizes disagree or `v` is out of range
inline Link label_link(const SimplicialComplex& cx, int v, const Eigen::VectorXi& L, int label) {
  detail::check_link_args(cx, v, L, "loft::label_link");
  detail::LinkScratch sc;
  detail::collect_link(cx, v, L.data(), label, sc);
  return detail::to_link(cx, v, sc, L.data(), label);
}

/// Whether a subcomplex of a vertex link is contractible. Links are 2-spheres or disks (K = 3)
/// and circles or arcs (K = 2), so their subcomplexes are planar or the whole sphere; for these a
/// non-empty complex is contractible iff it is connected and its Euler characteristic is 1.
/// The empty complex is not contractible.
inline bool is_contractible(const Link& link) {
  detail::LinkScratch sc;
  sc.verts = link.vertices;
  sc.edges = link.edges;
  sc.triangles = static_cast<int>(link.triangles.size());
  return sc.contractible();
}

/// Whether changing the label of `v` to or from `label` can change the topology of `label`
/// (dissertation 2.3.2): true iff the `label`-link of `v` is not contractible. For K = 3 and a
/// vertex on the boundary of the complex, the part of the `label`-link on the boundary must be
/// contractible too (otherwise the number of boundary loops of the label's surface can change).
/// The labels of `v` itself do not matter.
/// \param L `#V` vertex labels
/// \throws loft::InvalidInput if sizes disagree or `v` is out of range
inline bool is_topological_event(const SimplicialComplex& cx, int v, const Eigen::VectorXi& L,
                                 int label) {
  detail::check_link_args(cx, v, L, "loft::is_topological_event");
  detail::LinkScratch sc;
  return detail::is_event(cx, v, L.data(), label, sc);
}

}  // namespace loft

#endif  // LOFT_TOPOLOGY_LINK_HPP
