#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <type_traits>

#include <Eigen/Geometry>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/dual_interface.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/labels.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/interface/taubin_fair.hpp"

// The former *Options names still name the *Params structs (deprecated, so user code that uses
// them compiles with a warning).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
static_assert(std::is_same_v<loft::DualInterfaceOptions, loft::DualInterfaceParams>);
static_assert(std::is_same_v<loft::PLInterfaceOptions, loft::PLInterfaceParams>);
static_assert(std::is_same_v<loft::FairingOptions, loft::FairingParams>);
#pragma GCC diagnostic pop

TEST_CASE("dual_interface K=2: n=2 gives the dual level set, closed and oriented", "[interface]") {
  auto g = loft::grid_triangulation<double>(20, 20, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
  Eigen::Matrix<double, Eigen::Dynamic, 2> F(g.V.rows(), 2);
  for (int v = 0; v < g.V.rows(); ++v) F.row(v) << 0.5 - g.V.row(v).squaredNorm(), 0.0;
  const double c = 0.1;
  const Eigen::VectorXi L = loft::labels(F, Eigen::Vector2d(0, c));
  auto D = loft::dual_interface(mesh, L);
  // One segment per edge where f - c changes sign (2.3.1: the level set of f at c).
  loft::SimplicialComplex cx(mesh);
  std::set<std::pair<int, int>> crossing, dual;
  for (int e = 0; e < cx.num_edges(); ++e) {
    const int a = cx.edge(e)[0], b = cx.edge(e)[1];
    if ((F(a, 0) > c) != (F(b, 0) > c)) crossing.insert({a, b});
  }
  for (int p = 0; p < D.num_polygons(); ++p)
    dual.insert({D.polygon_edges(p, 0), D.polygon_edges(p, 1)});
  CHECK(crossing == dual);
  std::vector<int> valence(D.vertices.rows(), 0);
  double area2 = 0;
  for (int p = 0; p < D.num_polygons(); ++p) {
    REQUIRE(D.polygon_offsets[p + 1] - D.polygon_offsets[p] == 2);
    int q0 = D.polygon_vertices[D.polygon_offsets[p]],
        q1 = D.polygon_vertices[D.polygon_offsets[p] + 1];
    ++valence[q0];
    ++valence[q1];
    CHECK(D.polygon_labels(p, 0) == L(D.polygon_edges(p, 0)));
    // Label polygon_labels(p,0) is on the left; orient so that label 0 (inside) is on the left.
    if (D.polygon_labels(p, 0) != 0) std::swap(q0, q1);
    area2 += D.vertices(q0, 0) * D.vertices(q1, 1) - D.vertices(q0, 1) * D.vertices(q1, 0);
  }
  for (int v : valence) CHECK(v == 2);
  // Dual vertices are triangle barycentres.
  for (const auto& p : D.primal) CHECK(p.dimension == 2);
  CHECK(0.5 * area2 == Approx(M_PI * (0.5 - c)).epsilon(0.15));
}

TEST_CASE("dual_interface K=3: triangulated sphere is watertight with chi = 2", "[interface]") {
  auto g = loft::grid_tetrahedralization<double>(7, 7, 7, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  Eigen::VectorXi L(g.V.rows());
  for (int v = 0; v < g.V.rows(); ++v) L(v) = g.V.row(v).norm() < 0.55 ? 1 : 0;
  loft::DualInterfaceParams o;
  o.triangulate = true;
  auto D = loft::dual_interface(mesh, L, o);
  REQUIRE(D.triangles.rows() > 0);
  std::map<std::pair<int, int>, int> uses;
  std::set<int> used;
  for (int t = 0; t < D.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = D.triangles(t, k), b = D.triangles(t, (k + 1) % 3);
      used.insert(a);
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  for (auto& kv : uses) CHECK(kv.second == 2);
  CHECK(static_cast<long>(used.size()) - static_cast<long>(uses.size()) + D.triangles.rows() == 2);
  // Each polygon is the ring of tetrahedron barycentres around its (interior) edge.
  for (int p = 0; p < D.num_polygons(); ++p)
    for (int k = D.polygon_offsets[p]; k < D.polygon_offsets[p + 1]; ++k)
      CHECK(D.primal[D.polygon_vertices[k]].dimension == 3);
}

TEST_CASE("dual_interface K=3 orientation: normals point from the first label to the second",
          "[interface]") {
  auto g = loft::grid_tetrahedralization<double>(8, 7, 8, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  const double r = 0.6;
  // Label 1 inside a ball, 0 outside; then a half-space cut through the box boundary.
  for (int variant = 0; variant < 2; ++variant) {
    Eigen::VectorXi L(g.V.rows());
    for (int v = 0; v < g.V.rows(); ++v)
      L(v) = variant == 0 ? (g.V.row(v).norm() < r ? 1 : 0) : (g.V(v, 2) > 0.05 ? 1 : 0);
    loft::DualInterfaceParams o;
    o.triangulate = true;
    auto D = loft::dual_interface(mesh, L, o);
    REQUIRE(D.num_polygons() > 0);
    // Every fan triangle's normal has a positive component along x_b - x_a of its polygon's
    // primal edge (the ring winds once around the edge).
    int t = 0;
    for (int p = 0; p < D.num_polygons(); ++p) {
      const Eigen::RowVector3d ab = g.V.row(D.polygon_edges(p, 1)) - g.V.row(D.polygon_edges(p, 0));
      const int sides = D.polygon_offsets[p + 1] - D.polygon_offsets[p];
      const bool boundary =
          D.primal[D.polygon_vertices[D.polygon_offsets[p + 1] - 1]].dimension == 1;
      for (int k = 0; k < sides - (boundary ? 2 : 0); ++k, ++t) {
        const Eigen::RowVector3d x0 = D.vertices.row(D.triangles(t, 0)),
                                 x1 = D.vertices.row(D.triangles(t, 1)),
                                 x2 = D.vertices.row(D.triangles(t, 2));
        REQUIRE((x1 - x0).cross(x2 - x0).dot(ab) > 0);
      }
    }
    REQUIRE(t == D.triangles.rows());
    // Flipped where label 0 comes first, the triangles bound the region of label 1 with
    // outward normals: each directed interior edge is matched by its reverse, and for the ball
    // the enclosed (signed) volume is positive and close to the ball's.
    std::map<std::pair<int, int>, int> directed;
    double vol = 0;
    for (int k = 0; k < D.triangles.rows(); ++k) {
      int q[3] = {D.triangles(k, 0), D.triangles(k, 1), D.triangles(k, 2)};
      if (D.triangle_labels(k, 0) == 0) std::swap(q[1], q[2]);
      for (int j = 0; j < 3; ++j) ++directed[{q[j], q[(j + 1) % 3]}];
      vol += D.vertices.row(q[0]).dot(D.vertices.row(q[1]).cross(D.vertices.row(q[2]))) / 6;
    }
    int unmatched = 0;
    for (const auto& kv : directed) {
      const auto it = directed.find({kv.first.second, kv.first.first});
      const int rev = it == directed.end() ? 0 : it->second;
      if (rev != kv.second) ++unmatched;
    }
    if (variant == 0) {
      CHECK(unmatched == 0);
      CHECK(vol == Approx(4.0 / 3.0 * M_PI * r * r * r).epsilon(0.25));
    } else {
      CHECK(unmatched > 0);  // open along the box boundary
      for (const auto& kv : directed) {
        const Eigen::RowVector3d m =
            0.5 * (D.vertices.row(kv.first.first) + D.vertices.row(kv.first.second));
        if ((m.array().abs() < 1 - 1e-9).all()) {
          const auto it = directed.find({kv.first.second, kv.first.first});
          CHECK((it != directed.end() && it->second == kv.second));
        }
      }
    }
  }
}

TEST_CASE("dual_interface K=3: three labels touching the boundary", "[interface]") {
  auto g = loft::grid_tetrahedralization<double>(5, 5, 5, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  Eigen::VectorXi L(g.V.rows());
  for (int v = 0; v < g.V.rows(); ++v) L(v) = g.V(v, 0) > 0.1 ? 0 : (g.V(v, 1) > 0.1 ? 1 : 2);
  loft::DualInterfaceParams o;
  o.triangulate = true;
  auto D = loft::dual_interface(mesh, L, o);
  loft::SimplicialComplex cx(mesh);
  int bichromatic = 0;
  for (int e = 0; e < cx.num_edges(); ++e) bichromatic += L(cx.edge(e)[0]) != L(cx.edge(e)[1]);
  CHECK(D.num_polygons() == bichromatic);
  // Interface edges: inside the box used by >= 2 triangles, on the box boundary by 1.
  std::map<std::pair<int, int>, int> uses;
  for (int t = 0; t < D.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = D.triangles(t, k), b = D.triangles(t, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  int junction = 0;
  for (auto& kv : uses) {
    const Eigen::RowVector3d m =
        0.5 * (D.vertices.row(kv.first.first) + D.vertices.row(kv.first.second));
    const bool on_box = (m.array().abs() > 1 - 1e-9).any();
    if (on_box) {
      CHECK(kv.second == 1);
    } else {
      CHECK(kv.second >= 2);
      junction += kv.second >= 3;
    }
  }
  CHECK(junction > 0);
  CHECK_THROWS_AS(loft::dual_interface(mesh, Eigen::VectorXi::Zero(3)), loft::InvalidInput);
}
