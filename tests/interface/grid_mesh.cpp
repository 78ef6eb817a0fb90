#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/topology/simplicial_complex.hpp"

TEST_CASE("grid meshes: counts, orientation, volume and conformity", "[interface]") {
  SECTION("2D") {
    auto g = loft::grid_triangulation<double>(3, 2, Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 1));
    CHECK(g.V.rows() == 12);
    CHECK(g.S.rows() == 12);
    double area = 0;
    for (int t = 0; t < g.S.rows(); ++t) {
      const Eigen::Vector2d a = g.V.row(g.S(t, 1)) - g.V.row(g.S(t, 0));
      const Eigen::Vector2d b = g.V.row(g.S(t, 2)) - g.V.row(g.S(t, 0));
      const double A = 0.5 * (a.x() * b.y() - a.y() * b.x());
      CHECK(A > 0);
      area += A;
    }
    CHECK(area == Approx(3.0));
    loft::SimplexMesh<double, 2, 2> m(g.V, g.S);
    loft::SimplicialComplex cx(m);
    // Euler characteristic of a disk: V - E + F = 1.
    CHECK(cx.num_vertices() - cx.num_edges() + cx.num_simplices() == 1);
  }
  SECTION("3D Kuhn") {
    auto g = loft::grid_tetrahedralization<double>(2, 3, 2, Eigen::Vector3d(0, 0, 0),
                                                   Eigen::Vector3d(1, 1, 1));
    CHECK(g.S.rows() == 6 * 12);
    double vol = 0;
    for (int t = 0; t < g.S.rows(); ++t) {
      Eigen::Matrix3d E;
      for (int k = 0; k < 3; ++k)
        E.col(k) = (g.V.row(g.S(t, k + 1)) - g.V.row(g.S(t, 0))).transpose();
      const double v = E.determinant() / 6;
      CHECK(v > 0);
      vol += v;
    }
    CHECK(vol == Approx(1.0));
    loft::SimplexMesh<double, 3, 3> m(g.V, g.S);
    loft::SimplicialComplex cx(m);
    // Conforming: every face is in 1 or 2 tets, and chi(ball) = V - E + F - T = 1.
    for (int f = 0; f < cx.num_faces(); ++f) CHECK(cx.face_simplex_count(f) <= 2);
    CHECK(cx.num_vertices() - cx.num_edges() + cx.num_faces() - cx.num_simplices() == 1);
    CHECK_THROWS_AS(loft::grid_tetrahedralization<double>(0, 1, 1, Eigen::Vector3d(0, 0, 0),
                                                          Eigen::Vector3d(1, 1, 1)),
                    loft::InvalidInput);
  }
}

TEST_CASE("grid meshes model mesh_traits: the same complex and interface as through SimplexMesh",
          "[interface]") {
  auto g = loft::grid_tetrahedralization<double>(3, 2, 2, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  static_assert(loft::is_mesh_v<loft::GridMesh<double, 3>>);
  static_assert(loft::is_mesh_v<loft::GridMesh<double, 2>>);
  using T = loft::mesh_traits<loft::GridMesh<double, 3>>;
  REQUIRE(T::num_vertices(g) == g.V.rows());
  REQUIRE(T::num_simplices(g) == g.S.rows());
  for (int s = 0; s < g.S.rows(); ++s)
    for (int k = 0; k < 4; ++k) CHECK(T::simplex_vertex(g, s, k) == g.S(s, k));
  for (int v = 0; v < g.V.rows(); ++v) CHECK(loft::vertex_position(g, v) == g.V.row(v).transpose());
  const loft::SimplexMesh<double, 3, 3> m(g.V, g.S);
  const loft::SimplicialComplex direct(g), wrapped(m);
  CHECK(direct.num_edges() == wrapped.num_edges());
  CHECK(direct.num_faces() == wrapped.num_faces());
  // The same labelling gives the same interface set whichever way the mesh is passed.
  Eigen::MatrixXd F(g.V.rows(), 2);
  for (int v = 0; v < g.V.rows(); ++v) F.row(v) << 0.6 - g.V.row(v).norm(), 0.0;
  const auto a = loft::pl_interface(g, F, Eigen::Vector2d::Zero());
  const auto b = loft::pl_interface(m, F, Eigen::Vector2d::Zero());
  REQUIRE(a.cells.rows() > 0);
  CHECK(a.cells == b.cells);
  CHECK(a.vertices == b.vertices);
}
