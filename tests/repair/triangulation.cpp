// loft::NativeTriangulator on its own: invariants checked independently of the code under test
// (exact predicates only), bounds, degenerate inputs, brute force on small inputs, bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "loft/repair/native_triangulation.hpp"
#include "triangulation_check.hpp"

TEST_CASE("native triangulation: random PSLGs with crossing segments", "[repair][triangulation]") {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const int n = 20 + 15 * int(seed), ns = 3 * int(seed);
    const loft_test::TriPts P = loft_test::tri_random_points(n, seed);
    std::mt19937 rng(seed + 100);
    loft_test::TriSegs S(ns, 2);
    for (int s = 0; s < ns; ++s) {
      const int a = int(rng() % unsigned(n));
      S.row(s) << a, (a + 1 + int(rng() % unsigned(n - 1))) % n;
    }
    for (double area : {0.0, 0.002}) {
      for (double shape : {0.0, 0.125}) {
        INFO("seed " << seed << " area " << area << " shape " << shape);
        const loft_test::TriOut T = loft::NativeTriangulator{shape}(P, S, area);
        loft_test::tri_require_valid(P, S, T);
        if (area > 0) {
          // the size criterion: longest edge at most that of the equilateral triangle of area A
          CHECK(loft_test::tri_quality(T).second <= area);
        }
        if (shape == 0 && area == 0) {
          // no refinement: the vertices are the input points and the crossings only
          CHECK(T.vertices.rows() <= n + ns * ns);
        }
      }
    }
  }
}

TEST_CASE("native triangulation: angle and area bounds without small input angles",
          "[repair][triangulation]") {
  // a square domain with its sides as segments, random interior points and a few interior
  // segments meeting only at right angles
  loft_test::TriPts P = loft_test::tri_random_points(200, 9);
  P.conservativeResize(208, 2);
  P.row(200) << -0.5, -0.5;
  P.row(201) << 1.5, -0.5;
  P.row(202) << 1.5, 1.5;
  P.row(203) << -0.5, 1.5;
  P.row(204) << 1.25, -0.25;
  P.row(205) << 1.25, 1.25;
  P.row(206) << -0.25, 1.25;
  P.row(207) << -0.25, -0.25;
  loft_test::TriSegs S(7, 2);
  S << 200, 201, 201, 202, 202, 203, 203, 200, 204, 205, 205, 206, 206, 207;
  const loft_test::TriOut T = loft::NativeTriangulator{}(P, S, 0.001);
  loft_test::tri_require_valid(P, S, T);
  const auto q = loft_test::tri_quality(T);
  CHECK(q.first >= loft_test::kMinAngle - 1e-6);
  CHECK(q.second <= 0.001);
  // the size bound is an edge bound: about 4 A_hull / (sqrt(3) S^2) triangles at least
  CHECK(T.triangles.rows() >= 4 / 0.001);
}

TEST_CASE("native triangulation: brute-force Delaunay on small inputs", "[repair][triangulation]") {
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const int n = 4 + int(seed % 9);
    const loft_test::TriPts P = loft_test::tri_random_points(n, seed * 7);
    const loft_test::TriOut T = loft::NativeTriangulator{0.0}(P, loft_test::TriSegs(0, 2), 0.0);
    loft_test::tri_require_valid(P, loft_test::TriSegs(0, 2), T);
    // random points are in general position: the Delaunay triangles are exactly the triples
    // whose circumcircle contains no other point
    std::set<std::array<int, 3>> brute, got;
    auto key = [](int a, int b, int c) {
      std::array<int, 3> k{a, b, c};
      std::sort(k.begin(), k.end());
      return k;
    };
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        for (int c = b + 1; c < n; ++c) {
          std::array<double, 2> A{P(a, 0), P(a, 1)}, B{P(b, 0), P(b, 1)}, C{P(c, 0), P(c, 1)};
          int o = loft::orient2d(A.data(), B.data(), C.data());
          if (o == 0) continue;
          if (o < 0) std::swap(B, C);
          bool empty = true;
          for (int d = 0; d < n && empty; ++d) {
            if (d == a || d == b || d == c) continue;
            const std::array<double, 2> D{P(d, 0), P(d, 1)};
            empty = loft::incircle(A.data(), B.data(), C.data(), D.data()) <= 0;
          }
          if (empty) brute.insert(key(a, b, c));
        }
    std::vector<int> input_of(std::size_t(T.vertices.rows()), -1);
    for (int i = 0; i < n; ++i) input_of[std::size_t(T.input_vertex[std::size_t(i)])] = i;
    for (Eigen::Index t = 0; t < T.triangles.rows(); ++t)
      got.insert(key(input_of[std::size_t(T.triangles(t, 0))],
                     input_of[std::size_t(T.triangles(t, 1))],
                     input_of[std::size_t(T.triangles(t, 2))]));
    CHECK(got == brute);
  }
}

TEST_CASE("native triangulation: collinear and cocircular grids", "[repair][triangulation]") {
  // a 21 x 21 integer grid (every row and column collinear, every cell cocircular), its rows
  // and columns as segments
  const int g = 21;
  loft_test::TriPts P(g * g, 2);
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i) P.row(j * g + i) << i, j;
  loft_test::TriSegs S(2 * g, 2);
  for (int k = 0; k < g; ++k) {
    S.row(k) << k * g, k * g + g - 1;    // row k, through g collinear points
    S.row(g + k) << k, (g - 1) * g + k;  // column k
  }
  for (double area : {0.0, 0.2}) {
    const loft_test::TriOut T = loft::NativeTriangulator{}(P, S, area);
    loft_test::tri_require_valid(P, S, T);
    if (area == 0) CHECK(T.triangles.rows() == 2 * (g - 1) * (g - 1));
    if (area > 0) CHECK(loft_test::tri_quality(T).second <= 0.2);
    // halves of squares without refinement, the angle bound with it
    CHECK(loft_test::tri_quality(T).first >= (area == 0 ? 45 - 1e-9 : loft_test::kMinAngle));
  }
  // points on one circle (3-4-5 coordinates) and its centre
  loft_test::TriPts C(13, 2);
  const int base[12][2] = {{5, 0},  {4, 3},   {3, 4},   {0, 5},  {-3, 4}, {-4, 3},
                           {-5, 0}, {-4, -3}, {-3, -4}, {0, -5}, {3, -4}, {4, -3}};
  for (int k = 0; k < 12; ++k) C.row(k) << 1e3 + base[k][0] * 0.125, -7 + base[k][1] * 0.125;
  C.row(12) << 1e3, -7;
  const loft_test::TriOut Tc = loft::NativeTriangulator{0.0}(C, loft_test::TriSegs(0, 2), 0.0);
  loft_test::tri_require_valid(C, loft_test::TriSegs(0, 2), Tc);
  CHECK(Tc.triangles.rows() == 12);
  const loft_test::TriPts C12 = C.topRows(12);
  const loft_test::TriOut Tc0 = loft::NativeTriangulator{0.0}(C12, loft_test::TriSegs(0, 2), 0.0);
  loft_test::tri_require_valid(C12, loft_test::TriSegs(0, 2), Tc0);
  CHECK(Tc0.triangles.rows() == 10);
}

TEST_CASE("native triangulation: segments crossing at one point", "[repair][triangulation]") {
  // 12 segments through the origin (their ends on a circle), all crossing at one point
  const int k = 12;
  loft_test::TriPts P(2 * k, 2);
  for (int i = 0; i < k; ++i) {
    const double a = M_PI * i / k + 0.1;
    P.row(i) << std::cos(a), std::sin(a);
    P.row(k + i) << -std::cos(a), -std::sin(a);
  }
  loft_test::TriSegs S(k, 2);
  for (int i = 0; i < k; ++i) S.row(i) << i, k + i;
  const loft_test::TriOut T = loft::NativeTriangulator{0.0}(P, S, 0.0);
  loft_test::tri_require_valid(P, S, T);
  // the crossings are one vertex (or a few within rounding of each other) near the origin
  int near = 0;
  for (Eigen::Index v = 0; v < T.vertices.rows(); ++v) near += T.vertices.row(v).norm() < 1e-12;
  CHECK(near >= 1);
  CHECK(near <= k);
  CHECK(T.vertices.rows() <= 2 * k + near);
  const loft_test::TriOut R =
      loft::NativeTriangulator{}(P, S, 0.01);  // refined: terminates, still valid
  loft_test::tri_require_valid(P, S, R);
  CHECK(loft_test::tri_quality(R).second <= 0.01);
}

TEST_CASE("native triangulation: a thousand random crossing segments", "[repair][triangulation]") {
  const int ns = 1000;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1), d(-0.05, 0.05);
  loft_test::TriPts P(2 * ns, 2);
  loft_test::TriSegs S(ns, 2);
  for (int s = 0; s < ns; ++s) {
    const double x = u(rng), y = u(rng);
    P.row(2 * s) << x, y;
    P.row(2 * s + 1) << x + d(rng), y + d(rng);
    S.row(s) << 2 * s, 2 * s + 1;
  }
  const loft_test::TriOut T = loft::NativeTriangulator{0.0}(P, S, 0.0);
  loft_test::tri_require_valid(P, S, T);
  CHECK(T.vertices.rows() > 2 * ns + 100);  // there are crossings
  const loft_test::TriOut R = loft::NativeTriangulator{}(P, S, 0.0005);
  loft_test::tri_require_valid(P, S, R);
  CHECK(loft_test::tri_quality(R).second <= 0.0005);
}

TEST_CASE("native triangulation: nearly coincident, duplicate and overlapping input",
          "[repair][triangulation]") {
  // pairs of points 1e-12 apart with segments between them and across them
  loft_test::TriPts P(12, 2);
  P << 0, 0, 1e-12, 0, 1, 0, 1, 1e-12, 1, 1, 1 - 1e-12, 1 - 1e-12, 0, 1, 0, 1 + 1e-12,  //
      0.5, 0.5, 0.5 + 1e-12, 0.5, 0, 0, 1, 1;  // the last two duplicate points 0 and 4
  loft_test::TriSegs S(6, 2);
  S << 0, 1, 2, 3, 4, 5, 8, 9, 10, 11, 1, 3;  // 10-11 duplicates the diagonal 0-4 through 8/9
  for (double area : {0.0, 0.01}) {
    const loft_test::TriOut T = loft::NativeTriangulator{}(P, S, area);
    loft_test::tri_require_valid(P, S, T);
    CHECK(T.input_vertex[10] == T.input_vertex[0]);
    CHECK(T.input_vertex[11] == T.input_vertex[4]);
    CHECK(T.input_vertex[0] != T.input_vertex[1]);
    if (area > 0) CHECK(loft_test::tri_quality(T).second <= area);
  }
  // collinear overlapping segments share their edges
  loft_test::TriPts L(6, 2);
  L << 0, 0, 1, 0, 2, 0, 3, 0, 1.5, 1, 1.5, -1;
  loft_test::TriSegs O(4, 2);
  O << 0, 2, 1, 3, 0, 3, 4, 5;
  const loft_test::TriOut T = loft::NativeTriangulator{0.0}(L, O, 0.0);
  loft_test::tri_require_valid(L, O, T);
  // 0-1, 1-x, x-2, 2-3 on the line (x = (1.5, 0), where 4-5 crosses it) and 4-x, x-5
  CHECK(T.constrained_edges.rows() == 6);
}

TEST_CASE("native triangulation: degenerate point sets", "[repair][triangulation]") {
  loft_test::TriPts L(5, 2);
  L << 0, 0, 2, 2, 1, 1, 4, 4, 3, 3;
  loft_test::TriSegs S(2, 2);
  S << 0, 3, 1, 4;
  const loft_test::TriOut T = loft::NativeTriangulator{}(L, S, 0.1);
  CHECK(T.triangles.rows() == 0);
  CHECK(T.vertices.rows() == 5);
  CHECK(T.constrained_edges.rows() == 4);  // the chain 0-1-2-3-4 along the line
  const loft_test::TriOut E =
      loft::NativeTriangulator{}(loft_test::TriPts(0, 2), loft_test::TriSegs(0, 2), 0.1);
  CHECK(E.vertices.rows() == 0);
  CHECK(E.triangles.rows() == 0);
}

TEST_CASE("native triangulation: bad input is named", "[repair][triangulation]") {
  loft_test::TriPts P(3, 2);
  P << 0, 0, 1, 0, 0, 1;
  loft_test::TriSegs S(1, 2);
  auto message = [&](const loft_test::TriPts& p, const loft_test::TriSegs& s, double area,
                     double shape) {
    try {
      loft::NativeTriangulator{shape}(p, s, area);
    } catch (const loft::InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  S << 0, 3;
  CHECK(message(P, S, 0, 0.125).find("segment 0 has an index out of range") != std::string::npos);
  S << 1, 1;
  CHECK(message(P, S, 0, 0.125).find("segment 0 has zero length") != std::string::npos);
  loft_test::TriPts Q = P;
  Q.conservativeResize(4, 2);
  Q.row(3) << 1, 0;  // the same position as point 1
  S << 1, 3;
  CHECK(message(Q, S, 0, 0.125).find("segment 0 has zero length") != std::string::npos);
  S << 0, 1;
  Q = P;
  Q(2, 1) = std::nan("");
  CHECK(message(Q, S, 0, 0.125).find("point 2 is not finite") != std::string::npos);
  CHECK(message(P, S, std::nan(""), 0.125).find("max_area") != std::string::npos);
  CHECK(message(P, S, 0, 0.3).find("shape_bound") != std::string::npos);
  CHECK(message(P, S, 0, 0.125) == "no error");
}

// Small input angles (2°, 5° and 12° between segments from one apex): refinement terminates,
// the area bound holds everywhere and the angle bound everywhere outside the wedges of those
// angles (the documented exception: no refinement can remove an input angle below the bound).
TEST_CASE("native triangulation: small input angles terminate", "[repair][triangulation]") {
  const double deg = M_PI / 180;
  const double dirs[4] = {0.0, 2 * deg, 7 * deg, 19 * deg};  // gaps of 2°, 5° and 12°
  loft_test::TriPts P(9, 2);
  P << -1, -1, 2, -1, 2, 2, -1, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  for (int k = 0; k < 4; ++k) P.row(5 + k) << 1.5 * std::cos(dirs[k]), 1.5 * std::sin(dirs[k]);
  loft_test::TriSegs S(8, 2);
  S << 0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 4, 6, 4, 7, 4, 8;
  const loft_test::TriOut T = loft::NativeTriangulator{}(P, S, 0.002);
  loft_test::tri_require_valid(P, S, T);
  CHECK(T.vertices.rows() < 20000);  // no cascade
  std::vector<double> angles;
  const auto q = loft_test::tri_quality(T, &angles);
  CHECK(q.second <= 0.002);
  int bad_outside = 0, bad_inside = 0;
  for (Eigen::Index t = 0; t < T.triangles.rows(); ++t) {
    if (angles[std::size_t(t)] >= loft_test::kMinAngle - 1e-6) continue;
    // the centroid's direction from the apex: inside the wedges (0°..19°) or not
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int k = 0; k < 3; ++k) c += T.vertices.row(T.triangles(t, k)).transpose() / 3;
    const double a = std::atan2(c.y(), c.x());
    const bool in_wedge = a >= -1e-12 && a <= 19 * deg + 1e-12 && c.norm() < 1.5;
    (in_wedge ? bad_inside : bad_outside) += 1;
  }
  CHECK(bad_outside == 0);
  CHECK(bad_inside > 0);  // the 2° wedge keeps its skinny triangles
}

// Nearly collinear input as the repair's plane frames produce it: points of one straight line
// rounded to doubles (collinear only up to an ulp), two such lines that overlap (the same line
// sampled twice, like two planes' copies of one intersection line), and points within an ulp
// of the boundary. The segments are routed through the points that lie on them up to rounding,
// so refinement does not halve subsegments towards such a point down to the rounding level.
TEST_CASE("native triangulation: nearly collinear and overlapping chains",
          "[repair][triangulation]") {
  const double c = std::cos(0.3), s = std::sin(0.3);
  std::vector<std::array<double, 2>> pts = {{-1, -1}, {2, -1}, {2, 2}, {-1, 2}};
  std::vector<std::array<int, 2>> segs = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  for (int chain = 0; chain < 2; ++chain) {
    int prev = -1;
    for (int k = 0; k <= 20; ++k) {
      const double t = (k + 0.37 * chain) / 20.0 * 1.6;
      pts.push_back({t * c, t * s});
      const int id = int(pts.size()) - 1;
      if (prev >= 0) segs.push_back({prev, id});
      prev = id;
    }
  }
  // boundary points that miss the edge x = 2 by an ulp on either side, joined to the line
  for (int k = 1; k < 6; ++k) {
    const double x = k % 2 ? std::nextafter(2.0, 3.0) : std::nextafter(2.0, 1.0);
    pts.push_back({x, -1 + k / 2.0});
    segs.push_back({int(pts.size()) - 1, 4 + 3 * k});
  }
  loft_test::TriPts P(Eigen::Index(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) P.row(Eigen::Index(i)) << pts[i][0], pts[i][1];
  loft_test::TriSegs S(Eigen::Index(segs.size()), 2);
  for (std::size_t i = 0; i < segs.size(); ++i) S.row(Eigen::Index(i)) << segs[i][0], segs[i][1];
  for (double shape : {0.0, 0.125}) {
    INFO("shape " << shape);
    const loft_test::TriOut T = loft::NativeTriangulator{shape}(P, S, 0.002);
    loft_test::tri_require_valid(P, S, T);
    CHECK(loft_test::tri_quality(T).second <= 0.002);
    // no edge shorter than 1e-6: refinement stayed at the scale of the input
    double shortest = 1e300;
    for (Eigen::Index t = 0; t < T.triangles.rows(); ++t)
      for (int k = 0; k < 3; ++k)
        shortest = std::min(shortest, (T.vertices.row(T.triangles(t, k)) -
                                       T.vertices.row(T.triangles(t, (k + 1) % 3)))
                                          .norm());
    CHECK(shortest > 1e-6);
    CHECK(T.vertices.rows() < 20000);
  }
}

// A chain of segments along a hull edge, its points rounded to doubles (so within an ulp inside
// or outside the edge), as a plane frame puts an intersection line that runs along the domain
// boundary (Bermano, newliver): the triangles between the chain and the hull edge are slivers,
// and the rounded midpoint of a chain subsegment falls outside them. Before the fix such
// subsegments were never split and the area bound was missed by up to 375× on Bermano (here:
// in every one of 40 trials).
TEST_CASE("native triangulation: a chain of segments along a hull edge",
          "[repair][triangulation]") {
  for (unsigned trial = 1; trial <= 8; ++trial) {
    std::mt19937 rng(trial);
    std::uniform_real_distribution<double> u(0, 1);
    const double th = 0.3 + 1.2 * u(rng), len = 60 + 40 * u(rng);
    const double dx = len * std::cos(th), dy = len * std::sin(th);
    const double nx = -50 * std::sin(th), ny = 50 * std::cos(th);
    std::vector<std::array<double, 2>> pts = {
        {0.1, 0.3}, {0.1 + dx, 0.3 + dy}, {0.1 + dx + nx, 0.3 + dy + ny}, {0.1 + nx, 0.3 + ny}};
    std::vector<double> ts;
    for (int k = 0; k < 4; ++k) ts.push_back(u(rng));
    std::sort(ts.begin(), ts.end());
    std::vector<std::array<int, 2>> segs;
    int prev = 0;
    for (double t : ts) {
      pts.push_back({0.1 + t * dx, 0.3 + t * dy});
      segs.push_back({prev, int(pts.size()) - 1});
      prev = int(pts.size()) - 1;
    }
    segs.push_back({prev, 1});
    loft_test::TriPts P(Eigen::Index(pts.size()), 2);
    for (std::size_t i = 0; i < pts.size(); ++i) P.row(Eigen::Index(i)) << pts[i][0], pts[i][1];
    loft_test::TriSegs S(Eigen::Index(segs.size()), 2);
    for (std::size_t i = 0; i < segs.size(); ++i) S.row(Eigen::Index(i)) << segs[i][0], segs[i][1];
    for (double shape : {0.0, 0.125}) {
      INFO("trial " << trial << " shape " << shape);
      const loft_test::TriOut T = loft::NativeTriangulator{shape}(P, S, 2.0);
      const loft_test::TriCheck r = loft_test::tri_check(P, S, T);
      CHECK(r.not_ccw == 0);
      CHECK(r.repeated_edges == 0);
      CHECK(r.segments_missing == 0);
      CHECK(r.bad_map == 0);
      CHECK(r.area == Approx(r.hull).epsilon(1e-12));
      CHECK(loft_test::tri_quality(T).second <= 2.0);
      // constrained Delaunay except between the points of the chain, which are collinear up
      // to rounding: the triangles there have area ~1e-14 and the triangulator does not flip
      // a split point's two halves into one (see tri_check); every other edge is checked
      std::map<std::pair<int, int>, int> apex;
      for (Eigen::Index t = 0; t < T.triangles.rows(); ++t)
        for (int k = 0; k < 3; ++k)
          apex[{T.triangles(t, k), T.triangles(t, (k + 1) % 3)}] = T.triangles(t, (k + 2) % 3);
      std::set<std::pair<int, int>> con;
      for (Eigen::Index c = 0; c < T.constrained_edges.rows(); ++c)
        con.insert({std::min(T.constrained_edges(c, 0), T.constrained_edges(c, 1)),
                    std::max(T.constrained_edges(c, 0), T.constrained_edges(c, 1))});
      auto tri_area = [&](int a, int b, int c) {
        const auto pa = loft_test::tri_pt(T, a), pb = loft_test::tri_pt(T, b),
                   pc = loft_test::tri_pt(T, c);
        return 0.5 *
               std::abs((pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]));
      };
      int not_delaunay = 0, slivers = 0;
      for (const auto& [e, w] : apex) {
        const auto it = apex.find({e.second, e.first});
        if (it == apex.end() || e.first > e.second || con.count(e)) continue;
        const auto a = loft_test::tri_pt(T, e.first), b = loft_test::tri_pt(T, e.second),
                   c = loft_test::tri_pt(T, w), d = loft_test::tri_pt(T, it->second);
        if (loft::incircle(a.data(), b.data(), c.data(), d.data()) <= 0) continue;
        if (tri_area(e.first, e.second, w) < 1e-9 && tri_area(e.second, e.first, it->second) < 1e-9)
          ++slivers;
        else
          ++not_delaunay;
      }
      CHECK(not_delaunay == 0);
      CHECK(slivers <= 8);
    }
  }
}

// Brute force with segments: on small random PSLGs (non-crossing segments, no refinement) the
// triangles are exactly the triples that contain no other point, whose edges cross no segment,
// and whose circumcircle contains no point visible from the triangle's interior (the definition
// of the constrained Delaunay triangulation, unique for points in general position).
// Visibility is tested from sample points of the interior (the centroid and points near the
// corners and the edge midpoints), so the brute force does not share the triangulator's flips.
TEST_CASE("native triangulation: brute-force constrained Delaunay on small inputs",
          "[repair][triangulation]") {
  using Pt = std::array<double, 2>;
  auto o2 = [](const Pt& a, const Pt& b, const Pt& c) {
    return loft::orient2d(a.data(), b.data(), c.data());
  };
  // the closed segments p-q and r-s meet (touch or cross)
  auto meet = [&](const Pt& p, const Pt& q, const Pt& r, const Pt& s) {
    const int d1 = o2(p, q, r), d2 = o2(p, q, s), d3 = o2(r, s, p), d4 = o2(r, s, q);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    auto on = [&](const Pt& a, const Pt& b, const Pt& c) {  // c on the closed segment a-b
      return o2(a, b, c) == 0 && std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) &&
             std::min(a[1], b[1]) <= c[1] && c[1] <= std::max(a[1], b[1]);
    };
    return on(p, q, r) || on(p, q, s) || on(r, s, p) || on(r, s, q);
  };
  int compared = 0;
  for (unsigned seed = 1; seed <= 24; ++seed) {
    const int n = 6 + int(seed % 7);
    const loft_test::TriPts P = loft_test::tri_random_points(n, seed * 13 + 5);
    std::vector<Pt> p(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) p[std::size_t(i)] = {P(i, 0), P(i, 1)};
    // random segments that meet no accepted one except at a shared end point
    std::mt19937 rng(seed);
    std::vector<std::array<int, 2>> seg;
    for (int tries = 0; tries < 3 * n; ++tries) {
      const int a = int(rng() % unsigned(n)), b = int(rng() % unsigned(n));
      if (a == b) continue;
      bool ok = true;
      for (int c = 0; c < n && ok; ++c)  // no point on the segment
        if (c != a && c != b &&
            meet(p[std::size_t(a)], p[std::size_t(b)], p[std::size_t(c)], p[std::size_t(c)]))
          ok = false;
      for (const auto& s : seg) {
        if (!ok) break;
        const int shared = (s[0] == a || s[0] == b) + (s[1] == a || s[1] == b);
        if (shared == 2) ok = false;
        if (shared == 0 &&
            meet(p[std::size_t(a)], p[std::size_t(b)], p[std::size_t(s[0])], p[std::size_t(s[1])]))
          ok = false;
      }
      if (ok) seg.push_back({a, b});
    }
    loft_test::TriSegs S(Eigen::Index(seg.size()), 2);
    for (std::size_t s = 0; s < seg.size(); ++s) S.row(Eigen::Index(s)) << seg[s][0], seg[s][1];
    auto is_seg = [&](int a, int b) {
      for (const auto& s : seg)
        if ((s[0] == a && s[1] == b) || (s[0] == b && s[1] == a)) return true;
      return false;
    };
    // segment x-d crosses a segment properly (the sample x is interior, d a vertex)
    auto blocked = [&](const Pt& x, int d) {
      for (const auto& s : seg) {
        if (s[0] == d || s[1] == d) continue;
        const Pt &r = p[std::size_t(s[0])], &q = p[std::size_t(s[1])];
        if (meet(x, p[std::size_t(d)], r, q)) return true;
      }
      return false;
    };
    std::set<std::array<int, 3>> brute, got;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        for (int c = b + 1; c < n; ++c) {
          int v[3] = {a, b, c};
          const int o = o2(p[std::size_t(a)], p[std::size_t(b)], p[std::size_t(c)]);
          if (o == 0) continue;
          if (o < 0) std::swap(v[1], v[2]);
          const Pt &A = p[std::size_t(v[0])], &B = p[std::size_t(v[1])], &C = p[std::size_t(v[2])];
          bool ok = true;
          for (int d = 0; d < n && ok; ++d) {  // no point inside or on the boundary
            if (d == a || d == b || d == c) continue;
            const Pt& D = p[std::size_t(d)];
            ok = !(o2(A, B, D) >= 0 && o2(B, C, D) >= 0 && o2(C, A, D) >= 0);
          }
          for (int k = 0; k < 3 && ok; ++k) {  // no edge crosses a segment
            const int e0 = v[k], e1 = v[(k + 1) % 3];
            if (is_seg(e0, e1)) continue;
            for (const auto& s : seg) {
              if (s[0] == e0 || s[0] == e1 || s[1] == e0 || s[1] == e1) continue;
              if (meet(p[std::size_t(e0)], p[std::size_t(e1)], p[std::size_t(s[0])],
                       p[std::size_t(s[1])]))
                ok = false;
            }
          }
          std::vector<Pt> samples = {{(A[0] + B[0] + C[0]) / 3, (A[1] + B[1] + C[1]) / 3}};
          const Pt* corner[3] = {&A, &B, &C};
          for (int k = 0; k < 3; ++k) {
            const Pt &X = *corner[k], &Y = *corner[(k + 1) % 3], &Z = *corner[(k + 2) % 3];
            samples.push_back(
                {0.98 * X[0] + 0.01 * (Y[0] + Z[0]), 0.98 * X[1] + 0.01 * (Y[1] + Z[1])});
            samples.push_back(
                {0.49 * (X[0] + Y[0]) + 0.02 * Z[0], 0.49 * (X[1] + Y[1]) + 0.02 * Z[1]});
          }
          for (int d = 0; d < n && ok; ++d) {  // no visible point inside the circumcircle
            if (d == a || d == b || d == c) continue;
            if (loft::incircle(A.data(), B.data(), C.data(), p[std::size_t(d)].data()) <= 0)
              continue;
            for (const Pt& x : samples)
              if (!blocked(x, d)) ok = false;
          }
          if (ok) brute.insert({a, b, c});
        }
    const loft_test::TriOut T = loft::NativeTriangulator{0.0}(P, S, 0.0);
    loft_test::tri_require_valid(P, S, T);
    REQUIRE(T.vertices.rows() == n);  // no Steiner points
    std::vector<int> input_of(std::size_t(n), -1);
    for (int i = 0; i < n; ++i) input_of[std::size_t(T.input_vertex[std::size_t(i)])] = i;
    for (Eigen::Index t = 0; t < T.triangles.rows(); ++t) {
      std::array<int, 3> k = {input_of[std::size_t(T.triangles(t, 0))],
                              input_of[std::size_t(T.triangles(t, 1))],
                              input_of[std::size_t(T.triangles(t, 2))]};
      std::sort(k.begin(), k.end());
      got.insert(k);
    }
    INFO("seed " << seed << ", " << seg.size() << " segments");
    CHECK(got == brute);
    compared += seg.empty() ? 0 : 1;
  }
  CHECK(compared >= 20);  // the inputs do have segments
}
