/// \file
/// \brief OpenMesh adapter: loft meshes as OpenMesh `TriMesh`es and OpenMesh triangle meshes
/// accepted through `loft::mesh_traits`. Needs the CMake target `loft::openmesh`.
#ifndef LOFT_ADAPTERS_OPENMESH_HPP
#define LOFT_ADAPTERS_OPENMESH_HPP

#include <string>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/surface/triangle_mesh.hpp"

namespace loft {

/// OpenMesh traits with double-precision points and normals (OpenMesh's default is float).
struct OpenMeshDoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;   ///< double positions
  typedef OpenMesh::Vec3d Normal;  ///< double normals
};

/// The OpenMesh triangle mesh type loft converts to: array kernel, double precision.
using OpenMeshTriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshDoubleTraits>;

/// Copies `#V × 3` vertices and `#F × 3` triangles into an OpenMesh triangle mesh; vertex `i`
/// and face `t` keep their indices.
/// \tparam OMesh an OpenMesh `TriMesh_ArrayKernelT<Traits>` (default `OpenMeshTriMesh`)
/// \param V `#V × 3` positions \param F `#F × 3` 0-based triangles
/// \throws loft::InvalidInput for wrong shapes, out-of-range indices, or a face OpenMesh rejects
///   as complex (non-manifold); the message names the face
template <class OMesh = OpenMeshTriMesh, class DerivedV, class DerivedF>
OMesh to_openmesh(const Eigen::MatrixBase<DerivedV>& V, const Eigen::MatrixBase<DerivedF>& F) {
  const std::string where = "loft::to_openmesh";
  if (V.cols() != 3) throw InvalidInput(where, "vertices must be #V x 3");
  if (F.rows() > 0 && F.cols() != 3) throw InvalidInput(where, "faces must be #F x 3");
  OMesh m;
  std::vector<typename OMesh::VertexHandle> vh(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    vh[static_cast<std::size_t>(i)] = m.add_vertex(typename OMesh::Point(
        static_cast<double>(V(i, 0)), static_cast<double>(V(i, 1)), static_cast<double>(V(i, 2))));
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int k = 0; k < 3; ++k)
      if (F(t, k) < 0 || F(t, k) >= V.rows())
        throw InvalidInput(where, "face " + std::to_string(t) + " has an out-of-range index");
    const auto fh =
        m.add_face(vh[static_cast<std::size_t>(F(t, 0))], vh[static_cast<std::size_t>(F(t, 1))],
                   vh[static_cast<std::size_t>(F(t, 2))]);
    if (!fh.is_valid())
      throw InvalidInput(where, "OpenMesh rejected face " + std::to_string(t) +
                                    " (non-manifold or inconsistently oriented)");
  }
  return m;
}

/// Copies a `loft::TriangleMesh` (marching cubes output) into an OpenMesh triangle mesh.
/// \throws loft::InvalidInput as the matrix overload
template <class OMesh = OpenMeshTriMesh, class Scalar>
OMesh to_openmesh(const TriangleMesh<Scalar>& mesh) {
  return to_openmesh<OMesh>(mesh.vertices, mesh.faces);
}

/// Copies an OpenMesh triangle mesh into a `loft::TriangleMesh<double>` (vertex and face
/// indices preserved; deleted elements must have been garbage-collected).
template <class OMesh>
TriangleMesh<double> from_openmesh(const OMesh& m) {
  TriangleMesh<double> out;
  out.vertices.resize(static_cast<Eigen::Index>(m.n_vertices()), 3);
  for (const auto vh : m.vertices()) {
    const auto p = m.point(vh);
    for (int d = 0; d < 3; ++d) out.vertices(vh.idx(), d) = static_cast<double>(p[d]);
  }
  out.faces.resize(static_cast<Eigen::Index>(m.n_faces()), 3);
  for (const auto fh : m.faces()) {
    int k = 0;
    for (const auto vh : m.fv_range(fh))
      if (k < 3) out.faces(fh.idx(), k++) = vh.idx();
  }
  return out;
}

/// `mesh_traits` for OpenMesh triangle meshes (`TriMesh_ArrayKernelT<Traits>`): `dimension` 3,
/// `simplex_dimension` 2, `Index` int, `Scalar` the point's value type. Face vertices are read in
/// OpenMesh's circulation order (counter-clockwise).
template <class Traits>
struct mesh_traits<OpenMesh::TriMesh_ArrayKernelT<Traits>> {
  using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;  ///< the modelled type
  using Scalar = typename Mesh::Point::value_type;      ///< coordinate type
  using Index = int;                                    ///< index type
  static constexpr int dimension = 3;                   ///< ambient dimension
  static constexpr int simplex_dimension = 2;           ///< triangles
  /// Always 3.
  static int ambient_dimension(const Mesh&) noexcept { return 3; }
  /// `#V`.
  static Index num_vertices(const Mesh& m) noexcept { return static_cast<Index>(m.n_vertices()); }
  /// `#F`, the number of triangles.
  static Index num_simplices(const Mesh& m) noexcept { return static_cast<Index>(m.n_faces()); }
  /// Vertex `k` (0..2) of face `s`, in the face's circulation order.
  static Index simplex_vertex(const Mesh& m, Index s, int k) {
    auto it = m.cfv_iter(m.face_handle(static_cast<unsigned>(s)));
    for (int i = 0; i < k; ++i) ++it;
    return it->idx();
  }
  /// Coordinate `d` of vertex `v`.
  static Scalar coordinate(const Mesh& m, Index v, int d) {
    return m.point(m.vertex_handle(static_cast<unsigned>(v)))[d];
  }
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_OPENMESH_HPP
