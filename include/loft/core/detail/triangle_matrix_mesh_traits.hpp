/// \file
/// \brief `loft::detail::triangle_matrix_mesh_traits`: the `mesh_traits` body shared by the
/// owning triangle meshes that store a `vertices` matrix (`#V × Dim` coordinates) and a
/// `triangles` matrix (`#F × 3` vertex indices): `loft::PlanarTriangulation` and
/// `loft::PlaneMesh`. Not public API.
#ifndef LOFT_CORE_DETAIL_TRIANGLE_MATRIX_MESH_TRAITS_HPP
#define LOFT_CORE_DETAIL_TRIANGLE_MATRIX_MESH_TRAITS_HPP

namespace loft {
namespace detail {

/// Base of `mesh_traits<Mesh>` for a mesh type with the data members `vertices` (an Eigen
/// matrix of `#V` rows, one column per coordinate, a fixed number of columns) and `triangles`
/// (an `int` Eigen matrix of `#F × 3` vertex indices). A specialisation derives from it:
/// `struct mesh_traits<M<S>> : detail::triangle_matrix_mesh_traits<M<S>, S> {};`. Nothing is
/// checked: the algorithm that made the mesh is trusted to give finite coordinates and in-range
/// indices (wrap a user's matrices in a `SimplexMesh` to have them checked).
template <class Mesh_, class Scalar_>
struct triangle_matrix_mesh_traits {
  using Mesh = Mesh_;      ///< the modelled type
  using Scalar = Scalar_;  ///< coordinate type
  using Index = int;       ///< index type
  /// Ambient dimension: the number of columns of `vertices`.
  static constexpr int dimension = decltype(Mesh::vertices)::ColsAtCompileTime;
  static constexpr int simplex_dimension = 2;  ///< triangles
  static_assert(dimension > 0, "vertices needs a fixed number of columns");
  /// Always `dimension`.
  static int ambient_dimension(const Mesh&) noexcept { return dimension; }
  /// `#V`.
  static Index num_vertices(const Mesh& m) noexcept {
    return static_cast<Index>(m.vertices.rows());
  }
  /// `#F`.
  static Index num_simplices(const Mesh& m) noexcept {
    return static_cast<Index>(m.triangles.rows());
  }
  /// Vertex `k` (0..2) of triangle `s`.
  static Index simplex_vertex(const Mesh& m, Index s, int k) noexcept { return m.triangles(s, k); }
  /// Coordinate `d` (0 .. `dimension` − 1) of vertex `v`.
  static Scalar coordinate(const Mesh& m, Index v, int d) noexcept { return m.vertices(v, d); }
};

}  // namespace detail
}  // namespace loft

#endif  // LOFT_CORE_DETAIL_TRIANGLE_MATRIX_MESH_TRAITS_HPP
