#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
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
