#include "loft/core/simplex_mesh.hpp"

#include <catch2/catch.hpp>

#include "loft/core/mesh_traits.hpp"

namespace {
// A user mesh type adapted through mesh_traits, to prove the concept is enough on its own.
struct MyTets {
  std::vector<std::array<float, 3>> pts;
  std::vector<std::array<long, 4>> tets;
};
struct NotAMesh {};
}  // namespace

template <>
struct loft::mesh_traits<MyTets> {
  using Scalar = float;
  using Index = long;
  static constexpr int dimension = 3;
  static constexpr int simplex_dimension = 3;
  static int ambient_dimension(const MyTets&) { return 3; }
  static Index num_vertices(const MyTets& m) { return static_cast<Index>(m.pts.size()); }
  static Index num_simplices(const MyTets& m) { return static_cast<Index>(m.tets.size()); }
  static Index simplex_vertex(const MyTets& m, Index s, int k) {
    return m.tets[static_cast<size_t>(s)][static_cast<size_t>(k)];
  }
  static Scalar coordinate(const MyTets& m, Index v, int d) {
    return m.pts[static_cast<size_t>(v)][static_cast<size_t>(d)];
  }
};

TEST_CASE("SimplexMesh wraps Eigen matrices without copying", "[core]") {
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::MatrixXi T(1, 4);
  T << 0, 1, 2, 3;
  const loft::SimplexMesh<double, loft::Dynamic, 3> mesh(V, T);
  CHECK(mesh.vertices().data() == V.data());
  CHECK(mesh.simplices().data() == T.data());
  CHECK(mesh.num_vertices() == 4);
  CHECK(mesh.num_simplices() == 1);
  CHECK(mesh.ambient_dimension() == 3);

  Eigen::Matrix<double, Eigen::Dynamic, 3> V3 = V;
  Eigen::Matrix<int, Eigen::Dynamic, 4> T4 = T;
  const loft::SimplexMesh<double, 3, 3> fixed(V3, T4);
  CHECK(fixed.vertices().data() == V3.data());
  using Tr = loft::mesh_traits<loft::SimplexMesh<double, 3, 3>>;
  CHECK(Tr::simplex_vertex(fixed, 0, 2) == 2);
  CHECK(Tr::coordinate(fixed, 3, 2) == 1.0);
  CHECK(loft::vertex_position(fixed, 1).isApprox(Eigen::Vector3d(1, 0, 0)));
}

TEST_CASE("SimplexMesh rejects bad input with a clear error", "[core]") {
  Eigen::MatrixXd V(3, 2);
  V << 0, 0, 1, 0, 0, 1;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 3;
  using Mesh = loft::SimplexMesh<double, 2, 2>;
  CHECK_THROWS_AS(Mesh(V, F), loft::InvalidInput);
  CHECK_THROWS_WITH(Mesh(V, F), Catch::Contains("simplex 0") && Catch::Contains("vertex 3"));
  F(0, 2) = 2;
  CHECK_NOTHROW(Mesh(V, F));
  V(1, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(Mesh(V, F), Catch::Contains("vertex 1") && Catch::Contains("non-finite"));
  F(0, 0) = -1;
  V(1, 1) = 0;
  CHECK_THROWS_AS(Mesh(V, F), loft::InvalidInput);
}

TEST_CASE("mesh-traits concept detection", "[core]") {
  STATIC_REQUIRE(loft::is_mesh_v<loft::SimplexMesh<double, 3, 2>>);
  STATIC_REQUIRE(loft::is_mesh_v<MyTets>);
  STATIC_REQUIRE_FALSE(loft::is_mesh_v<NotAMesh>);
  MyTets m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2, 3}}};
  CHECK(loft::vertex_position(m, 3).isApprox(Eigen::Vector3f(0, 0, 1)));
}
