/// \file
/// \brief `loft::frontier_network`: the frontier between differently labelled vertices on the
/// plane triangles of a labelled `SectionMesh`, cut into segments at arrangement edges and at
/// junctions of three labels (the "overlapping loops" model of dissertation 2.4.2; the types are
/// in `cell_candidates.hpp`), and `loft::plane_triangle_faces` (the arrangement face of every
/// plane triangle).
#ifndef LOFT_SECTIONS_FRONTIER_HPP
#define LOFT_SECTIONS_FRONTIER_HPP

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/sections/arrangement.hpp"
#include "loft/sections/cell_candidates.hpp"
#include "loft/sections/section_mesh.hpp"

namespace loft {

namespace detail {
/// Key of an unordered vertex pair.
inline std::uint64_t pair_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}
}  // namespace detail

/// The arrangement face of every plane triangle of a section mesh: the face on the triangle's
/// plane that bounds the cell of a tetrahedron having the triangle as a face.
///
/// \return `#P` face ids (rows of `SectionMesh::plane_triangles`)
/// \throws loft::NumericalError if a plane triangle is no tetrahedron's face or the two
///         tetrahedra on it do not see the same arrangement face
template <class Scalar>
Eigen::VectorXi plane_triangle_faces(const PlaneArrangement<Scalar>& arr,
                                     const SectionMesh<Scalar>& m) {
  const char* where = "loft::plane_triangle_faces";
  // (wall, cell) -> face
  std::map<std::pair<int, int>, int> face_of;
  for (std::size_t f = 0; f < arr.faces().size(); ++f) {
    const auto& af = arr.faces()[f];
    if (af.wall < 0) continue;
    face_of[{af.wall, af.negative_cell}] = int(f);
    face_of[{af.wall, af.positive_cell}] = int(f);
  }
  // sorted triple -> plane triangle
  struct TriKey {
    std::array<int, 3> v;
    int row;
  };
  std::unordered_map<std::uint64_t, std::vector<TriKey>> tri_of;
  auto hash3 = [](const std::array<int, 3>& s) {
    return (std::uint64_t(std::uint32_t(s[0])) * 0x9E3779B97F4A7C15ull) ^
           (std::uint64_t(std::uint32_t(s[1])) << 21) ^ std::uint64_t(std::uint32_t(s[2]));
  };
  const Eigen::Index np = m.plane_triangles.rows();
  tri_of.reserve(std::size_t(np));
  for (Eigen::Index t = 0; t < np; ++t) {
    std::array<int, 3> s{m.plane_triangles(t, 0), m.plane_triangles(t, 1), m.plane_triangles(t, 2)};
    std::sort(s.begin(), s.end());
    tri_of[hash3(s)].push_back({s, int(t)});
  }
  Eigen::VectorXi face = Eigen::VectorXi::Constant(np, -1);
  static constexpr int fv[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (int t = 0; t < m.num_tets(); ++t)
    for (const auto& f : fv) {
      std::array<int, 3> s{m.T(t, f[0]), m.T(t, f[1]), m.T(t, f[2])};
      if (m.vertex_planes[std::size_t(s[0])].empty() ||
          m.vertex_planes[std::size_t(s[1])].empty() || m.vertex_planes[std::size_t(s[2])].empty())
        continue;
      std::sort(s.begin(), s.end());
      auto it = tri_of.find(hash3(s));
      if (it == tri_of.end()) continue;
      for (const auto& k : it->second) {
        if (k.v != s) continue;
        const int wall = m.triangle_plane(k.row);
        auto fo = face_of.find({wall, m.tet_cell(t)});
        if (fo == face_of.end())
          throw NumericalError(where, "plane triangle " + std::to_string(k.row) +
                                          " bounds a cell without a face on its plane");
        if (face(k.row) >= 0 && face(k.row) != fo->second)
          throw NumericalError(where, "the two sides of plane triangle " + std::to_string(k.row) +
                                          " see different arrangement faces");
        face(k.row) = fo->second;
      }
    }
  for (Eigen::Index t = 0; t < np; ++t)
    if (face(t) < 0)
      throw NumericalError(where,
                           "plane triangle " + std::to_string(t) + " is no tetrahedron's face");
  return face;
}

namespace detail {
/// The frontier of one arrangement face on its plane triangles (`frontier_network`): its nodes
/// (bichromatic mesh edges, junctions), their links and the network point of each point node.
struct FaceFrontier {
  std::vector<std::array<int, 2>> node_edge;  ///< per node: its mesh edge ({-1, -1}: junction)
  std::vector<int> node_count;                ///< per node: the face triangles on its edge
  std::vector<std::array<int, 2>> links;      ///< node pairs
  std::vector<std::vector<int>> node_links;   ///< per node: its links
  std::vector<int> junction_tri;              ///< per node: its triangle if a junction, else -1
  std::vector<int> node_point;                ///< per node: its network point, or -1
};

/// The frontier nodes and links of the plane triangles `tris` of one face.
template <class Scalar>
FaceFrontier face_frontier_nodes(const SectionMesh<Scalar>& m, const std::vector<int>& tris,
                                 const char* where) {
  FaceFrontier ff;
  const auto& L = m.vertex_label;
  // frontier nodes: bichromatic edges of the face's triangles (with their triangle count)
  std::unordered_map<std::uint64_t, int> node_of;
  auto& node_edge = ff.node_edge;
  auto& node_count = ff.node_count;
  auto& links = ff.links;
  auto& node_links = ff.node_links;
  auto& junction_tri = ff.junction_tri;
  auto edge_node = [&](int a, int b) {
    const std::uint64_t k = detail::pair_key(a, b);
    auto it = node_of.find(k);
    if (it != node_of.end()) {
      ++node_count[std::size_t(it->second)];
      return it->second;
    }
    const int id = int(node_edge.size());
    node_of.emplace(k, id);
    node_edge.push_back({std::min(a, b), std::max(a, b)});
    node_count.push_back(1);
    node_links.emplace_back();
    junction_tri.push_back(-1);
    return id;
  };
  auto link = [&](int x, int y) {
    const int id = int(links.size());
    links.push_back({x, y});
    node_links[std::size_t(x)].push_back(id);
    node_links[std::size_t(y)].push_back(id);
  };
  for (int t : tris) {
    int v[3], l[3];
    for (int c = 0; c < 3; ++c) {
      v[c] = m.plane_triangles(t, c);
      l[c] = L(v[c]);
      if (l[c] < 0)
        throw InvalidInput(where, "plane vertex " + std::to_string(v[c]) + " has no label");
    }
    int bic[3], nb = 0;
    for (int c = 0; c < 3; ++c)
      if (l[c] != l[(c + 1) % 3]) bic[nb++] = edge_node(v[c], v[(c + 1) % 3]);
    if (nb == 2) {
      link(bic[0], bic[1]);
    } else if (nb == 3) {
      const int j = int(node_edge.size());
      node_edge.push_back({-1, -1});
      node_count.push_back(0);
      node_links.emplace_back();
      junction_tri.push_back(t);
      for (int c = 0; c < 3; ++c) link(bic[c], j);
    }
  }
  return ff;
}

/// The network points of the point nodes of face f: its junctions, and its edges on an
/// arrangement edge (one point per mesh edge, shared through `edge_point` by the faces around).
template <class Scalar>
void face_frontier_points(const PlaneArrangement<Scalar>& arr, const SectionMesh<Scalar>& m,
                          std::size_t f, FaceFrontier& ff,
                          std::unordered_map<std::uint64_t, int>& edge_point, FrontierNetwork& net,
                          const char* where) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  auto pos = [&](int v) { return Vec3(m.V.row(v).transpose()); };
  const ArrangementFace& af = arr.faces()[f];
  // points of the face: boundary edges (on an arrangement edge) and junctions
  const auto& node_edge = ff.node_edge;
  const auto& node_count = ff.node_count;
  const auto& node_links = ff.node_links;
  const auto& junction_tri = ff.junction_tri;
  const std::size_t nn = node_edge.size();
  ff.node_point.assign(nn, -1);
  auto& node_point = ff.node_point;
  for (std::size_t x = 0; x < nn; ++x) {
    if (junction_tri[x] >= 0) {
      FrontierPoint p;
      p.face = int(f);
      p.triangle = junction_tri[x];
      for (int c = 0; c < 3; ++c) p.position += pos(m.plane_triangles(p.triangle, c));
      p.position /= 3;
      node_point[x] = int(net.points.size());
      net.points.push_back(p);
      if (node_links[x].size() != 3)
        throw NumericalError(
            where, "a junction with " + std::to_string(node_links[x].size()) + " frontier links");
      continue;
    }
    if (node_count[x] == 2) {
      if (node_links[x].size() != 2)
        throw NumericalError(where, "an edge inside face " + std::to_string(f) + " with " +
                                        std::to_string(node_links[x].size()) + " links");
      continue;
    }
    if (node_count[x] != 1 || node_links[x].size() != 1)
      throw NumericalError(where, "a frontier edge of face " + std::to_string(f) +
                                      " on more than two of its triangles");
    const auto e = node_edge[x];
    const std::uint64_t k = detail::pair_key(e[0], e[1]);
    auto it = edge_point.find(k);
    if (it != edge_point.end()) {
      node_point[x] = it->second;
      continue;
    }
    // the arrangement edge of the face nearest the edge's midpoint
    const Vec3 mid = (pos(e[0]) + pos(e[1])) / 2;
    int best = -1;
    Scalar bd = std::numeric_limits<Scalar>::max();
    for (int ae : af.edges) {
      const auto& E = arr.edges()[std::size_t(ae)];
      const Vec3 a = arr.vertices()[std::size_t(E.v0)].position;
      const Vec3 ab = arr.vertices()[std::size_t(E.v1)].position - a;
      const Scalar tt = std::clamp((mid - a).dot(ab) / ab.squaredNorm(), Scalar(0), Scalar(1));
      const Scalar d = (a + tt * ab - mid).norm();
      if (d < bd) bd = d, best = ae;
    }
    const Scalar tol = std::max(Scalar(1e3) * arr.tolerance(),
                                Scalar(1e-6) * (arr.box_hi() - arr.box_lo()).norm());
    if (best < 0 || bd > tol)
      throw NumericalError(where, "a frontier edge on the boundary of face " + std::to_string(f) +
                                      " lies on none of its edges");
    FrontierPoint p;
    p.edge = best;
    p.mesh_edge = e;
    p.position = mid;
    node_point[x] = int(net.points.size());
    edge_point.emplace(k, node_point[x]);
    net.points.push_back(p);
  }
}

/// The segments of face f: walks from its point nodes through inner edges, then closed cycles.
template <class Scalar>
void face_frontier_segments(const SectionMesh<Scalar>& m, std::size_t f, const FaceFrontier& ff,
                            FrontierNetwork& net) {
  const auto& L = m.vertex_label;
  const auto& node_edge = ff.node_edge;
  const auto& links = ff.links;
  const auto& node_links = ff.node_links;
  const auto& junction_tri = ff.junction_tri;
  const auto& node_point = ff.node_point;
  const std::size_t nn = node_edge.size();
  std::vector<char> used(links.size(), 0);
  auto walk = [&](int start, int first_link, FrontierSegment& s) {
    int cur = start, l = first_link;
    if (junction_tri[std::size_t(cur)] < 0) s.mesh_edges.push_back(node_edge[std::size_t(cur)]);
    for (;;) {
      used[std::size_t(l)] = 1;
      const int nxt =
          links[std::size_t(l)][0] == cur ? links[std::size_t(l)][1] : links[std::size_t(l)][0];
      cur = nxt;
      if (junction_tri[std::size_t(cur)] < 0) s.mesh_edges.push_back(node_edge[std::size_t(cur)]);
      if (node_point[std::size_t(cur)] >= 0) return cur;
      int next_link = -1;
      for (int q : node_links[std::size_t(cur)])
        if (!used[std::size_t(q)]) next_link = q;
      if (next_link < 0) return -1;  // back at the start of a closed cycle
      l = next_link;
    }
  };
  auto labels_of = [&](const std::array<int, 2>& e) {
    const int a = L(e[0]), b = L(e[1]);
    return std::array<int, 2>{std::min(a, b), std::max(a, b)};
  };
  for (std::size_t x = 0; x < nn; ++x) {
    if (node_point[x] < 0) continue;
    for (int l : node_links[x]) {
      if (used[std::size_t(l)]) continue;
      FrontierSegment s;
      s.face = int(f);
      s.start = node_point[x];
      const int end = walk(int(x), l, s);
      s.end = node_point[std::size_t(end)];
      s.labels = labels_of(s.mesh_edges.front());
      net.face_segments[f].push_back(int(net.segments.size()));
      net.segments.push_back(std::move(s));
    }
  }
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (used[l]) continue;
    FrontierSegment s;
    s.face = int(f);
    s.closed = true;
    const int x = links[l][0];
    walk(x, int(l), s);
    s.mesh_edges.pop_back();  // the start edge, reached again
    s.labels = labels_of(s.mesh_edges.front());
    net.face_segments[f].push_back(int(net.segments.size()));
    net.segments.push_back(std::move(s));
  }
}
}  // namespace detail

/// The frontier network of a labelled section mesh (see `FrontierNetwork` for the model).
///
/// Per arrangement face, on its plane triangles: every mesh edge whose two vertices have
/// different labels is a frontier node (at its midpoint); a triangle with two labels joins its
/// two such edges; a triangle with three labels is a **junction** point (at its barycentre)
/// joined to its three edges. An edge on the boundary of the face (it lies on an arrangement
/// edge) is a **point** shared by every face around that arrangement edge (keyed by the mesh
/// edge). The frontier of a face is cut at its points into segments: maximal chains through
/// edges inside the face. `FrontierSegment::mesh_edges` lists the crossed edges in order,
/// including the edge of an end point on an arrangement edge (a junction is no edge), so every
/// segment crosses at least one mesh edge. Ids are assigned in face order, so the network is
/// deterministic. Box faces carry no frontier (the box is label 0).
///
/// \param arr the arrangement the mesh was built for
/// \param m the mesh, labelled (`label_section_mesh`)
/// \param triangle_face optional: `plane_triangle_faces(arr, m)` if already computed
/// \throws loft::LogicError if the mesh is not labelled; loft::InvalidInput if a plane vertex
///         has no label; loft::NumericalError if a face-boundary edge lies on no arrangement
///         edge of its face, or a frontier node does not have the valence the model requires
template <class Scalar>
FrontierNetwork frontier_network(const PlaneArrangement<Scalar>& arr, const SectionMesh<Scalar>& m,
                                 const Eigen::VectorXi* triangle_face = nullptr) {
  const char* where = "loft::frontier_network";
  if (m.vertex_label.size() != m.V.rows()) throw LogicError(where, "the mesh is not labelled");
  const Eigen::VectorXi tf = triangle_face ? *triangle_face : plane_triangle_faces(arr, m);
  const std::size_t nf = arr.faces().size();
  std::vector<std::vector<int>> face_tris(nf);
  for (Eigen::Index t = 0; t < tf.size(); ++t) face_tris[std::size_t(tf(t))].push_back(int(t));
  FrontierNetwork net;
  net.face_segments.assign(nf, {});
  std::unordered_map<std::uint64_t, int> edge_point;  // mesh edge on an arrangement edge -> point
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& tris = face_tris[f];
    if (tris.empty()) continue;
    detail::FaceFrontier ff = detail::face_frontier_nodes(m, tris, where);
    detail::face_frontier_points(arr, m, f, ff, edge_point, net, where);
    detail::face_frontier_segments(m, f, ff, net);
  }
  net.triangle_face = tf;
  return net;
}

}  // namespace loft

#endif  // LOFT_SECTIONS_FRONTIER_HPP
