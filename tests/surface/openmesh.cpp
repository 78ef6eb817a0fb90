#include "loft/adapters/openmesh.hpp"

#include <catch2/catch.hpp>

#include "loft/core/mesh_traits.hpp"
#include "loft/surface/marching_cubes.hpp"
#include "loft/surface/mesh_topology.hpp"
#include "loft/surface/pointwise_function.hpp"

TEST_CASE("openmesh: marching cubes surface round trips through OpenMesh", "[adapters]") {
  const auto f = loft::make_pointwise_function<3, double>(
      [](const Eigen::Vector3d& x) { return x.norm() - 1; });
  Eigen::MatrixXd s(1, 3);
  s << 1, 0, 0;
  loft::SurfaceParams<double> p;
  p.resolution = 12;
  p.box_min = Eigen::Vector3d::Constant(-1.2);
  p.box_max = Eigen::Vector3d::Constant(1.2);
  const auto mesh = loft::marching_cubes(f, s, p);
  const loft::OpenMeshTriMesh om = loft::to_openmesh(mesh);
  REQUIRE(om.n_vertices() == static_cast<std::size_t>(mesh.vertices.rows()));
  REQUIRE(om.n_faces() == static_cast<std::size_t>(mesh.faces.rows()));
  // Closed and manifold for OpenMesh too: no boundary vertex; Euler characteristic 2.
  for (const auto vh : om.vertices()) CHECK_FALSE(om.is_boundary(vh));
  CHECK(static_cast<long>(om.n_vertices()) - static_cast<long>(om.n_edges()) +
            static_cast<long>(om.n_faces()) ==
        2);
  const auto back = loft::from_openmesh(om);
  CHECK(back.vertices == mesh.vertices);
  // Face vertex order may rotate but the cyclic order (orientation) is kept.
  for (Eigen::Index t = 0; t < mesh.faces.rows(); ++t) {
    bool same = false;
    for (int r = 0; r < 3; ++r)
      same = same || (back.faces(t, 0) == mesh.faces(t, r) &&
                      back.faces(t, 1) == mesh.faces(t, (r + 1) % 3) &&
                      back.faces(t, 2) == mesh.faces(t, (r + 2) % 3));
    CHECK(same);
  }
}

TEST_CASE("openmesh: meshes are accepted through mesh_traits", "[adapters]") {
  using OM = loft::OpenMeshTriMesh;
  static_assert(loft::is_mesh_v<OM>, "OpenMesh TriMesh must model the mesh-traits concept");
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::MatrixXi F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  const OM om = loft::to_openmesh(V, F);
  using T = loft::mesh_traits<OM>;
  CHECK(T::num_vertices(om) == 4);
  CHECK(T::num_simplices(om) == 4);
  CHECK(T::coordinate(om, 3, 2) == 1.0);
  CHECK(loft::vertex_position(om, 1) == Eigen::Vector3d(1, 0, 0));
  Eigen::MatrixXi G(4, 3);
  for (int s = 0; s < 4; ++s)
    for (int k = 0; k < 3; ++k) G(s, k) = T::simplex_vertex(om, s, k);
  CHECK(loft::mesh_topology(4, G).closed);
  CHECK(loft::mesh_topology(4, G).oriented);
  Eigen::MatrixXi bad = F;
  bad(1, 2) = 7;
  CHECK_THROWS_AS(loft::to_openmesh(V, bad), loft::InvalidInput);
}
