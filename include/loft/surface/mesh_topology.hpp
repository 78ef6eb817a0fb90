/// \file
/// \brief `loft::mesh_topology`: components, genus per component, closedness, manifoldness and
/// orientation of a triangle mesh.
#ifndef LOFT_SURFACE_MESH_TOPOLOGY_HPP
#define LOFT_SURFACE_MESH_TOPOLOGY_HPP

#include <algorithm>
#include <array>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/detail/union_find.hpp"
#include "loft/core/error.hpp"

namespace loft {

/// Topological summary of a triangle mesh (see `loft::mesh_topology`).
struct MeshTopology {
  long vertices = 0;                ///< `#V` (referenced or not)
  long faces = 0;                   ///< `#F`
  long edges = 0;                   ///< distinct undirected edges
  int components = 0;               ///< connected components of the faces (through shared vertices)
  std::vector<int> genus;           ///< per component: \f$(2 - \chi - b)/2\f$, b = boundary loops
  std::vector<int> euler;           ///< per component: \f$\chi = V - E + F\f$
  std::vector<int> boundary_loops;  ///< per component
  std::vector<long> component_faces;  ///< per component: number of faces
  long boundary_edges = 0;            ///< edges with one incident face
  long nonmanifold_edges = 0;         ///< edges with three or more incident faces
  long nonmanifold_vertices = 0;      ///< vertices whose faces do not form a single fan
  long misoriented_edges = 0;         ///< interior edges used twice in the same direction
  long degenerate_faces = 0;          ///< faces with a repeated vertex index
  long isolated_vertices = 0;         ///< vertices in no face
  bool closed = false;                ///< no boundary edges (and at least one face)
  bool manifold = false;              ///< edge- and vertex-manifold, no degenerate face
  bool oriented = false;              ///< consistently oriented (no misoriented edge)
};

/// Counts components, Euler characteristic and genus per component, boundary loops, and checks
/// that the mesh is closed, manifold and consistently oriented. The genus is computed per
/// connected component (never from one global Euler characteristic), as
/// \f$g = (2 - \chi - b)/2\f$ for an orientable component with \f$b\f$ boundary loops.
///
/// \param num_vertices the number of vertices `#V`
/// \param F `#F × 3` 0-based triangles
/// \return the summary
/// \throws loft::InvalidInput if `F` does not have 3 columns or holds an index outside `[0, #V)`
template <class DerivedF>
MeshTopology mesh_topology(Eigen::Index num_vertices, const Eigen::MatrixBase<DerivedF>& F) {
  const std::string where = "loft::mesh_topology";
  if (F.rows() > 0 && F.cols() != 3) throw InvalidInput(where, "faces must be #F x 3");
  MeshTopology T;
  T.vertices = static_cast<long>(num_vertices);
  T.faces = static_cast<long>(F.rows());
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (F(t, k) < 0 || F(t, k) >= num_vertices)
        throw InvalidInput(where, "face " + std::to_string(t) + " has vertex index " +
                                      std::to_string(F(t, k)) + " outside [0, " +
                                      std::to_string(num_vertices) + ")");
  const std::size_t nv = static_cast<std::size_t>(num_vertices);
  // Directed half-edges (a, b, face), grouped by undirected edge.
  struct HalfEdge {
    int lo, hi;
    bool forward;  // a < b
    bool operator<(const HalfEdge& o) const { return lo != o.lo ? lo < o.lo : hi < o.hi; }
  };
  std::vector<HalfEdge> he;
  he.reserve(static_cast<std::size_t>(F.rows()) * 3);
  std::vector<char> used(nv, 0);
  detail::UnionFind uf(nv);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int v[3] = {static_cast<int>(F(t, 0)), static_cast<int>(F(t, 1)),
                      static_cast<int>(F(t, 2))};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      ++T.degenerate_faces;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int a = v[k], b = v[(k + 1) % 3];
      he.push_back({std::min(a, b), std::max(a, b), a < b});
      used[static_cast<std::size_t>(a)] = 1;
    }
    uf.unite(v[0], v[1]);
    uf.unite(v[1], v[2]);
  }
  std::sort(he.begin(), he.end());
  std::vector<std::array<int, 2>> boundary;
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    int fw = 0;
    while (j < he.size() && he[j].lo == he[i].lo && he[j].hi == he[i].hi) fw += he[j++].forward;
    const std::size_t n = j - i;
    ++T.edges;
    if (n == 1) {
      ++T.boundary_edges;
      boundary.push_back({he[i].lo, he[i].hi});
    } else if (n == 2) {
      if (fw != 1) ++T.misoriented_edges;
    } else {
      ++T.nonmanifold_edges;
    }
    i = j;
  }
  // Vertex manifoldness: the link edges (opposite edges of incident faces) form one path/cycle.
  {
    std::vector<std::array<int, 3>> corners;  // (vertex, a, b)
    corners.reserve(static_cast<std::size_t>(F.rows()) * 3);
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
      const int v[3] = {static_cast<int>(F(t, 0)), static_cast<int>(F(t, 1)),
                        static_cast<int>(F(t, 2))};
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
      for (int k = 0; k < 3; ++k) corners.push_back({v[k], v[(k + 1) % 3], v[(k + 2) % 3]});
    }
    std::sort(corners.begin(), corners.end());
    std::vector<int> nodes;
    for (std::size_t i = 0; i < corners.size();) {
      std::size_t j = i;
      while (j < corners.size() && corners[j][0] == corners[i][0]) ++j;
      nodes.clear();
      for (std::size_t k = i; k < j; ++k)
        nodes.push_back(corners[k][1]), nodes.push_back(corners[k][2]);
      std::sort(nodes.begin(), nodes.end());
      nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
      detail::UnionFind luf(nodes.size());
      auto id = [&](int x) {
        return static_cast<int>(std::lower_bound(nodes.begin(), nodes.end(), x) - nodes.begin());
      };
      for (std::size_t k = i; k < j; ++k) luf.unite(id(corners[k][1]), id(corners[k][2]));
      int roots = 0;
      for (std::size_t k = 0; k < nodes.size(); ++k)
        roots += luf.find(static_cast<int>(k)) == static_cast<int>(k);
      if (roots != 1) ++T.nonmanifold_vertices;
      i = j;
    }
  }
  // Components, per-component V, E, F and boundary loops.
  std::vector<int> comp(nv, -1);
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) {
      ++T.isolated_vertices;
      continue;
    }
    const int r = uf.find(static_cast<int>(v));
    if (comp[static_cast<std::size_t>(r)] < 0) comp[static_cast<std::size_t>(r)] = T.components++;
    comp[v] = comp[static_cast<std::size_t>(r)];
  }
  const std::size_t nc = static_cast<std::size_t>(T.components);
  std::vector<long> cv(nc, 0), ce(nc, 0), cf(nc, 0);
  std::vector<int> loops(nc, 0);
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v]) ++cv[static_cast<std::size_t>(comp[v])];
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int a = static_cast<int>(F(t, 0)), b = static_cast<int>(F(t, 1)),
              c = static_cast<int>(F(t, 2));
    if (a == b || b == c || a == c) continue;
    ++cf[static_cast<std::size_t>(comp[static_cast<std::size_t>(a)])];
  }
  for (std::size_t i = 0; i < he.size(); ++i)
    if (i == 0 || he[i].lo != he[i - 1].lo || he[i].hi != he[i - 1].hi)
      ++ce[static_cast<std::size_t>(comp[static_cast<std::size_t>(he[i].lo)])];
  {
    detail::UnionFind buf(nv);
    for (const auto& e : boundary) buf.unite(e[0], e[1]);
    std::vector<char> seen(nv, 0);
    for (const auto& e : boundary) {
      const int r = buf.find(e[0]);
      if (!seen[static_cast<std::size_t>(r)]) {
        seen[static_cast<std::size_t>(r)] = 1;
        ++loops[static_cast<std::size_t>(comp[static_cast<std::size_t>(e[0])])];
      }
    }
  }
  for (std::size_t c = 0; c < nc; ++c) {
    const long chi = cv[c] - ce[c] + cf[c];
    T.euler.push_back(static_cast<int>(chi));
    T.boundary_loops.push_back(loops[c]);
    T.genus.push_back(static_cast<int>((2 - chi - loops[c]) / 2));
    T.component_faces.push_back(cf[c]);
  }
  T.closed = T.faces > 0 && T.boundary_edges == 0;
  T.manifold = T.nonmanifold_edges == 0 && T.nonmanifold_vertices == 0 && T.degenerate_faces == 0;
  T.oriented = T.misoriented_edges == 0;
  return T;
}

/// Overload taking the vertex matrix: `V` is `#V × Dim` (only its row count is used).
template <class DerivedV, class DerivedF>
MeshTopology mesh_topology(const Eigen::MatrixBase<DerivedV>& V,
                           const Eigen::MatrixBase<DerivedF>& F) {
  return mesh_topology(V.rows(), F);
}

}  // namespace loft

#endif  // LOFT_SURFACE_MESH_TOPOLOGY_HPP
