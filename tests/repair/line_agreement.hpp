// Test-side measurement of how well the planes of a curve network agree along their
// intersection lines (issue 14), computed from the written curves alone: plane normals, vertex
// coordinates, edges and their (left, right) labels. It does not use the repair's discretisation,
// lines, shared vertices or label functions; it works on any type with the members `normal`,
// `vertices` (#V x 3), `edges` (#E x 2) and `labels` (#E x 2, left label first).
#ifndef LOFT_TESTS_REPAIR_LINE_AGREEMENT_HPP
#define LOFT_TESTS_REPAIR_LINE_AGREEMENT_HPP

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace loft_test {

// The diagonal of the bounding box of all curve vertices of a network.
template <class Network>
double network_diagonal(const Network& net) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const auto& p : net.planes)
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      const Eigen::Vector3d x(double(p.vertices(i, 0)), double(p.vertices(i, 1)),
                              double(p.vertices(i, 2)));
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  return (hi - lo).norm();
}

// The result of `line_disagreement`.
struct LineDisagreement {
  double differ = 0;    // sampled length where the two planes' labels differ
  double labelled = 0;  // sampled length where either label is not 0
  int pairs = 0;        // non-parallel plane pairs measured
  double fraction() const { return labelled > 0 ? differ / labelled : 0.0; }
};

namespace detail_agree {
using V3 = Eigen::Vector3d;
using V2 = Eigen::Vector2d;

// one plane in its own 2D frame
struct FlatPlane {
  V3 n, o, u, v;                 // unit normal, origin, frame axes (u x v = n)
  double offset = 0;             // n . x on the plane (mean over the vertices)
  std::vector<V2> a, b;          // edge ends in the frame
  std::vector<int> left, right;  // labels
  V3 lo, hi;                     // 3D bounding box of the curve vertices
  V2 to2(const V3& x) const { return V2((x - o).dot(u), (x - o).dot(v)); }
};

template <class Plane>
FlatPlane flatten(const Plane& p) {
  FlatPlane f;
  f.n = V3(double(p.normal(0)), double(p.normal(1)), double(p.normal(2))).normalized();
  const V3 ax = std::abs(f.n(0)) < 0.9 ? V3::UnitX() : V3::UnitY();
  f.u = f.n.cross(ax).normalized();
  f.v = f.n.cross(f.u);
  f.o = V3::Zero();
  f.lo = V3::Constant(std::numeric_limits<double>::max());
  f.hi = -f.lo;
  const auto nv = p.vertices.rows();
  for (Eigen::Index i = 0; i < nv; ++i) {
    const V3 x(double(p.vertices(i, 0)), double(p.vertices(i, 1)), double(p.vertices(i, 2)));
    f.o += x;
    f.lo = f.lo.cwiseMin(x);
    f.hi = f.hi.cwiseMax(x);
  }
  if (nv > 0) f.o /= double(nv);
  f.offset = f.n.dot(f.o);
  for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
    const auto row = [&](int i) {
      return V3(double(p.vertices(i, 0)), double(p.vertices(i, 1)), double(p.vertices(i, 2)));
    };
    f.a.push_back(f.to2(row(p.edges(e, 0))));
    f.b.push_back(f.to2(row(p.edges(e, 1))));
    f.left.push_back(p.labels(e, 0));
    f.right.push_back(p.labels(e, 1));
  }
  return f;
}

// Every plane of `net` flattened; [lo, hi] the bounding box of all their curve vertices.
template <class Network>
std::vector<FlatPlane> flatten_all(const Network& net, V3& lo, V3& hi) {
  std::vector<FlatPlane> fp;
  lo = V3::Constant(std::numeric_limits<double>::max());
  hi = -lo;
  for (const auto& p : net.planes) {
    fp.push_back(flatten(p));
    if (!p.vertices.rows()) continue;
    lo = lo.cwiseMin(fp.back().lo);
    hi = hi.cwiseMax(fp.back().hi);
  }
  return fp;
}

inline double seg_dist(const V2& x, const V2& a, const V2& b) {
  const V2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((x - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - x).norm();
}

// distance from x (frame coordinates) to the plane's curves
inline double curve_dist(const FlatPlane& f, const V2& x) {
  double d = std::numeric_limits<double>::max();
  for (std::size_t e = 0; e < f.a.size(); ++e) d = std::min(d, seg_dist(x, f.a[e], f.b[e]));
  return d;
}

// label at x by casting a ray in direction r (frame) to the first curve edge: the label of
// that edge on the side facing x; 0 if the ray meets no edge
inline int ray_label(const FlatPlane& f, const V2& x, const V2& r) {
  double best = std::numeric_limits<double>::max();
  int label = 0;
  for (std::size_t e = 0; e < f.a.size(); ++e) {
    const V2 ab = f.b[e] - f.a[e];
    const double den = r(0) * ab(1) - r(1) * ab(0);
    if (den == 0) continue;
    const V2 ax = f.a[e] - x;
    const double s = (ax(0) * ab(1) - ax(1) * ab(0)) / den;  // along the ray
    const double w = (ax(0) * r(1) - ax(1) * r(0)) / den;    // along the edge
    if (s <= 0 || w < 0 || w > 1 || s >= best) continue;
    best = s;
    // left of a -> b (in the frame, n = u x v) is the side of (-ab.y, ab.x)
    const double side = -ab(1) * (x(0) - f.a[e](0)) + ab(0) * (x(1) - f.a[e](1));
    label = side > 0 ? f.left[e] : f.right[e];
  }
  return label;
}

// parameter interval of the line p0 + t d inside the box [lo, hi]; false if it misses it
inline bool clip(const V3& p0, const V3& d, V3 lo, V3 hi, double pad, double& t0, double& t1) {
  lo.array() -= pad;
  hi.array() += pad;
  t0 = -std::numeric_limits<double>::max();
  t1 = std::numeric_limits<double>::max();
  for (int c = 0; c < 3; ++c) {
    if (std::abs(d(c)) < 1e-14) {
      if (p0(c) < lo(c) || p0(c) > hi(c)) return false;
      continue;
    }
    double u0 = (lo(c) - p0(c)) / d(c), u1 = (hi(c) - p0(c)) / d(c);
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
  }
  return t1 > t0;
}
}  // namespace detail_agree

// The disagreement of issue 14: for each pair of non-parallel planes, their intersection line is
// sampled with step `diagonal / samples_per_diagonal` (diagonal of the bounding box of all curve
// vertices) over the part of it inside either plane's curve bounding box; at each sample each
// plane's label is found by ray casting in the plane (perpendicular to the line) to the first
// curve edge; samples within `skip_steps` steps of either plane's curves are skipped; the lengths
// where the labels differ and where either is not 0 are summed over all pairs.
template <class Network>
LineDisagreement line_disagreement(const Network& net, double samples_per_diagonal = 2000,
                                   double skip_steps = 3) {
  using namespace detail_agree;
  V3 lo, hi;
  const std::vector<FlatPlane> fp = flatten_all(net, lo, hi);
  LineDisagreement out;
  const double h = (hi - lo).norm() / samples_per_diagonal;
  for (std::size_t i = 0; i < fp.size(); ++i)
    for (std::size_t j = i + 1; j < fp.size(); ++j) {
      const FlatPlane &A = fp[i], &B = fp[j];
      if (A.a.empty() || B.a.empty()) continue;
      V3 d = A.n.cross(B.n);
      if (d.norm() < 1e-6) continue;
      d.normalize();
      Eigen::Matrix3d M;
      M.row(0) = A.n.transpose();
      M.row(1) = B.n.transpose();
      M.row(2) = d.transpose();
      const V3 p0 = M.fullPivLu().solve(V3(A.offset, B.offset, 0));
      double ta0, ta1, tb0, tb1;
      const bool ina = clip(p0, d, A.lo, A.hi, 2 * h, ta0, ta1);
      const bool inb = clip(p0, d, B.lo, B.hi, 2 * h, tb0, tb1);
      if (!ina && !inb) continue;
      const double t0 = ina && inb ? std::min(ta0, tb0) : (ina ? ta0 : tb0);
      const double t1 = ina && inb ? std::max(ta1, tb1) : (ina ? ta1 : tb1);
      ++out.pairs;
      const V2 ra = A.to2(A.o + A.n.cross(d)) - A.to2(A.o);
      const V2 rb = B.to2(B.o + B.n.cross(d)) - B.to2(B.o);
      for (double t = t0 + h / 2; t < t1; t += h) {
        const V3 x = p0 + t * d;
        const V2 xa = A.to2(x), xb = B.to2(x);
        if (curve_dist(A, xa) < skip_steps * h || curve_dist(B, xb) < skip_steps * h) continue;
        const int la = ray_label(A, xa, ra), lb = ray_label(B, xb, rb);
        if (la != lb) out.differ += h;
        if (la != 0 || lb != 0) out.labelled += h;
      }
    }
  return out;
}

// The result of `line_crossings`.
struct LineCrossings {
  int on_line = 0;         // curve vertices of one plane on its line with another plane
  int unmatched = 0;       // ... without a vertex of identical coordinates in the other plane
  int edge_crossings = 0;  // curve edges that cross another plane strictly between their ends
};

// The exact form of the agreement: for every pair of non-parallel planes (A, B), every curve
// vertex of A within `tol * diagonal` of B's plane (that is, on the line A ∩ B) must appear with
// bit-identical coordinates among B's vertices, and no curve edge of A may cross B's plane
// other than at a vertex (both ends farther than that tolerance, on opposite sides).
template <class Network>
LineCrossings line_crossings(const Network& net, double tol = 1e-10) {
  using namespace detail_agree;
  V3 lo, hi;
  const std::vector<FlatPlane> fp = flatten_all(net, lo, hi);
  const double eps = tol * (hi - lo).norm();
  LineCrossings out;
  for (std::size_t i = 0; i < fp.size(); ++i)
    for (std::size_t j = 0; j < fp.size(); ++j) {
      if (i == j || fp[i].n.cross(fp[j].n).norm() < 1e-6) continue;
      const auto& P = net.planes[i];
      const auto& Q = net.planes[j];
      const FlatPlane& B = fp[j];
      auto sd = [&](Eigen::Index v) {
        const V3 x(double(P.vertices(v, 0)), double(P.vertices(v, 1)), double(P.vertices(v, 2)));
        return B.n.dot(x) - B.offset;
      };
      for (Eigen::Index v = 0; v < P.vertices.rows(); ++v) {
        if (std::abs(sd(v)) > eps) continue;
        ++out.on_line;
        bool found = false;
        for (Eigen::Index w = 0; w < Q.vertices.rows() && !found; ++w)
          found = Q.vertices(w, 0) == P.vertices(v, 0) && Q.vertices(w, 1) == P.vertices(v, 1) &&
                  Q.vertices(w, 2) == P.vertices(v, 2);
        if (!found) ++out.unmatched;
      }
      for (Eigen::Index e = 0; e < P.edges.rows(); ++e) {
        const double s0 = sd(P.edges(e, 0)), s1 = sd(P.edges(e, 1));
        if ((s0 > eps && s1 < -eps) || (s0 < -eps && s1 > eps)) ++out.edge_crossings;
      }
    }
  return out;
}

}  // namespace loft_test

#endif
