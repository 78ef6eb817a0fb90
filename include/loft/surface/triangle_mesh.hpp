/// \file
/// \brief `loft::TriangleMesh`: the mesh that marching cubes returns.
#ifndef LOFT_SURFACE_TRIANGLE_MESH_HPP
#define LOFT_SURFACE_TRIANGLE_MESH_HPP

#include <Eigen/Core>

#include "loft/core/mesh_traits.hpp"

namespace loft {

/// A triangle mesh in 3D: `#V × 3` positions and `#F × 3` 0-based vertex indices, each triangle
/// counter-clockwise seen from outside (its normal \f$(v_1-v_0)\times(v_2-v_0)\f$ points towards
/// increasing \f$f\f$). Plain value type.
template <class Scalar = double>
struct TriangleMesh {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> vertices;  ///< `#V × 3` positions
  Eigen::Matrix<int, Eigen::Dynamic, 3> faces;        ///< `#F × 3` vertex indices
};

/// `mesh_traits` for `TriangleMesh`: a mesh from marching cubes can be passed to any algorithm
/// that takes a mesh, without wrapping it in a `SimplexMesh`.
template <class Scalar_>
struct mesh_traits<TriangleMesh<Scalar_>> {
  using Mesh = TriangleMesh<Scalar_>;          ///< the modelled type
  using Scalar = Scalar_;                      ///< coordinate type
  using Index = int;                           ///< index type
  static constexpr int dimension = 3;          ///< ambient dimension
  static constexpr int simplex_dimension = 2;  ///< triangles
  /// Always 3.
  static int ambient_dimension(const Mesh&) noexcept { return 3; }
  /// `#V`.
  static Index num_vertices(const Mesh& m) noexcept {
    return static_cast<Index>(m.vertices.rows());
  }
  /// `#F`.
  static Index num_simplices(const Mesh& m) noexcept { return static_cast<Index>(m.faces.rows()); }
  /// Vertex `k` (0..2) of triangle `s`.
  static Index simplex_vertex(const Mesh& m, Index s, int k) noexcept { return m.faces(s, k); }
  /// Coordinate `d` of vertex `v`.
  static Scalar coordinate(const Mesh& m, Index v, int d) noexcept { return m.vertices(v, d); }
};

}  // namespace loft

#endif  // LOFT_SURFACE_TRIANGLE_MESH_HPP
