#include <catch2/catch.hpp>

#include <random>
#include <set>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/link.hpp"

namespace {
// Brute-force contractibility by greedy elementary collapses (exact for subcomplexes of
// 2-spheres, which are planar or the whole sphere): a non-empty complex is contractible iff it
// collapses to one vertex.
bool collapses_to_point(const loft::Link& link) {
  std::set<int> V(link.vertices.begin(), link.vertices.end());
  std::set<std::array<int, 2>> E(link.edges.begin(), link.edges.end());
  std::set<std::array<int, 3>> T(link.triangles.begin(), link.triangles.end());
  if (V.empty()) return false;
  bool changed = true;
  while (changed) {
    changed = false;
    for (auto e = E.begin(); e != E.end() && !changed; ++e) {
      int count = 0;
      std::array<int, 3> only{};
      for (auto& t : T) {
        const bool has = (t[0] == (*e)[0] || t[1] == (*e)[0] || t[2] == (*e)[0]) &&
                         (t[0] == (*e)[1] || t[1] == (*e)[1] || t[2] == (*e)[1]);
        if (has) ++count, only = t;
      }
      if (count == 1) {
        T.erase(only);
        E.erase(e);
        changed = true;
      }
    }
    for (auto v = V.begin(); v != V.end() && !changed; ++v) {
      int count = 0;
      std::array<int, 2> only{};
      for (auto& e : E)
        if (e[0] == *v || e[1] == *v) ++count, only = e;
      bool in_triangle = false;
      for (auto& t : T) in_triangle = in_triangle || t[0] == *v || t[1] == *v || t[2] == *v;
      if (count == 1 && !in_triangle && V.size() > 1) {
        E.erase(only);
        V.erase(v);
        changed = true;
      }
    }
  }
  return V.size() == 1 && E.empty() && T.empty();
}
}  // namespace

TEST_CASE("vertex links are spheres/disks (K=3) and circles/arcs (K=2)", "[topology]") {
  auto g3 = loft::grid_tetrahedralization<double>(3, 3, 3, Eigen::Vector3d(0, 0, 0),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> m3(g3.V, g3.S);
  loft::SimplicialComplex c3(m3);
  for (int v = 0; v < c3.num_vertices(); ++v)
    CHECK(loft::vertex_link(c3, v).euler() == (c3.is_boundary_vertex(v) ? 1 : 2));
  auto g2 = loft::grid_triangulation<double>(4, 4, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> m2(g2.V, g2.S);
  loft::SimplicialComplex c2(m2);
  for (int v = 0; v < c2.num_vertices(); ++v)
    CHECK(loft::vertex_link(c2, v).euler() == (c2.is_boundary_vertex(v) ? 1 : 0));
  CHECK_THROWS_AS(loft::vertex_link(c2, -1), loft::InvalidInput);
}

TEST_CASE("i-link contractibility matches brute-force collapse on random labels", "[topology]") {
  std::mt19937 rng(3);
  auto g3 = loft::grid_tetrahedralization<double>(3, 3, 3, Eigen::Vector3d(0, 0, 0),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> m3(g3.V, g3.S);
  loft::SimplicialComplex c3(m3);
  auto g2 = loft::grid_triangulation<double>(5, 5, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> m2(g2.V, g2.S);
  loft::SimplicialComplex c2(m2);
  int contractible = 0, not_contractible = 0;
  for (int trial = 0; trial < 6; ++trial)
    for (const loft::SimplicialComplex* cx : {&c2, &c3}) {
      const int n = 2 + trial % 3;
      Eigen::VectorXi L(cx->num_vertices());
      for (int v = 0; v < L.size(); ++v) L(v) = static_cast<int>(rng() % n);
      for (int v = 0; v < cx->num_vertices(); ++v)
        for (int i = 0; i < n; ++i) {
          const loft::Link link = loft::label_link(*cx, v, L, i);
          const bool c = loft::is_contractible(link);
          CHECK(c == collapses_to_point(link));
          (c ? contractible : not_contractible)++;
        }
    }
  CHECK(contractible > 50);
  CHECK(not_contractible > 50);
}

TEST_CASE("the precomputed link table gives the event test of every vertex and label",
          "[topology]") {
  std::mt19937 rng(4);
  auto g3 = loft::grid_tetrahedralization<double>(5, 4, 5, Eigen::Vector3d(0, 0, 0),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> m3(g3.V, g3.S);
  loft::SimplicialComplex c3(m3);
  auto g2 = loft::grid_triangulation<double>(7, 6, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> m2(g2.V, g2.S);
  loft::SimplicialComplex c2(m2);
  int events = 0, quiet = 0;
  for (const loft::SimplicialComplex* cx : {&c2, &c3}) {
    const loft::detail::LinkTable table(*cx);
    for (int trial = 0; trial < 8; ++trial) {
      const int n = 2 + trial % 3;
      Eigen::VectorXi L(cx->num_vertices());
      // Blocks of labels (few events) and uniformly random ones (many).
      for (int v = 0; v < L.size(); ++v)
        L(v) = trial < 4 ? static_cast<int>((v / (3 + trial)) % n) : static_cast<int>(rng() % n);
      for (int v = 0; v < cx->num_vertices(); ++v)
        for (int i = 0; i < n; ++i) {
          const bool e = loft::is_topological_event(*cx, v, L, i);
          REQUIRE(table.is_event(v, L.data(), i) == e);
          (e ? events : quiet)++;
        }
    }
  }
  CHECK(events > 100);
  CHECK(quiet > 100);
}

TEST_CASE("a label change that is not an event keeps the per-label topology", "[topology]") {
  std::mt19937 rng(11);
  auto g3 = loft::grid_tetrahedralization<double>(4, 4, 4, Eigen::Vector3d(0, 0, 0),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> m3(g3.V, g3.S);
  loft::SimplicialComplex c3(m3);
  auto g2 = loft::grid_triangulation<double>(7, 7, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> m2(g2.V, g2.S);
  loft::SimplicialComplex c2(m2);
  int events = 0, quiet = 0;
  for (int trial = 0; trial < 4; ++trial)
    for (const loft::SimplicialComplex* cx : {&c2, &c3}) {
      const int n = 2 + trial % 2;
      Eigen::VectorXi L(cx->num_vertices());
      // Blobby labels: a few random centres, so that regions are not all noise.
      for (int v = 0; v < L.size(); ++v) L(v) = static_cast<int>(rng() % n);
      const auto t0 = loft::label_topology(*cx, L, n);
      for (int v = 0; v < cx->num_vertices(); ++v)
        for (int j = 0; j < n; ++j) {
          const int i = L(v);
          if (j == i) continue;
          const bool ev =
              loft::is_topological_event(*cx, v, L, i) || loft::is_topological_event(*cx, v, L, j);
          Eigen::VectorXi L2 = L;
          L2(v) = j;
          const auto t1 = loft::label_topology(*cx, L2, n);
          if (!ev) {
            ++quiet;
            CHECK(t1 == t0);
          } else {
            ++events;
          }
        }
    }
  CHECK(quiet > 20);
  CHECK(events > 20);
}
