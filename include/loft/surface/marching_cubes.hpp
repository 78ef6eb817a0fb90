/// \file
/// \brief `loft::marching_cubes`: a closed, manifold, outward-oriented triangle mesh of the zero
/// level set of a 3D implicit function, found by walking from seed points.
#ifndef LOFT_SURFACE_MARCHING_CUBES_HPP
#define LOFT_SURFACE_MARCHING_CUBES_HPP

#include <array>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"
#include "loft/surface/detail/marching_grid.hpp"
#include "loft/surface/implicit_function.hpp"
#include "loft/surface/surface_params.hpp"
#include "loft/surface/triangle_mesh.hpp"

namespace loft {

/// Triangulates the zero level set \f$f = 0\f$ of a 3D implicit function.
///
/// The grid has `params.resolution` cubic cells along the longest side of the padded bounding
/// box of `seeds` (or of `params.box_min/box_max`). Each cube is split into the six Freudenthal
/// tetrahedra around its main diagonal and each tetrahedron is polygonised (marching
/// tetrahedra inside marching cubes): the split is the same on both sides of every face, so the
/// case ambiguity of classic marching cubes cannot occur and the mesh is watertight by
/// construction. In `SurfaceMode::FollowSeeds` (default) only the cubes the surface crosses are
/// visited, by a breadth-first walk from the cubes holding the seeds, each layer of the walk
/// being one batched call of `f.evaluate` on `params.threads` threads; the cost grows with the
/// surface area. `SurfaceMode::FullGrid` scans the whole box.
///
/// Guarantees: one vertex per crossed grid edge (no duplicates), each on its edge at parameter
/// \f$t \in [10^{-4}, 1-10^{-4}]\f$ (so no two vertices coincide and no triangle is degenerate),
/// moved towards the zero set by `params.refine_iterations` Illinois steps; every edge is shared
/// by exactly two triangles unless the walk hit its limit or the surface leaves a `FullGrid` box
/// (`stats->hit_limit`, or open boundary in `loft::mesh_topology`); triangles are oriented
/// counter-clockwise seen from the side where \f$f > 0\f$ (outward normals for the loft sign
/// convention: f < 0 inside). Components that do not pass within `params.seed_search_radius`
/// cells of a seed are not found in `FollowSeeds` mode.
///
/// The surfacing stage of VIPSS (dissertation ch. 4: the zero level set of eq. 4.5's Hermite
/// interpolant).
///
/// \tparam Function a model of the implicit-function concept (loft/surface/implicit_function.hpp)
/// \param f the function; `evaluate` may be called concurrently
/// \param seeds `#S × 3` points near the surface (the input points for VIPSS); may be empty in
///   `FullGrid` mode with an explicit box
/// \param params grid, mode, refinement, threads and progress
/// \param stats optional counters (evaluations, cells, layers, ...)
/// \return the mesh, `#V × 3` vertices and `#F × 3` triangles
/// \throws loft::InvalidInput for bad parameters, seeds that are not `#S × 3` or not finite
/// \throws loft::NumericalError if `f` returns NaN or Inf
/// \throws loft::Cancelled if the progress callback asks to stop
template <class Function, class DerivedS>
TriangleMesh<typename DerivedS::Scalar> marching_cubes(
    const Function& f, const Eigen::MatrixBase<DerivedS>& seeds,
    const SurfaceParams<typename DerivedS::Scalar>& params = {}, SurfaceStats* stats = nullptr) {
  using Scalar = typename DerivedS::Scalar;
  static_assert(is_implicit_function_v<Function, Scalar, 3>,
                "loft::marching_cubes: Function must provide evaluate(const Eigen::Ref<const "
                "Eigen::Matrix<Scalar, Eigen::Dynamic, 3>>&, Eigen::Ref<Eigen::Matrix<Scalar, "
                "Eigen::Dynamic, 1>>) const (see loft/surface/implicit_function.hpp)");
  std::vector<std::array<int, 3>> tris;
  // Marching tetrahedra: one triangle, or a quad split along its shorter diagonal, per crossed
  // tetrahedron, oriented counter-clockwise seen from the outside (along s.dir).
  const auto emit = [&](const detail::CrossedSimplex<3, Scalar>& s, const auto& vid) {
    // Emits triangle (e0, e1, e2) given as tet-vertex pairs, oriented along dir.
    auto tri = [&](std::array<std::array<int, 2>, 3> e) {
      const Eigen::Vector3d m0 = s.mid(e[0][0], e[0][1]), m1 = s.mid(e[1][0], e[1][1]),
                            m2 = s.mid(e[2][0], e[2][1]);
      if ((m1 - m0).cross(m2 - m0).dot(s.dir) < 0) std::swap(e[1], e[2]);
      tris.push_back({vid(e[0][0], e[0][1]), vid(e[1][0], e[1][1]), vid(e[2][0], e[2][1])});
    };
    if (s.ni == 1 || s.no == 1) {
      const int a = s.ni == 1 ? s.in[0] : s.out[0];
      int o[3], n = 0;
      for (int k = 0; k < 4; ++k)
        if (k != a) o[n++] = k;
      tri({{{a, o[0]}, {a, o[1]}, {a, o[2]}}});
      return;
    }
    // Quad q0=(i0,o0), q1=(i0,o1), q2=(i1,o1), q3=(i1,o0); split along its shorter diagonal.
    const std::array<std::array<int, 2>, 4> q = {
        {{s.in[0], s.out[0]}, {s.in[0], s.out[1]}, {s.in[1], s.out[1]}, {s.in[1], s.out[0]}}};
    auto lin = [&](const std::array<int, 2>& e) {
      const Scalar fa = s.v[static_cast<std::size_t>(e[0])],
                   fb = s.v[static_cast<std::size_t>(e[1])];
      const double t = static_cast<double>(fa / (fa - fb));
      const auto& a = s.P[static_cast<std::size_t>(e[0])];
      const auto& b = s.P[static_cast<std::size_t>(e[1])];
      return Eigen::Vector3d(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]),
                             a[2] + t * (b[2] - a[2]));
    };
    if ((lin(q[0]) - lin(q[2])).squaredNorm() <= (lin(q[1]) - lin(q[3])).squaredNorm()) {
      tri({q[0], q[1], q[2]});
      tri({q[0], q[2], q[3]});
    } else {
      tri({q[0], q[1], q[3]});
      tri({q[1], q[2], q[3]});
    }
  };
  const auto finish = [&](Eigen::Matrix<Scalar, Eigen::Dynamic, 3>&& vertices, std::size_t) {
    TriangleMesh<Scalar> mesh;
    mesh.vertices = std::move(vertices);
    mesh.faces.resize(static_cast<Eigen::Index>(tris.size()), 3);
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k)
        mesh.faces(static_cast<Eigen::Index>(t), k) = tris[t][static_cast<std::size_t>(k)];
    return mesh;
  };
  return detail::march_grid<3>(f, seeds, params, stats, "loft::marching_cubes", emit, finish);
}

}  // namespace loft

#endif  // LOFT_SURFACE_MARCHING_CUBES_HPP
