/// \file
/// \brief `loft::SimplicialComplex`: the combinatorics (edges, faces, stars, boundary) of a pure
/// simplicial complex of dimension K = 2 or 3, built once from any model of `loft::mesh_traits`.
#ifndef LOFT_CORE_SIMPLICIAL_COMPLEX_HPP
#define LOFT_CORE_SIMPLICIAL_COMPLEX_HPP

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"

namespace loft {

/// The combinatorial structure of a pure simplicial complex of dimension `K` (2: triangles,
/// 3: tetrahedra), with all indices as `int`.
///
/// Local numbering (used by every loft algorithm that walks a simplex):
/// - `K = 2`, triangle `(v0, v1, v2)`: local edge `k` joins `v_k` and `v_{(k+1) mod 3}`.
/// - `K = 3`, tetrahedron `(v0, v1, v2, v3)`: local edges `(0,1) (0,2) (0,3) (1,2) (1,3) (2,3)`;
///   local face `k` is the triangle opposite `v_k`.
///
/// Edges are stored with their smaller vertex first; faces (K = 3) with sorted vertices. A
/// vertex, edge or face is on the boundary when it lies on a (K−1)-simplex that belongs to exactly
/// one top simplex.
class SimplicialComplex {
 public:
  /// An empty complex.
  SimplicialComplex() = default;

  /// Builds the complex of `mesh`.
  /// \tparam Mesh a model of `loft::mesh_traits` with `simplex_dimension` 2 or 3
  /// \throws loft::InvalidInput if a simplex repeats a vertex or an index is out of range, or the
  /// counts do not fit in `int`
  template <class Mesh>
  explicit SimplicialComplex(const Mesh& mesh) {
    LOFT_ASSERT_MESH(Mesh);
    using T = mesh_traits<Mesh>;
    static_assert(T::simplex_dimension == 2 || T::simplex_dimension == 3,
                  "loft::SimplicialComplex: simplex_dimension must be 2 or 3");
    const long long nv = static_cast<long long>(T::num_vertices(mesh));
    const long long ns = static_cast<long long>(T::num_simplices(mesh));
    if (nv > std::numeric_limits<int>::max() / 2 || ns > std::numeric_limits<int>::max() / 8)
      throw InvalidInput("loft::SimplicialComplex", "mesh too large for int indices");
    m_K = T::simplex_dimension;
    m_nv = static_cast<int>(nv);
    m_ns = static_cast<int>(ns);
    const int kp = m_K + 1;
    m_simplices.resize(static_cast<std::size_t>(m_ns) * kp);
    for (int s = 0; s < m_ns; ++s)
      for (int k = 0; k < kp; ++k) {
        const long long v =
            static_cast<long long>(T::simplex_vertex(mesh, static_cast<typename T::Index>(s), k));
        if (v < 0 || v >= nv)
          throw InvalidInput("loft::SimplicialComplex", "simplex " + std::to_string(s) +
                                                            " refers to vertex " +
                                                            std::to_string(v) + " out of range");
        m_simplices[static_cast<std::size_t>(s) * kp + k] = static_cast<int>(v);
      }
    for (int s = 0; s < m_ns; ++s)
      for (int a = 0; a < kp; ++a)
        for (int b = a + 1; b < kp; ++b)
          if (vertex(s, a) == vertex(s, b))
            throw InvalidInput(
                "loft::SimplicialComplex",
                "simplex " + std::to_string(s) + " repeats vertex " + std::to_string(vertex(s, a)));
    build();
  }

  /// The simplex dimension `K` (2 or 3).
  int simplex_dimension() const noexcept { return m_K; }
  /// `#V`.
  int num_vertices() const noexcept { return m_nv; }
  /// `#S`, the number of top simplices.
  int num_simplices() const noexcept { return m_ns; }
  /// `#E`.
  int num_edges() const noexcept { return static_cast<int>(m_edges.size()); }
  /// `#F` (triangles; for K = 2 these are the top simplices, for K = 3 the tetrahedron faces).
  int num_faces() const noexcept { return m_K == 2 ? m_ns : static_cast<int>(m_faces.size()); }
  /// Number of edges of a top simplex: 3 (K = 2) or 6 (K = 3).
  int edges_per_simplex() const noexcept { return m_K == 2 ? 3 : 6; }

  /// Vertex `k` (0..K) of top simplex `s`.
  int vertex(int s, int k) const noexcept {
    return m_simplices[static_cast<std::size_t>(s) * (m_K + 1) + k];
  }
  /// The two vertices (smaller first) of edge `e`.
  const std::array<int, 2>& edge(int e) const noexcept { return m_edges[e]; }
  /// Global edge of local edge `l` of top simplex `s` (see the class documentation).
  int simplex_edge(int s, int l) const noexcept {
    return m_simplex_edges[static_cast<std::size_t>(s) * edges_per_simplex() + l];
  }
  /// Number of top simplices that contain edge `e`.
  int edge_simplex_count(int e) const noexcept { return m_edge_count[e]; }
  /// The sorted vertices of face `f` (K = 3 only).
  const std::array<int, 3>& face(int f) const noexcept { return m_faces[f]; }
  /// Global face of local face `k` (opposite vertex `k`) of tetrahedron `s` (K = 3 only).
  int simplex_face(int s, int k) const noexcept {
    return m_simplex_faces[static_cast<std::size_t>(s) * 4 + k];
  }
  /// Number of tetrahedra that contain face `f` (1 on the boundary, 2 inside; K = 3 only).
  int face_simplex_count(int f) const noexcept { return m_face_count[f]; }
  /// The top simplices that contain vertex `v` (its star), as a pointer range.
  std::pair<const int*, const int*> star(int v) const noexcept {
    return {m_star.data() + m_star_offsets[v], m_star.data() + m_star_offsets[v + 1]};
  }
  /// True if vertex `v` lies on the boundary of the complex (or belongs to no simplex).
  bool is_boundary_vertex(int v) const noexcept { return m_boundary_vertex[v] != 0; }
  /// True if edge `e` lies on the boundary: for K = 2 it belongs to one triangle, for K = 3 it
  /// lies on a boundary face.
  bool is_boundary_edge(int e) const noexcept { return m_boundary_edge[e] != 0; }

  /// Local edge table: the local vertex pair of local edge `l`.
  static std::array<int, 2> local_edge(int K, int l) noexcept {
    if (K == 2) return {l, (l + 1) % 3};
    static constexpr int a[6] = {0, 0, 0, 1, 1, 2}, b[6] = {1, 2, 3, 2, 3, 3};
    return {a[l], b[l]};
  }
  /// For K = 3: local edge index of local vertex pair `(i, j)`, `i != j`.
  static int local_edge_index3(int i, int j) noexcept {
    if (i > j) std::swap(i, j);
    static constexpr int t[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
    return t[i][j];
  }

 private:
  // Numbers the distinct keys of `n` slots in lexicographic order: `key_of(q)` is the key
  // `(first, rest)` of slot `q`, `first` a vertex. Keys are bucketed by `first` (counting sort),
  // each bucket sorted by `(rest, slot)`: the order of a global lexicographic sort, in
  // O(n + Σ bucket log bucket). Calls `new_key(first, rest)` for each distinct key in order and
  // sets `slot_id[q]` to the number of slot q's key and `count[k]` to the slots of key k.
  template <class Rest, class KeyOf, class NewKey>
  void number_keys(std::size_t n, KeyOf&& key_of, NewKey&& new_key, std::vector<int>& slot_id,
                   std::vector<int>& count) const {
    std::vector<int> first(static_cast<std::size_t>(m_nv) + 1, 0);
    for (std::size_t q = 0; q < n; ++q) ++first[static_cast<std::size_t>(key_of(q).first) + 1];
    for (int v = 0; v < m_nv; ++v) first[v + 1] += first[v];
    std::vector<std::pair<Rest, int>> keys(n);  // (rest, slot) per bucket `first`
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (std::size_t q = 0; q < n; ++q) {
      const auto k = key_of(q);
      keys[static_cast<std::size_t>(fill[static_cast<std::size_t>(k.first)]++)] = {
          k.second, static_cast<int>(q)};
    }
    slot_id.assign(n, -1);
    for (int a = 0; a < m_nv; ++a) {
      const auto lo = keys.begin() + first[static_cast<std::size_t>(a)];
      const auto hi = keys.begin() + first[static_cast<std::size_t>(a) + 1];
      std::sort(lo, hi);
      for (auto it = lo; it != hi; ++it) {
        if (it == lo || it->first != (it - 1)->first) {
          new_key(a, it->first);
          count.push_back(0);
        }
        slot_id[static_cast<std::size_t>(it->second)] = static_cast<int>(count.size()) - 1;
        ++count.back();
      }
    }
  }

  void build() {
    const int ne = edges_per_simplex();
    // Edges: keys (a, b), a < b, of slot s * ne + l (local edge l of simplex s).
    number_keys<int>(
        static_cast<std::size_t>(m_ns) * static_cast<std::size_t>(ne),
        [&](std::size_t q) {
          const auto le = local_edge(m_K, static_cast<int>(q % static_cast<std::size_t>(ne)));
          const int s = static_cast<int>(q / static_cast<std::size_t>(ne));
          const int a = vertex(s, le[0]), b = vertex(s, le[1]);
          return std::make_pair(std::min(a, b), std::max(a, b));
        },
        [&](int a, int b) {
          m_edges.push_back({a, b});
        },
        m_simplex_edges, m_edge_count);
    m_boundary_vertex.assign(static_cast<std::size_t>(m_nv), 0);
    m_boundary_edge.assign(m_edges.size(), 0);
    if (m_K == 2) {
      for (std::size_t e = 0; e < m_edges.size(); ++e)
        if (m_edge_count[e] == 1) {
          m_boundary_edge[e] = 1;
          m_boundary_vertex[static_cast<std::size_t>(m_edges[e][0])] = 1;
          m_boundary_vertex[static_cast<std::size_t>(m_edges[e][1])] = 1;
        }
    } else {
      // Faces: sorted vertex triples (a, (b, c)) of slot 4 s + k (the face opposite vertex k).
      const std::size_t n = static_cast<std::size_t>(m_ns) * 4;
      std::vector<std::array<int, 3>> tri(n);
      for (int s = 0; s < m_ns; ++s)
        for (int k = 0; k < 4; ++k) {
          std::array<int, 3> f;
          int c = 0;
          for (int j = 0; j < 4; ++j)
            if (j != k) f[c++] = vertex(s, j);
          std::sort(f.begin(), f.end());
          tri[static_cast<std::size_t>(s) * 4 + static_cast<std::size_t>(k)] = f;
        }
      number_keys<std::array<int, 2>>(
          n,
          [&](std::size_t q) {
            return std::make_pair(tri[q][0], std::array<int, 2>{{tri[q][1], tri[q][2]}});
          },
          [&](int a, const std::array<int, 2>& bc) {
            m_faces.push_back({{a, bc[0], bc[1]}});
          },
          m_simplex_faces, m_face_count);
      for (int s = 0; s < m_ns; ++s)
        for (int k = 0; k < 4; ++k) {
          const int f = simplex_face(s, k);
          if (m_face_count[f] != 1) continue;
          int loc[3], c = 0;
          for (int j = 0; j < 4; ++j)
            if (j != k) loc[c++] = j;
          for (int a = 0; a < 3; ++a) {
            m_boundary_vertex[static_cast<std::size_t>(vertex(s, loc[a]))] = 1;
            const int e = simplex_edge(s, local_edge_index3(loc[a], loc[(a + 1) % 3]));
            m_boundary_edge[static_cast<std::size_t>(e)] = 1;
          }
        }
    }
    // Stars.
    m_star_offsets.assign(static_cast<std::size_t>(m_nv) + 1, 0);
    for (int v : m_simplices) ++m_star_offsets[static_cast<std::size_t>(v) + 1];
    for (int v = 0; v < m_nv; ++v) m_star_offsets[v + 1] += m_star_offsets[v];
    m_star.resize(m_simplices.size());
    std::vector<int> fill(m_star_offsets.begin(), m_star_offsets.end() - 1);
    for (int s = 0; s < m_ns; ++s)
      for (int k = 0; k <= m_K; ++k) m_star[static_cast<std::size_t>(fill[vertex(s, k)]++)] = s;
    for (int v = 0; v < m_nv; ++v)
      if (m_star_offsets[v + 1] == m_star_offsets[v]) m_boundary_vertex[v] = 1;
  }

  int m_K = 2;
  int m_nv = 0;
  int m_ns = 0;
  std::vector<int> m_simplices;
  std::vector<std::array<int, 2>> m_edges;
  std::vector<int> m_simplex_edges;
  std::vector<int> m_edge_count;
  std::vector<std::array<int, 3>> m_faces;
  std::vector<int> m_simplex_faces;
  std::vector<int> m_face_count;
  std::vector<int> m_star_offsets;
  std::vector<int> m_star;
  std::vector<char> m_boundary_vertex;
  std::vector<char> m_boundary_edge;
};

namespace detail {
/// Throws `loft::InvalidInput` (from `where`) unless `cx` is the complex of `mesh`: the same
/// simplex dimension, vertex count and top simplices (O(#S)). Used by the overloads that take a
/// prebuilt complex.
template <class Mesh>
void check_complex_of(const SimplicialComplex& cx, const Mesh& mesh, const char* where) {
  using T = mesh_traits<Mesh>;
  const bool counts =
      cx.simplex_dimension() == T::simplex_dimension &&
      static_cast<long long>(cx.num_vertices()) == static_cast<long long>(T::num_vertices(mesh)) &&
      static_cast<long long>(cx.num_simplices()) == static_cast<long long>(T::num_simplices(mesh));
  if (!counts)
    throw InvalidInput(where, "the SimplicialComplex (" + std::to_string(cx.num_vertices()) +
                                  " vertices, " + std::to_string(cx.num_simplices()) +
                                  " simplices) was not built from this mesh (" +
                                  std::to_string(T::num_vertices(mesh)) + " vertices, " +
                                  std::to_string(T::num_simplices(mesh)) + " simplices)");
  for (int s = 0; s < cx.num_simplices(); ++s)
    for (int k = 0; k <= T::simplex_dimension; ++k)
      if (static_cast<long long>(T::simplex_vertex(mesh, static_cast<typename T::Index>(s), k)) !=
          cx.vertex(s, k))
        throw InvalidInput(where, "the SimplicialComplex was not built from this mesh (simplex " +
                                      std::to_string(s) + " differs)");
}
}  // namespace detail

}  // namespace loft

#endif  // LOFT_CORE_SIMPLICIAL_COMPLEX_HPP
