/// \file
/// \brief `loft::PlanarTriangulation`, the result of the plane triangulator policy used by
/// `loft::discretize_planes` (dissertation 3.3.1, "Discretization").
///
/// **Triangulator concept.** A triangulator is any copyable type `T` with
/// ```
/// loft::PlanarTriangulation<Scalar> T::operator()(
///     const Eigen::Matrix<Scalar, Eigen::Dynamic, 2>& points,     // #P × 2
///     const Eigen::Matrix<int, Eigen::Dynamic, 2>& segments,      // #S × 2 indices into points
///     Scalar max_area) const;
/// ```
/// that returns a conforming triangulation of the convex hull of `points` in which every
/// segment is a union of triangle edges. Models: `loft::NativeTriangulator`
/// (`loft/repair/native_triangulation.hpp`, MIT, the default), `loft::CgalTriangulator`
/// (`loft/adapters/cgal_triangulation.hpp`, constrained Delaunay + Delaunay refinement).
#ifndef LOFT_REPAIR_PLANAR_TRIANGULATION_HPP
#define LOFT_REPAIR_PLANAR_TRIANGULATION_HPP

#include <vector>

#include <Eigen/Core>

#include "loft/core/mesh_traits.hpp"

namespace loft {

/// A triangulation of a planar domain returned by a triangulator.
template <class Scalar = double>
struct PlanarTriangulation {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 2> vertices;  ///< `#V × 2` positions
  Eigen::Matrix<int, Eigen::Dynamic, 3> triangles;    ///< `#F × 3` counter-clockwise triangles
  /// `#P`: the vertex of each input point (several input points at one position share one).
  std::vector<int> input_vertex;
  /// `#C × 2`: the triangle edges that lie on input segments.
  Eigen::Matrix<int, Eigen::Dynamic, 2> constrained_edges;
};

/// `mesh_traits` for `PlanarTriangulation`: a triangulation can be passed to any algorithm that
/// takes a mesh (for example `loft::SimplicialComplex`, `loft::flood_labels`), without wrapping
/// it in a `SimplexMesh`. Unlike `SimplexMesh`, nothing is checked: a triangulator's result is
/// trusted to have finite coordinates and in-range indices.
template <class Scalar_>
struct mesh_traits<PlanarTriangulation<Scalar_>> {
  using Mesh = PlanarTriangulation<Scalar_>;   ///< the modelled type
  using Scalar = Scalar_;                      ///< coordinate type
  using Index = int;                           ///< index type
  static constexpr int dimension = 2;          ///< ambient dimension
  static constexpr int simplex_dimension = 2;  ///< triangles
  /// Always 2.
  static int ambient_dimension(const Mesh&) noexcept { return 2; }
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
  /// Coordinate `d` (0 or 1) of vertex `v`.
  static Scalar coordinate(const Mesh& m, Index v, int d) noexcept { return m.vertices(v, d); }
};

}  // namespace loft

#endif  // LOFT_REPAIR_PLANAR_TRIANGULATION_HPP
