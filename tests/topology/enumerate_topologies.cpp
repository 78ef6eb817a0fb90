#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/topology/enumerate_topologies.hpp"

namespace {
double total(const Eigen::VectorXd& x) {
  double s = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) s += x(i);
  return s;
}
}  // namespace

TEST_CASE("vertex_weights: incident areas and volumes", "[topology]") {
  auto g = loft::grid_triangulation<double>(4, 4, Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 2));
  loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
  const Eigen::VectorXd all = loft::vertex_weights(mesh, false);
  CHECK(total(all) == Approx(3 * 4.0));  // each triangle counted by its 3 vertices
  const Eigen::VectorXd inner = loft::vertex_weights(mesh);
  CHECK(inner(0) == 0.0);
  CHECK(inner(6) == Approx(6 * 0.125));  // interior grid vertex: 6 triangles of area 1/8
  auto g3 = loft::grid_tetrahedralization<double>(2, 2, 2, Eigen::Vector3d(0, 0, 0),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> m3(g3.V, g3.S);
  CHECK(total(loft::vertex_weights(m3, false)) == Approx(4.0));
}

TEST_CASE("enumerate_topologies n=2: the level-set topologies of two bumps", "[topology]") {
  auto g = loft::grid_triangulation<double>(24, 12, Eigen::Vector2d(-2, -1), Eigen::Vector2d(2, 1));
  loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
  loft::SimplicialComplex cx(mesh);
  // f = 0.1 + 0.8 bump(a) + 0.5 bump(b) in (0, 1): label 0 where f - f_1 offsets favour it.
  Eigen::MatrixXd F(g.V.rows(), 2);
  for (int v = 0; v < g.V.rows(); ++v) {
    const Eigen::Vector2d p = g.V.row(v);
    const double f = 0.1 + 0.8 * std::exp(-(p - Eigen::Vector2d(-1, 0)).squaredNorm() / 0.2) +
                     0.5 * std::exp(-(p - Eigen::Vector2d(1, 0)).squaredNorm() / 0.2);
    F(v, 0) = f;
    F(v, 1) = 1 - f;
  }
  const Eigen::VectorXd w = loft::vertex_weights(mesh);
  const auto cands = loft::enumerate_topologies(cx, F, w);
  // Level sets of 2f - 1 at levels in (-1, 1): both bumps, the big bump only, nothing, all.
  std::set<std::pair<int, int>> counts;  // (#components of label 0, #components of label 1)
  for (const auto& c : cands)
    counts.insert({c.topology.num_components(0), c.topology.num_components(1)});
  CHECK(counts.count({2, 1}));
  CHECK(counts.count({1, 1}));
  CHECK(counts.count({0, 1}));
  CHECK(counts.count({1, 0}));
  // Distinct topologies, ranked by score; each candidate's labels, topology and score agree.
  std::set<std::vector<std::vector<std::array<int, 3>>>> sigs;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    const auto& c = cands[k];
    CHECK(sigs.insert(c.topology.signature()).second);
    if (k) CHECK(cands[k - 1].score >= c.score);
    CHECK(c.labels == loft::labels(F, c.offset));
    CHECK(loft::label_topology(cx, c.labels, 2) == c.topology);
    double h = 0;
    for (int v = 0; v < F.rows(); ++v) h += w(v) * std::log(F(v, c.labels(v)));
    CHECK(c.score == Approx(h));
    CHECK(c.samples >= 1);
  }
  // The best labelling is the argmax of F at zero offset (maximum likelihood) in topology.
  CHECK(cands.front().topology ==
        loft::label_topology(cx, loft::labels(F, Eigen::Vector2d(0, 0)), 2));
}

TEST_CASE("enumerate_topologies n=3 on tetrahedra, Dynamic labels", "[topology]") {
  auto g = loft::grid_tetrahedralization<double>(5, 5, 5, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  loft::SimplicialComplex cx(mesh);
  Eigen::MatrixXd F(g.V.rows(), 3);
  for (int v = 0; v < g.V.rows(); ++v) {
    const Eigen::Vector3d p = g.V.row(v);
    F(v, 0) = 0.2 + 0.6 * std::exp(-(p - Eigen::Vector3d(0.5, 0, 0)).squaredNorm() / 0.3);
    F(v, 1) = 0.2 + 0.6 * std::exp(-(p + Eigen::Vector3d(0.5, 0, 0)).squaredNorm() / 0.3);
    F(v, 2) = 1 - 0.5 * (F(v, 0) + F(v, 1));
  }
  loft::EnumerationParams o;
  o.skip_zero_interval = true;
  const auto cands = loft::enumerate_topologies(cx, F, loft::vertex_weights(mesh), o);
  REQUIRE(cands.size() >= 2);
  for (const auto& c : cands) {
    CHECK(c.interval >= 1);
    CHECK(loft::label_topology(cx, c.labels, 3) == c.topology);
  }
  // The same candidates, in the same order, on one thread and on three; `labelled` fills only
  // the best-ranked labellings.
  o.rays.threads = 1;
  loft::EnumerationStats st;
  st.rays = -7;  // overwritten, not accumulated
  const auto one = loft::enumerate_topologies(cx, F, loft::vertex_weights(mesh), o, &st);
  // the statistics argument: every lattice ray swept, each event has two sides
  CHECK(st.rays ==
        static_cast<long long>(loft::unique_directions(loft::ray_directions(3, 1), 3).size()));
  CHECK(st.events > 0);
  CHECK(st.critical_sides <= 2 * st.events);
  o.rays.threads = 3;
  o.labelled = 1;
  const auto three = loft::enumerate_topologies(cx, F, loft::vertex_weights(mesh), o);
  REQUIRE(one.size() == cands.size());
  REQUIRE(three.size() == cands.size());
  for (std::size_t k = 0; k < cands.size(); ++k) {
    CHECK(one[k].topology == three[k].topology);
    CHECK(one[k].score == three[k].score);
    CHECK(one[k].ray == three[k].ray);
    CHECK(one[k].interval == three[k].interval);
    CHECK(one[k].samples == three[k].samples);
    CHECK(three[k].labels.size() == (k == 0 ? g.V.rows() : 0));
    if (k > 0) CHECK(one[k - 1].score >= one[k].score);
  }
  CHECK(three[0].labels == one[0].labels);
  o.labelled = -2;
  CHECK_THROWS_AS(loft::enumerate_topologies(cx, F, loft::vertex_weights(mesh), o),
                  loft::InvalidInput);
  o.labelled = 256;
  o.min_value = 0;
  CHECK_THROWS_AS(loft::enumerate_topologies(cx, F, loft::vertex_weights(mesh), o),
                  loft::InvalidInput);
}

TEST_CASE("the region-local topology used by the enumeration equals label_topology", "[topology]") {
  std::mt19937 rng(2);
  auto g3 = loft::grid_tetrahedralization<double>(4, 3, 4, Eigen::Vector3d(0, 0, 0),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> m3(g3.V, g3.S);
  auto g2 = loft::grid_triangulation<double>(6, 7, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> m2(g2.V, g2.S);
  const loft::SimplicialComplex c3(m3), c2(m2);
  for (const loft::SimplicialComplex* cx : {&c2, &c3}) {
    loft::detail::SingleLabelScratch sc;
    sc.init(*cx);
    for (int trial = 0; trial < 10; ++trial) {
      const int n = 2 + trial % 3;
      Eigen::VectorXi L(cx->num_vertices());
      for (int v = 0; v < L.size(); ++v) L(v) = static_cast<int>(rng() % n);
      const auto t = loft::label_topology(*cx, L, n);
      for (int i = 0; i < n; ++i) {
        std::vector<int> members;
        for (int v = 0; v < L.size(); ++v)
          if (L(v) == i) members.push_back(v);
        const auto mine = loft::detail::single_label_topology(*cx, L.data(), i, members, sc);
        REQUIRE(mine.size() == t.labels[i].size());
        for (std::size_t k = 0; k < mine.size(); ++k) {
          CHECK(mine[k].euler == t.labels[i][k].euler);
          CHECK(mine[k].genus == t.labels[i][k].genus);
          CHECK(mine[k].boundary_loops == t.labels[i][k].boundary_loops);
          CHECK(mine[k].holes == t.labels[i][k].holes);
        }
      }
    }
  }
}
