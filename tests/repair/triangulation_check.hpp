// Independent checks of a triangulator's output (exact predicates only), shared by the native
// triangulator's tests and the CGAL cross-check.
#ifndef LOFT_TESTS_REPAIR_TRIANGULATION_CHECK_HPP
#define LOFT_TESTS_REPAIR_TRIANGULATION_CHECK_HPP

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/repair/planar_triangulation.hpp"
#include "loft/repair/robust_predicates.hpp"

namespace loft_test {
using TriPts = Eigen::Matrix<double, Eigen::Dynamic, 2>;
using TriSegs = Eigen::Matrix<int, Eigen::Dynamic, 2>;
using TriOut = loft::PlanarTriangulation<double>;

inline std::array<double, 2> tri_pt(const TriOut& t, int v) {
  return {t.vertices(v, 0), t.vertices(v, 1)};
}

// area of the convex hull of the input points (monotone chain with the exact orientation test)
inline double tri_hull_area(const TriPts& P) {
  std::vector<std::array<double, 2>> p;
  for (Eigen::Index i = 0; i < P.rows(); ++i) p.push_back({P(i, 0), P(i, 1)});
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return 0;
  std::vector<std::array<double, 2>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && loft::orient2d(h[k - 2].data(), h[k - 1].data(), p[i].data()) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lo = k + 1; i > 0; --i) {
    while (k >= lo && loft::orient2d(h[k - 2].data(), h[k - 1].data(), p[i - 1].data()) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  double a = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto &u = h[i], &v = h[(i + 1) % h.size()];
    a += u[0] * v[1] - u[1] * v[0];
  }
  return a / 2;
}

struct TriCheck {
  int not_ccw = 0, repeated_edges = 0, not_delaunay = 0, segments_missing = 0, bad_map = 0;
  double area = 0, hull = 0;
};

// All the invariants of the concept, computed from the output alone.
inline TriCheck tri_check(const TriPts& P, const TriSegs& S, const TriOut& T) {
  TriCheck r;
  const int nv = int(T.vertices.rows());
  std::map<std::pair<int, int>, int> apex;  // directed edge -> opposite vertex
  for (Eigen::Index t = 0; t < T.triangles.rows(); ++t) {
    const int v[3] = {T.triangles(t, 0), T.triangles(t, 1), T.triangles(t, 2)};
    const auto a = tri_pt(T, v[0]), b = tri_pt(T, v[1]), c = tri_pt(T, v[2]);
    if (loft::orient2d(a.data(), b.data(), c.data()) <= 0) ++r.not_ccw;
    r.area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    for (int k = 0; k < 3; ++k)
      if (!apex.emplace(std::make_pair(v[k], v[(k + 1) % 3]), v[(k + 2) % 3]).second)
        ++r.repeated_edges;
  }
  r.hull = tri_hull_area(P);
  std::set<std::pair<int, int>> con;
  for (Eigen::Index c = 0; c < T.constrained_edges.rows(); ++c) {
    const int a = T.constrained_edges(c, 0), b = T.constrained_edges(c, 1);
    con.insert({std::min(a, b), std::max(a, b)});
  }
  // constrained Delaunay: every interior edge off the segments passes the exact in-circle test,
  // with the points that split a segment counted as lying on it (their rounded position misses
  // it by an ulp): a flip that would make a triangle of the two halves at such a point (a
  // Steiner vertex with exactly two constrained edges) is not required
  std::vector<char> is_input(static_cast<std::size_t>(nv), 0);
  for (int v : T.input_vertex)
    if (v >= 0 && v < nv) is_input[std::size_t(v)] = 1;
  std::vector<std::vector<int>> cadj(static_cast<std::size_t>(nv));
  for (const auto& c : con) {
    cadj[std::size_t(c.first)].push_back(c.second);
    cadj[std::size_t(c.second)].push_back(c.first);
  }
  auto halves = [&](int q, int p1, int p2) {
    const auto& a = cadj[std::size_t(q)];
    return !is_input[std::size_t(q)] && a.size() == 2 &&
           ((a[0] == p1 && a[1] == p2) || (a[0] == p2 && a[1] == p1));
  };
  for (const auto& [e, w] : apex) {
    const auto it = apex.find({e.second, e.first});
    if (it == apex.end() || con.count({std::min(e.first, e.second), std::max(e.first, e.second)}))
      continue;
    if (halves(e.first, w, it->second) || halves(e.second, w, it->second)) continue;
    const auto a = tri_pt(T, e.first), b = tri_pt(T, e.second), c = tri_pt(T, w),
               d = tri_pt(T, it->second);
    if (loft::incircle(a.data(), b.data(), c.data(), d.data()) > 0) ++r.not_delaunay;
  }
  // input_vertex: every input point is at its vertex
  if (T.input_vertex.size() != std::size_t(P.rows())) ++r.bad_map;
  for (std::size_t i = 0; i < T.input_vertex.size(); ++i) {
    const int v = T.input_vertex[i];
    if (v < 0 || v >= nv || T.vertices(v, 0) != P(Eigen::Index(i), 0) ||
        T.vertices(v, 1) != P(Eigen::Index(i), 1))
      ++r.bad_map;
  }
  // every segment is a chain of constrained edges from one end to the other through vertices on
  // the segment (up to the rounding of crossing points)
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(nv));
  for (const auto& e : con) {
    adj[std::size_t(e.first)].push_back(e.second);
    adj[std::size_t(e.second)].push_back(e.first);
  }
  for (Eigen::Index s = 0; s < S.rows(); ++s) {
    if (r.bad_map) break;
    const int a = T.input_vertex[std::size_t(S(s, 0))], b = T.input_vertex[std::size_t(S(s, 1))];
    const auto pa = tri_pt(T, a), pb = tri_pt(T, b);
    const double dx = pb[0] - pa[0], dy = pb[1] - pa[1], L2 = dx * dx + dy * dy;
    auto param = [&](int v) {
      const auto p = tri_pt(T, v);
      const double t = ((p[0] - pa[0]) * dx + (p[1] - pa[1]) * dy) / L2;
      const double ex = pa[0] + t * dx - p[0], ey = pa[1] + t * dy - p[1];
      return (ex * ex + ey * ey <= 1e-20 * L2) ? t : -1.0;
    };
    // search over constrained edges between vertices on the segment, moving forward only
    std::vector<int> stack{a};
    std::set<int> seen{a};
    bool reached = false;
    while (!stack.empty() && !reached) {
      const int cur = stack.back();
      stack.pop_back();
      const double tcur = cur == a ? 0.0 : param(cur);
      for (int o : adj[std::size_t(cur)]) {
        if (seen.count(o)) continue;
        const double t = o == b ? 1.0 : param(o);
        if (!(t > tcur) || t > 1 + 1e-12) continue;
        if (o == b) reached = true;
        seen.insert(o);
        stack.push_back(o);
      }
    }
    if (!reached) ++r.segments_missing;
  }
  return r;
}

inline void tri_require_valid(const TriPts& P, const TriSegs& S, const TriOut& T) {
  const TriCheck r = tri_check(P, S, T);
  CHECK(r.not_ccw == 0);
  CHECK(r.repeated_edges == 0);
  CHECK(r.not_delaunay == 0);
  CHECK(r.segments_missing == 0);
  CHECK(r.bad_map == 0);
  // the triangles tile the convex hull: counter-clockwise, no directed edge twice, same area
  CHECK(r.area == Approx(r.hull).epsilon(1e-12));
}

// smallest angle (degrees) and largest area of the triangles
inline std::pair<double, double> tri_quality(const TriOut& T,
                                             std::vector<double>* angles = nullptr) {
  double amin = 180, amax = 0;
  for (Eigen::Index t = 0; t < T.triangles.rows(); ++t) {
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) p[k] = T.vertices.row(T.triangles(t, k)).transpose();
    const Eigen::Vector2d u = p[1] - p[0], w = p[2] - p[0];
    amax = std::max(amax, 0.5 * (u.x() * w.y() - u.y() * w.x()));
    double tmin = 180;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d e1 = (p[(k + 1) % 3] - p[k]).normalized(),
                            e2 = (p[(k + 2) % 3] - p[k]).normalized();
      tmin = std::min(tmin, std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) * 180 / M_PI);
    }
    if (angles) angles->push_back(tmin);
    amin = std::min(amin, tmin);
  }
  return {amin, amax};
}

inline TriPts tri_random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  TriPts P(n, 2);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), u(rng);
  return P;
}

const double kMinAngle = std::asin(std::sqrt(0.125)) * 180 / M_PI;  // 20.7°
}  // namespace loft_test

#endif  // LOFT_TESTS_REPAIR_TRIANGULATION_CHECK_HPP
