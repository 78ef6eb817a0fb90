#include "loft/surface/marching_cubes.hpp"

#include <catch2/catch.hpp>
#include <set>

#include "loft/surface/mesh_topology.hpp"
#include "test_functions.hpp"

namespace {
using Mesh = loft::TriangleMesh<double>;

double signed_volume(const Mesh& m) {
  double v = 0;
  for (Eigen::Index t = 0; t < m.faces.rows(); ++t) {
    const Eigen::Vector3d a = m.vertices.row(m.faces(t, 0)), b = m.vertices.row(m.faces(t, 1)),
                          c = m.vertices.row(m.faces(t, 2));
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}
double min_area(const Mesh& m) {
  double a = 1e300;
  for (Eigen::Index t = 0; t < m.faces.rows(); ++t) {
    const Eigen::Vector3d p = m.vertices.row(m.faces(t, 0)), q = m.vertices.row(m.faces(t, 1)),
                          r = m.vertices.row(m.faces(t, 2));
    a = std::min(a, (q - p).cross(r - p).norm() / 2);
  }
  return a;
}
std::size_t distinct_positions(const Mesh& m) {
  std::set<std::array<double, 3>> s;
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    s.insert({m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2)});
  return s.size();
}
// Checks the guarantees every mesh must satisfy: closed, manifold, oriented, no duplicates, no
// degenerate triangles.
void check_clean(const Mesh& m) {
  const auto T = loft::mesh_topology(m.vertices, m.faces);
  CHECK(T.closed);
  CHECK(T.manifold);
  CHECK(T.oriented);
  CHECK(T.isolated_vertices == 0);
  CHECK(distinct_positions(m) == static_cast<std::size_t>(m.vertices.rows()));
  CHECK(min_area(m) > 0);
}
}  // namespace

TEST_CASE("marching cubes: sphere is closed, genus 0, outward, on the surface", "[surface]") {
  const Eigen::Vector3d c(0.1, -0.2, 0.3);
  const double r = 0.8;
  const auto f = loft::make_pointwise_function<3, double>(
      [&](const Eigen::Vector3d& x) { return sphere_sdf(x, c, r); });
  const Eigen::MatrixXd seeds = sphere_points(50, c, r);
  loft::SurfaceParams<double> p;
  p.resolution = 30;
  p.refine_iterations = 2;
  loft::SurfaceStats st;
  const Mesh m = loft::marching_cubes(f, seeds, p, &st);
  check_clean(m);
  const auto T = loft::mesh_topology(m.vertices, m.faces);
  REQUIRE(T.components == 1);
  CHECK(T.genus[0] == 0);
  CHECK(T.euler[0] == 2);
  // Outward orientation: the signed volume is positive and close to 4/3 pi r^3.
  const double vol = signed_volume(m), exact = 4.0 / 3.0 * M_PI * r * r * r;
  CHECK(vol > 0);
  CHECK(std::abs(vol - exact) < 0.02 * exact);
  // Vertices on the zero set: refined error far below the cell size h. The worst vertices sit
  // on edges nearly tangent to the sphere, where f is not monotone along the edge.
  const double h = (2 * r * 1.1) / 30;
  auto errors = [&](const Mesh& mm) {
    double mx = 0, mean = 0;
    for (Eigen::Index i = 0; i < mm.vertices.rows(); ++i) {
      const double e = std::abs(sphere_sdf(mm.vertices.row(i).transpose(), c, r));
      mx = std::max(mx, e);
      mean += e / static_cast<double>(mm.vertices.rows());
    }
    return std::make_pair(mx, mean);
  };
  const auto [err_max, err_mean] = errors(m);
  CHECK(err_max < 0.01 * h);
  CHECK(err_mean < 1e-4 * h);
  CHECK(st.unresolved_seeds == 0);
  CHECK_FALSE(st.hit_limit);
  CHECK(st.evaluations == st.grid_evaluations + 2 * static_cast<std::size_t>(m.vertices.rows()));
  // Refinement makes vertices far more accurate than linear interpolation.
  p.refine_iterations = 0;
  const Mesh lin = loft::marching_cubes(f, seeds, p);
  const auto [lin_max, lin_mean] = errors(lin);
  CHECK(lin_max > 2 * err_max);
  CHECK(lin_mean > 100 * err_mean);
  CHECK(lin.faces.rows() == m.faces.rows());
}

TEST_CASE("marching cubes: torus has genus 1", "[surface]") {
  const Eigen::Vector3d c(0, 0, 0);
  const auto f = loft::make_pointwise_function<3, double>(
      [&](const Eigen::Vector3d& x) { return torus_sdf(x, c, 1.0, 0.35); });
  loft::SurfaceParams<double> p;
  p.resolution = 40;
  p.refine_iterations = 2;
  const Mesh m = loft::marching_cubes(f, torus_points(60, c, 1.0, 0.35), p);
  check_clean(m);
  const auto T = loft::mesh_topology(m.vertices, m.faces);
  REQUIRE(T.components == 1);
  CHECK(T.genus[0] == 1);
  CHECK(signed_volume(m) > 0);
  const double h = 2.7 * 1.1 / 40;  // longest side of the padded box / resolution
  double err = 0, mean = 0;
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i) {
    const double e = std::abs(torus_sdf(m.vertices.row(i).transpose(), c, 1.0, 0.35));
    err = std::max(err, e);
    mean += e / static_cast<double>(m.vertices.rows());
  }
  CHECK(err < 0.05 * h);
  CHECK(mean < 1e-4 * h);
}

TEST_CASE("marching cubes: genus 2 from two tori joined at the origin", "[surface]") {
  const Eigen::Vector3d c1(-1, 0, 0), c2(1, 0, 0);
  const auto f = loft::make_pointwise_function<3, double>([&](const Eigen::Vector3d& x) {
    return std::min(torus_sdf(x, c1, 1.0, 0.3), torus_sdf(x, c2, 1.0, 0.3));
  });
  Eigen::MatrixXd seeds(1, 3);
  seeds << 2.3, 0, 0;  // one seed: the walk must find the whole connected surface
  loft::SurfaceParams<double> p;
  p.resolution = 60;
  p.box_min = (Eigen::VectorXd(3) << -2.5, -1.5, -0.5).finished();
  p.box_max = (Eigen::VectorXd(3) << 2.5, 1.5, 0.5).finished();
  const Mesh m = loft::marching_cubes(f, seeds, p);
  check_clean(m);
  const auto T = loft::mesh_topology(m.vertices, m.faces);
  REQUIRE(T.components == 1);
  CHECK(T.genus[0] == 2);
}

TEST_CASE("marching cubes: two spheres, seeded and full grid", "[surface]") {
  const Eigen::Vector3d a(-1, 0, 0), b(1.2, 0.3, 0);
  const auto f = loft::make_pointwise_function<3, double>([&](const Eigen::Vector3d& x) {
    return std::min(sphere_sdf(x, a, 0.6), sphere_sdf(x, b, 0.5));
  });
  Eigen::MatrixXd seeds(2, 3);
  seeds.row(0) = (a + Eigen::Vector3d(0.6, 0, 0)).transpose();
  seeds.row(1) = (b + Eigen::Vector3d(0, 0, 0.5)).transpose();
  loft::SurfaceParams<double> p;
  p.resolution = 40;
  p.box_min = (Eigen::VectorXd(3) << -2, -1, -1).finished();
  p.box_max = (Eigen::VectorXd(3) << 2, 1, 1).finished();
  loft::SurfaceStats walk, full;
  const Mesh m = loft::marching_cubes(f, seeds, p, &walk);
  check_clean(m);
  const auto T = loft::mesh_topology(m.vertices, m.faces);
  REQUIRE(T.components == 2);
  CHECK(T.genus == std::vector<int>{0, 0});
  // The full-grid scan of the same box yields the same mesh (up to vertex order).
  p.mode = loft::SurfaceMode::FullGrid;
  const Mesh g = loft::marching_cubes(f, seeds, p, &full);
  CHECK(g.vertices.rows() == m.vertices.rows());
  CHECK(g.faces.rows() == m.faces.rows());
  CHECK(std::abs(signed_volume(g) - signed_volume(m)) < 1e-12);
  // Following the surface costs far fewer evaluations than the full grid (41 x 21 x 21 points).
  CHECK(full.grid_evaluations == 41u * 21u * 21u);
  CHECK(walk.grid_evaluations < full.grid_evaluations / 2);
  // Seeded on one sphere only: the other component is not found.
  p.mode = loft::SurfaceMode::FollowSeeds;
  const Mesh one = loft::marching_cubes(f, seeds.topRows(1), p);
  CHECK(loft::mesh_topology(one.vertices, one.faces).components == 1);
}

TEST_CASE("marching cubes: the walk leaves the seeds' box to close the surface", "[surface]") {
  const auto f = loft::make_pointwise_function<3, double>(
      [](const Eigen::Vector3d& x) { return x.norm() - 1; });
  Eigen::MatrixXd seeds(3, 3);  // a small cap of the sphere
  seeds << 0, 0, 1, 0.1, 0, 0.995, 0, 0.1, 0.995;
  loft::SurfaceParams<double> p;
  p.resolution = 4;  // cell ~ 0.03: the sphere reaches far outside the padded box (0.11 wide)
  p.walk_margin = 30;
  loft::SurfaceStats st;
  const Mesh m = loft::marching_cubes(f, seeds, p, &st);
  check_clean(m);
  CHECK_FALSE(st.hit_limit);
  // With a tight margin the walk stops and reports it; the mesh is then open.
  p.walk_margin = 1;
  const Mesh open = loft::marching_cubes(f, seeds, p, &st);
  CHECK(st.hit_limit);
  CHECK_FALSE(loft::mesh_topology(open.vertices, open.faces).closed);
}

TEST_CASE("marching cubes: exact zeros at grid points give no degenerate triangles", "[surface]") {
  // A plane-bounded box whose faces pass through lattice points: f = 0 at many corners.
  const auto f = loft::make_pointwise_function<3, double>([](const Eigen::Vector3d& x) {
    return std::max({std::abs(x.x()), std::abs(x.y()), std::abs(x.z())}) - 0.5;
  });
  Eigen::MatrixXd seeds(1, 3);
  seeds << 0.5, 0.1, 0.1;
  loft::SurfaceParams<double> p;
  p.resolution = 8;
  p.box_min = Eigen::Vector3d::Constant(-1);
  p.box_max = Eigen::Vector3d::Constant(1);
  const Mesh m = loft::marching_cubes(f, seeds, p);
  check_clean(m);
  CHECK(loft::mesh_topology(m.vertices, m.faces).genus == std::vector<int>{0});
}

TEST_CASE("marching cubes: bad input is rejected with a clear error", "[surface]") {
  const auto f = loft::make_pointwise_function<3, double>(
      [](const Eigen::Vector3d& x) { return x.norm() - 1; });
  loft::SurfaceParams<double> p;
  p.resolution = 0;
  CHECK_THROWS_AS(loft::marching_cubes(f, Eigen::MatrixXd::Zero(1, 3), p), loft::InvalidInput);
  CHECK_THROWS_AS(loft::marching_cubes(f, Eigen::MatrixXd::Zero(1, 2)), loft::InvalidInput);
  CHECK_THROWS_AS(loft::marching_cubes(f, Eigen::MatrixXd(0, 3)), loft::InvalidInput);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(1, 3);
  nan(0, 1) = std::nan("");
  CHECK_THROWS_AS(loft::marching_cubes(f, nan), loft::InvalidInput);
  const auto bad = loft::make_pointwise_function<3, double>(
      [](const Eigen::Vector3d& x) { return x.x() > 0.5 ? std::nan("") : x.norm() - 1; });
  Eigen::MatrixXd s(1, 3);
  s << 1, 0, 0;
  CHECK_THROWS_AS(loft::marching_cubes(bad, s), loft::NumericalError);
  loft::SurfaceParams<double> q;
  q.resolution = 10;
  q.progress = [](const std::string&, double) { return false; };
  CHECK_THROWS_AS(loft::marching_cubes(f, s, q), loft::Cancelled);
}

namespace {
// A user-written model of the concept with a threaded evaluate: it must receive the thread count.
struct CountingSphere {
  mutable int calls = 0;
  mutable int last_threads = -1;
  void evaluate(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3>>& Q,
                Eigen::Ref<Eigen::VectorXd> values, int threads = 0) const {
    ++calls;
    last_threads = threads;
    for (Eigen::Index i = 0; i < Q.rows(); ++i)
      values(i) = std::sqrt(Q(i, 0) * Q(i, 0) + Q(i, 1) * Q(i, 1) + Q(i, 2) * Q(i, 2)) - 1.0;
  }
};
}  // namespace

TEST_CASE("marching cubes: a threaded evaluate gets one call per batch", "[surface]") {
  static_assert(loft::is_implicit_function_v<CountingSphere, double, 3>);
  static_assert(loft::has_threaded_evaluate_v<CountingSphere, double, 3>);
  CountingSphere f;
  Eigen::MatrixXd s(1, 3);
  s << 1, 0, 0;
  loft::SurfaceParams<double> p;
  p.resolution = 12;
  p.threads = 2;
  p.box_min = Eigen::Vector3d::Constant(-1.2);
  p.box_max = Eigen::Vector3d::Constant(1.2);
  loft::SurfaceStats st;
  const Mesh m = loft::marching_cubes(f, s, p, &st);
  check_clean(m);
  CHECK(f.last_threads == 2);
  // One call per walk layer plus one per refinement step.
  CHECK(static_cast<std::size_t>(f.calls) ==
        st.layers + static_cast<std::size_t>(p.refine_iterations));
}
