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

#include "loft/core/detail/triangle_matrix_mesh_traits.hpp"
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
/// it in a `SimplexMesh`: `vertices` give the coordinates (dimension 2), `triangles` the
/// simplices. Unlike `SimplexMesh`, nothing is checked: a triangulator's result is trusted to
/// have finite coordinates and in-range indices.
template <class Scalar_>
struct mesh_traits<PlanarTriangulation<Scalar_>>
    : detail::triangle_matrix_mesh_traits<PlanarTriangulation<Scalar_>, Scalar_> {};

}  // namespace loft

#endif  // LOFT_REPAIR_PLANAR_TRIANGULATION_HPP
