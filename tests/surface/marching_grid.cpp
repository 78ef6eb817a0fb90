// The grid driver shared by marching squares (Dim = 2) and marching cubes (Dim = 3), checked
// against brute force on small random lattices: one vertex per sign-change edge at the linear
// zero, one segment / triangle pair per crossed simplex, closed and oriented output when the
// zero set stays inside the box, and the area / volume of a circle / sphere converging.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "loft/surface/marching_cubes.hpp"
#include "loft/surface/marching_squares.hpp"
#include "loft/surface/mesh_topology.hpp"
#include "loft/surface/pointwise_function.hpp"

namespace {

// Function values at the integer points of [0, n]^Dim (the lattice of a box [0, n]^Dim with
// resolution n, so h = 1), looked up at the nearest lattice point.
template <int Dim>
struct LatticeTable {
  int n = 0;
  std::vector<double> f;
  int index(const std::array<int, Dim>& p) const {
    int k = 0;
    for (int d = Dim - 1; d >= 0; --d) k = k * (n + 1) + p[std::size_t(d)];
    return k;
  }
  double at(const std::array<int, Dim>& p) const { return f[std::size_t(index(p))]; }
  double operator()(const Eigen::Matrix<double, Dim, 1>& x) const {
    std::array<int, Dim> p{};
    for (int d = 0; d < Dim; ++d) p[std::size_t(d)] = int(std::lround(x(d)));
    return at(p);
  }
  // Every lattice point, in index order.
  std::vector<std::array<int, Dim>> points(int m) const {
    std::vector<std::array<int, Dim>> out;
    int total = 1;
    for (int d = 0; d < Dim; ++d) total *= m + 1;
    for (int k = 0; k < total; ++k) {
      std::array<int, Dim> p{};
      int r = k;
      for (int d = 0; d < Dim; ++d, r /= m + 1) p[std::size_t(d)] = r % (m + 1);
      out.push_back(p);
    }
    return out;
  }
};

// Random values in [-1, 1] (a few exact zeros, which count as outside); with `inside_only`,
// positive on the boundary of the box so that the zero set does not meet it.
template <int Dim>
LatticeTable<Dim> random_table(int n, bool inside_only, std::mt19937& rng) {
  LatticeTable<Dim> T;
  T.n = n;
  std::uniform_real_distribution<double> U(-1, 1);
  for (const auto& p : T.points(n)) {
    double v = U(rng);
    if (std::abs(v) < 0.05) v = 0;
    bool boundary = false;
    for (int d = 0; d < Dim; ++d)
      boundary = boundary || p[std::size_t(d)] == 0 || p[std::size_t(d)] == n;
    if (inside_only && boundary) v = 0.1 + std::abs(v);
    T.f.push_back(v);
  }
  return T;
}

// Brute force: the point where the linear interpolant of f vanishes on every lattice edge of the
// Freudenthal split, (p, p + e_S) for a non-empty axis set S, whose end values differ in sign
// (f < 0 against f >= 0), with the parameter kept in [1e-4, 1 - 1e-4].
template <int Dim>
std::vector<Eigen::Matrix<double, Dim, 1>> sign_change_points(const LatticeTable<Dim>& T) {
  std::vector<Eigen::Matrix<double, Dim, 1>> out;
  for (const auto& p : T.points(T.n))
    for (int S = 1; S < (1 << Dim); ++S) {
      std::array<int, Dim> q = p;
      bool inside = true;
      for (int d = 0; d < Dim; ++d) {
        q[std::size_t(d)] += (S >> d) & 1;
        inside = inside && q[std::size_t(d)] <= T.n;
      }
      if (!inside) continue;
      const double fp = T.at(p), fq = T.at(q);
      if ((fp < 0) == (fq < 0)) continue;
      const double t = std::min(1 - 1e-4, std::max(1e-4, fp / (fp - fq)));
      Eigen::Matrix<double, Dim, 1> x;
      for (int d = 0; d < Dim; ++d)
        x(d) = p[std::size_t(d)] + t * (q[std::size_t(d)] - p[std::size_t(d)]);
      out.push_back(x);
    }
  return out;
}

// Brute force: the simplices marching must emit. Each cell [c, c + 1]^Dim is cut into the Dim!
// simplices 0, e_s0, e_s0 + e_s1, ... (one per axis permutation s); a crossed triangle gives one
// segment, a crossed tetrahedron one triangle (one corner apart) or two (two against two).
template <int Dim>
long expected_simplices(const LatticeTable<Dim>& T) {
  long count = 0;
  for (const auto& c : T.points(T.n - 1)) {
    std::array<int, Dim> perm{};
    for (int d = 0; d < Dim; ++d) perm[std::size_t(d)] = d;
    do {
      std::array<int, Dim> p = c;
      int inside = T.at(p) < 0 ? 1 : 0;
      for (int d = 0; d < Dim; ++d) {
        ++p[std::size_t(perm[std::size_t(d)])];
        inside += T.at(p) < 0 ? 1 : 0;
      }
      if (inside == 0 || inside == Dim + 1) continue;
      count += Dim == 3 && inside == 2 ? 2 : 1;
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
  return count;
}

struct Marched {
  Eigen::MatrixXd vertices;
  long simplices = 0;  // triangles (3D) or segments (2D)
  bool closed = false, manifold = false;
  double measure = 0;  // enclosed volume (3D) or area (2D), signed by orientation
};

template <int Dim, class Function>
Marched march(const Function& f, const loft::SurfaceParams<double>& p,
              const Eigen::MatrixXd& seeds) {
  Marched m;
  if constexpr (Dim == 3) {
    const auto mesh = loft::marching_cubes(f, seeds, p);
    m.vertices = mesh.vertices;
    m.simplices = long(mesh.faces.rows());
    const auto T = loft::mesh_topology(mesh.vertices, mesh.faces);
    m.closed = T.closed;
    m.manifold = T.manifold && T.oriented && T.isolated_vertices == 0;
    for (Eigen::Index t = 0; t < mesh.faces.rows(); ++t) {
      const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(t, 0)),
                            b = mesh.vertices.row(mesh.faces(t, 1)),
                            c = mesh.vertices.row(mesh.faces(t, 2));
      m.measure += a.dot(b.cross(c)) / 6;
    }
  } else {
    const auto curves = loft::marching_squares(f, seeds, p);
    m.vertices = curves.vertices;
    m.closed = curves.closed();
    // manifold: every vertex on exactly one chain, once (closed chains repeat their first)
    std::vector<int> seen(std::size_t(curves.vertices.rows()), 0);
    for (const auto& l : curves.lines) {
      m.simplices += long(l.size()) - 1;
      for (std::size_t k = 0; k + 1 < l.size(); ++k) {
        ++seen[std::size_t(l[k])];
        const auto u = curves.vertices.row(l[k]), v = curves.vertices.row(l[k + 1]);
        m.measure += (u(0) * v(1) - u(1) * v(0)) / 2;
      }
    }
    m.manifold = std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; });
  }
  return m;
}

template <int Dim>
void check_random_lattices(bool inside_only) {
  std::mt19937 rng(inside_only ? 11u : 7u);
  int nonempty = 0;
  for (int trial = 0; trial < (Dim == 2 ? 60 : 25); ++trial) {
    const int n = 2 + int(rng() % (Dim == 2 ? 7 : 3));
    const auto T = random_table<Dim>(n, inside_only, rng);
    const auto f = loft::make_pointwise_function<Dim, double>(
        [&T](const Eigen::Matrix<double, Dim, 1>& x) { return T(x); });
    loft::SurfaceParams<double> p;
    p.mode = loft::SurfaceMode::FullGrid;
    p.resolution = n;
    p.refine_iterations = 0;
    p.box_min = Eigen::VectorXd::Zero(Dim);
    p.box_max = Eigen::VectorXd::Constant(Dim, n);
    const Marched m = march<Dim>(f, p, Eigen::MatrixXd(0, Dim));
    const auto expected = sign_change_points<Dim>(T);
    CAPTURE(Dim, trial, n);
    // one vertex per sign-change edge, at the zero of the linear interpolant, none elsewhere
    REQUIRE(m.vertices.rows() == Eigen::Index(expected.size()));
    std::vector<int> hits(expected.size(), 0);
    for (Eigen::Index i = 0; i < m.vertices.rows(); ++i) {
      int found = 0;
      for (std::size_t k = 0; k < expected.size(); ++k)
        if ((m.vertices.row(i).transpose() - expected[k]).norm() < 1e-12) ++hits[k], ++found;
      CHECK(found == 1);
    }
    CHECK(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
    CHECK(m.simplices == expected_simplices<Dim>(T));
    if (inside_only && m.simplices > 0) {  // (n = 2 in 3D: one interior point, maybe >= 0)
      ++nonempty;
      CHECK(m.closed);
      CHECK(m.manifold);
      // oriented with the inside (f < 0) enclosed: the signed measure is positive
      CHECK(m.measure > 0);
    }
  }
  if (inside_only) CHECK(nonempty > 10);
}

// |enclosed measure - exact| of the disk / ball of radius r around an off-grid centre.
template <int Dim>
double measure_error(int resolution) {
  const Eigen::Matrix<double, Dim, 1> c = Eigen::Matrix<double, Dim, 1>::Constant(0.03);
  const double r = 0.8;
  const auto f = loft::make_pointwise_function<Dim, double>(
      [&](const Eigen::Matrix<double, Dim, 1>& x) { return (x - c).norm() - r; });
  Eigen::MatrixXd seeds = Eigen::MatrixXd::Zero(1, Dim);
  seeds(0, 0) = c(0) + r;
  for (int d = 1; d < Dim; ++d) seeds(0, d) = c(d);
  loft::SurfaceParams<double> p;
  p.resolution = resolution;
  p.refine_iterations = 2;
  p.box_min = Eigen::VectorXd::Constant(Dim, -1);
  p.box_max = Eigen::VectorXd::Constant(Dim, 1);
  const Marched m = march<Dim>(f, p, seeds);
  REQUIRE(m.closed);
  const double exact = Dim == 2 ? M_PI * r * r : 4.0 / 3.0 * M_PI * r * r * r;
  return std::abs(m.measure - exact) / exact;
}

template <int Dim>
void check_convergence() {
  // The vertices are on the circle / sphere; the error is that of the inscribed polygon /
  // polyhedron, O(h^2): halving h must divide it by clearly more than 2.
  const double e8 = measure_error<Dim>(8), e16 = measure_error<Dim>(16),
               e32 = measure_error<Dim>(32);
  CAPTURE(Dim, e8, e16, e32);
  CHECK(e16 < e8 / 2.5);
  CHECK(e32 < e16 / 2.5);
  CHECK(e32 < 2e-3);
}

}  // namespace

TEST_CASE("marching grid driver: random lattices match brute force (2D and 3D)", "[surface]") {
  SECTION("the zero set may meet the box") {
    check_random_lattices<2>(false);
    check_random_lattices<3>(false);
  }
  SECTION("the zero set inside the box: closed, manifold, oriented") {
    check_random_lattices<2>(true);
    check_random_lattices<3>(true);
  }
}

TEST_CASE("marching grid driver: circle area and sphere volume converge", "[surface]") {
  check_convergence<2>();
  check_convergence<3>();
}

TEST_CASE("marching grid driver: errors name the function called", "[surface]") {
  const auto nan2 = loft::make_pointwise_function<2, double>(
      [](const Eigen::Vector2d& x) { return x.x() > 0.5 ? std::nan("") : x.norm() - 1; });
  const auto nan3 = loft::make_pointwise_function<3, double>(
      [](const Eigen::Vector3d& x) { return x.x() > 0.5 ? std::nan("") : x.norm() - 1; });
  const Eigen::MatrixXd s2 = Eigen::RowVector2d(1, 0), s3 = Eigen::RowVector3d(1, 0, 0);
  CHECK_THROWS_WITH(loft::marching_squares(nan2, s2),
                    Catch::StartsWith("loft::marching_squares: the implicit function returned"));
  CHECK_THROWS_WITH(loft::marching_cubes(nan3, s3),
                    Catch::StartsWith("loft::marching_cubes: the implicit function returned"));
  // NaN only off the lattice: thrown by the refinement, named the same
  const auto off2 = loft::make_pointwise_function<2, double>([](const Eigen::Vector2d& x) {
    const auto on_lattice = [](double u) {  // lattice of the box below: -1.2 + 0.12 k
      const double k = (u + 1.2) / 0.12;
      return std::abs(k - std::round(k)) < 1e-6;
    };
    return on_lattice(x.x()) && on_lattice(x.y()) ? x.norm() - 1 : std::nan("");
  });
  loft::SurfaceParams<double> p;
  p.resolution = 20;
  p.box_min = Eigen::VectorXd::Constant(2, -1.2);
  p.box_max = Eigen::VectorXd::Constant(2, 1.2);
  REQUIRE(p.refine_iterations > 0);
  CHECK_THROWS_WITH(loft::marching_squares(off2, s2, p),
                    Catch::StartsWith("loft::marching_squares:"));
  CHECK_THROWS_WITH(loft::marching_squares(nan2, Eigen::MatrixXd::Zero(1, 3)),
                    Catch::StartsWith("loft::marching_squares: seeds must be #S x 2"));
  CHECK_THROWS_WITH(loft::marching_cubes(nan3, Eigen::MatrixXd(0, 3)),
                    Catch::StartsWith("loft::marching_cubes:"));
}
