// Tests of the repair report: certified Hausdorff distances between curve sets (analytic cases,
// dense sampling), per-label region topology from curves (hand-made planes, and an independent
// raster count through loft::label_topology), and repair_report on synthetic networks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "loft/core/simplex_mesh.hpp"
#include "loft/curves/curve_distance.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair.hpp"
#include "loft/repair/native_triangulation.hpp"
#include "loft/repair/repair_report.hpp"
#include "loft/repair/synthetic_network.hpp"
#include "loft/repair/topology_sites.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/simplicial_complex.hpp"

#include "grid_fixture.hpp"
#include "line_agreement.hpp"
#include "loft/sections/consistency.hpp"
#include "loft/sections/section_input.hpp"
#include "repair_checks.hpp"

namespace {
using Plane = loft::CurvePlane<double>;

// A plane z = 0 from 2D points and (a, b, left, right) edges.
Plane plane_z(const std::vector<Eigen::Vector2d>& pts, const std::vector<Eigen::Vector4i>& e) {
  Plane p;
  p.vertices.resize(Eigen::Index(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i)
    p.vertices.row(Eigen::Index(i)) << pts[i](0), pts[i](1), 0;
  p.edges.resize(Eigen::Index(e.size()), 2);
  p.labels.resize(Eigen::Index(e.size()), 2);
  for (std::size_t k = 0; k < e.size(); ++k) {
    p.edges.row(Eigen::Index(k)) << e[k](0), e[k](1);
    p.labels.row(Eigen::Index(k)) << e[k](2), e[k](3);
  }
  return p;
}

// Appends a closed polygon (counter-clockwise if ccw) with `inside` on its inner side.
void add_polygon(std::vector<Eigen::Vector2d>& pts, std::vector<Eigen::Vector4i>& e,
                 const std::vector<Eigen::Vector2d>& poly, int inside, int outside) {
  const int base = int(pts.size()), m = int(poly.size());
  double area = 0;
  for (int i = 0; i < m; ++i) {
    const auto& a = poly[std::size_t(i)];
    const auto& b = poly[std::size_t((i + 1) % m)];
    area += a(0) * b(1) - b(0) * a(1);
  }
  for (const auto& q : poly) pts.push_back(q);
  for (int i = 0; i < m; ++i)  // left of a -> b is the inside of a ccw polygon
    e.push_back(area > 0 ? Eigen::Vector4i(base + i, base + (i + 1) % m, inside, outside)
                         : Eigen::Vector4i(base + i, base + (i + 1) % m, outside, inside));
}

std::vector<Eigen::Vector2d> circle(double cx, double cy, double r, int n, double phase = 0) {
  std::vector<Eigen::Vector2d> c;
  for (int i = 0; i < n; ++i) {
    const double t = phase + 2 * M_PI * i / n;
    c.emplace_back(cx + r * std::cos(t), cy + r * std::sin(t));
  }
  return c;
}

std::vector<Eigen::Vector2d> square(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// Dense sampling estimate of the directed distance (a lower bound of the true one).
double sampled_directed(const Plane& a, const Plane& b, int samples) {
  double worst = 0;
  for (Eigen::Index e = 0; e < a.edges.rows(); ++e)
    for (int s = 0; s <= samples; ++s) {
      const double t = double(s) / samples;
      const Eigen::Vector3d x = (1 - t) * a.vertices.row(a.edges(e, 0)).transpose() +
                                t * a.vertices.row(a.edges(e, 1)).transpose();
      double best = 1e300;
      for (Eigen::Index f = 0; f < b.edges.rows(); ++f)
        best = std::min(best, loft::detail::point_segment_distance3<double>(
                                  x, b.vertices.row(b.edges(f, 0)).transpose(),
                                  b.vertices.row(b.edges(f, 1)).transpose()));
      worst = std::max(worst, best);
    }
  return worst;
}

// Independent region count: label grid points by casting a ray and taking the side of the
// first edge hit (label 0 if none), triangulate the grid, and count with loft::label_topology.
loft::LabelTopology raster_topology(const Plane& p, int n, int res) {
  Eigen::Vector3d nn = p.normal.normalized();
  const Eigen::Vector3d ax =
      std::abs(nn(0)) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d fu = nn.cross(ax).normalized(), fv = nn.cross(fu);
  std::vector<Eigen::Vector2d> q(std::size_t(p.vertices.rows()));
  Eigen::Vector2d lo(1e300, 1e300), hi = -lo;
  for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
    const Eigen::Vector3d x = p.vertices.row(i).transpose();
    q[std::size_t(i)] = Eigen::Vector2d(x.dot(fu), x.dot(fv));
    lo = lo.cwiseMin(q[std::size_t(i)]);
    hi = hi.cwiseMax(q[std::size_t(i)]);
  }
  const Eigen::Vector2d pad = 0.1 * (hi - lo) + Eigen::Vector2d(1e-3, 1e-3);
  lo -= pad;
  hi += pad;
  const Eigen::Vector2d dir(1, 0.0137);
  Eigen::MatrixXd V(res * res, 2);
  Eigen::VectorXi L(res * res);
  for (int j = 0; j < res; ++j)
    for (int i = 0; i < res; ++i) {
      const Eigen::Vector2d x(lo(0) + (hi(0) - lo(0)) * (i + 0.31) / res,
                              lo(1) + (hi(1) - lo(1)) * (j + 0.47) / res);
      V.row(j * res + i) = x.transpose();
      double tbest = 1e300;
      int label = 0;
      for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
        const Eigen::Vector2d a = q[std::size_t(p.edges(e, 0))], b = q[std::size_t(p.edges(e, 1))];
        const Eigen::Vector2d ab = b - a;
        const double den = dir(0) * (-ab(1)) - dir(1) * (-ab(0));
        if (std::abs(den) < 1e-300) continue;
        const Eigen::Vector2d r = a - x;
        const double t = (r(0) * (-ab(1)) - r(1) * (-ab(0))) / den;
        const double s = (dir(0) * r(1) - dir(1) * r(0)) / den;
        if (t > 0 && s >= 0 && s <= 1 && t < tbest) {
          tbest = t;
          const double side = ab(0) * (x(1) - a(1)) - ab(1) * (x(0) - a(0));
          label = side > 0 ? p.labels(e, 0) : p.labels(e, 1);
        }
      }
      L(j * res + i) = label;
    }
  Eigen::MatrixXi T(2 * (res - 1) * (res - 1), 3);
  int t = 0;
  for (int j = 0; j + 1 < res; ++j)
    for (int i = 0; i + 1 < res; ++i) {
      const int a = j * res + i, b = a + 1, c = a + res, d = c + 1;
      T.row(t++) << a, b, d;
      T.row(t++) << a, d, c;
    }
  loft::SimplexMesh<double, 2, 2> mesh(V, T);
  return loft::label_topology(loft::SimplicialComplex(mesh), L, n);
}

using loft_test::nested_shape;  // the synthetic setup shared with pipeline.cpp
using loft_test::small_params;
using loft_test::three_planes;
}  // namespace

TEST_CASE("report: Hausdorff distance on analytic cases", "[repair][report]") {
  std::vector<Eigen::Vector2d> pa, pb;
  std::vector<Eigen::Vector4i> ea, eb;
  SECTION("parallel segments") {
    const Plane a = plane_z({{0, 0}, {3, 0}}, {{0, 1, 1, 0}});
    const Plane b = plane_z({{0, 0.25}, {3, 0.25}}, {{0, 1, 1, 0}});
    CHECK(loft::curve_hausdorff(a, b) == Approx(0.25).epsilon(1e-5));
  }
  SECTION("a gap in the middle of an edge: vertices alone see distance 0") {
    // a = [0, 10] on the x axis, b = [0, 4] and [6, 10]: every vertex of one lies on the other,
    // the true distance is 1 (from x = 5 to the nearest end of b).
    const Plane a = plane_z({{0, 0}, {10, 0}}, {{0, 1, 1, 0}});
    const Plane b = plane_z({{0, 0}, {4, 0}, {6, 0}, {10, 0}}, {{0, 1, 1, 0}, {2, 3, 1, 0}});
    const double h = loft::curve_hausdorff(a, b);
    CHECK(h == Approx(1.0).epsilon(1e-5));
    CHECK(h <= 1.0);  // certified lower end
    CHECK(loft::curve_hausdorff(b, a) == Approx(h));
  }
  SECTION("square inscribed in a circle") {
    // a unit circle (fine polygon) and its inscribed square: both directed distances are
    // 1 − cos(π/4) (edge midpoint of the square, and the circle point above it). 1000 sides:
    // a multiple of 8, so the polygon has a vertex on the circle above each edge midpoint and
    // the expected value is exact (4000 sides took two minutes under the sanitizers).
    add_polygon(pa, ea, circle(0, 0, 1, 1000), 1, 0);
    add_polygon(pb, eb, circle(0, 0, 1, 4), 1, 0);
    const double expect = 1 - std::cos(M_PI / 4);
    const double h = loft::curve_hausdorff(plane_z(pa, ea), plane_z(pb, eb));
    CHECK(h == Approx(expect).epsilon(1e-4));
    // square to circle only: the maximum is at the midpoint of each square edge (not a vertex)
    const double d = loft::detail::directed_curve_distance(plane_z(pb, eb), plane_z(pa, ea), 1e-9);
    CHECK(d == Approx(expect).epsilon(1e-4));
  }
  SECTION("concentric squares") {
    // side 1 inside side 2, same centre: outer corner to inner corner sqrt(0.5)
    add_polygon(pa, ea, square(0, 0, 1, 1), 1, 0);
    add_polygon(pb, eb, square(-0.5, -0.5, 1.5, 1.5), 1, 0);
    CHECK(loft::curve_hausdorff(plane_z(pa, ea), plane_z(pb, eb)) ==
          Approx(std::sqrt(0.5)).epsilon(1e-5));
  }
  SECTION("empty sets and bad tolerance") {
    const Plane a = plane_z({{0, 0}, {1, 0}}, {{0, 1, 1, 0}});
    const Plane empty;
    CHECK(loft::curve_hausdorff(empty, empty) == 0);
    CHECK(std::isinf(loft::curve_hausdorff(a, empty)));
    CHECK_THROWS_AS(loft::curve_hausdorff(a, a, 0.0), loft::InvalidInput);
    CHECK(loft::curve_hausdorff(a, a) == 0);
  }
}

TEST_CASE("report: Hausdorff distance against dense sampling on random polylines",
          "[repair][report]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector2d> pa, pb;
    for (int i = 0; i < 6; ++i) pa.emplace_back(u(rng), u(rng));
    for (int i = 0; i < 9; ++i) pb.emplace_back(u(rng), u(rng));
    std::vector<Eigen::Vector4i> ea, eb;
    for (int i = 0; i + 1 < 6; ++i) ea.push_back({i, i + 1, 1, 0});
    for (int i = 0; i + 1 < 9; ++i) eb.push_back({i, i + 1, 1, 0});
    const Plane a = plane_z(pa, ea), b = plane_z(pb, eb);
    const double rel = 1e-7;
    const double h = loft::curve_hausdorff(a, b, rel);
    const int samples = 4000;  // edges are at most 2 sqrt(2) long: sampling error <= 3.6e-4
    const double s = std::max(sampled_directed(a, b, samples), sampled_directed(b, a, samples));
    CHECK(h >= s - 1e-9);           // the branch and bound finds at least what sampling finds
    CHECK(h <= s + 3.6e-4 + 1e-6);  // and no more than sampling's error above it
    CHECK(loft::curve_hausdorff(b, a, rel) == Approx(h).margin(1e-6));
  }
}

TEST_CASE("report: Hausdorff distance of identical and partly identical curves",
          "[repair][report]") {
  // The pieces that lie on the other curve set are bounded by 0 (convexity of the distance to one
  // segment) and dropped: an identical curve gives exactly 0 (every vertex is an end point of an
  // edge of the other set), and one moved vertex gives the dense-sampling value.
  std::vector<Eigen::Vector2d> pa;
  std::vector<Eigen::Vector4i> ea;
  add_polygon(pa, ea, circle(0, 0, 1, 64), 1, 0);
  const Plane a = plane_z(pa, ea);
  CHECK(loft::curve_hausdorff(a, a, 1e-9) == 0.0);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> pick(0, 63);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<Eigen::Vector2d> pb = pa;
    const int moved = pick(rng);
    pb[std::size_t(moved)] += Eigen::Vector2d(u(rng), u(rng));
    const Plane b = plane_z(pb, ea);
    const double h = loft::curve_hausdorff(a, b, 1e-7);
    // edges are at most 0.17 long (0.098 + the move): 400 samples per edge err by at most
    // 0.17 / 800 < 2.2e-4 below the true value (the distance is 1-Lipschitz)
    const double s = std::max(sampled_directed(a, b, 400), sampled_directed(b, a, 400));
    CHECK(h >= s - 1e-9);
    CHECK(h <= s + 2.2e-4 + 1e-6);
    CHECK(h > 0);
  }
}

TEST_CASE("report: region topology from curves, hand-made planes", "[repair][report]") {
  std::vector<Eigen::Vector2d> pts;
  std::vector<Eigen::Vector4i> e;
  SECTION("one disk") {
    add_polygon(pts, e, circle(0, 0, 1, 12), 1, 0);
    const auto t = loft::curve_plane_topology(plane_z(pts, e), 2);
    CHECK(t.to_string(2) == "0:[h1] 1:[h0]");
  }
  SECTION("clockwise loops are read with their stored labels") {
    auto c = circle(0, 0, 1, 12);
    std::reverse(c.begin(), c.end());
    add_polygon(pts, e, c, 1, 0);  // add_polygon puts label 1 inside whatever the orientation
    CHECK(loft::curve_plane_topology(plane_z(pts, e), 2).to_string(2) == "0:[h1] 1:[h0]");
  }
  SECTION("annulus with a core and a second ring") {
    // label 1 ring around a label-0 hole that holds a label-2 disk; a separate label-1 disk with
    // two label-0 holes
    add_polygon(pts, e, circle(0, 0, 2, 16), 1, 0);
    add_polygon(pts, e, circle(0, 0, 1, 16), 0, 1);
    add_polygon(pts, e, circle(0, 0, 0.5, 16), 2, 0);
    add_polygon(pts, e, square(4, -1, 8, 1), 1, 0);
    add_polygon(pts, e, square(4.5, -0.5, 5.5, 0.5), 0, 1);
    add_polygon(pts, e, square(6.5, -0.5, 7.5, 0.5), 0, 1);
    const auto t = loft::curve_plane_topology(plane_z(pts, e), 3);
    // label 0: the unbounded part (2 holes), the ring's hole (1 hole: the core), two square holes
    CHECK(t.to_string(2) == "0:[h0 h0 h1 h2] 1:[h1 h2] 2:[h0]");
    CHECK(t == raster_topology(plane_z(pts, e), 3, 300));
  }
  SECTION("a disk split in two labels (junctions of degree 3)") {
    // square [0,2]x[0,1] split at x = 1: left half label 1, right half label 2
    pts = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}};
    e = {{0, 1, 1, 0}, {1, 2, 2, 0}, {2, 3, 2, 0}, {3, 4, 2, 0},
         {4, 5, 1, 0}, {5, 0, 1, 0}, {1, 4, 1, 2}};
    const auto t = loft::curve_plane_topology(plane_z(pts, e), 3);
    CHECK(t.to_string(2) == "0:[h1] 1:[h0] 2:[h0]");
    CHECK(t == raster_topology(plane_z(pts, e), 3, 200));
  }
  SECTION("bad input") {
    add_polygon(pts, e, circle(0, 0, 1, 12), 1, 0);
    CHECK_THROWS_AS(loft::curve_plane_topology(plane_z(pts, e), 1), loft::InvalidInput);
    e[3](3) = 2;  // one edge claims another outside label: the traced cycle changes label
    CHECK_THROWS_AS(loft::curve_plane_topology(plane_z(pts, e), 3), loft::InvalidInput);
  }
}

TEST_CASE("report: an already consistent input changes nothing", "[repair][report]") {
  // noise 0: the planes cut the same spheres, fine polygons so that they agree on the lines
  const auto net = loft_test::nested_network(0.0, 1, 96);
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, small_params());
  const auto& s = repair.stats();
  CHECK(s.inconsistent_after == 0);
  const auto r = loft::repair_report(net, repair.result());
  REQUIRE(r.planes.size() == 3);
  CHECK(r.topology_changes == 0);
  for (const auto& p : r.planes) {
    CHECK_FALSE(p.changed());
    // the shell is an annulus with the core inside its hole
    CHECK(p.before.to_string(2) == "0:[h1] 1:[h1] 2:[h0]");
    CHECK(p.after == p.before);
    // the output is the interface of the signed distances on a mesh of this resolution
    CHECK(p.hausdorff < 0.1);
  }
  WARN("consistent input: inconsistent_before " << s.inconsistent_before << ", max Hausdorff "
                                                << r.max_hausdorff);
}

namespace {
// The report of two perturbed networks against the topology counted on a `res` x `res` raster of
// each plane (ray casting to the nearest curve edge) and a dense sampling of the curves.
void check_against_raster(int res) {
  int planes_checked = 0;
  for (unsigned seed : {1u, 2u}) {
    const auto net = loft_test::nested_network(0.06, seed);
    loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
    repair.compute(net, small_params());
    REQUIRE(repair.stats().inconsistent_before > 0);
    REQUIRE(repair.stats().inconsistent_after == 0);
    const auto& out = repair.result();
    const auto r = loft::repair_report(net, out);
    int changes = 0;
    for (std::size_t k = 0; k < net.planes.size(); ++k) {
      const auto before = raster_topology(net.planes[k], 3, res);
      const auto after = raster_topology(out.planes[k], 3, res);
      INFO("seed " << seed << " plane " << k << ": curves " << r.planes[k].after.to_string(2)
                   << ", raster " << after.to_string(2));
      CHECK(r.planes[k].before == before);
      CHECK(r.planes[k].after == after);
      const auto sb = before.signature(), sa = after.signature();
      std::vector<int> changed;
      for (int l = 0; l < 3; ++l)
        if (sb[std::size_t(l)] != sa[std::size_t(l)]) changed.push_back(l);
      CHECK(r.planes[k].changed_labels == changed);
      changes += int(changed.size());
      // Hausdorff against dense sampling of both curve sets
      const double s = std::max(sampled_directed(net.planes[k], out.planes[k], 64),
                                sampled_directed(out.planes[k], net.planes[k], 64));
      CHECK(r.planes[k].hausdorff >= s - 1e-9);
      CHECK(r.planes[k].hausdorff < 0.3);
      ++planes_checked;
    }
    CHECK(r.topology_changes == changes);
  }
  CHECK(planes_checked == 6);
}
}  // namespace

TEST_CASE("report: perturbed networks against an independent raster count", "[repair][report]") {
  check_against_raster(120);
}

TEST_CASE("report: perturbed networks against a raster count at twice the resolution",
          "[repair][report][.slow]") {
  check_against_raster(240);
}

TEST_CASE("report: bad input", "[repair][report]") {
  auto net = loft::synthetic_sphere_network(nested_shape(), three_planes(), 0.0, 1);
  auto fewer = net;
  fewer.planes.pop_back();
  CHECK_THROWS_AS(loft::repair_report(net, fewer), loft::InvalidInput);
  CHECK_THROWS_AS(loft::synthetic_sphere_network(nested_shape(), three_planes(), -1.0, 1),
                  loft::InvalidInput);
  CHECK_THROWS_AS(loft::synthetic_sphere_network({{Eigen::Vector3d::Zero(), 0.0, 1, 0}},
                                                 three_planes(), 0.0, 1),
                  loft::InvalidInput);
}

// issue 14, part 2: the report is optional, so a plane whose region topology cannot be computed
// (here an open curve: the first edge of a circle removed, so its boundary cycle changes label
// at the open end, the defect the issue saw) makes the report partial, not a failure: that plane
// keeps its Hausdorff distance and says why its topology is missing, the other planes are
// complete. The same on the input side (a library caller may pass a network the reader would
// reject).
TEST_CASE("report: a plane whose topology fails makes the report partial", "[repair][report]") {
  // input: the perturbed nested spheres; output: every plane's curves scaled by 1.02 about their
  // centroid c (so 0 < H <= 0.02 max |v - c|; not the input itself: the certified distance
  // between identical curves is slow), and plane 1 without its first edge. Distances certified
  // to 1e-4 of the diagonal (a lower bound of the true one, enough for the bounds below; 1e-6
  // took 100 s under the sanitizers)
  const auto net = loft::synthetic_sphere_network(nested_shape(), three_planes(), 0.05, 1);
  auto scaled = net;
  std::vector<double> reach;
  for (auto& p : scaled.planes) {
    const Eigen::RowVector3d c = p.vertices.colwise().mean();
    double r = 0;
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      r = std::max(r, (p.vertices.row(i) - c).norm());
      p.vertices.row(i) = c + 1.02 * (p.vertices.row(i) - c);
    }
    reach.push_back(0.02 * r);
  }
  auto open = scaled;
  auto& q = open.planes[1];
  const Eigen::Index ne = q.edges.rows() - 1;
  q.edges = Eigen::Matrix<int, Eigen::Dynamic, 2>(q.edges.bottomRows(ne));
  q.labels = Eigen::Matrix<int, Eigen::Dynamic, 2>(q.labels.bottomRows(ne));
  // the defect: curve_plane_topology rejects the plane
  CHECK_THROWS_AS(loft::curve_plane_topology(q, 3), loft::InvalidInput);
  loft::RepairReport r;
  REQUIRE_NOTHROW(r = loft::repair_report(net, open, 3, 1e-4));
  REQUIRE(r.planes.size() == 3);
  CHECK_FALSE(r.complete());
  CHECK(r.topology_unknown == 1);
  const auto& bad = r.planes[1];
  CHECK_FALSE(bad.topology_known());
  CHECK(bad.topology_error.rfind("output: ", 0) == 0);
  CHECK(bad.topology_error.find("boundary cycle") != std::string::npos);
  CHECK(bad.changed_labels.empty());
  CHECK(bad.before == loft::curve_plane_topology(net.planes[1], 3));  // the side that worked
  CHECK(bad.after.labels.empty());
  // the distance is still there: the removed edge's points are within half its length of its
  // two ends, which are still on the curve
  const Eigen::RowVector3d a = scaled.planes[1].vertices.row(scaled.planes[1].edges(0, 0));
  const Eigen::RowVector3d b = scaled.planes[1].vertices.row(scaled.planes[1].edges(0, 1));
  CHECK(bad.hausdorff > 0);
  CHECK(bad.hausdorff <= reach[1] + (a - b).norm() / 2 + 1e-9);
  CHECK(r.max_hausdorff >= bad.hausdorff);
  for (int k : {0, 2}) {
    const auto& pr = r.planes[std::size_t(k)];
    CHECK(pr.topology_known());
    CHECK(pr.hausdorff > 0);
    CHECK(pr.hausdorff <= reach[std::size_t(k)] + 1e-9);
    CHECK_FALSE(pr.changed());  // scaling keeps the topology
    CHECK(pr.before == loft::curve_plane_topology(net.planes[std::size_t(k)], 3));
  }
  CHECK(r.topology_changes == 0);
  // the input side, and both sides at once
  const auto rin = loft::repair_report(open, net, 3, 1e-4);
  CHECK(rin.topology_unknown == 1);
  CHECK(rin.planes[1].topology_error.rfind("input: ", 0) == 0);
  CHECK(rin.planes[1].before.labels.empty());
  auto open2 = net;
  open2.planes[1] = open.planes[1];
  open2.planes[1].vertices = net.planes[1].vertices;
  const auto both = loft::repair_report(open2, open, 3, 1e-4);
  CHECK(both.topology_unknown == 1);
  CHECK(both.planes[1].topology_error.find("input: ") == 0);
  CHECK(both.planes[1].topology_error.find("; output: ") != std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Topology sites (loft::TopologySiteAnalysis) on two-plane networks with analytic answers.
namespace {
// A curve plane through the origin with normal n, from polygons in the plane's 2D frame
// (u, v) = (x, y) for z = 0 and (x, z) for y = 0; label `inside` inside each polygon.
loft::CurvePlane<double> polygons_plane(const Eigen::Vector3d& n,
                                        const std::vector<std::vector<Eigen::Vector2d>>& polys,
                                        int inside) {
  std::vector<Eigen::Vector2d> pts;
  std::vector<Eigen::Vector4i> e;
  for (const auto& poly : polys) add_polygon(pts, e, poly, inside, 0);
  Plane p = plane_z(pts, e);
  p.normal = n;
  p.offset = 0;
  if (n.isApprox(Eigen::Vector3d::UnitY()))
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      const double y = p.vertices(i, 1);
      p.vertices(i, 1) = 0;
      p.vertices(i, 2) = y;
    }
  return p;
}

// Plane A (z = 0) with the label-1 polygons `a`, plane B (y = 0) with `b`, normalised.
loft::CurveNetwork<double> two_plane_network(const std::vector<std::vector<Eigen::Vector2d>>& a,
                                             const std::vector<std::vector<Eigen::Vector2d>>& b) {
  loft::CurveNetwork<double> net;
  net.planes.push_back(polygons_plane(Eigen::Vector3d::UnitZ(), a, 1));
  net.planes.push_back(polygons_plane(Eigen::Vector3d::UnitY(), b, 1));
  loft::normalize_curve_network(net, "two planes");
  return net;
}

// small_params() at the finer sizes of the two-plane networks
loft::RepairParams<double> two_plane_params() {
  auto p = small_params();
  p.step = 0.02;
  p.max_area = 0.005;
  return p;
}

// Independent check of a labelling of every plane: consistent on the shared vertices, and its
// per-plane topology (loft::label_topology on the plane triangulations).
std::vector<loft::LabelTopology> topology_of(const loft::Discretization<double>& disc,
                                             const std::vector<std::vector<int>>& labels, int n,
                                             int& inconsistent) {
  std::vector<loft::LabelTopology> out;
  for (std::size_t p = 0; p < disc.planes.size(); ++p) {
    loft::SimplexMesh<double, 2, 2> mesh(disc.planes[p].vertices, disc.planes[p].triangles);
    Eigen::VectorXi L(Eigen::Index(labels[p].size()));
    for (std::size_t v = 0; v < labels[p].size(); ++v) L(Eigen::Index(v)) = labels[p][v];
    out.push_back(loft::label_topology(loft::SimplicialComplex(mesh), L, n));
  }
  inconsistent = 0;
  for (const auto& hs : disc.holders) {
    bool bad = false;
    for (const auto& h : hs)
      bad = bad || labels[std::size_t(h.first)][std::size_t(h.second)] !=
                       labels[std::size_t(hs[0].first)][std::size_t(hs[0].second)];
    inconsistent += bad;
  }
  return out;
}
}  // namespace

TEST_CASE("topology sites: a gap that consistency forces closed", "[repair][report][sites]") {
  // Plane A (z = 0): two label-1 disks of radius 0.55 at x = ±0.6, so the line y = z = 0 reads
  // 0 | 1 | 0 | 1 | 0 with a background gap at |x| < 0.05. Plane B (y = 0): one label-1 disk of
  // radius 1.15 at the origin, so the same line reads 0 | 1 | 0 with no gap. Consistency forces
  // either A to close the gap (A's disks merge: label 1 loses a component, label 0 a hole) or B to
  // open it (a background island inside B's disk: B's label 1 gains a hole, label 0 a component).
  const auto net = two_plane_network({circle(-0.6, 0, 0.55, 64), circle(0.6, 0, 0.55, 64)},
                                     {circle(0, 0, 1.15, 96)});
  const auto params = two_plane_params();
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, params);
  REQUIRE(repair.stats().inconsistent_before > 0);
  REQUIRE(repair.stats().inconsistent_after == 0);
  const auto report = loft::repair_report(net, repair.result(), 2);
  loft::TopologySiteAnalysis<double> a;
  a.compute(repair);
  CHECK(a.reconstruction_error() < 1e-8);
  // the curves and the vertex labelling agree on what changed
  CHECK(a.changed() == report.changed_pairs());
  CHECK(a.topology_before(0).to_string(2) == "0:[h2] 1:[h0 h0]");
  CHECK(a.topology_before(1).to_string(2) == "0:[h1] 1:[h0]");
  // whichever plane the repair changed, each site is at the gap, on its line, and forced
  REQUIRE_FALSE(a.sites().empty());
  for (const auto& s : a.sites()) {
    INFO(s.summary);
    CHECK(s.event == (s.plane == 0 ? loft::TopologyEvent::Merge : loft::TopologyEvent::Birth));
    CHECK(s.position.norm() < 0.1);
    CHECK(s.inconsistent_distance < 0.05);  // the gap's line vertices were inconsistent
    REQUIRE_FALSE(s.evidence.empty());
    const auto& e = s.evidence.front();
    CHECK(e.distance < 0.05);
    CHECK(e.other_plane == 1 - s.plane);
    CHECK(e.pattern);
    CHECK(e.disagreements > 0);
    CHECK((s.plane == 0 ? e.this_runs : e.other_runs) == "1|0|1");  // A's gap
    CHECK((s.plane == 0 ? e.other_runs : e.this_runs) == "1");      // B has none
    CHECK(s.verdict == loft::SiteVerdict::Forced);
    // keeping this plane changes the other plane instead (checked independently)
    const auto& cf = s.counterfactual;
    REQUIRE(cf.feasible);
    CHECK_FALSE(cf.pinned.empty());
    int bad = -1;
    const auto topo = topology_of(repair.discretization(), cf.labels, 2, bad);
    CHECK(bad == 0);
    CHECK(topo[std::size_t(s.plane)] == a.topology_before(s.plane));
    const int other = 1 - s.plane;
    CHECK_FALSE(topo[std::size_t(other)] == a.topology_before(other));
    CHECK_FALSE(cf.new_changes.empty());
    for (const auto& c : cf.new_changes) CHECK(c.first == other);
    // the same with a smooth change (the site's vertices off the line fixed too): the site is
    // kept, the other plane changes instead, and it costs more than the repair
    const auto& k = s.keep;
    REQUIRE(k.computed);
    CHECK(k.keeps);
    CHECK(k.inconsistent == 0);
    bool other_changes = false;
    for (const auto& c : k.changed) other_changes = other_changes || c.first == other;
    CHECK(other_changes);
    CHECK(k.energy > k.energy_repair);
    // compute() shares one counterfactual and one keep cost among the sites with the same
    // pins and kept vertices: each equals the public call's own computation
    const auto cf2 = a.counterfactual(cf.pinned, cf.pin_labels);
    CHECK(cf2.energy == cf.energy);
    CHECK(cf2.flips == cf.flips);
    CHECK(cf2.labels == cf.labels);
    CHECK(cf2.changed == cf.changed);
    CHECK(cf2.new_changes == cf.new_changes);
    const auto k2 = a.keep_cost(s, cf.pinned, cf.pin_labels);
    CHECK(k2.energy == k.energy);
    CHECK(k2.flips == k.flips);
    CHECK(k2.runs == k.runs);
    CHECK(k2.keeps == k.keeps);
    CHECK(k2.changed == k.changed);
    CHECK(k2.constrained == k.constrained);
    REQUIRE(k2.functions.size() == k.functions.size());
    for (std::size_t q = 0; q < k.functions.size(); ++q)
      CHECK(k2.functions[q].cwiseEqual(k.functions[q]).all());
  }
  // the sites of plane 0 (label 1 merges, label 0 loses a hole) pin the same vertices
  std::set<std::vector<int>> pin_sets;
  for (const auto& s : a.sites()) pin_sets.insert(s.counterfactual.pinned);
  CHECK(pin_sets.size() < a.sites().size());
  WARN(a.sites().front().summary);
}

TEST_CASE("topology sites: an inconsistency fixed without a topology change",
          "[repair][report][sites]") {
  // Plane A (z = 0): a label-1 disk of radius 0.5; plane B (y = 0): radius 0.6, both at the
  // origin. The line disagrees at 0.5 < |x| < 0.6; moving the ends of either disk fixes it.
  const auto net = two_plane_network({circle(0, 0, 0.5, 64)}, {circle(0, 0, 0.6, 64)});
  const auto params = two_plane_params();
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, params);
  REQUIRE(repair.stats().inconsistent_before > 0);
  REQUIRE(repair.stats().inconsistent_after == 0);
  CHECK(loft::repair_report(net, repair.result(), 2).topology_changes == 0);
  loft::TopologySiteAnalysis<double> a;
  a.compute(repair);
  CHECK(a.changed().empty());
  CHECK(a.sites().empty());
  CHECK(a.reconstruction_error() < 1e-8);
  // counterfactuals: pin the inconsistent vertices of the reduced set to A's input labels (B
  // shrinks) or to B's (A grows): neither needs a topology change
  const auto& disc = repair.discretization();
  const auto& red = repair.reduced_set();
  for (int which = 0; which < 2; ++which) {
    std::vector<int> pins, labels;
    for (int g : red)
      if (a.inconsistent_input()[std::size_t(g)]) {
        for (const auto& h : disc.holders[std::size_t(g)])
          if (h.first == which) {
            pins.push_back(g);
            labels.push_back(a.labels_before(which)[std::size_t(h.second)]);
          }
      }
    REQUIRE_FALSE(pins.empty());
    const auto cf = a.counterfactual(pins, labels);
    INFO("pinned to plane " << which << "'s input labels: energy " << cf.energy);
    CHECK(cf.feasible);
    int bad = -1;
    const auto topo = topology_of(disc, cf.labels, 2, bad);
    CHECK(bad == 0);
    CHECK(cf.inconsistent == 0);
    for (int p = 0; p < 2; ++p) CHECK(topo[std::size_t(p)] == a.topology_before(p));
    CHECK(cf.changed.empty());
    CHECK(cf.new_changes.empty());
    // the pinned labels are kept on every plane
    for (std::size_t k = 0; k < pins.size(); ++k)
      for (const auto& h : disc.holders[std::size_t(pins[k])])
        CHECK(cf.labels[std::size_t(h.first)][std::size_t(h.second)] == labels[k]);
    CHECK(cf.energy > 0);
  }
  // pinning to the repair's own labels finds its energy again
  std::vector<int> own;
  for (int g : red) own.push_back(repair.labels()[std::size_t(g)]);
  CHECK(a.counterfactual(red, own).energy == Approx(a.energy_repair()).epsilon(1e-9));
  // a label absent on the plane cannot be pinned; a vertex outside the reduced set is an error
  CHECK_FALSE(a.counterfactual({red.front()}, {7}).feasible);
  int outside = -1;
  for (std::size_t g = 0; g < disc.holders.size() && outside < 0; ++g)
    if (std::find(red.begin(), red.end(), int(g)) == red.end()) outside = int(g);
  if (outside >= 0) CHECK_THROWS_AS(a.counterfactual({outside}, {0}), loft::InvalidInput);
  CHECK_THROWS_AS(a.counterfactual({red.front()}, {}), loft::InvalidInput);
  CHECK_THROWS_AS(loft::TopologySiteAnalysis<double>().sites(), loft::LogicError);
}

TEST_CASE("topology sites: shipped newliver data", "[repair][report][sites][data]") {
  const auto shipped = loft_test::repaired_shipped("newliver", loft_test::ShippedSizes::Published);
  if (!shipped) return;
  auto& [net, p, repair] = *shipped;
  REQUIRE(repair.stats().inconsistent_after == 0);
  const auto report = loft::repair_report(net, repair.result(), repair.stats().labels);
  // issue 14: the input disagrees on 9.7 % of its labelled line length, the output nowhere (a
  // test-side measurement from the curves alone), every crossing one point in both planes
  {
    const auto before = loft_test::line_disagreement(net);
    CHECK(before.fraction() == Approx(0.097).margin(0.005));
    const auto after = loft_test::check_repaired(repair, 8).labels;
    WARN("newliver line disagreement: input " << 100 * before.fraction() << " %, output "
                                              << 100 * after.fraction() << " %");
    // the raw consistency check of the reconstruction from cross-sections: the input fails it,
    // the repaired network passes it (loft-repair followed by the reconstruction)
    CHECK_FALSE(loft::section_consistency(loft::validate_sections_input(net)).consistent());
    const auto raw = loft::section_consistency(loft::validate_sections_input(repair.result()));
    CHECK(raw.consistent());
    CHECK(raw.max_length() < 1e-9 * loft_test::network_diagonal(net));
  }
  loft::TopologySiteAnalysis<double> a;
  a.compute(repair);
  CHECK(a.reconstruction_error() < 1e-8);
  CHECK(a.changed() == report.changed_pairs());
  // every changed (plane, label) has a site; every verdict's counterfactual is a consistent
  // labelling whose topology (recomputed here) is what the verdict says
  for (const auto& c : a.changed()) {
    int found = 0;
    for (const auto& s : a.sites()) found += s.plane == c.first && s.label == c.second;
    CHECK(found > 0);
  }
  for (const auto& s : a.sites()) {
    WARN("newliver site: " << s.summary);
    const auto& cf = s.counterfactual;
    if (!cf.feasible) continue;
    int bad = -1;
    const auto topo = topology_of(repair.discretization(), cf.labels, repair.stats().labels, bad);
    CHECK(bad == 0);
    // not forced: the site itself keeps its input topology, and every (plane, label) whose
    // recomputed topology differs from the input's is one the counterfactual lists as changed,
    // none of them new (with the native mesh the repair's other change can stay: measured
    // 2026-12-17; with the CGAL mesh it went away too)
    // a NotForced verdict rests on the counterfactual or on a kept repair with a smooth g that is
    // consistent and changes no topology (the witness, re-checked on its curves below)
    const bool witness = s.keep.computed && !s.keep.capped && s.keep.keeps &&
                         s.keep.inconsistent == 0 && s.keep.changed.empty();
    if (s.verdict == loft::SiteVerdict::NotForced && !witness) {
      CHECK(cf.new_changes.empty());
      for (std::size_t k = 0; k < topo.size(); ++k) {
        const auto sig = topo[k].signature(), before = a.topology_before(int(k)).signature();
        for (std::size_t l = 0; l < sig.size() && l < before.size(); ++l) {
          if (sig[l] == before[l]) continue;
          const std::pair<int, int> pl{int(k), int(l)};
          INFO("plane " << k << " label " << l << " changes in the counterfactual");
          CHECK(std::find(cf.changed.begin(), cf.changed.end(), pl) != cf.changed.end());
          // a site whose event the repair's own line labels do not make near it is not forced
          // without any pin (the counterfactual is the least-change labelling, unpinned: the
          // only not-forced sites with no pinned vertex) and may still change its label
          // elsewhere on the plane; otherwise the site itself keeps its topology
          if (!cf.pinned.empty()) CHECK_FALSE((int(k) == s.plane && int(l) == s.label));
        }
      }
    }
    if (s.verdict == loft::SiteVerdict::Forced) {
      CHECK_FALSE(cf.new_changes.empty());
      CHECK_FALSE(witness);  // a witness overrules the counterfactual
    }
    // keeping the site with a smooth g: when the analysis finds no topology change on any plane,
    // the curves of that repair (PL interface, faired, as the repair's output) say the same
    const auto& k = s.keep;
    if (k.computed && k.changed.empty()) {
      CHECK(k.inconsistent == 0);
      for (std::size_t q = 0; q < net.planes.size(); ++q) {
        const auto curves =
            loft::CurveNetworkRepair<double, loft::NativeTriangulator>::extract_curves(
                repair.discretization().planes[q], k.functions[q], p.fairing_iterations);
        CHECK(loft::curve_plane_topology(curves, repair.stats().labels) == report.planes[q].before);
      }
    }
  }
}

// keep_unforced_topology: repairs again with the not-forced sites fixed, until none is left;
// the final repair is consistent and its output curves keep every plane's topology (~1 min in
// the sanitizer build, hence [.slow]: Release only, tests/repair/CMakeLists.txt)
TEST_CASE("topology sites: shipped newliver without its unforced topology changes",
          "[repair][report][sites][data][.slow]") {
  const auto shipped = loft_test::repaired_shipped("newliver", loft_test::ShippedSizes::Published);
  if (!shipped) return;
  auto& [net, p, repair] = *shipped;
  const auto kept = loft::keep_unforced_topology(repair, net, p);
  WARN("newliver keep_unforced_topology: "
       << kept.rounds << " rounds, " << kept.kept_sites << " sites, " << kept.fixed.size()
       << " fixed labels, energy " << repair.stats().energy_final);
  CHECK(kept.rounds >= 1);
  CHECK(kept.unforced.empty());
  CHECK(kept.changed.empty());
  CHECK(repair.fixed_labels().size() == kept.fixed.size());
  const auto after = loft::repair_report(net, repair.result(), repair.stats().labels);
  CHECK(after.topology_changes == 0);
  CHECK(after.max_hausdorff < 5 * p.step);
  // issue 14: without the unforced topology changes the curves move at most 1.25x the published
  // program's 0.0175 of the bounding-box diagonal, and still agree exactly on the lines
  WARN("newliver kept: max Hausdorff " << after.max_hausdorff << " = "
                                       << after.max_hausdorff / loft_test::network_diagonal(net)
                                       << " of the diagonal");
  CHECK(after.max_hausdorff <= 0.022 * loft_test::network_diagonal(net));
  loft_test::check_repaired(repair);
  // this is loft-repair's default: its output also passes the raw consistency check of the
  // reconstruction from cross-sections, and its re-repairs reused the first preprocessing
  CHECK(repair.stats().preprocessing_reused);
  const auto raw_kept = loft::section_consistency(loft::validate_sections_input(repair.result()));
  CHECK(raw_kept.consistent());
  CHECK(raw_kept.max_length() < 1e-9 * loft_test::network_diagonal(net));
}

// loft-repair without parameters (sizes relative to the input, the default lambda) and its
// default keep step: no topology change is left and the curves move at most 0.022 of the
// diagonal (1.25x the published program's 0.0175). On the native mesh the counterfactual of one
// site makes another change, and only the kept repair with a smooth g shows that consistency
// does not force it (TopologySiteParams::keep_witness).
TEST_CASE("topology sites: shipped newliver, the tool's default run keeps its topology",
          "[repair][report][sites][data][.slow]") {
  const auto shipped = loft_test::repaired_shipped("newliver", loft_test::ShippedSizes::Relative);
  if (!shipped) return;
  auto& [net, p, repair] = *shipped;
  const auto plain = loft::repair_report(net, repair.result(), repair.stats().labels);
  const auto kept = loft::keep_unforced_topology(repair, net, p);
  const auto after = loft::repair_report(net, repair.result(), repair.stats().labels);
  const double D = loft_test::network_diagonal(net);
  WARN("newliver default: plain " << plain.topology_changes << " changes, max Hausdorff "
                                  << plain.max_hausdorff / D << " D; kept " << kept.rounds
                                  << " rounds, " << after.topology_changes << " changes, "
                                  << after.max_hausdorff / D << " D");
  CHECK(kept.changed.empty());
  CHECK(after.topology_changes == 0);
  CHECK(after.max_hausdorff <= 0.022 * D);
  loft_test::check_repaired(repair);
}
