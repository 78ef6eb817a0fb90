/// \file
/// \brief `loft::marching_cubes`: a closed, manifold, outward-oriented triangle mesh of the zero
/// level set of a 3D implicit function, found by walking from seed points.
#ifndef LOFT_SURFACE_MARCHING_CUBES_HPP
#define LOFT_SURFACE_MARCHING_CUBES_HPP

#include <array>
#include <chrono>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"
#include "loft/surface/detail/lattice_walk.hpp"
#include "loft/surface/implicit_function.hpp"
#include "loft/surface/surface_params.hpp"
#include "loft/surface/triangle_mesh.hpp"

namespace loft {

namespace detail {
inline Eigen::Vector3d lattice_mid(const LatticePoint<3>& a, const LatticePoint<3>& b) {
  return Eigen::Vector3d(a[0] + b[0], a[1] + b[1], a[2] + b[2]) / 2;
}
}  // namespace detail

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
  const std::string where = "loft::marching_cubes";
  params.check();
  detail::check_seeds<3>(seeds, params, where);
  const auto t0 = std::chrono::steady_clock::now();
  SurfaceStats local;
  SurfaceStats& st = stats ? *stats : local;
  st = SurfaceStats{};

  const auto g = detail::make_grid<3, Scalar>(seeds, params, where);
  detail::LatticeSampler<3, Scalar, Function> S(f, g, params.threads);
  const std::vector<std::uint64_t> cells =
      detail::find_crossed_cells<3, Scalar>(S, g, seeds, params, st);

  static const auto tets = detail::freudenthal_simplices<3>();
  detail::EdgeVertices<3, Scalar> ev;
  std::vector<std::array<int, 3>> tris;
  tris.reserve(cells.size() * 4);
  for (const auto key : cells) {
    const auto c = detail::lattice_unkey<3>(key);
    for (const auto& tet : tets) {
      std::array<detail::LatticePoint<3>, 4> P;
      std::array<Scalar, 4> v;
      int in[4], out[4], ni = 0, no = 0;
      for (int k = 0; k < 4; ++k) {
        P[static_cast<std::size_t>(k)] = detail::corner<3>(c, tet[static_cast<std::size_t>(k)]);
        v[static_cast<std::size_t>(k)] = S.value(P[static_cast<std::size_t>(k)]);
        if (v[static_cast<std::size_t>(k)] < 0)
          in[ni++] = k;
        else
          out[no++] = k;
      }
      if (ni == 0 || no == 0) continue;
      auto vid = [&](int a, int b) {
        return ev.get(P[static_cast<std::size_t>(a)], P[static_cast<std::size_t>(b)],
                      v[static_cast<std::size_t>(a)], v[static_cast<std::size_t>(b)]);
      };
      auto mid = [&](int a, int b) {
        return detail::lattice_mid(P[static_cast<std::size_t>(a)], P[static_cast<std::size_t>(b)]);
      };
      Eigen::Vector3d dir = Eigen::Vector3d::Zero();  // from inside towards outside
      for (int k = 0; k < no; ++k) dir += mid(out[k], out[k]) / no;
      for (int k = 0; k < ni; ++k) dir -= mid(in[k], in[k]) / ni;
      // Emits triangle (e0, e1, e2) given as tet-vertex pairs, oriented along dir.
      auto emit = [&](std::array<std::array<int, 2>, 3> e) {
        const Eigen::Vector3d m0 = mid(e[0][0], e[0][1]), m1 = mid(e[1][0], e[1][1]),
                              m2 = mid(e[2][0], e[2][1]);
        if ((m1 - m0).cross(m2 - m0).dot(dir) < 0) std::swap(e[1], e[2]);
        tris.push_back({vid(e[0][0], e[0][1]), vid(e[1][0], e[1][1]), vid(e[2][0], e[2][1])});
      };
      if (ni == 1 || no == 1) {
        const int s = ni == 1 ? in[0] : out[0];
        int o[3], n = 0;
        for (int k = 0; k < 4; ++k)
          if (k != s) o[n++] = k;
        emit({{{s, o[0]}, {s, o[1]}, {s, o[2]}}});
      } else {
        // Quad q0=(i0,o0), q1=(i0,o1), q2=(i1,o1), q3=(i1,o0); split along its shorter diagonal.
        const std::array<std::array<int, 2>, 4> q = {
            {{in[0], out[0]}, {in[0], out[1]}, {in[1], out[1]}, {in[1], out[0]}}};
        auto lin = [&](const std::array<int, 2>& e) {
          const Scalar fa = v[static_cast<std::size_t>(e[0])],
                       fb = v[static_cast<std::size_t>(e[1])];
          const double t = static_cast<double>(fa / (fa - fb));
          const auto& a = P[static_cast<std::size_t>(e[0])];
          const auto& b = P[static_cast<std::size_t>(e[1])];
          return Eigen::Vector3d(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]),
                                 a[2] + t * (b[2] - a[2]));
        };
        if ((lin(q[0]) - lin(q[2])).squaredNorm() <= (lin(q[1]) - lin(q[3])).squaredNorm()) {
          emit({q[0], q[1], q[2]});
          emit({q[0], q[2], q[3]});
        } else {
          emit({q[0], q[1], q[3]});
          emit({q[1], q[2], q[3]});
        }
      }
    }
  }
  st.cells = cells.size();
  st.layers = S.batches();
  st.grid_evaluations = S.evaluations();
  st.evaluations = S.evaluations();
  TriangleMesh<Scalar> mesh;
  mesh.vertices =
      ev.positions(g, f, params.refine_iterations, params.threads, params.progress, st.evaluations);
  mesh.faces.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k)
      mesh.faces(static_cast<Eigen::Index>(t), k) = tris[t][static_cast<std::size_t>(k)];
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return mesh;
}

}  // namespace loft

#endif  // LOFT_SURFACE_MARCHING_CUBES_HPP
