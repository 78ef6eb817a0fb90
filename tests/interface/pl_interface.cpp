#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/interface/taubin_fair.hpp"

namespace {
using Mesh2 = loft::SimplexMesh<double, 2, 2>;
using Mesh3 = loft::SimplexMesh<double, 3, 3>;

// Counts how many cells use each undirected interface edge.
template <class Cells>
std::map<std::pair<int, int>, int> edge_uses(const Cells& C) {
  std::map<std::pair<int, int>, int> m;
  for (Eigen::Index c = 0; c < C.rows(); ++c)
    for (int k = 0; k < C.cols(); ++k) {
      int a = C(c, k), b = C(c, (k + 1) % C.cols());
      if (C.cols() == 2 && k == 1) break;
      if (a > b) std::swap(a, b);
      ++m[{a, b}];
    }
  return m;
}
}  // namespace

TEST_CASE("pl_interface K=2: one triangle with three labels (hand-built)", "[interface]") {
  Eigen::MatrixXd V(3, 2);
  V << 0, 0, 1, 0, 0, 1;
  Eigen::MatrixXi T(1, 3);
  T << 0, 1, 2;
  Mesh2 mesh(V, T);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  auto I = loft::pl_interface(mesh, F, Eigen::Vector3d::Zero());
  REQUIRE(I.vertices.rows() == 4);  // 3 edge points + 1 face point
  REQUIRE(I.cells.rows() == 3);
  int face = -1;
  for (int q = 0; q < 4; ++q)
    if (I.primal[q].dimension == 2) face = q;
  REQUIRE(face >= 0);
  CHECK(I.vertices(face, 0) == Approx(1.0 / 3));
  CHECK(I.vertices(face, 1) == Approx(1.0 / 3));
  for (int c = 0; c < 3; ++c) {
    CHECK(I.cells(c, 0) == face);
    const int e = I.cells(c, 1);
    REQUIRE(I.primal[e].dimension == 1);
    const int a = I.primal[e].vertices[0], b = I.primal[e].vertices[1];
    // Midpoint of the edge (identity F, zero offsets).
    CHECK(I.vertices(e, 0) == Approx(0.5 * (V(a, 0) + V(b, 0))));
    CHECK(I.vertices(e, 1) == Approx(0.5 * (V(a, 1) + V(b, 1))));
    // The label on the left of face -> edge point is the one whose vertex is on the left.
    const Eigen::Vector2d d = I.vertices.row(e) - I.vertices.row(face);
    for (int v : {a, b}) {
      const Eigen::Vector2d r = V.row(v) - I.vertices.row(face);
      const bool left = d.x() * r.y() - d.y() * r.x() > 0;
      CHECK((I.cell_labels(c, left ? 0 : 1) == I.vertex_labels(v)));
    }
  }
  // Reversing the triangle orientation keeps the left/right convention.
  T << 0, 2, 1;
  Mesh2 mesh_cw(V, T);
  auto J = loft::pl_interface(mesh_cw, F, Eigen::Vector3d::Zero());
  for (int c = 0; c < 3; ++c) {
    const int f = J.cells(c, 0), e = J.cells(c, 1);
    const Eigen::Vector2d d = J.vertices.row(e) - J.vertices.row(f);
    const int a = J.primal[e].vertices[0];
    const Eigen::Vector2d r = V.row(a) - J.vertices.row(f);
    const bool left = d.x() * r.y() - d.y() * r.x() > 0;
    CHECK(J.cell_labels(c, left ? 0 : 1) == a);
  }
}

TEST_CASE("pl_interface K=2, n=2 equals the level set of f at c (2.3.1)", "[interface]") {
  auto g = loft::grid_triangulation<double>(24, 24, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  Mesh2 mesh(g.V, g.S);
  const double r = 0.6, level = 0.1;
  // f > level inside the disk of radius sqrt(r^2 - level).
  Eigen::Matrix<double, Eigen::Dynamic, 2> F(g.V.rows(), 2);
  for (int v = 0; v < g.V.rows(); ++v) {
    F(v, 0) = r * r - g.V.row(v).squaredNorm();
    F(v, 1) = 0;
  }
  auto I = loft::pl_interface(mesh, F, Eigen::Vector2d(0, level));
  REQUIRE(I.cells.rows() > 0);
  // Every interface vertex is an edge point at the linear zero of f - level on its edge.
  int crossing_edges = 0;
  loft::SimplicialComplex cx(mesh);
  for (int e = 0; e < cx.num_edges(); ++e) {
    const int a = cx.edge(e)[0], b = cx.edge(e)[1];
    if ((F(a, 0) > level) != (F(b, 0) > level)) ++crossing_edges;
  }
  CHECK(I.vertices.rows() == crossing_edges);
  for (int q = 0; q < I.vertices.rows(); ++q) {
    REQUIRE(I.primal[q].dimension == 1);
    const int a = I.primal[q].vertices[0], b = I.primal[q].vertices[1];
    const double fa = F(a, 0) - level, fb = F(b, 0) - level;
    const double t = fa / (fa - fb);
    CHECK((I.vertices.row(q) - ((1 - t) * g.V.row(a) + t * g.V.row(b))).norm() < 1e-12);
  }
  // A closed curve: valence 2 everywhere; label 0 (inside) on the left -> counter-clockwise,
  // enclosed area close to pi (r^2 - level).
  std::vector<int> valence(I.vertices.rows(), 0);
  double area2 = 0;
  for (int c = 0; c < I.cells.rows(); ++c) {
    ++valence[I.cells(c, 0)];
    ++valence[I.cells(c, 1)];
    CHECK(I.cell_labels(c, 0) + I.cell_labels(c, 1) == 1);
    Eigen::Vector2d p = I.vertices.row(I.cells(c, 0)), q = I.vertices.row(I.cells(c, 1));
    if (I.cell_labels(c, 0) != 0) std::swap(p, q);  // orient with label 0 on the left
    area2 += p.x() * q.y() - p.y() * q.x();
  }
  for (int v : valence) CHECK(v == 2);
  CHECK(0.5 * area2 == Approx(M_PI * (r * r - level)).epsilon(0.03));
}

TEST_CASE("pl_interface K=2: three sectors meet at one junction", "[interface]") {
  auto g = loft::grid_triangulation<double>(16, 16, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  Mesh2 mesh(g.V, g.S);
  // Three labels by angle sectors, Dynamic columns.
  Eigen::MatrixXd F(g.V.rows(), 3);
  for (int v = 0; v < g.V.rows(); ++v)
    for (int i = 0; i < 3; ++i) {
      const double a = 2 * M_PI * i / 3 + 0.1;
      F(v, i) = std::cos(a) * g.V(v, 0) + std::sin(a) * g.V(v, 1);
    }
  auto I = loft::pl_interface(mesh, F, Eigen::Vector3d::Zero());
  int faces = 0;
  std::vector<int> valence(I.vertices.rows(), 0);
  for (int c = 0; c < I.cells.rows(); ++c) {
    ++valence[I.cells(c, 0)];
    ++valence[I.cells(c, 1)];
  }
  loft::SimplicialComplex cx(mesh);
  for (int q = 0; q < I.vertices.rows(); ++q) {
    if (I.primal[q].dimension == 2) {
      ++faces;
      CHECK(valence[q] == 3);
    } else {
      // An edge point has valence 2 inside the complex, 1 on its boundary.
      int e = -1;
      for (int k = 0; k < cx.num_edges(); ++k)
        if (cx.edge(k)[0] == I.primal[q].vertices[0] && cx.edge(k)[1] == I.primal[q].vertices[1])
          e = k;
      REQUIRE(e >= 0);
      CHECK(valence[q] == (cx.is_boundary_edge(e) ? 1 : 2));
    }
  }
  CHECK(faces == 1);
  // Exactly three curve ends on the boundary of the square.
  CHECK(std::count(valence.begin(), valence.end(), 1) == 3);
}

TEST_CASE("pl_interface K=3: sphere is watertight with chi = 2", "[interface]") {
  auto g = loft::grid_tetrahedralization<double>(8, 8, 8, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  Mesh3 mesh(g.V, g.S);
  Eigen::Matrix<double, Eigen::Dynamic, 2> F(g.V.rows(), 2);
  for (int v = 0; v < g.V.rows(); ++v) {
    F(v, 0) = 0.55 - g.V.row(v).norm();
    F(v, 1) = 0;
  }
  auto I = loft::pl_interface(mesh, F, Eigen::Vector2d(0, 0));
  REQUIRE(I.cells.rows() > 0);
  auto uses = edge_uses(I.cells);
  for (auto& kv : uses) CHECK(kv.second == 2);
  const long chi = I.vertices.rows() - static_cast<long>(uses.size()) + I.cells.rows();
  CHECK(chi == 2);
  for (int q = 0; q < I.vertices.rows(); ++q) {
    CHECK(I.primal[q].dimension == 1);
    const int a = I.primal[q].vertices[0], b = I.primal[q].vertices[1];
    const double fa = F(a, 0), fb = F(b, 0);
    const double t = fa / (fa - fb);
    CHECK((I.vertices.row(q) - ((1 - t) * g.V.row(a) + t * g.V.row(b))).norm() < 1e-12);
  }
}

TEST_CASE("pl_interface K=3: three and four labels give closed sheets with junctions",
          "[interface]") {
  auto g = loft::grid_tetrahedralization<double>(6, 6, 6, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  Mesh3 mesh(g.V, g.S);
  loft::SimplicialComplex cx(mesh);
  for (int n : {3, 4}) {
    // Label 0: outside the ball; labels 1..n-1: sectors of the ball around the z axis.
    Eigen::MatrixXd F = Eigen::MatrixXd::Constant(g.V.rows(), n, -10);
    for (int v = 0; v < g.V.rows(); ++v) {
      const Eigen::Vector3d p = g.V.row(v);
      if (p.norm() > 0.7) {
        F(v, 0) = 1;
        continue;
      }
      const double ang = std::atan2(p.y() + 0.01, p.x() + 0.013) + M_PI;
      const int sector = std::min(n - 2, static_cast<int>(ang / (2 * M_PI) * (n - 1)));
      F(v, 1 + sector) = 1;
    }
    auto I = loft::pl_interface(mesh, F, Eigen::VectorXd::Zero(n));
    auto uses = edge_uses(I.cells);
    int junction_edges = 0;
    for (auto& kv : uses) {
      CHECK(kv.second >= 2);
      if (kv.second >= 3) ++junction_edges;
    }
    CHECK(junction_edges > 0);
    // Every cell separates two different labels, which are the labels of its primal simplices.
    for (int c = 0; c < I.cells.rows(); ++c) CHECK(I.cell_labels(c, 0) != I.cell_labels(c, 1));
    // Per label pair, the sheets separating 0 (outside) from the rest form a closed sphere.
    std::map<std::pair<int, int>, int> outer;
    int outer_cells = 0;
    std::set<int> outer_verts;
    for (int c = 0; c < I.cells.rows(); ++c)
      if (I.cell_labels(c, 0) == 0 || I.cell_labels(c, 1) == 0) {
        ++outer_cells;
        for (int k = 0; k < 3; ++k) {
          outer_verts.insert(I.cells(c, k));
          int a = I.cells(c, k), b = I.cells(c, (k + 1) % 3);
          if (a > b) std::swap(a, b);
          ++outer[{a, b}];
        }
      }
    for (auto& kv : outer) CHECK(kv.second == 2);
    CHECK(static_cast<long>(outer_verts.size()) - static_cast<long>(outer.size()) + outer_cells ==
          2);
  }
}

TEST_CASE("pl_interface: bad input throws loft::InvalidInput", "[interface]") {
  auto g = loft::grid_triangulation<double>(2, 2, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  Mesh2 mesh(g.V, g.S);
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(g.V.rows() - 1, 2);
  CHECK_THROWS_AS(loft::pl_interface(mesh, F, Eigen::Vector2d(0, 0)), loft::InvalidInput);
  F = Eigen::MatrixXd::Zero(g.V.rows(), 2);
  CHECK_THROWS_AS(loft::pl_interface(mesh, F, Eigen::Vector3d(0, 0, 0)), loft::InvalidInput);
  F(0, 0) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(loft::pl_interface(mesh, F, Eigen::Vector2d(0, 0)), loft::InvalidInput);
}

namespace {
// A user mesh type: float coordinates in an array of structs, triangles as index triples.
struct MyPoint {
  float x, y;
};
struct MyMesh {
  std::vector<MyPoint> points;
  std::vector<std::array<long, 3>> triangles;
};
}  // namespace

template <>
struct loft::mesh_traits<MyMesh> {
  using Scalar = float;
  using Index = long;
  static constexpr int dimension = 2;
  static constexpr int simplex_dimension = 2;
  static int ambient_dimension(const MyMesh&) { return 2; }
  static Index num_vertices(const MyMesh& m) { return static_cast<Index>(m.points.size()); }
  static Index num_simplices(const MyMesh& m) { return static_cast<Index>(m.triangles.size()); }
  static Index simplex_vertex(const MyMesh& m, Index s, int k) {
    return m.triangles[static_cast<std::size_t>(s)][static_cast<std::size_t>(k)];
  }
  static Scalar coordinate(const MyMesh& m, Index v, int d) {
    return d == 0 ? m.points[static_cast<std::size_t>(v)].x
                  : m.points[static_cast<std::size_t>(v)].y;
  }
};

TEST_CASE("pl_interface and taubin_fair on a user mesh type (mesh_traits)", "[interface]") {
  // Two triangles forming the unit square; labels 0 on the left column, 1 on the right.
  MyMesh m;
  m.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  Eigen::Matrix<float, Eigen::Dynamic, 2> F(4, 2);
  F << 1, 0, 0, 1, 0, 1, 1, 0;
  auto I = loft::pl_interface(m, F, Eigen::Vector2f(0, 0));
  static_assert(std::is_same<decltype(I), loft::PLInterface<float, 2, 2>>::value, "type");
  // The interface is the vertical segment x = 0.5 through three edge points.
  REQUIRE(I.vertices.rows() == 3);
  for (int q = 0; q < 3; ++q) CHECK(I.vertices(q, 0) == Approx(0.5f));
  CHECK(I.cells.rows() == 2);
  loft::taubin_fair(m, I);
  for (int q = 0; q < 3; ++q) CHECK(I.vertices(q, 0) == Approx(0.5f));
}

namespace {
// Signed volume enclosed by the triangles of I whose labels include `label`, each flipped
// where `label` is the larger of its two labels, so that normals point out of the label's region
// (the K = 3 orientation convention); also counts directed edges that are not matched by their
// reverse (0 for a closed, consistently oriented surface).
template <class I3>
double oriented_volume(const I3& I, int label, int& unmatched) {
  std::map<std::pair<int, int>, int> directed;
  double vol = 0;
  for (int c = 0; c < I.cells.rows(); ++c) {
    if (I.cell_labels(c, 0) != label && I.cell_labels(c, 1) != label) continue;
    int q[3] = {I.cells(c, 0), I.cells(c, 1), I.cells(c, 2)};
    if (I.cell_labels(c, 1) == label) std::swap(q[1], q[2]);
    const Eigen::Vector3d a = I.vertices.row(q[0]), b = I.vertices.row(q[1]),
                          d = I.vertices.row(q[2]);
    vol += a.dot(b.cross(d)) / 6;
    for (int k = 0; k < 3; ++k) ++directed[{q[k], q[(k + 1) % 3]}];
  }
  unmatched = 0;
  for (const auto& kv : directed) {
    auto it = directed.find({kv.first.second, kv.first.first});
    if (it == directed.end() || it->second != kv.second) ++unmatched;
  }
  return vol;
}
}  // namespace

TEST_CASE("pl_interface K=3 orientation: normals point from the smaller label to the larger",
          "[interface]") {
  auto g = loft::grid_tetrahedralization<double>(10, 10, 10, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  Mesh3 mesh(g.V, g.S);
  SECTION("sphere: label 0 inside, label 1 outside; outward normals, volume of the ball") {
    Eigen::Matrix<double, Eigen::Dynamic, 2> F(g.V.rows(), 2);
    for (int v = 0; v < g.V.rows(); ++v) {
      F(v, 0) = 0.61 - g.V.row(v).norm();
      F(v, 1) = 0;
    }
    const auto I = loft::pl_interface(mesh, F, Eigen::Vector2d(0, 0));
    REQUIRE(I.cells.rows() > 100);
    int outward = 0;
    for (int c = 0; c < I.cells.rows(); ++c) {
      REQUIRE(I.cell_labels(c, 0) == 0);
      REQUIRE(I.cell_labels(c, 1) == 1);
      const Eigen::Vector3d a = I.vertices.row(I.cells(c, 0)), b = I.vertices.row(I.cells(c, 1)),
                            d = I.vertices.row(I.cells(c, 2));
      outward += (b - a).cross(d - a).dot((a + b + d) / 3) > 0;
    }
    CHECK(outward == I.cells.rows());  // a star-shaped surface: every normal points away from 0
    int unmatched = -1;
    const double vol = oriented_volume(I, 0, unmatched);
    CHECK(unmatched == 0);
    CHECK(vol == Approx(4.0 / 3.0 * M_PI * 0.61 * 0.61 * 0.61).epsilon(0.1));
    // Swapping the roles of the labels (label 1 inside) turns every normal inwards.
    Eigen::Matrix<double, Eigen::Dynamic, 2> G(g.V.rows(), 2);
    G.col(0) = F.col(1);
    G.col(1) = F.col(0);
    const auto J = loft::pl_interface(mesh, G, Eigen::Vector2d(0, 0));
    CHECK(oriented_volume(J, 0, unmatched) == Approx(-vol));
    CHECK(oriented_volume(J, 1, unmatched) == Approx(vol));
  }
  SECTION("three and four labels: every inner label's region has a closed outward boundary") {
    for (int n : {3, 4}) {
      Eigen::MatrixXd F = Eigen::MatrixXd::Constant(g.V.rows(), n, -10);
      for (int v = 0; v < g.V.rows(); ++v) {
        const Eigen::Vector3d p = g.V.row(v);
        if (p.norm() > 0.7) {
          F(v, 0) = 1;
          continue;
        }
        const double ang = std::atan2(p.y() + 0.01, p.x() + 0.013) + M_PI;
        const int sector = std::min(n - 2, static_cast<int>(ang / (2 * M_PI) * (n - 1)));
        F(v, 1 + sector) = 1;
      }
      const auto I = loft::pl_interface(mesh, F, Eigen::VectorXd::Zero(n));
      for (int c = 0; c < I.cells.rows(); ++c) CHECK(I.cell_labels(c, 0) < I.cell_labels(c, 1));
      double sum = 0;
      for (int i = 1; i < n; ++i) {
        int unmatched = -1;
        const double vol = oriented_volume(I, i, unmatched);
        CHECK(unmatched == 0);
        CHECK(vol > 0.2);
        sum += vol;
      }
      // The sectors fill the ball bounded by the 0-sheets, whose normals point inwards.
      int unmatched = -1;
      const double outer = oriented_volume(I, 0, unmatched);
      CHECK(unmatched == 0);
      CHECK(sum == Approx(-outer).epsilon(1e-9));
      CHECK(sum == Approx(4.0 / 3.0 * M_PI * 0.343).epsilon(0.1));
    }
  }
}
