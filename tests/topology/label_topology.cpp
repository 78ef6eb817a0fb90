#include <catch2/catch.hpp>

#include <map>
#include <random>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/topology/label_topology.hpp"
#include "shapes.hpp"

namespace {
using Mesh3 = loft::SimplexMesh<double, 3, 3>;

std::vector<int> genera(const loft::LabelTopology& t, int label) {
  std::vector<int> g;
  for (auto& c : t.labels[label]) {
    CHECK(c.boundary_loops == 0);
    g.push_back(c.genus);
  }
  return g;
}

// Independent count: extract the indicator's PL interface (the marching-tetrahedra surface,
// quads split in two) with pl_interface, then count vertices, unique edges and triangles per
// connected component, boundary loops from edges used once, and g = (2 - chi - b) / 2.
std::vector<std::pair<int, int>> brute_topology(const Mesh3& mesh, const Eigen::VectorXi& L,
                                                int label) {
  Eigen::Matrix<double, Eigen::Dynamic, 2> F(L.size(), 2);
  for (int v = 0; v < L.size(); ++v) {
    F(v, 0) = L(v) == label ? 1.0 : 0.0;
    F(v, 1) = 0.5;
  }
  auto I = loft::pl_interface(mesh, F, Eigen::Vector2d(0, 0));
  const int n = static_cast<int>(I.vertices.rows());
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  std::function<int(int)> find = [&](int x) {
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  std::map<std::pair<int, int>, int> uses;
  for (int c = 0; c < I.cells.rows(); ++c)
    for (int k = 0; k < 3; ++k) {
      int a = I.cells(c, k), b = I.cells(c, (k + 1) % 3);
      parent[find(a)] = find(b);
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  std::map<int, std::array<int, 4>> comp;  // root -> V, E, F, loops
  for (int i = 0; i < n; ++i) ++comp[find(i)][0];
  for (auto& kv : uses) ++comp[find(kv.first.first)][1];
  for (int c = 0; c < I.cells.rows(); ++c) ++comp[find(I.cells(c, 0))][2];
  std::vector<int> bp(n);
  for (int i = 0; i < n; ++i) bp[i] = i;
  std::function<int(int)> bfind = [&](int x) { return bp[x] == x ? x : bp[x] = bfind(bp[x]); };
  std::vector<char> onb(n, 0);
  for (auto& kv : uses)
    if (kv.second == 1) {
      bp[bfind(kv.first.first)] = bfind(kv.first.second);
      onb[kv.first.first] = onb[kv.first.second] = 1;
    }
  std::map<int, int> loop_root_seen;
  for (int i = 0; i < n; ++i)
    if (onb[i] && !loop_root_seen.count(bfind(i))) {
      loop_root_seen[bfind(i)] = 1;
      ++comp[find(i)][3];
    }
  std::vector<std::pair<int, int>> out;
  for (auto& kv : comp) {
    const int chi = kv.second[0] - kv.second[1] + kv.second[2];
    out.push_back({(2 - chi - kv.second[3]) / 2, kv.second[3]});
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST_CASE("label_topology K=3: shapes of known genus", "[topology]") {
  auto g = shapes::cube(18);
  Mesh3 mesh(g.V, g.S);
  loft::SimplicialComplex cx(mesh);
  struct Case {
    const char* name;
    bool (*inside)(const Eigen::Vector3d&);
    std::vector<int> genus;
  };
  const Case cases[] = {{"ball", shapes::ball, {0}},
                        {"solid torus", shapes::torus, {1}},
                        {"genus-2 handlebody", shapes::genus2, {2}},
                        {"ball with a cavity", shapes::cavity, {0, 0}},
                        {"two balls", shapes::two_balls, {0, 0}}};
  for (const auto& c : cases) {
    INFO(c.name);
    const Eigen::VectorXi L = shapes::label_by(g.V, c.inside);
    const auto t = loft::label_topology(cx, L, 2);
    CHECK(genera(t, 1) == c.genus);
    CHECK(genera(t, 0) == c.genus);  // the outside is bounded by the same surfaces
    // Genus comes per component: the cavity's chi is 2 + 2, never one global (2 - 4) / 2.
    for (auto& comp : t.labels[1]) CHECK(comp.euler == 2 - 2 * comp.genus);
  }
  // Three labels: a ball split in two halves, inside a box of label 0. Each half is a ball
  // bounded by one sphere; label 0 sees the outer sphere only.
  Eigen::VectorXi L(g.V.rows());
  for (int v = 0; v < g.V.rows(); ++v) {
    const Eigen::Vector3d p = g.V.row(v);
    L(v) = p.norm() < 0.7 ? (p.x() > 0.03 ? 1 : 2) : 0;
  }
  const auto t = loft::label_topology(cx, L, 4);
  CHECK(genera(t, 0) == std::vector<int>{0});
  CHECK(genera(t, 1) == std::vector<int>{0});
  CHECK(genera(t, 2) == std::vector<int>{0});
  CHECK(t.labels[3].empty());
}

TEST_CASE("label_topology K=3: random labellings agree with an independent count", "[topology]") {
  auto g = loft::grid_tetrahedralization<double>(4, 4, 3, Eigen::Vector3d(0, 0, 0),
                                                 Eigen::Vector3d(1, 1, 1));
  Mesh3 mesh(g.V, g.S);
  loft::SimplicialComplex cx(mesh);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 3;
    Eigen::VectorXi L(g.V.rows());
    for (int v = 0; v < L.size(); ++v) L(v) = static_cast<int>(rng() % n);
    const auto t = loft::label_topology(cx, L, n);
    for (int i = 0; i < n; ++i) {
      std::vector<std::pair<int, int>> mine;
      for (auto& c : t.labels[i]) mine.push_back({c.genus, c.boundary_loops});
      std::sort(mine.begin(), mine.end());
      CHECK(mine == brute_topology(mesh, L, i));
    }
  }
}

TEST_CASE("label_topology K=2: components and holes of regions", "[topology]") {
  auto g = loft::grid_triangulation<double>(20, 20, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
  loft::SimplicialComplex cx(mesh);
  Eigen::VectorXi L(g.V.rows());
  for (int v = 0; v < g.V.rows(); ++v) {
    const double r = g.V.row(v).norm();
    const bool in_annulus = r > 0.3 && r < 0.7;
    const bool in_dot = (g.V.row(v) - Eigen::RowVector2d(0.85, 0.85)).norm() < 0.1;
    L(v) = in_annulus || in_dot ? 1 : 0;
  }
  const auto t = loft::label_topology(cx, L, 3);
  // Label 1: the annulus (1 hole) and a small disk (0 holes).
  REQUIRE(t.labels[1].size() == 2);
  CHECK(t.labels[1][0].holes == 0);
  CHECK(t.labels[1][1].holes == 1);
  // Label 0: the inner disk (0 holes) and the outside (2 holes: the annulus and the dot).
  REQUIRE(t.labels[0].size() == 2);
  CHECK(t.labels[0][0].holes == 0);
  CHECK(t.labels[0][1].holes == 2);
  CHECK(t.labels[2].empty());
  CHECK_THROWS_AS(loft::label_topology(cx, L, 1), loft::InvalidInput);
  CHECK_THROWS_AS(loft::label_topology(cx, Eigen::VectorXi::Zero(3), 2), loft::InvalidInput);
}
