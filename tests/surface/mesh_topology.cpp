#include "loft/surface/mesh_topology.hpp"
#include "loft/surface/triangle_mesh.hpp"

#include <catch2/catch.hpp>

TEST_CASE("mesh topology: tetrahedron, open triangle, bow tie, flipped face", "[surface]") {
  Eigen::MatrixXi F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  auto T = loft::mesh_topology(4, F);
  CHECK(T.closed);
  CHECK(T.manifold);
  CHECK(T.oriented);
  CHECK(T.components == 1);
  CHECK(T.edges == 6);
  CHECK(T.genus == std::vector<int>{0});
  // One triangle: a disk, genus 0 with one boundary loop.
  Eigen::MatrixXi one(1, 3);
  one << 0, 1, 2;
  T = loft::mesh_topology(3, one);
  CHECK_FALSE(T.closed);
  CHECK(T.boundary_loops == std::vector<int>{1});
  CHECK(T.genus == std::vector<int>{0});
  // Two triangles sharing only a vertex: not vertex-manifold.
  Eigen::MatrixXi bow(2, 3);
  bow << 0, 1, 2, 0, 3, 4;
  T = loft::mesh_topology(5, bow);
  CHECK(T.nonmanifold_vertices == 1);
  CHECK_FALSE(T.manifold);
  // A flipped face breaks the orientation.
  Eigen::MatrixXi flip = F;
  std::swap(flip(3, 1), flip(3, 2));
  T = loft::mesh_topology(4, flip);
  CHECK_FALSE(T.oriented);
  CHECK(T.misoriented_edges == 3);
  // Three faces on an edge.
  Eigen::MatrixXi fin(3, 3);
  fin << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  CHECK(loft::mesh_topology(5, fin).nonmanifold_edges == 1);
  CHECK_THROWS_AS(loft::mesh_topology(3, F), loft::InvalidInput);
}

TEST_CASE("mesh topology: genus per component, not from a global Euler number", "[surface]") {
  // A triangulated torus (4 x 4 grid with wrap-around) plus a disjoint tetrahedron.
  const int n = 4;
  std::vector<std::array<int, 3>> tris;
  auto id = [&](int i, int j) { return ((i + n) % n) * n + (j + n) % n; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  const int o = n * n;
  for (const auto& t : std::vector<std::array<int, 3>>{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}})
    tris.push_back({o + t[0], o + t[1], o + t[2]});
  Eigen::MatrixXi F(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k)
      F(static_cast<Eigen::Index>(t), k) = tris[t][static_cast<std::size_t>(k)];
  const auto T = loft::mesh_topology(o + 4, F);
  REQUIRE(T.components == 2);
  CHECK(T.genus == std::vector<int>{1, 0});
  CHECK(T.euler == std::vector<int>{0, 2});
  CHECK(T.closed);
  CHECK(T.manifold);
  CHECK(T.oriented);
}

TEST_CASE("TriangleMesh models mesh_traits", "[surface]") {
  static_assert(loft::is_mesh_v<loft::TriangleMesh<double>>);
  static_assert(loft::is_mesh_v<loft::TriangleMesh<float>>);
  loft::TriangleMesh<double> tet;
  tet.vertices.resize(4, 3);
  tet.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  tet.faces.resize(4, 3);
  tet.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  using T = loft::mesh_traits<loft::TriangleMesh<double>>;
  CHECK(T::dimension == 3);
  CHECK(T::simplex_dimension == 2);
  CHECK(T::num_vertices(tet) == 4);
  CHECK(T::num_simplices(tet) == 4);
  CHECK(T::simplex_vertex(tet, 3, 1) == 2);
  CHECK(T::coordinate(tet, 3, 2) == 1.0);
  CHECK(loft::vertex_position(tet, 1) == Eigen::Vector3d(1, 0, 0));
}
