/// \file
/// \brief `loft::discretize_planes`: triangulates every plane of a curve network, constrained
/// by its curves and its intersection lines, with vertices shared along each intersection line
/// (dissertation 3.3.1, "Discretization").
#ifndef LOFT_REPAIR_DISCRETIZE_PLANES_HPP
#define LOFT_REPAIR_DISCRETIZE_PLANES_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/detail/triangle_matrix_mesh_traits.hpp"
#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/core/progress.hpp"
#include "loft/curves/curve_network.hpp"
#include "loft/repair/planar_triangulation.hpp"

namespace loft {

/// Parameters of `loft::discretize_planes`.
template <class Scalar = double>
struct DiscretizationParams {
  /// Sampling step along the intersection lines, in the units of the input (`fcm -s`).
  Scalar step = Scalar(0.02);
  /// Largest triangle area, in squared input units (`fcm -t ...a<A>`); <= 0: no bound.
  Scalar max_area = Scalar(0.001);
  /// The domain of every plane is its section with the bounding box of all curve vertices,
  /// enlarged on every side by `margin` times the box diagonal.
  Scalar margin = Scalar(0.05);
  /// Points on a line closer than `snap * step` are merged; curve vertices closer than that to
  /// a line are moved onto it.
  Scalar snap = Scalar(0.05);
  /// Rounds of sharing the Steiner points that the triangulator put on intersection lines.
  int share_rounds = 4;
  /// Most plane-mesh vertices, all planes together; 0: no limit. A resource limit for untrusted
  /// input: refinement around features much smaller than `step` can make many vertices from a
  /// tiny file, and the repair's cost grows with them. Exceeding it throws
  /// `loft::InvalidInput` ("loft::discretize_planes") as soon as a plane is triangulated.
  int max_vertices = 0;
  /// Optional progress callback (stage `"repair.discretize"`).
  ProgressCallback progress;

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(step > 0) || !std::isfinite(double(step)))
      throw InvalidInput("loft::DiscretizationParams::step", "must be > 0");
    if (!std::isfinite(double(max_area)))
      throw InvalidInput("loft::DiscretizationParams::max_area", "must be finite");
    if (!(margin > 0) || !std::isfinite(double(margin)))
      throw InvalidInput("loft::DiscretizationParams::margin", "must be > 0");
    if (!(snap >= 0) || !(snap < Scalar(0.5)))
      throw InvalidInput("loft::DiscretizationParams::snap", "must be in [0, 0.5)");
    if (share_rounds < 0)
      throw InvalidInput("loft::DiscretizationParams::share_rounds", "must be >= 0");
    if (max_vertices < 0)
      throw InvalidInput("loft::DiscretizationParams::max_vertices", "must be >= 0");
  }
};

/// The triangulation of one plane, in a 2D frame of the plane.
template <class Scalar = double>
struct PlaneMesh {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;  ///< a 3D point or direction
  Vec3 origin;                               ///< a point of the plane, the origin of the frame
  Vec3 axis_u;                               ///< first unit axis of the frame
  Vec3 axis_v;                               ///< second unit axis; `axis_u × axis_v = normal`
  Vec3 normal;                               ///< unit normal of the plane (as in the input network)
  Eigen::Matrix<Scalar, Eigen::Dynamic, 2> vertices;   ///< `#V × 2` frame coordinates
  Eigen::Matrix<int, Eigen::Dynamic, 3> triangles;     ///< `#F × 3` counter-clockwise
  Eigen::Matrix<int, Eigen::Dynamic, 2> curve_edges;   ///< `#C × 2` mesh edges on input curves
  Eigen::Matrix<int, Eigen::Dynamic, 2> curve_labels;  ///< `#C × 2` (left, right) labels
  /// `#V`: index of the vertex in `Discretization::points` (-1 if not on an intersection line).
  std::vector<int> shared;

  /// `#V × 3` positions in space.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> positions() const {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 3> P(vertices.rows(), 3);
    for (Eigen::Index i = 0; i < vertices.rows(); ++i) {
      const Vec3 x = origin + vertices(i, 0) * axis_u + vertices(i, 1) * axis_v;
      P.row(i) = x.transpose();
    }
    return P;
  }
  /// Frame coordinates of a point of space (projected on the plane).
  Eigen::Matrix<Scalar, 2, 1> to_plane(const Vec3& x) const {
    const Vec3 d = x - origin;
    return Eigen::Matrix<Scalar, 2, 1>(d.dot(axis_u), d.dot(axis_v));
  }
};

/// `mesh_traits` for `PlaneMesh`: the plane's triangulation in its 2D frame (`vertices`,
/// `triangles`; coordinate 0 is along `axis_u`, 1 along `axis_v`), so a plane mesh can be
/// passed to any algorithm that takes a mesh (for example `loft::pl_interface`,
/// `loft::flood_labels`, `loft::SimplicialComplex`) without wrapping it in a `SimplexMesh`.
/// Unlike `SimplexMesh`, nothing is checked (`discretize_planes` made it).
template <class Scalar_>
struct mesh_traits<PlaneMesh<Scalar_>>
    : detail::triangle_matrix_mesh_traits<PlaneMesh<Scalar_>, Scalar_> {};

/// An intersection line between two planes, with its shared vertices in order.
struct IntersectionLine {
  int plane_a = -1;         ///< first plane
  int plane_b = -1;         ///< second plane (`plane_a < plane_b`)
  std::vector<int> points;  ///< indices into `Discretization::points`, ordered along the line
};

/// The triangulated planes and the vertices they share (the set I of the dissertation).
template <class Scalar = double>
struct Discretization {
  std::vector<PlaneMesh<Scalar>> planes;            ///< one mesh per input plane
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> points;  ///< `#I × 3` shared vertices
  /// For each shared vertex, the (plane, mesh vertex) pairs that hold it (the planes P_v).
  std::vector<std::vector<std::pair<int, int>>> holders;
  std::vector<IntersectionLine> lines;        ///< all intersection lines inside the domain
  std::vector<std::vector<int>> point_lines;  ///< for each shared vertex, the lines through it
  /// Number of Steiner points the triangulator left on a line that could not be shared.
  int unshared_line_points = 0;
};

namespace detail {

template <class Scalar>
struct DiscCand {
  Scalar t;
  int prio;    // 3 junction/endpoint, 2 curve hit, 1 sample
  int shared;  // global id (prio 3) or -1
  int plane, vertex, edge;
  Scalar s;  // edge parameter
};

template <class Scalar>
Scalar seg_dist2(const Eigen::Matrix<Scalar, 2, 1>& p, const Eigen::Matrix<Scalar, 2, 1>& a,
                 const Eigen::Matrix<Scalar, 2, 1>& b, Scalar* param = nullptr) {
  const Eigen::Matrix<Scalar, 2, 1> ab = b - a;
  const Scalar l2 = ab.squaredNorm();
  Scalar t = l2 > 0 ? (p - a).dot(ab) / l2 : Scalar(0);
  t = std::clamp(t, Scalar(0), Scalar(1));
  if (param) *param = t;
  return (a + t * ab - p).squaredNorm();
}

/// The domain of `discretize_planes`: the bounding box of all curve vertices enlarged by
/// `margin` times its diagonal, with the tolerances derived from its diagonal.
template <class Scalar>
struct DiscDomain {
  Eigen::Matrix<Scalar, 3, 1> lo, hi, center;  // the enlarged box and its centre
  Scalar tol = 0;                              // 1e-9 × the enlarged diagonal
};

template <class Scalar>
DiscDomain<Scalar> discretization_domain(const CurveNetwork<Scalar>& net, Scalar margin) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  DiscDomain<Scalar> d;
  d.lo = Vec3::Constant(std::numeric_limits<Scalar>::max());
  d.hi = -d.lo;
  for (const auto& p : net.planes)
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      const Vec3 x = p.vertices.row(i).transpose();
      d.lo = d.lo.cwiseMin(x);
      d.hi = d.hi.cwiseMax(x);
    }
  if (!(d.lo.array() <= d.hi.array()).all())
    throw InvalidInput("loft::discretize_planes", "the network has no vertices");
  const Scalar diag0 = std::max((d.hi - d.lo).norm(), Scalar(1e-12));
  d.lo.array() -= margin * diag0;
  d.hi.array() += margin * diag0;
  d.tol = Scalar(1e-9) * (d.hi - d.lo).norm();
  d.center = (d.lo + d.hi) / 2;
  return d;
}

/// Sets the frame of plane mesh `m` (normal `normal`, offset `offset`): unit axes with
/// `axis_u × axis_v = normal`, the origin the projection of `center` on the plane.
template <class Scalar>
void set_plane_frame(PlaneMesh<Scalar>& m, const Eigen::Matrix<Scalar, 3, 1>& normal, Scalar offset,
                     const Eigen::Matrix<Scalar, 3, 1>& center) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  m.normal = normal.normalized();
  const Vec3 ax = std::abs(m.normal(0)) < Scalar(0.9) ? Vec3::UnitX() : Vec3::UnitY();
  m.axis_u = m.normal.cross(ax).normalized();
  m.axis_v = m.normal.cross(m.axis_u);
  m.origin = center - (m.normal.dot(center) - offset) * m.normal;
}

/// The line where the planes `(na, oa)` and `(nb, ob)` (unit normals, offsets) meet inside the
/// domain: `p0 + t d` for `t` in `[t0, t1]`, `p0` the point of the line nearest the centre.
/// \return false if the planes are parallel or the line misses the domain
template <class Scalar>
bool plane_pair_line(const Eigen::Matrix<Scalar, 3, 1>& na, Scalar oa,
                     const Eigen::Matrix<Scalar, 3, 1>& nb, Scalar ob,
                     const DiscDomain<Scalar>& dom, Eigen::Matrix<Scalar, 3, 1>& p0,
                     Eigen::Matrix<Scalar, 3, 1>& d, Scalar& t0, Scalar& t1) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  d = na.cross(nb);
  if (d.norm() < Scalar(1e-6)) return false;  // parallel
  d.normalize();
  // point on both planes closest to the box center
  Eigen::Matrix<Scalar, 3, 3> Ms;
  Ms.row(0) = na.transpose();
  Ms.row(1) = nb.transpose();
  Ms.row(2) = d.transpose();
  const Vec3 rhs(oa, ob, d.dot(dom.center));
  p0 = Ms.fullPivLu().solve(rhs);
  t0 = -std::numeric_limits<Scalar>::max();
  t1 = std::numeric_limits<Scalar>::max();
  for (int c = 0; c < 3; ++c) {
    if (std::abs(d(c)) < Scalar(1e-12)) {
      if (p0(c) < dom.lo(c) || p0(c) > dom.hi(c)) return false;
      continue;
    }
    Scalar u0 = (dom.lo(c) - p0(c)) / d(c), u1 = (dom.hi(c) - p0(c)) / d(c);
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
  }
  return t1 - t0 > 10 * dom.tol;
}

/// The polygon where the plane of `m` (offset `offset`) cuts the box of `dom`, in the frame of
/// `m`, counter-clockwise, without repeated corners.
template <class Scalar>
std::vector<Eigen::Matrix<Scalar, 2, 1>> plane_box_polygon(const PlaneMesh<Scalar>& m,
                                                           Scalar offset,
                                                           const DiscDomain<Scalar>& dom) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  const Vec3 &lo = dom.lo, &hi = dom.hi;
  const Scalar off = offset, tol = dom.tol;
  std::vector<Vec2> pts;
  for (int c = 0; c < 3; ++c)
    for (int mask = 0; mask < 4; ++mask) {
      Vec3 x0, x1;
      const int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      x0(c) = lo(c);
      x1(c) = hi(c);
      x0(c1) = x1(c1) = (mask & 1) ? hi(c1) : lo(c1);
      x0(c2) = x1(c2) = (mask & 2) ? hi(c2) : lo(c2);
      const Scalar s0 = m.normal.dot(x0) - off, s1 = m.normal.dot(x1) - off;
      if ((s0 < 0) == (s1 < 0) && s0 != 0) continue;
      const Scalar s = s0 == s1 ? Scalar(0) : s0 / (s0 - s1);
      pts.push_back(m.to_plane(x0 + s * (x1 - x0)));
    }
  Vec2 c = Vec2::Zero();
  for (const auto& x : pts) c += x;
  c /= Scalar(std::max<std::size_t>(pts.size(), 1));
  std::sort(pts.begin(), pts.end(), [&](const Vec2& x, const Vec2& y) {
    return std::atan2(x(1) - c(1), x(0) - c(0)) < std::atan2(y(1) - c(1), y(0) - c(0));
  });
  std::vector<Vec2> uniq;
  for (const auto& x : pts)
    if (uniq.empty() || (uniq.back() - x).norm() > 1e3 * tol) uniq.push_back(x);
  while (uniq.size() > 1 && (uniq.front() - uniq.back()).norm() <= 1e3 * tol) uniq.pop_back();
  return uniq;
}

/// A geometric intersection line `p0 + t d`, `t` in `[t0, t1]` (`d` a unit vector). Three or
/// more planes through one line share one geometric line, sampled once.
template <class Scalar>
struct DiscLine {
  Eigen::Matrix<Scalar, 3, 1> p0, d;  // the point nearest the domain's centre, the direction
  Scalar t0, t1;                      // the parameters of the line's ends in the domain
};

/// Points along a geometric line: (parameter `t`, shared point id), sorted by `t`.
template <class Scalar>
using DiscLinePoints = std::vector<std::pair<Scalar, int>>;

/// The state that the stages of `discretize_planes` share: the candidate shared points, the
/// geometric lines and their points, and the curves as the triangulation sees them.
template <class Scalar>
struct DiscWork {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, 3>> cv;  // per plane: curve vertices (snapped)
  std::vector<std::vector<int>> vshared;  // per plane, per curve vertex: its point id, or -1
  std::vector<std::vector<DiscLinePoints<Scalar>>> esplit;  // per plane, per curve edge: (s, id)
  std::vector<Vec3> gpts;                                   // the candidate shared points (by id)
  std::vector<DiscLine<Scalar>> geoms;                      // the geometric lines
  std::vector<DiscLinePoints<Scalar>> line_pts;             // per geometric line: its points
  std::vector<int> group_of;  // per entry of `Discretization::lines`: its geometric line
  std::vector<std::vector<int>> group_planes;  // per geometric line: the planes through it
  std::vector<std::vector<int>> plane_lines;   // per plane: the geometric lines through it

  /// The id of the first point within `1e3 tol` of `x`; `x` is added if there is none.
  int find_or_add(const Vec3& x, Scalar tol) {
    for (std::size_t i = 0; i < gpts.size(); ++i)
      if ((gpts[i] - x).norm() <= 1e3 * tol) return static_cast<int>(i);
    gpts.push_back(x);
    return static_cast<int>(gpts.size() - 1);
  }
};

/// Sets the frame of every plane mesh of `out` and the working copies of the curves in `w`
/// (not yet snapped, no shared vertex, no split edge).
template <class Scalar>
void init_disc_planes(const CurveNetwork<Scalar>& net, const DiscDomain<Scalar>& dom,
                      Discretization<Scalar>& out, DiscWork<Scalar>& w) {
  const std::size_t np = net.planes.size();
  out.planes.resize(np);
  w.cv.resize(np);
  w.vshared.resize(np);
  w.esplit.resize(np);
  for (std::size_t a = 0; a < np; ++a) {
    const auto& p = net.planes[a];
    set_plane_frame(out.planes[a], p.normal, p.offset, dom.center);
    w.cv[a] = p.vertices;
    w.vshared[a].assign(std::size_t(p.vertices.rows()), -1);
    w.esplit[a].resize(std::size_t(p.edges.rows()));
  }
}

/// The intersection lines of all plane pairs inside the domain: one entry of `out.lines` per
/// pair, grouped into geometric lines (`w.geoms`, `w.group_of`, `w.group_planes`), and per plane
/// the geometric lines through it (`w.plane_lines`).
template <class Scalar>
void find_intersection_lines(const CurveNetwork<Scalar>& net, const DiscDomain<Scalar>& dom,
                             Discretization<Scalar>& out, DiscWork<Scalar>& w) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const int np = static_cast<int>(net.planes.size());
  const Scalar tol = dom.tol;
  for (int a = 0; a < np; ++a)
    for (int b = a + 1; b < np; ++b) {
      const auto& pa = net.planes[std::size_t(a)];
      const auto& pb = net.planes[std::size_t(b)];
      Vec3 p0, d;
      Scalar t0 = 0, t1 = 0;
      if (!plane_pair_line(out.planes[std::size_t(a)].normal, pa.offset,
                           out.planes[std::size_t(b)].normal, pb.offset, dom, p0, d, t0, t1))
        continue;
      IntersectionLine line;
      line.plane_a = a;
      line.plane_b = b;
      // three or more planes through one line: the pairs share one geometric line, sampled once
      int grp = -1;
      for (std::size_t k = 0; k < w.geoms.size() && grp < 0; ++k) {
        const Vec3 r = p0 - w.geoms[k].p0;
        if (w.geoms[k].d.cross(d).norm() <= Scalar(1e-9) &&
            (r - r.dot(w.geoms[k].d) * w.geoms[k].d).norm() <= 1e3 * tol)
          grp = int(k);
      }
      if (grp < 0) {
        grp = int(w.geoms.size());
        w.geoms.push_back({p0, d, t0, t1});
        w.group_planes.emplace_back();
      }
      auto& gp = w.group_planes[std::size_t(grp)];
      for (int q : {a, b})
        if (std::find(gp.begin(), gp.end(), q) == gp.end()) gp.push_back(q);
      out.lines.push_back(line);
      w.group_of.push_back(grp);
    }
  w.plane_lines.assign(std::size_t(np), {});
  for (std::size_t l = 0; l < w.geoms.size(); ++l)
    for (int q : w.group_planes[l]) w.plane_lines[std::size_t(q)].push_back(int(l));
}

/// The fixed points of geometric line `grp`: its two ends and its crossings with the planes
/// not through it (points common to three planes), as candidates of priority 3.
template <class Scalar>
std::vector<DiscCand<Scalar>> line_fixed_points(const CurveNetwork<Scalar>& net,
                                                const std::vector<PlaneMesh<Scalar>>& planes,
                                                std::size_t grp, Scalar tol, DiscWork<Scalar>& w) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const Vec3 p0 = w.geoms[grp].p0, d = w.geoms[grp].d;
  const Scalar t0 = w.geoms[grp].t0, t1 = w.geoms[grp].t1;
  const std::vector<int>& through = w.group_planes[grp];
  std::vector<DiscCand<Scalar>> hard;
  hard.push_back({t0, 3, w.find_or_add(p0 + t0 * d, tol), -1, -1, -1, 0});
  hard.push_back({t1, 3, w.find_or_add(p0 + t1 * d, tol), -1, -1, -1, 0});
  for (int c = 0; c < int(planes.size()); ++c) {
    if (std::find(through.begin(), through.end(), c) != through.end()) continue;
    const Vec3 nc = planes[std::size_t(c)].normal;
    const Scalar den = nc.dot(d);
    if (std::abs(den) < Scalar(1e-6)) continue;
    const Scalar t = (net.planes[std::size_t(c)].offset - nc.dot(p0)) / den;
    if (t <= t0 || t >= t1) continue;
    hard.push_back({t, 3, w.find_or_add(p0 + t * d, tol), -1, -1, -1, 0});
  }
  return hard;
}

/// The points where the curves of the planes through geometric line `grp` meet it, as
/// candidates of priority 2: curve vertices within `snapd` of the line and crossings of the
/// other curve edges.
template <class Scalar>
std::vector<DiscCand<Scalar>> line_curve_points(const CurveNetwork<Scalar>& net,
                                                const std::vector<PlaneMesh<Scalar>>& planes,
                                                std::size_t grp, Scalar snapd,
                                                const DiscWork<Scalar>& w) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const Vec3 p0 = w.geoms[grp].p0, d = w.geoms[grp].d;
  const std::vector<int>& through = w.group_planes[grp];
  std::vector<DiscCand<Scalar>> soft;
  for (std::size_t side = 0; side < through.size(); ++side) {
    const int q = through[side];               // plane of the curves
    const int o = through[side == 0 ? 1 : 0];  // another plane through the line
    const auto& pq = net.planes[std::size_t(q)];
    const Vec3 no = planes[std::size_t(o)].normal;
    const Scalar off = net.planes[std::size_t(o)].offset;
    std::vector<Scalar> sd(std::size_t(pq.vertices.rows()));
    for (Eigen::Index i = 0; i < pq.vertices.rows(); ++i) {
      const Vec3 x = pq.vertices.row(i).transpose();
      sd[std::size_t(i)] = no.dot(x) - off;
      if (std::abs(sd[std::size_t(i)]) <= snapd)
        soft.push_back({d.dot(x - p0), 2, -1, q, int(i), -1, 0});
    }
    for (Eigen::Index e = 0; e < pq.edges.rows(); ++e) {
      const int i = pq.edges(e, 0), j = pq.edges(e, 1);
      const Scalar si = sd[std::size_t(i)], sj = sd[std::size_t(j)];
      if (std::abs(si) <= snapd || std::abs(sj) <= snapd) continue;
      if ((si < 0) == (sj < 0)) continue;
      const Scalar s = si / (si - sj);
      const Vec3 x = (1 - s) * pq.vertices.row(i).transpose() + s * pq.vertices.row(j).transpose();
      soft.push_back({d.dot(x - p0), 2, -1, q, -1, int(e), s});
    }
  }
  return soft;
}

/// Merges the candidates of geometric line `grp`: the fixed points first, then each curve point
/// in order of `t` joins the nearest kept point within `max(snapd, 1e3 tol)` or becomes a new
/// shared point; the curve vertex or edge it came from records its point (`w.vshared`,
/// `w.esplit`). \return the kept points (unsorted)
template <class Scalar>
DiscLinePoints<Scalar> merge_line_points(const std::vector<DiscCand<Scalar>>& hard,
                                         std::vector<DiscCand<Scalar>> soft, std::size_t grp,
                                         Scalar snapd, Scalar tol, DiscWork<Scalar>& w) {
  const auto& g = w.geoms[grp];
  DiscLinePoints<Scalar> kept;
  for (const auto& h : hard) {
    bool dup = false;
    for (const auto& k : kept) dup = dup || k.second == h.shared;
    if (!dup) kept.push_back({h.t, h.shared});
  }
  std::sort(soft.begin(), soft.end(), [](const auto& x, const auto& y) { return x.t < y.t; });
  for (const auto& s : soft) {
    if (s.t < g.t0 - snapd || s.t > g.t1 + snapd) continue;
    int best = -1;
    Scalar bd = std::numeric_limits<Scalar>::max();
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const Scalar dd = std::abs(kept[k].first - s.t);
      if (dd < bd) {
        bd = dd;
        best = int(k);
      }
    }
    int gid;
    if (best >= 0 && bd <= std::max(snapd, 1e3 * tol)) {
      gid = kept[std::size_t(best)].second;
    } else {
      gid = static_cast<int>(w.gpts.size());
      w.gpts.push_back(g.p0 + s.t * g.d);
      kept.push_back({s.t, gid});
    }
    if (s.vertex >= 0) {
      auto& vs = w.vshared[std::size_t(s.plane)][std::size_t(s.vertex)];
      if (vs < 0) vs = gid;
    } else {
      w.esplit[std::size_t(s.plane)][std::size_t(s.edge)].push_back({s.s, gid});
    }
  }
  return kept;
}

/// The points of geometric line `grp`: the kept points and uniform samples between consecutive
/// ones, at most `step` apart (new shared points), sorted along the line.
template <class Scalar>
DiscLinePoints<Scalar> densify_line(DiscLinePoints<Scalar> kept, std::size_t grp, Scalar step,
                                    DiscWork<Scalar>& w) {
  const auto& g = w.geoms[grp];
  std::sort(kept.begin(), kept.end());
  DiscLinePoints<Scalar> dense;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    dense.push_back(kept[k]);
    if (k + 1 == kept.size()) break;
    const Scalar ta = kept[k].first, tb = kept[k + 1].first;
    const int nseg = static_cast<int>(std::ceil((tb - ta) / step - Scalar(1e-9)));
    for (int j = 1; j < nseg; ++j) {
      const Scalar t = ta + (tb - ta) * Scalar(j) / Scalar(nseg);
      w.gpts.push_back(g.p0 + t * g.d);
      dense.push_back({t, static_cast<int>(w.gpts.size() - 1)});
    }
  }
  std::sort(dense.begin(), dense.end());
  return dense;
}

/// Samples every geometric line (`w.line_pts`): fixed points, curve points, uniform samples;
/// then moves the curve vertices that became shared onto their points (`w.cv`).
template <class Scalar>
void sample_lines(const CurveNetwork<Scalar>& net, const std::vector<PlaneMesh<Scalar>>& planes,
                  Scalar step, Scalar snapd, Scalar tol, DiscWork<Scalar>& w) {
  for (std::size_t grp = 0; grp < w.geoms.size(); ++grp) {
    const auto hard = line_fixed_points(net, planes, grp, tol, w);
    auto soft = line_curve_points(net, planes, grp, snapd, w);
    auto kept = merge_line_points(hard, std::move(soft), grp, snapd, tol, w);
    w.line_pts.push_back(densify_line(std::move(kept), grp, step, w));
  }
  for (std::size_t a = 0; a < w.vshared.size(); ++a)
    for (std::size_t i = 0; i < w.vshared[a].size(); ++i)
      if (w.vshared[a][i] >= 0)
        w.cv[a].row(Eigen::Index(i)) = w.gpts[std::size_t(w.vshared[a][i])].transpose();
}

/// The input of the triangulator for one plane, in the plane's frame, and the curve segments
/// it contains.
template <class Scalar>
struct DiscPlaneInput {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  std::vector<Vec2> P;                       // the points
  std::vector<int> P_gid;                    // per point: its shared point id, or -1
  std::map<int, int> gid_local;              // shared point id -> point
  std::vector<std::pair<int, int>> segs;     // the constrained segments
  std::vector<Vec2> seg_a, seg_b;            // the curve segments (after splitting)
  std::vector<std::pair<int, int>> seg_lab;  // their (left, right) labels

  /// The point of shared point `gid` (added, projected into the frame of `m`, if new).
  int add_gid(int gid, const PlaneMesh<Scalar>& m,
              const std::vector<Eigen::Matrix<Scalar, 3, 1>>& gpts) {
    auto it = gid_local.find(gid);
    if (it != gid_local.end()) return it->second;
    const int id = int(P.size());
    P.push_back(m.to_plane(gpts[std::size_t(gid)]));
    P_gid.push_back(gid);
    gid_local[gid] = id;
    return id;
  }
};

/// Adds the boundary of plane `a` to `in`: the polygon `poly` (plane ∩ box) with the end points
/// of the plane's lines inserted on its edges, as a closed ring of segments.
template <class Scalar>
void add_boundary_ring(const std::vector<Eigen::Matrix<Scalar, 2, 1>>& poly,
                       const PlaneMesh<Scalar>& m, int a, const DiscWork<Scalar>& w,
                       DiscPlaneInput<Scalar>& in) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  std::vector<DiscLinePoints<Scalar>> on_edge(poly.size());
  for (int l : w.plane_lines[std::size_t(a)])
    for (int end = 0; end < 2; ++end) {
      const auto& lp = w.line_pts[std::size_t(l)];
      const int gid = end == 0 ? lp.front().second : lp.back().second;
      const Vec2 x = m.to_plane(w.gpts[std::size_t(gid)]);
      std::size_t best = 0;
      Scalar bd = std::numeric_limits<Scalar>::max(), bs = 0;
      for (std::size_t k = 0; k < poly.size(); ++k) {
        Scalar s;
        const Scalar dd = seg_dist2(x, poly[k], poly[(k + 1) % poly.size()], &s);
        if (dd < bd) {
          bd = dd;
          best = k;
          bs = s;
        }
      }
      on_edge[best].push_back({bs, in.add_gid(gid, m, w.gpts)});
    }
  std::vector<int> ring;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    ring.push_back(int(in.P.size()));
    in.P.push_back(poly[k]);
    in.P_gid.push_back(-1);
    auto& oe = on_edge[k];
    std::sort(oe.begin(), oe.end());
    for (const auto& x : oe) ring.push_back(x.second);
  }
  for (std::size_t k = 0; k < ring.size(); ++k)
    in.segs.push_back({ring[k], ring[(k + 1) % ring.size()]});
}

/// The triangulator's input for plane `a` (its frame `m`, its domain polygon `poly`): the
/// boundary ring, the points of its lines as chains of segments, and its curves (shared
/// vertices and edge splits from the lines, the other vertices as snapped).
template <class Scalar>
DiscPlaneInput<Scalar> plane_constraints(const CurvePlane<Scalar>& pc,
                                         const std::vector<Eigen::Matrix<Scalar, 2, 1>>& poly,
                                         const PlaneMesh<Scalar>& m, int a,
                                         const DiscWork<Scalar>& w) {
  DiscPlaneInput<Scalar> in;
  add_boundary_ring(poly, m, a, w, in);
  // lines
  for (int l : w.plane_lines[std::size_t(a)]) {
    int prev = -1;
    for (const auto& x : w.line_pts[std::size_t(l)]) {
      const int id = in.add_gid(x.second, m, w.gpts);
      if (prev >= 0 && prev != id) in.segs.push_back({prev, id});
      prev = id;
    }
  }
  // curves
  std::vector<int> cv_local(std::size_t(pc.vertices.rows()));
  for (Eigen::Index i = 0; i < pc.vertices.rows(); ++i) {
    const int g = w.vshared[std::size_t(a)][std::size_t(i)];
    if (g >= 0) {
      cv_local[std::size_t(i)] = in.add_gid(g, m, w.gpts);
    } else {
      cv_local[std::size_t(i)] = int(in.P.size());
      in.P.push_back(m.to_plane(w.cv[std::size_t(a)].row(i).transpose()));
      in.P_gid.push_back(-1);
    }
  }
  for (Eigen::Index e = 0; e < pc.edges.rows(); ++e) {
    auto sp = w.esplit[std::size_t(a)][std::size_t(e)];
    std::sort(sp.begin(), sp.end());
    int prev = cv_local[std::size_t(pc.edges(e, 0))];
    std::vector<int> chain{prev};
    for (const auto& x : sp) chain.push_back(in.add_gid(x.second, m, w.gpts));
    chain.push_back(cv_local[std::size_t(pc.edges(e, 1))]);
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      if (chain[k] == chain[k + 1]) continue;
      in.segs.push_back({chain[k], chain[k + 1]});
      in.seg_a.push_back(in.P[std::size_t(chain[k])]);
      in.seg_b.push_back(in.P[std::size_t(chain[k + 1])]);
      in.seg_lab.push_back({pc.labels(e, 0), pc.labels(e, 1)});
    }
  }
  return in;
}

/// The triangles of `tri` without slivers: points of one intersection line are collinear in
/// space but only up to rounding in the plane frame, which can leave triangles of area ~1e-17
/// between them (kept: twice the area above `1e-8` times the longest squared edge).
template <class Scalar>
Eigen::Matrix<int, Eigen::Dynamic, 3> non_sliver_triangles(const PlanarTriangulation<Scalar>& tri) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  std::vector<int> keep;
  for (Eigen::Index t = 0; t < tri.triangles.rows(); ++t) {
    const Vec2 a = tri.vertices.row(tri.triangles(t, 0)).transpose();
    const Vec2 b = tri.vertices.row(tri.triangles(t, 1)).transpose();
    const Vec2 c = tri.vertices.row(tri.triangles(t, 2)).transpose();
    const Scalar area2 = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    const Scalar e2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (area2 > Scalar(1e-8) * e2) keep.push_back(int(t));
  }
  Eigen::Matrix<int, Eigen::Dynamic, 3> T(Eigen::Index(keep.size()), 3);
  for (std::size_t k = 0; k < keep.size(); ++k) T.row(Eigen::Index(k)) = tri.triangles.row(keep[k]);
  return T;
}

/// The Steiner points that the triangulator put on the lines of plane `m` (vertices of `tri`
/// that are not input points, within `100 tol` of a line): appends (t, vertex) to `added` of the
/// first such line. \return whether any was found
template <class Scalar>
bool line_steiner_points(const PlaneMesh<Scalar>& m, const PlanarTriangulation<Scalar>& tri,
                         const std::vector<char>& is_input, const std::vector<int>& lines,
                         const std::vector<DiscLine<Scalar>>& geoms, Scalar tol,
                         std::vector<DiscLinePoints<Scalar>>& added) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  bool any = false;
  for (Eigen::Index v = 0; v < tri.vertices.rows(); ++v) {
    if (is_input[std::size_t(v)]) continue;
    const Vec2 x = tri.vertices.row(v).transpose();
    for (int l : lines) {
      const auto& g = geoms[std::size_t(l)];
      const Vec2 q0 = m.to_plane(g.p0 + g.t0 * g.d), q1 = m.to_plane(g.p0 + g.t1 * g.d);
      Scalar s;
      if (seg_dist2(x, q0, q1, &s) <= Scalar(1e4) * tol * tol) {
        const Scalar t = g.t0 + s * (g.t1 - g.t0);
        added[std::size_t(l)].push_back({t, int(v)});
        any = true;
        break;
      }
    }
  }
  return any;
}

/// The curve edges of plane mesh `m` (`curve_edges`, `curve_labels`): the constrained edges of
/// `tri` that lie on a curve segment of `in`, with the segment's labels turned to the edge's
/// direction.
template <class Scalar>
void set_curve_edges(const PlanarTriangulation<Scalar>& tri, const DiscPlaneInput<Scalar>& in,
                     Scalar tol, PlaneMesh<Scalar>& m) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  std::vector<int> ce;
  std::vector<int> cl;
  const auto& sa = in.seg_a;
  const auto& sb = in.seg_b;
  for (Eigen::Index c = 0; c < tri.constrained_edges.rows(); ++c) {
    const int u = tri.constrained_edges(c, 0), w = tri.constrained_edges(c, 1);
    const Vec2 xu = tri.vertices.row(u).transpose(), xw = tri.vertices.row(w).transpose();
    const Vec2 mid = (xu + xw) / 2;
    const Scalar lim = std::max(Scalar(1e-10) * (xw - xu).squaredNorm(), Scalar(1e2) * tol * tol);
    for (std::size_t s = 0; s < sa.size(); ++s) {
      if (mid(0) < std::min(sa[s](0), sb[s](0)) - 1e3 * tol ||
          mid(0) > std::max(sa[s](0), sb[s](0)) + 1e3 * tol ||
          mid(1) < std::min(sa[s](1), sb[s](1)) - 1e3 * tol ||
          mid(1) > std::max(sa[s](1), sb[s](1)) + 1e3 * tol)
        continue;
      if (seg_dist2(mid, sa[s], sb[s]) > lim) continue;
      if (seg_dist2(xu, sa[s], sb[s]) > lim || seg_dist2(xw, sa[s], sb[s]) > lim) continue;
      const bool same = (xw - xu).dot(sb[s] - sa[s]) > 0;
      ce.push_back(u);
      ce.push_back(w);
      cl.push_back(same ? in.seg_lab[s].first : in.seg_lab[s].second);
      cl.push_back(same ? in.seg_lab[s].second : in.seg_lab[s].first);
      break;
    }
  }
  m.curve_edges.resize(Eigen::Index(ce.size() / 2), 2);
  m.curve_labels.resize(Eigen::Index(ce.size() / 2), 2);
  for (std::size_t k = 0; k < ce.size() / 2; ++k) {
    m.curve_edges(Eigen::Index(k), 0) = ce[2 * k];
    m.curve_edges(Eigen::Index(k), 1) = ce[2 * k + 1];
    m.curve_labels(Eigen::Index(k), 0) = cl[2 * k];
    m.curve_labels(Eigen::Index(k), 1) = cl[2 * k + 1];
  }
}

/// Triangulates plane `a` (mesh `m`) with its current line points: the constrained
/// triangulation without slivers, the shared ids of its input vertices, and its curve edges.
/// With `added`, the Steiner points on its lines are appended there (`line_steiner_points`).
/// \return whether any Steiner point was appended
template <class Scalar, class Triangulator>
bool triangulate_disc_plane(const CurveNetwork<Scalar>& net, const DiscDomain<Scalar>& dom,
                            Scalar max_area, const Triangulator& triangulate, int a,
                            const DiscWork<Scalar>& w, PlaneMesh<Scalar>& m,
                            std::vector<DiscLinePoints<Scalar>>* added) {
  const auto& pc = net.planes[std::size_t(a)];
  const DiscPlaneInput<Scalar> in =
      plane_constraints(pc, plane_box_polygon(m, pc.offset, dom), m, a, w);
  Eigen::Matrix<Scalar, Eigen::Dynamic, 2> PM(Eigen::Index(in.P.size()), 2);
  for (std::size_t i = 0; i < in.P.size(); ++i) PM.row(Eigen::Index(i)) = in.P[i].transpose();
  Eigen::Matrix<int, Eigen::Dynamic, 2> SM(Eigen::Index(in.segs.size()), 2);
  for (std::size_t s = 0; s < in.segs.size(); ++s) {
    SM(Eigen::Index(s), 0) = in.segs[s].first;
    SM(Eigen::Index(s), 1) = in.segs[s].second;
  }
  PlanarTriangulation<Scalar> tri = triangulate(PM, SM, max_area);
  m.vertices = tri.vertices;
  m.triangles = non_sliver_triangles(tri);
  m.shared.assign(std::size_t(tri.vertices.rows()), -1);
  std::vector<char> is_input(std::size_t(tri.vertices.rows()), 0);
  for (std::size_t i = 0; i < in.P.size(); ++i) {
    const int v = tri.input_vertex[i];
    is_input[std::size_t(v)] = 1;
    if (in.P_gid[i] >= 0) m.shared[std::size_t(v)] = in.P_gid[i];
  }
  const bool any = added && line_steiner_points(m, tri, is_input, w.plane_lines[std::size_t(a)],
                                                w.geoms, dom.tol, *added);
  set_curve_edges(tri, in, dom.tol, m);
  return any;
}

/// Adds the Steiner points found in a sharing round (`added`, per geometric line) to the points
/// of their lines, except those within `1e3 tol` of a point already there, and marks the planes
/// through a line that got new points as `dirty`.
template <class Scalar>
void add_line_steiner_points(const std::vector<DiscLinePoints<Scalar>>& added, Scalar tol,
                             DiscWork<Scalar>& w, std::vector<int>& dirty) {
  for (std::size_t l = 0; l < w.geoms.size(); ++l) {
    if (added[l].empty()) continue;
    const auto& g = w.geoms[l];
    for (const auto& x : added[l]) {
      bool dup = false;
      for (const auto& k : w.line_pts[l]) dup = dup || std::abs(k.first - x.first) <= 1e3 * tol;
      if (dup) continue;
      w.gpts.push_back(g.p0 + x.first * g.d);
      w.line_pts[l].push_back({x.first, int(w.gpts.size() - 1)});
    }
    std::sort(w.line_pts[l].begin(), w.line_pts[l].end());
    for (int q : w.group_planes[l]) dirty[std::size_t(q)] = 1;
  }
}

/// The number of vertices of the plane meshes that lie on one of their lines (within `100 tol`)
/// without being shared.
template <class Scalar>
int count_unshared_line_points(const std::vector<PlaneMesh<Scalar>>& planes,
                               const DiscWork<Scalar>& w, Scalar tol) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  int n = 0;
  for (std::size_t a = 0; a < planes.size(); ++a) {
    const auto& m = planes[a];
    for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
      if (m.shared[std::size_t(v)] >= 0) continue;
      const Vec2 x = m.vertices.row(v).transpose();
      for (int l : w.plane_lines[a]) {
        const auto& g = w.geoms[std::size_t(l)];
        if (seg_dist2(x, m.to_plane(g.p0 + g.t0 * g.d), m.to_plane(g.p0 + g.t1 * g.d)) <=
            Scalar(1e4) * tol * tol) {
          ++n;
          break;
        }
      }
    }
  }
  return n;
}

/// Keeps the shared points held by at least two planes: fills `out.points`, `out.holders`,
/// `out.point_lines` and the points of every line of `out.lines`, and renumbers the `shared`
/// ids of the plane meshes (-1 for the others).
template <class Scalar>
void compact_shared_points(const DiscWork<Scalar>& w, Discretization<Scalar>& out) {
  const auto& gpts = w.gpts;
  std::vector<std::vector<std::pair<int, int>>> holders(gpts.size());
  for (std::size_t a = 0; a < out.planes.size(); ++a) {
    const auto& m = out.planes[a];
    for (std::size_t v = 0; v < m.shared.size(); ++v)
      if (m.shared[v] >= 0) holders[std::size_t(m.shared[v])].push_back({int(a), int(v)});
  }
  std::vector<int> remap(gpts.size(), -1);
  int nI = 0;
  for (std::size_t g = 0; g < gpts.size(); ++g) {
    std::set<int> planes;
    for (const auto& h : holders[g]) planes.insert(h.first);
    if (planes.size() >= 2) remap[g] = nI++;
  }
  out.points.resize(nI, 3);
  out.holders.assign(std::size_t(nI), {});
  for (std::size_t g = 0; g < gpts.size(); ++g)
    if (remap[g] >= 0) {
      out.points.row(remap[g]) = gpts[g].transpose();
      out.holders[std::size_t(remap[g])] = holders[g];
    }
  for (auto& m : out.planes)
    for (auto& s : m.shared)
      if (s >= 0) s = remap[std::size_t(s)];
  out.point_lines.assign(std::size_t(nI), {});
  for (std::size_t l = 0; l < out.lines.size(); ++l) {
    for (const auto& x : w.line_pts[std::size_t(w.group_of[l])]) {
      const int g = remap[std::size_t(x.second)];
      if (g < 0) continue;
      if (!out.lines[l].points.empty() && out.lines[l].points.back() == g) continue;
      out.lines[l].points.push_back(g);
      out.point_lines[std::size_t(g)].push_back(int(l));
    }
  }
}

// throws when the plane meshes together have more than `limit` vertices
template <class Scalar>
void check_vertex_limit(const std::vector<PlaneMesh<Scalar>>& planes, int limit) {
  long long n = 0;
  for (const auto& pm : planes) n += static_cast<long long>(pm.vertices.rows());
  if (n > limit)
    throw InvalidInput("loft::discretize_planes",
                       "the plane meshes have " + std::to_string(n) +
                           " vertices, more than max_vertices = " + std::to_string(limit));
}
}  // namespace detail

/// Triangulates each plane of `net` (dissertation 3.3.1, "Discretization").
///
/// The domain of every plane is its section with an enlarged bounding box of all curves. The
/// triangulation is constrained by the curve edges and by the intersection lines with the other
/// planes. Every intersection line is sampled uniformly with `params.step`, plus the points where
/// it meets curves of its two planes (curve vertices closer than `snap * step` are moved onto the
/// line) and other lines (points common to three planes); all planes through a line use these
/// same vertices. Region labels are not computed here (see `loft::flood_labels`).
///
/// \tparam Triangulator a model of the triangulator concept (planar_triangulation.hpp)
/// \param net a normalised network (`loft::normalize_curve_network`, or read by
///        `loft::read_contour`)
/// \param params sampling and size parameters (checked)
/// \param triangulate the triangulator
/// \throws loft::InvalidInput on bad parameters, a network without planes, or more vertices
///         than `params.max_vertices`
template <class Scalar, class Triangulator>
Discretization<Scalar> discretize_planes(const CurveNetwork<Scalar>& net,
                                         const DiscretizationParams<Scalar>& params,
                                         const Triangulator& triangulate) {
  params.check();
  const int np = static_cast<int>(net.planes.size());
  if (np == 0) throw InvalidInput("loft::discretize_planes", "the network has no planes");
  const auto dom = detail::discretization_domain(net, params.margin);
  const Scalar snapd = params.snap * params.step;

  Discretization<Scalar> out;
  detail::DiscWork<Scalar> w;
  detail::init_disc_planes(net, dom, out, w);
  detail::find_intersection_lines(net, dom, out, w);
  detail::sample_lines(net, out.planes, params.step, snapd, dom.tol, w);
  // triangulate the planes; the Steiner points that the triangulator put on a line become
  // points of the line, and the planes through it are triangulated again (`share_rounds` times)
  std::vector<int> dirty(static_cast<std::size_t>(np), 1);
  for (int round = 0; round <= params.share_rounds; ++round) {
    std::vector<detail::DiscLinePoints<Scalar>> added(w.geoms.size());
    bool any = false;
    for (int a = 0; a < np; ++a) {
      if (!dirty[std::size_t(a)]) continue;
      dirty[std::size_t(a)] = 0;
      report_progress(params.progress, "repair.discretize", double(a) / np);
      const bool found = detail::triangulate_disc_plane(
          net, dom, params.max_area, triangulate, a, w, out.planes[std::size_t(a)],
          round < params.share_rounds ? &added : nullptr);
      any = any || found;
      if (params.max_vertices > 0) detail::check_vertex_limit(out.planes, params.max_vertices);
    }
    if (!any) break;
    detail::add_line_steiner_points(added, dom.tol, w, dirty);
  }
  out.unshared_line_points = detail::count_unshared_line_points(out.planes, w, dom.tol);
  detail::compact_shared_points(w, out);
  report_progress(params.progress, "repair.discretize", 1.0);
  return out;
}

}  // namespace loft

#endif  // LOFT_REPAIR_DISCRETIZE_PLANES_HPP
