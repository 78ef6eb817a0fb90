// The owning mesh types of the repair (PlanarTriangulation, PlaneMesh) model mesh_traits, and
// the interface functions give the same result with a complex built once and passed in.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "loft/core/simplex_mesh.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/generators/grid_mesh.hpp"
#include "loft/interface/dual_interface.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/repair/discretize_planes.hpp"
#include "loft/repair/planar_triangulation.hpp"

namespace {

// A 4 x 3 grid of [0, 2] x [0, 1] as a plane mesh of the plane z = 1 (frame axes x, y).
loft::PlaneMesh<double> grid_plane_mesh() {
  const auto g =
      loft::grid_triangulation<double>(4, 3, Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 1));
  loft::PlaneMesh<double> pm;
  pm.origin = Eigen::Vector3d(0, 0, 1);
  pm.axis_u = Eigen::Vector3d::UnitX();
  pm.axis_v = Eigen::Vector3d::UnitY();
  pm.normal = Eigen::Vector3d::UnitZ();
  pm.vertices = g.V;
  pm.triangles = g.S;
  pm.shared.assign(std::size_t(g.V.rows()), -1);
  return pm;
}

// Two labels: inside / outside the circle of radius r around (1, 0.5), offset by c.
Eigen::MatrixXd circle_function(const Eigen::MatrixXd& V, double r) {
  Eigen::MatrixXd F(V.rows(), 2);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    F.row(v) << r - (V.row(v) - Eigen::RowVector2d(1, 0.5)).norm(), 0.0;
  return F;
}

// CHECKs that `a` and `b` agree in each of the `members` (pointers to members of A).
template <class A, class... M>
void check_same_members(const A& a, const A& b, M... members) {
  const auto same = [&](auto m) { CHECK(a.*m == b.*m); };
  (same(members), ...);
}

template <class A>
void check_same_pl(const A& a, const A& b) {
  check_same_members(a, b, &A::vertices, &A::cells, &A::cell_labels, &A::vertex_labels);
  REQUIRE(a.primal.size() == b.primal.size());
  for (std::size_t q = 0; q < a.primal.size(); ++q) {
    CHECK(a.primal[q].dimension == b.primal[q].dimension);
    CHECK(a.primal[q].vertices == b.primal[q].vertices);
    CHECK(a.primal[q].simplex == b.primal[q].simplex);
  }
}

template <class A>
void check_same_dual(const A& a, const A& b) {
  check_same_members(a, b, &A::vertices, &A::polygon_offsets, &A::polygon_vertices,
                     &A::polygon_edges, &A::polygon_labels, &A::triangles, &A::triangle_labels);
}

// The interfaces of `F` at `c` (pl_interface on `pm`, dual_interface on `dm`, two models of the
// same K-complex) are the same with the complex built once and passed in as without it.
template <class PMesh, class DMesh, class DerivedC>
void check_complex_once(const PMesh& pm, const DMesh& dm, const loft::SimplicialComplex& cx,
                        const Eigen::MatrixXd& F, const Eigen::MatrixBase<DerivedC>& c,
                        const loft::DualInterfaceParams& o = {}) {
  const auto once = loft::pl_interface(pm, cx, F, c);
  REQUIRE(once.cells.rows() > 0);
  check_same_pl(once, loft::pl_interface(pm, F, c));
  const Eigen::VectorXi L = loft::labels(F, c);
  check_same_dual(loft::dual_interface(dm, cx, L, o), loft::dual_interface(dm, L, o));
}

}  // namespace

TEST_CASE("PlanarTriangulation and PlaneMesh model mesh_traits", "[interface][mesh_traits]") {
  static_assert(loft::is_mesh_v<loft::PlanarTriangulation<double>>);
  static_assert(loft::is_mesh_v<loft::PlaneMesh<double>>);
  static_assert(loft::is_mesh_v<loft::PlaneMesh<float>>);
  const auto pm = grid_plane_mesh();
  loft::PlanarTriangulation<double> pt;
  pt.vertices = pm.vertices;
  pt.triangles = pm.triangles;
  using TP = loft::mesh_traits<loft::PlaneMesh<double>>;
  using TT = loft::mesh_traits<loft::PlanarTriangulation<double>>;
  REQUIRE(TP::num_vertices(pm) == 20);
  REQUIRE(TT::num_vertices(pt) == 20);
  REQUIRE(TP::num_simplices(pm) == 24);
  REQUIRE(TT::num_simplices(pt) == 24);
  for (int s = 0; s < 24; ++s)
    for (int k = 0; k < 3; ++k) {
      CHECK(TP::simplex_vertex(pm, s, k) == pm.triangles(s, k));
      CHECK(TT::simplex_vertex(pt, s, k) == pt.triangles(s, k));
    }
  // the coordinates are the frame coordinates: vertex (i, j) of the grid at (i/2, j/3)
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 4; ++i) {
      const int v = i + 5 * j;
      CHECK((loft::vertex_position(pm, v) - Eigen::Vector2d(0.5 * i, j / 3.0)).norm() < 1e-15);
      CHECK((loft::vertex_position(pt, v) - Eigen::Vector2d(0.5 * i, j / 3.0)).norm() < 1e-15);
    }
  // a disk: V - E + F = 1, and 4*4 + 5*3 grid edges + 12 diagonals
  const loft::SimplicialComplex a(pm), b(pt);
  CHECK(a.num_edges() == 4 * 4 + 5 * 3 + 12);
  CHECK(b.num_edges() == a.num_edges());
  CHECK(a.num_vertices() - a.num_edges() + a.num_simplices() == 1);
  int boundary = 0;
  for (int e = 0; e < a.num_edges(); ++e) boundary += a.is_boundary_edge(e) ? 1 : 0;
  CHECK(boundary == 2 * (4 + 3));
}

TEST_CASE("a PlaneMesh gives the interfaces of its SimplexMesh view", "[interface][mesh_traits]") {
  const auto pm = grid_plane_mesh();
  const loft::SimplexMesh<double, 2, 2> sm(pm.vertices, pm.triangles);
  const Eigen::MatrixXd F = circle_function(pm.vertices, 0.4);
  const Eigen::Vector2d c = Eigen::Vector2d::Zero();
  const auto a = loft::pl_interface(pm, F, c);
  const auto b = loft::pl_interface(sm, F, c);
  REQUIRE(a.cells.rows() > 0);
  check_same_pl(a, b);
  // every edge point lies on its primal edge, where the linear interpolant vanishes
  for (Eigen::Index q = 0; q < a.vertices.rows(); ++q) {
    REQUIRE(a.primal[std::size_t(q)].dimension == 1);
    const int u = a.primal[std::size_t(q)].vertices[0], w = a.primal[std::size_t(q)].vertices[1];
    const double du = F(u, 0) - F(u, 1), dw = F(w, 0) - F(w, 1);
    const double t = du / (du - dw);
    const Eigen::RowVector2d x = (1 - t) * pm.vertices.row(u) + t * pm.vertices.row(w);
    CHECK((a.vertices.row(q) - x).norm() < 1e-12);
  }
  const Eigen::VectorXi L = loft::labels(F, c);
  check_same_dual(loft::dual_interface(pm, L), loft::dual_interface(sm, L));
}

TEST_CASE("pl_interface and dual_interface: a complex built once gives the result of each call",
          "[interface]") {
  SECTION("K = 2, one complex for several functions") {
    const auto pm = grid_plane_mesh();
    const loft::SimplicialComplex cx(pm);
    for (double r : {0.2, 0.45, 0.7})
      check_complex_once(pm, pm, cx, circle_function(pm.vertices, r), Eigen::Vector2d(0.0, 0.01));
  }
  SECTION("K = 3") {
    // (the mesh and argument types of grid_mesh.cpp and dual_interface.cpp: no new
    // instantiation of the interface functions in this test executable)
    const auto g = loft::grid_tetrahedralization<double>(2, 2, 3, Eigen::Vector3d(-1, -1, -1),
                                                         Eigen::Vector3d(1, 1, 1));
    const loft::SimplicialComplex cx(g);
    Eigen::MatrixXd F(g.V.rows(), 2);
    for (Eigen::Index v = 0; v < g.V.rows(); ++v)
      F.row(v) << 0.8 - g.V.row(v).norm(), 0.2 * g.V(v, 0);
    const loft::SimplexMesh<double, 3, 3> m(g.V, g.S);
    loft::DualInterfaceParams o;
    o.triangulate = true;
    check_complex_once(g, m, cx, F, Eigen::Vector2d::Zero(), o);
  }
  SECTION("a complex of another mesh is refused") {
    const auto pm = grid_plane_mesh();
    const Eigen::MatrixXd F = circle_function(pm.vertices, 0.4);
    const Eigen::Vector2d c = Eigen::Vector2d::Zero();
    const Eigen::VectorXi L = loft::labels(F, c);
    // other counts
    const auto small =
        loft::grid_triangulation<double>(2, 2, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
    const loft::SimplicialComplex other(small);
    CHECK_THROWS_AS(loft::pl_interface(pm, other, F, c), loft::InvalidInput);
    CHECK_THROWS_AS(loft::dual_interface(pm, other, L), loft::InvalidInput);
    // the same counts, one triangle's vertices rotated
    auto rotated = pm;
    rotated.triangles.row(5) << pm.triangles(5, 1), pm.triangles(5, 2), pm.triangles(5, 0);
    const loft::SimplicialComplex rx(rotated);
    CHECK_THROWS_AS(loft::pl_interface(pm, rx, F, c), loft::InvalidInput);
    CHECK_THROWS_AS(loft::dual_interface(pm, rx, L), loft::InvalidInput);
  }
}
