/// \file
/// \brief `loft::flood_labels`: region labels of the triangles and vertices of a triangulated
/// plane from its labelled curve edges (dissertation 3.3.1, "flooding process").
#ifndef LOFT_CURVES_FLOOD_LABELS_HPP
#define LOFT_CURVES_FLOOD_LABELS_HPP

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"

namespace loft {

/// Region labels of a triangulated plane.
struct RegionLabels {
  Eigen::VectorXi triangle_labels;  ///< `#F` label of each triangle
  Eigen::VectorXi
      vertex_labels;           ///< `#V` label of each vertex (lowest label around a curve vertex)
  std::vector<bool> on_curve;  ///< `#V` whether the vertex lies on a curve edge
};

namespace detail {
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}
}  // namespace detail

/// Floods region labels over a triangle mesh whose triangles are counter-clockwise, starting from
/// the labelled curve edges: the triangle on the left of a curve edge `a → b` gets
/// `curve_labels(e, 0)`, the one on the right `curve_labels(e, 1)`, and labels spread across
/// edges that are not curve edges. Triangles in components that touch no curve get label 0.
///
/// \tparam Mesh a mesh-traits model with `simplex_dimension == 2`, counter-clockwise triangles
/// \param mesh the triangulated plane (`#V` vertices, `#F` triangles)
/// \param curve_edges `#C × 2` mesh edges on the curves
/// \param curve_labels `#C × 2` (left, right) labels
/// \param where names the plane in error messages
/// \throws loft::InvalidInput if two curve edges put different labels in one region ("labels
///         that disagree on two sides of a region"), or on out-of-range indices
template <class Mesh, class DerivedE, class DerivedL>
RegionLabels flood_labels(const Mesh& mesh, const Eigen::MatrixBase<DerivedE>& curve_edges,
                          const Eigen::MatrixBase<DerivedL>& curve_labels,
                          const std::string& where = "loft::flood_labels") {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  static_assert(T::simplex_dimension == 2, "loft::flood_labels needs a triangle mesh");
  const int nv = static_cast<int>(T::num_vertices(mesh));
  const int nf = static_cast<int>(T::num_simplices(mesh));
  if (curve_labels.rows() != curve_edges.rows())
    throw InvalidInput(where, "curve_edges and curve_labels have different row counts");
  // directed curve edges: key -> (label left of min->max, label right)
  std::unordered_map<std::uint64_t, std::pair<int, int>> curve;
  RegionLabels out;
  out.on_curve.assign(std::size_t(nv), false);
  for (Eigen::Index e = 0; e < curve_edges.rows(); ++e) {
    const int a = int(curve_edges(e, 0)), b = int(curve_edges(e, 1));
    if (a < 0 || b < 0 || a >= nv || b >= nv)
      throw InvalidInput(where, "curve edge " + std::to_string(e) + " is out of range");
    const int l = int(curve_labels(e, 0)), r = int(curve_labels(e, 1));
    curve[detail::edge_key(a, b)] = a < b ? std::make_pair(l, r) : std::make_pair(r, l);
    out.on_curve[std::size_t(a)] = out.on_curve[std::size_t(b)] = true;
  }
  std::unordered_map<std::uint64_t, std::pair<int, int>> edge_tris;
  edge_tris.reserve(std::size_t(3 * nf));
  out.triangle_labels = Eigen::VectorXi::Constant(nf, -1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = int(T::simplex_vertex(mesh, f, k)),
                b = int(T::simplex_vertex(mesh, f, (k + 1) % 3));
      auto& et = edge_tris.try_emplace(detail::edge_key(a, b), -1, -1).first->second;
      (et.first < 0 ? et.first : et.second) = f;
      auto it = curve.find(detail::edge_key(a, b));
      if (it != curve.end()) {
        // triangle is on the left of a -> b
        const int lab = a < b ? it->second.first : it->second.second;
        int& tl = out.triangle_labels(f);
        if (tl >= 0 && tl != lab)
          throw InvalidInput(where, "labels disagree on two sides of a region (triangle " +
                                        std::to_string(f) + " gets " + std::to_string(tl) +
                                        " and " + std::to_string(lab) + ")");
        tl = lab;
      }
    }
  std::vector<int> stack;
  for (int f = 0; f < nf; ++f)
    if (out.triangle_labels(f) >= 0) stack.push_back(f);
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    const int lab = out.triangle_labels(f);
    for (int k = 0; k < 3; ++k) {
      const int a = int(T::simplex_vertex(mesh, f, k)),
                b = int(T::simplex_vertex(mesh, f, (k + 1) % 3));
      const auto key = detail::edge_key(a, b);
      if (curve.count(key)) continue;
      const auto& et = edge_tris[key];
      const int g = et.first == f ? et.second : et.first;
      if (g < 0) continue;
      if (out.triangle_labels(g) < 0) {
        out.triangle_labels(g) = lab;
        stack.push_back(g);
      } else if (out.triangle_labels(g) != lab) {
        throw InvalidInput(where, "labels disagree on two sides of a region (labels " +
                                      std::to_string(lab) + " and " +
                                      std::to_string(out.triangle_labels(g)) +
                                      " meet without a curve between them)");
      }
    }
  }
  for (int f = 0; f < nf; ++f)
    if (out.triangle_labels(f) < 0) out.triangle_labels(f) = 0;
  out.vertex_labels = Eigen::VectorXi::Constant(nv, -1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      int& vl = out.vertex_labels(int(T::simplex_vertex(mesh, f, k)));
      vl = vl < 0 ? out.triangle_labels(f) : std::min(vl, out.triangle_labels(f));
    }
  for (int v = 0; v < nv; ++v)
    if (out.vertex_labels(v) < 0) out.vertex_labels(v) = 0;
  return out;
}

}  // namespace loft

#endif  // LOFT_CURVES_FLOOD_LABELS_HPP
