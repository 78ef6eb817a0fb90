#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/labels.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/ray_sampling.hpp"

TEST_CASE("ray_directions: (2b+1)^(n-1) - 1 distinct directions orthogonal to (1,...,1)",
          "[topology]") {
  for (int n : {2, 3, 4, 5})
    for (int b : {1, 2}) {
      const auto dirs = loft::ray_directions(n, b);
      CHECK(dirs.size() == static_cast<std::size_t>(std::pow(2 * b + 1, n - 1) - 1));
      std::set<std::vector<long>> seen;
      for (const auto& d : dirs) {
        double sum = 0, norm2 = 0;
        for (int i = 0; i < n; ++i) sum += d(i), norm2 += d(i) * d(i);
        CHECK(std::abs(sum) < 1e-12);
        CHECK(norm2 > 0.25);
        std::vector<long> key;
        for (int i = 0; i < n; ++i) key.push_back(std::lround(d(i) * 1e6));
        seen.insert(key);
      }
      CHECK(seen.size() == dirs.size());
    }
  CHECK_THROWS_AS(loft::ray_directions(1, 1), loft::InvalidInput);
  CHECK_THROWS_AS(loft::ray_directions(3, 0), loft::InvalidInput);
}

namespace {
// Checks a sampled ray by brute force: (1) events are genuine ties of the top two labels,
// (2) between consecutive event times the labelling given by loft::labels changes exactly at the
// event vertices, (3) within an interval every labelling between consecutive events (and on a
// dense uniform sample) has the topology of the interval's midpoint.
template <class FMat>
void check_ray(const loft::SimplicialComplex& cx, const FMat& F, const loft::Ray& ray, int n,
               int& checked_changes) {
  const Eigen::VectorXd& d = ray.direction;
  for (std::size_t k = 1; k < ray.events.size(); ++k) CHECK(ray.events[k - 1].t <= ray.events[k].t);
  for (const auto& e : ray.events) {
    CHECK(e.t >= 0);
    CHECK(e.t < ray.t_end);
    const double a = F(e.vertex, e.from) + e.t * d(e.from), b = F(e.vertex, e.to) + e.t * d(e.to);
    CHECK(a == Approx(b).margin(1e-9));
    for (int k = 0; k < n; ++k) CHECK(F(e.vertex, k) + e.t * d(k) <= a + 1e-9);
  }
  // Distinct event times.
  std::vector<double> times{0.0};
  for (const auto& e : ray.events)
    if (e.t > times.back()) times.push_back(e.t);
  times.push_back(ray.t_end);
  auto labels_at = [&](double t) {
    Eigen::VectorXd c(n);
    for (int i = 0; i < n; ++i) c(i) = t * d(i);
    return loft::labels(F, c);
  };
  Eigen::VectorXi prev = labels_at(0.5 * (times[0] + times[1]));
  std::size_t ev = 0;
  while (ev < ray.events.size() && ray.events[ev].t <= times[0]) ++ev;
  for (std::size_t k = 1; k + 1 < times.size(); ++k) {
    const Eigen::VectorXi cur = labels_at(0.5 * (times[k] + times[k + 1]));
    std::set<int> changed;
    for (int v = 0; v < cur.size(); ++v)
      if (cur(v) != prev(v)) changed.insert(v);
    std::set<int> at;
    while (ev < ray.events.size() && ray.events[ev].t == times[k])
      at.insert(ray.events[ev++].vertex);
    CHECK(changed == at);
    ++checked_changes;
    prev = cur;
  }
  for (const auto& iv : ray.intervals) {
    const Eigen::VectorXi Lm = loft::labels(F, iv.offset);
    // The offset is the midpoint shifted along (1,...,1): same labelling as t * d.
    CHECK(Lm == labels_at(0.5 * (iv.begin + iv.end)));
    for (int i = 0; i < n; ++i) {
      CHECK(iv.offset(i) >= 0);
      CHECK(iv.offset(i) < 1);
    }
    const auto t0 = loft::label_topology(cx, Lm, n);
    for (std::size_t k = 0; k + 1 < times.size(); ++k) {
      const double m = 0.5 * (times[k] + times[k + 1]);
      if (m <= iv.begin || m >= iv.end) continue;
      CHECK(loft::label_topology(cx, labels_at(m), n) == t0);
    }
    for (int s = 1; s < 40; ++s) {
      const double t = iv.begin + (iv.end - iv.begin) * s / 40.0;
      CHECK(loft::label_topology(cx, labels_at(t), n) == t0);
    }
  }
}

Eigen::MatrixXd smooth_random_field(const Eigen::MatrixXd& V, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::MatrixXd F(V.rows(), n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd w(V.cols());
    for (int k = 0; k < V.cols(); ++k) w(k) = 3 * U(rng);
    const double ph = U(rng) * 3;
    for (int v = 0; v < V.rows(); ++v) F(v, i) = 0.5 + 0.3 * std::sin(V.row(v).dot(w) + ph);
  }
  return F;
}
}  // namespace

TEST_CASE("sample_rays K=2: brute force along every ray finds no change inside an interval",
          "[topology]") {
  std::mt19937 rng(5);
  auto g = loft::grid_triangulation<double>(9, 9, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
  loft::SimplicialComplex cx(mesh);
  int changes = 0, critical = 0, total = 0;
  for (int n : {2, 3}) {
    const Eigen::MatrixXd F = smooth_random_field(g.V, n, rng);
    const auto rays = loft::sample_rays(cx, F);
    REQUIRE(rays.size() == loft::ray_directions(n, 1).size());
    for (const auto& r : rays) {
      check_ray(cx, F, r, n, changes);
      critical += r.num_critical();
      total += static_cast<int>(r.events.size());
      CHECK(static_cast<int>(r.intervals.size()) <= r.num_critical() + 1);
    }
  }
  CHECK(changes > 20);
  CHECK(critical > 0);
  CHECK(critical < total);
}

TEST_CASE("sample_rays K=3 with fixed n = 3: brute force along every ray", "[topology]") {
  std::mt19937 rng(9);
  auto g = loft::grid_tetrahedralization<double>(4, 4, 4, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  loft::SimplicialComplex cx(mesh);
  const Eigen::MatrixXd Fd = smooth_random_field(g.V, 3, rng);
  const Eigen::Matrix<double, Eigen::Dynamic, 3> F = Fd;
  loft::RaySamplingParams o;
  o.threads = 2;
  const auto rays = loft::sample_rays(cx, F, o);
  int changes = 0, critical = 0;
  for (const auto& r : rays) {
    check_ray(cx, F, r, 3, changes);
    critical += r.num_critical();
  }
  CHECK(critical > 0);
  SECTION("one ray by direction; bad input") {
    const auto r = loft::sample_ray(cx, F, rays[3].direction, o);
    CHECK(r.events.size() == rays[3].events.size());
    CHECK_THROWS_AS(loft::sample_ray(cx, F, Eigen::Vector3d(1, 1, 1)), loft::InvalidInput);
    CHECK_THROWS_AS(loft::sample_ray(cx, F, Eigen::Vector2d(1, 0)), loft::InvalidInput);
    o.b = 0;
    CHECK_THROWS_AS(loft::sample_rays(cx, F, o), loft::InvalidInput);
    o.b = 1;
    o.progress = [](const std::string&, double f) { return f < 0.5; };
    CHECK_THROWS_AS(loft::sample_rays(cx, F, o), loft::Cancelled);
  }
}
