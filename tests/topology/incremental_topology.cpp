// Brute force for the incremental per-label topology of the enumeration: every update after a
// vertex flip, and every interval a ray sweep records, must equal loft::label_topology computed
// from scratch on the same labelling.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/labels.hpp"
#include "loft/topology/detail/incremental_topology.hpp"
#include "loft/topology/enumerate_topologies.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/link.hpp"
#include "untracked_topology.hpp"

namespace {
using Key = std::tuple<int, int, int, int>;  // genus, boundary loops, holes, euler

std::vector<Key> keys(const std::vector<loft::TopologyComponent>& comps) {
  std::vector<Key> k;
  for (const auto& c : comps) k.emplace_back(c.genus, c.boundary_loops, c.holes, c.euler);
  std::sort(k.begin(), k.end());
  return k;
}

// Blobby labels: argmax of n random bumps plus a little noise, so that labels have few,
// large components (the local path) and some small ones (the flood path).
Eigen::VectorXi blob_labels(const Eigen::MatrixXd& V, int n, double noise, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Eigen::VectorXd> c(static_cast<std::size_t>(n));
  for (auto& x : c) {
    x.resize(V.cols());
    for (int k = 0; k < V.cols(); ++k) x(k) = 0.8 * U(rng);
  }
  Eigen::VectorXi L(V.rows());
  for (int v = 0; v < V.rows(); ++v) {
    int best = 0;
    double bv = -1e300;
    for (int i = 0; i < n; ++i) {
      const double f =
          -(V.row(v).transpose() - c[static_cast<std::size_t>(i)]).squaredNorm() + noise * U(rng);
      if (f > bv) bv = f, best = i;
    }
    L(v) = best;
  }
  return L;
}

// Flips random vertices to a random neighbour's label (or a random label) and checks the
// incremental update of both labels against the from-scratch topology.
void check_random_flips(const loft::SimplicialComplex& cx, Eigen::VectorXi L, int n, int flips,
                        std::mt19937& rng, loft::detail::IncrementalStats& stats) {
  loft::detail::IncrementalTopology inc(cx);
  loft::LabelTopology topo = loft::label_topology(cx, L, n);
  for (int f = 0; f < flips; ++f) {
    const int v = static_cast<int>(rng() % static_cast<unsigned>(cx.num_vertices()));
    const auto star = cx.star(v);
    const int s = star.first[rng() % static_cast<unsigned>(star.second - star.first)];
    int b = L(cx.vertex(s, static_cast<int>(rng() % (cx.simplex_dimension() + 1))));
    if (rng() % 10 == 0) b = static_cast<int>(rng() % static_cast<unsigned>(n));
    const int a = L(v);
    if (a == b) continue;
    // A small budget sometimes: the update must then say so and leave the caller to recompute.
    const int budget = rng() % 5 == 0 ? 8 : 1 << 30;
    bool ok[2];
    for (int side = 0; side < 2; ++side) {
      const int i = side == 0 ? a : b;
      auto& comps_i = topo.labels[static_cast<std::size_t>(i)];
      // K = 3: the untracked oracle; K = 2: the library's region update.
      ok[side] = cx.simplex_dimension() == 3
                     ? oracle::untracked_update(inc, L.data(), v, a, b, i, comps_i, budget)
                     : inc.update(L.data(), v, a, b, i, comps_i, budget);
      REQUIRE(L(v) == a);  // restored
      // With an unbounded budget, a full flood of the components at v always succeeds.
      std::vector<loft::TopologyComponent> comps;
      if (budget > 1000) REQUIRE(inc.flood(L.data(), v, i, budget, comps));
    }
    L(v) = b;
    const auto fresh = loft::label_topology(cx, L, n);
    for (int side = 0; side < 2; ++side) {
      const int i = side == 0 ? a : b;
      if (!ok[side]) {
        topo.labels[static_cast<std::size_t>(i)] = fresh.labels[static_cast<std::size_t>(i)];
        continue;
      }
      REQUIRE(keys(topo.labels[static_cast<std::size_t>(i)]) ==
              keys(fresh.labels[static_cast<std::size_t>(i)]));
    }
    REQUIRE(topo == fresh);
  }
  stats.local += inc.stats.local;
  stats.flooded += inc.stats.flooded;
  stats.overflow += inc.stats.overflow;
}
}  // namespace

TEST_CASE("incremental topology K=3: every flip equals label_topology from scratch", "[topology]") {
  std::mt19937 rng(11);
  auto g = loft::grid_tetrahedralization<double>(7, 6, 7, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  const loft::SimplicialComplex cx(mesh);
  loft::detail::IncrementalStats stats;
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 2 + trial % 3;
    const double noise = trial < 3 ? 0.0 : 0.3;
    check_random_flips(cx, blob_labels(g.V, n, noise, rng), n, 300, rng, stats);
  }
  // Uniformly random labels: many tiny components.
  Eigen::VectorXi L(cx.num_vertices());
  for (int v = 0; v < L.size(); ++v) L(v) = static_cast<int>(rng() % 3);
  check_random_flips(cx, L, 3, 300, rng, stats);
  CHECK(stats.local > 10);
  CHECK(stats.flooded > 50);
  CHECK(stats.overflow > 0);
}

namespace {
// The surface vertices of label i in L, with the component index single_label_topology gives.
std::vector<std::pair<int, int>> fresh_node_comps(const loft::SimplicialComplex& cx,
                                                  const Eigen::VectorXi& L, int i,
                                                  loft::detail::SingleLabelScratch& sc) {
  std::vector<int> border;
  for (int e = 0; e < cx.num_edges(); ++e) {
    const int a = cx.edge(e)[0], b = cx.edge(e)[1];
    if (L(a) == i && L(b) != i) border.push_back(a);
    if (L(b) == i && L(a) != i) border.push_back(b);
  }
  std::sort(border.begin(), border.end());
  border.erase(std::unique(border.begin(), border.end()), border.end());
  std::vector<int> nc(2 * static_cast<std::size_t>(cx.num_edges()), -1);
  loft::detail::single_label_topology(cx, L.data(), i, border, sc, nc.data());
  std::vector<std::pair<int, int>> out;
  for (int e = 0; e < cx.num_edges(); ++e)
    for (int s = 0; s < 2; ++s)
      if (L(cx.edge(e)[s]) == i && L(cx.edge(e)[1 - s]) != i)
        out.emplace_back(2 * e + s, nc[2 * e + s]);
  return out;
}

// Random flips through the tracked mode (K = 3): the critical sides (link test) by
// track_update, the others by track_assign, as the enumeration does. After every flip the
// tracked components equal label_topology, and the identities of the surface vertices induce
// exactly the partition into components of a from-scratch analysis.
void check_tracked_flips(const loft::SimplicialComplex& cx, Eigen::VectorXi L, int n, int flips,
                         std::mt19937& rng, loft::detail::IncrementalStats& stats) {
  loft::detail::IncrementalTopology inc(cx);
  loft::detail::IncrementalTopology inc_oracle(cx);  // the untracked oracle's own state
  loft::LabelTopology oracle_topo = loft::label_topology(cx, L, n);
  int oracle_agreed = 0;
  loft::detail::SingleLabelScratch sc;
  sc.init(cx);
  auto rebuild = [&](int i) {
    std::vector<int> border;
    for (const auto& p : fresh_node_comps(cx, L, i, sc)) {
      const auto& e = cx.edge(p.first / 2);
      border.push_back(e[static_cast<std::size_t>(p.first % 2)]);
    }
    std::sort(border.begin(), border.end());
    border.erase(std::unique(border.begin(), border.end()), border.end());
    inc.track_rebuild(L.data(), i, border, sc);
  };
  inc.tracked.labels.assign(static_cast<std::size_t>(n), {});
  for (int i = 0; i < n; ++i) rebuild(i);
  int checked_ids = 0;
  for (int f = 0; f < flips; ++f) {
    const int v = static_cast<int>(rng() % static_cast<unsigned>(cx.num_vertices()));
    const auto star = cx.star(v);
    const int s = star.first[rng() % static_cast<unsigned>(star.second - star.first)];
    int b = L(cx.vertex(s, static_cast<int>(rng() % 4)));
    if (rng() % 10 == 0) b = static_cast<int>(rng() % static_cast<unsigned>(n));
    const int a = L(v);
    if (a == b) continue;
    const int budget = rng() % 5 == 0 ? 8 : 1 << 30;
    bool critical[2], ok[2] = {true, true}, oracle_ok[2] = {false, false};
    for (int side = 0; side < 2; ++side) {
      const int i = side == 0 ? a : b;
      critical[side] = loft::is_topological_event(cx, v, L, i);
      if (critical[side]) {
        ok[side] = inc.track_update(L.data(), v, a, b, i, budget);
        oracle_ok[side] =
            oracle::untracked_update(inc_oracle, L.data(), v, a, b, i,
                                     oracle_topo.labels[static_cast<std::size_t>(i)], budget);
      }
      REQUIRE(L(v) == a);
    }
    L(v) = b;
    const auto fresh = loft::label_topology(cx, L, n);
    for (int side = 0; side < 2; ++side) {
      const int i = side == 0 ? a : b;
      auto& oi = oracle_topo.labels[static_cast<std::size_t>(i)];
      if (critical[side] && !oracle_ok[side]) oi = fresh.labels[static_cast<std::size_t>(i)];
      // Both updates succeeded: the tracked components equal the oracle's.
      if (critical[side] && oracle_ok[side] && ok[side]) {
        std::vector<loft::TopologyComponent> mine;
        inc.tracked.labels[static_cast<std::size_t>(i)].sorted(mine);
        REQUIRE(keys(mine) == keys(oi));
        ++oracle_agreed;
      }
    }
    for (int side = 0; side < 2; ++side)
      if (!critical[side] && ok[side]) ok[side] = inc.track_assign(L.data(), v, side == 0 ? a : b);
    for (int side = 0; side < 2; ++side)
      if (!ok[side]) rebuild(side == 0 ? a : b);
    REQUIRE(oracle_topo == fresh);
    for (int i = 0; i < n; ++i) {
      std::vector<loft::TopologyComponent> mine;
      inc.tracked.labels[static_cast<std::size_t>(i)].sorted(mine);
      REQUIRE(keys(mine) == keys(fresh.labels[static_cast<std::size_t>(i)]));
      // Same identity (after merges) <=> same component, and every identity is a live component.
      std::map<int, int> id_to_fresh, fresh_to_id;
      for (const auto& p : fresh_node_comps(cx, L, i, sc)) {
        const int id = inc.tracked.labels[static_cast<std::size_t>(i)].canon(
            inc.tracked.node_comp[static_cast<std::size_t>(p.first)]);
        REQUIRE(inc.tracked.labels[static_cast<std::size_t>(i)].valid(id));
        REQUIRE(id_to_fresh.emplace(id, p.second).first->second == p.second);
        REQUIRE(fresh_to_id.emplace(p.second, id).first->second == id);
        ++checked_ids;
      }
      REQUIRE(id_to_fresh.size() == mine.size());
    }
  }
  CHECK(checked_ids > 0);
  CHECK(oracle_agreed > 0);
  stats.local += inc.stats.local;
  stats.flooded += inc.stats.flooded;
  stats.overflow += inc.stats.overflow;
  stats.ambiguous += inc.stats.ambiguous;
  stats.at_boundary_traced += inc.stats.at_boundary_traced;
  stats.merges += inc.stats.merges;
}
}  // namespace

TEST_CASE("tracked incremental topology K=3: identities name the components after every flip",
          "[topology]") {
  std::mt19937 rng(13);
  auto g = loft::grid_tetrahedralization<double>(7, 6, 7, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  const loft::SimplicialComplex cx(mesh);
  loft::detail::IncrementalStats stats;
  const int flips = 300;  // ~1 s in Release, ~3 s under ASan
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 2 + trial % 3;
    check_tracked_flips(cx, blob_labels(g.V, n, trial < 3 ? 0.0 : 0.3, rng), n, flips, rng, stats);
  }
  Eigen::VectorXi L(cx.num_vertices());
  for (int v = 0; v < L.size(); ++v) L(v) = static_cast<int>(rng() % 3);
  check_tracked_flips(cx, L, 3, flips, rng, stats);
  CHECK(stats.local > 10);    // the open component was named by its identity
  CHECK(stats.flooded > 50);  // every component at v finished
  CHECK(stats.overflow > 0);  // small budgets: given up and rebuilt
  CHECK(stats.ambiguous == 0);
  CHECK(stats.at_boundary_traced > 10);  // boundary curves through v traced
  CHECK(stats.merges > 0);               // named components merged into the open one
}

TEST_CASE("incremental topology K=2: every flip equals label_topology from scratch", "[topology]") {
  std::mt19937 rng(12);
  auto g = loft::grid_triangulation<double>(14, 11, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
  const loft::SimplicialComplex cx(mesh);
  loft::detail::IncrementalStats stats;
  for (int trial = 0; trial < 4; ++trial) {
    const int n = 2 + trial % 3;
    check_random_flips(cx, blob_labels(g.V, n, trial < 2 ? 0.0 : 0.4, rng), n, 300, rng, stats);
  }
  CHECK(stats.flooded > 100);
}

namespace {
Eigen::MatrixXd wavy_field(const Eigen::MatrixXd& V, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::MatrixXd F(V.rows(), n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd w(V.cols());
    for (int k = 0; k < V.cols(); ++k) w(k) = 4 * U(rng);
    const double ph = 3 * U(rng);
    for (int v = 0; v < V.rows(); ++v) F(v, i) = 0.5 + 0.3 * std::sin(V.row(v).dot(w) + ph);
  }
  return F;
}

// Sweeps every ray with the enumeration's incremental machinery and compares each recorded
// interval with label_topology of the labelling at the interval's offset.
template <class Mesh>
void check_sweeps(const Mesh& mesh, const Eigen::MatrixXd& F, loft::EnumerationStats& st) {
  const loft::SimplicialComplex cx(mesh);
  const int n = static_cast<int>(F.cols());
  const Eigen::VectorXd w = loft::vertex_weights(mesh);
  const loft::detail::VertexNeighbours nb(cx);
  loft::detail::SingleLabelScratch sc;
  sc.init(cx);
  loft::detail::IncrementalTopology inc(cx);
  loft::EnumerationParams opts;
  int intervals = 0;
  for (const auto& d : loft::ray_directions(n, 1)) {
    const loft::Ray ray = loft::sample_ray(cx, F, d);
    std::vector<loft::detail::IntervalSample> out;
    loft::detail::sweep_ray(cx, nb, F, w, ray, 0, opts, sc, inc, st, out);
    REQUIRE(out.size() == ray.intervals.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
      const Eigen::VectorXi L = loft::labels(F, ray.intervals[k].offset);
      const auto fresh = loft::label_topology(cx, L, n);
      REQUIRE(out[k].topology == fresh);
      for (int i = 0; i < n; ++i)
        REQUIRE(keys(out[k].topology.labels[static_cast<std::size_t>(i)]) ==
                keys(fresh.labels[static_cast<std::size_t>(i)]));
      ++intervals;
    }
  }
  st.local_updates += inc.stats.local;
  st.flood_updates += inc.stats.flooded;
  CHECK(intervals > 10);
}
}  // namespace

TEST_CASE("ray sweeps with incremental topology match label_topology on every interval",
          "[topology]") {
  std::mt19937 rng(21);
  loft::EnumerationStats st;
  auto g3 = loft::grid_tetrahedralization<double>(6, 6, 6, Eigen::Vector3d(-1, -1, -1),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> m3(g3.V, g3.S);
  for (int n : {2, 3}) check_sweeps(m3, wavy_field(g3.V, n, rng), st);
  auto g2 =
      loft::grid_triangulation<double>(12, 12, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> m2(g2.V, g2.S);
  for (int n : {2, 3, 4}) check_sweeps(m2, wavy_field(g2.V, n, rng), st);
  CHECK(st.critical_sides > 50);
  CHECK(st.local_updates > 0);
  CHECK(st.flood_updates > 0);
}
