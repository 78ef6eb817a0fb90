/// \file
/// \brief Output curves that agree exactly along the intersection lines: the repaired vector
/// functions made equal on every shared vertex, and each crossing of a curve with a line
/// computed once and written with the same coordinates in every plane through that line
/// (`loft::agree_on_shared_vertices`, `loft::extract_agreeing_curves`, issue 14).
#ifndef LOFT_REPAIR_LINE_AGREEMENT_HPP
#define LOFT_REPAIR_LINE_AGREEMENT_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/simplicial_complex.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/interface/taubin_fair.hpp"
#include "loft/repair/discretize_planes.hpp"

namespace loft {

/// Where the curves of the planes cross the intersection lines: one point per line edge
/// (two consecutive shared vertices of a line) whose two ends carry different labels, the same
/// for every plane through the line.
template <class Scalar = double>
struct LineCrossingPoints {
  /// Key `(g1, g2)`, `g1 < g2` shared vertices consecutive on a line: the crossing point in
  /// space, on the segment between them (at least `min_fraction` of its length from either end).
  std::map<std::pair<int, int>, Eigen::Matrix<Scalar, 3, 1>> points;
  /// Line edges whose ends are inconsistent (the planes disagree on a label there); they get no
  /// common point (each plane keeps its own, so the curves may disagree there).
  int skipped = 0;
  /// Per plane and mesh vertex, `line_steiner_points`: for an unshared vertex on a line, the
  /// line edge `(g1, g2)` it splits; `(-1, -1)` otherwise.
  std::vector<std::vector<std::pair<int, int>>> steiner;
};

/// The vertices that the triangulator put on an intersection line and the discretisation could
/// not share with the other planes (`Discretization::unshared_line_points`): per plane and mesh
/// vertex, the two consecutive shared vertices `(g1, g2)`, `g1 < g2`, of the line between which
/// it lies; `(-1, -1)` for every other vertex. A vertex is on a line if it is within `1e-7` of the
/// plane's domain diagonal from it (the discretisation's own test).
template <class Scalar>
std::vector<std::vector<std::pair<int, int>>> line_steiner_points(
    const Discretization<Scalar>& disc) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  std::vector<std::vector<std::pair<int, int>>> out(disc.planes.size());
  for (std::size_t p = 0; p < disc.planes.size(); ++p) {
    const auto& pm = disc.planes[p];
    out[p].assign(std::size_t(pm.vertices.rows()), {-1, -1});
    if (pm.vertices.rows() == 0) continue;
    const auto P = pm.positions();
    const Scalar tol = Scalar(1e-7) * (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
    for (const auto& line : disc.lines) {
      if ((line.plane_a != int(p) && line.plane_b != int(p)) || line.points.size() < 2) continue;
      const Vec3 x0 = disc.points.row(line.points.front()).transpose();
      Vec3 d = disc.points.row(line.points.back()).transpose() - x0;
      if (!(d.norm() > 0)) continue;
      d.normalize();
      std::vector<Scalar> t(line.points.size());
      for (std::size_t k = 0; k < t.size(); ++k)
        t[k] = d.dot(disc.points.row(line.points[k]).transpose() - x0);
      for (Eigen::Index v = 0; v < pm.vertices.rows(); ++v) {
        if (pm.shared[std::size_t(v)] >= 0 || out[p][std::size_t(v)].first >= 0) continue;
        const Vec3 r = P.row(v).transpose() - x0;
        const Scalar tv = d.dot(r);
        if ((r - tv * d).norm() > tol || !(tv > t.front()) || !(tv < t.back())) continue;
        const std::size_t k =
            std::size_t(std::upper_bound(t.begin(), t.end(), tv) - t.begin());  // t[k-1] <= tv
        if (k == 0 || k >= t.size()) continue;
        const int g1 = line.points[k - 1], g2 = line.points[k];
        out[p][std::size_t(v)] = {std::min(g1, g2), std::max(g1, g2)};
      }
    }
  }
  return out;
}

/// Gives every vertex on the boundary of a plane's domain its input label, so that the output
/// curves are closed: where the repair's change lets another label reach the domain boundary,
/// its PL interface would end there as an open curve (which the `.contour` reader,
/// `normalize_curve_network` and `curve_plane_topology` reject); with the input label on the
/// boundary the curve closes just inside it. A boundary vertex whose label is not the input's
/// gets that label's value raised to `margin` above the largest other value. A shared vertex is
/// changed only if all its planes have the same input label there (then on each of them, so they
/// stay consistent).
///
/// \param disc the discretisation
/// \param F0 per plane, the input functions (`#V × n`, `−∞` for absent labels)
/// \param F per plane, the repaired functions, changed in place
/// \param margin > 0, in the units of the functions
/// \return the number of (plane, vertex) values raised
template <class Scalar, class Matrix>
int keep_boundary_labels(const Discretization<Scalar>& disc, const std::vector<Matrix>& F0,
                         std::vector<Matrix>& F, Scalar margin) {
  auto argmax = [](const Matrix& M, Eigen::Index v) {
    int best = 0;
    for (Eigen::Index i = 1; i < M.cols(); ++i)
      if (M(v, i) > M(v, best)) best = int(i);
    return best;
  };
  int raised = 0;
  for (std::size_t p = 0; p < disc.planes.size(); ++p) {
    const auto& pm = disc.planes[p];
    // boundary edges: edges of exactly one triangle
    std::vector<std::pair<int, int>> edges;
    edges.reserve(std::size_t(3 * pm.triangles.rows()));
    for (Eigen::Index t = 0; t < pm.triangles.rows(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = pm.triangles(t, k), b = pm.triangles(t, (k + 1) % 3);
        edges.push_back({std::min(a, b), std::max(a, b)});
      }
    std::sort(edges.begin(), edges.end());
    std::vector<char> boundary(std::size_t(pm.vertices.rows()), 0);
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      if (j - i == 1)
        boundary[std::size_t(edges[i].first)] = boundary[std::size_t(edges[i].second)] = 1;
      i = j;
    }
    for (Eigen::Index v = 0; v < pm.vertices.rows(); ++v) {
      if (!boundary[std::size_t(v)]) continue;
      const int l0 = argmax(F0[p], v);
      const int g = pm.shared[std::size_t(v)];
      if (g >= 0) {
        bool same = true;
        for (const auto& h : disc.holders[std::size_t(g)])
          same = same && argmax(F0[std::size_t(h.first)], h.second) == l0;
        if (!same) continue;
      }
      auto& Fp = F[p];
      Scalar other = -std::numeric_limits<Scalar>::infinity();
      for (Eigen::Index i = 0; i < Fp.cols(); ++i)
        if (i != l0) other = std::max(other, Fp(v, i));
      if (Fp(v, l0) > other) continue;
      Fp(v, l0) = other + margin;
      ++raised;
    }
  }
  return raised;
}

/// Makes the per-plane vector functions equal on every shared vertex whose planes agree on its
/// label (what the repair guarantees when `inconsistent_after == 0`), so that the curves of all
/// planes through a line cross it at the same points.
///
/// At a shared vertex with holders `(p, v)` the labels present on every holder get the mean of
/// the holders' values (the common label keeps the largest mean: a label that is largest on
/// every plane is largest in the sum). A label present on some holders only is moved by the same
/// amount as the largest value of its plane and kept strictly below it, so no vertex label
/// changes. Inconsistent shared vertices are left as they are. Then every unshared vertex that
/// the triangulator put on a line (`line_steiner_points`) between consistent shared vertices
/// `g1`, `g2` gets the linear interpolation of its plane's values at them, with the labels other
/// than those of `g1` and `g2` kept strictly below, so that along the line each plane's function
/// is the same linear interpolation as in the planes without that vertex.
///
/// \param disc the discretisation (`holders`)
/// \param F per plane, `#V × n` functions (`−∞` for labels absent on the plane), changed in place
/// \param steiner `line_steiner_points(disc)` if already computed (else computed here)
/// \return the number of shared vertices left as they are (inconsistent)
template <class Scalar, class Matrix>
int agree_on_shared_vertices(
    const Discretization<Scalar>& disc, std::vector<Matrix>& F,
    const std::vector<std::vector<std::pair<int, int>>>* steiner = nullptr) {
  int left = 0;
  std::vector<Scalar> mean;
  std::vector<int> count;
  for (const auto& hs : disc.holders) {
    if (hs.empty()) continue;
    const Eigen::Index n = F[std::size_t(hs.front().first)].cols();
    auto label = [&](const std::pair<int, int>& h) {
      const auto& Fp = F[std::size_t(h.first)];
      int best = 0;
      for (Eigen::Index i = 1; i < n; ++i)
        if (Fp(h.second, i) > Fp(h.second, best)) best = int(i);
      return best;
    };
    const int l0 = label(hs.front());
    bool same = true;
    for (const auto& h : hs) same = same && label(h) == l0;
    if (!same) {
      ++left;
      continue;
    }
    mean.assign(std::size_t(n), Scalar(0));
    count.assign(std::size_t(n), 0);
    for (const auto& h : hs)
      for (Eigen::Index i = 0; i < n; ++i) {
        const Scalar x = F[std::size_t(h.first)](h.second, i);
        if (std::isfinite(double(x))) {
          mean[std::size_t(i)] += x;
          ++count[std::size_t(i)];
        }
      }
    const int nh = int(hs.size());
    for (Eigen::Index i = 0; i < n; ++i)
      mean[std::size_t(i)] = count[std::size_t(i)] == nh ? mean[std::size_t(i)] / Scalar(nh)
                                                         : -std::numeric_limits<Scalar>::infinity();
    Scalar cmax = -std::numeric_limits<Scalar>::infinity();
    for (Eigen::Index i = 0; i < n; ++i) cmax = std::max(cmax, mean[std::size_t(i)]);
    const Scalar below = cmax - Scalar(1e-12) * (Scalar(1) + std::abs(cmax));
    for (const auto& h : hs) {
      auto& Fp = F[std::size_t(h.first)];
      const Scalar pmax = Fp(h.second, l0);
      for (Eigen::Index i = 0; i < n; ++i) {
        Scalar& x = Fp(h.second, i);
        if (!std::isfinite(double(x))) continue;
        if (count[std::size_t(i)] == nh)
          x = mean[std::size_t(i)];
        else
          x = std::min(x - pmax + cmax, below);
      }
    }
  }
  // unshared vertices on lines: the linear interpolation between the shared vertices around them
  std::vector<std::vector<std::pair<int, int>>> own;
  if (!steiner) {
    own = line_steiner_points(disc);
    steiner = &own;
  }
  auto label_at = [&](const Matrix& Fp, Eigen::Index v) {
    int best = 0;
    for (Eigen::Index i = 1; i < Fp.cols(); ++i)
      if (Fp(v, i) > Fp(v, best)) best = int(i);
    return best;
  };
  for (std::size_t p = 0; p < steiner->size(); ++p) {
    const auto& pm = disc.planes[p];
    auto& Fp = F[p];
    for (Eigen::Index v = 0; v < pm.vertices.rows(); ++v) {
      const auto seg = (*steiner)[p][std::size_t(v)];
      if (seg.first < 0) continue;
      int v1 = -1, v2 = -1;
      bool consistent = true;
      for (int end = 0; end < 2; ++end) {
        const auto& hs = disc.holders[std::size_t(end == 0 ? seg.first : seg.second)];
        int mine = -1, l0 = -1;
        for (const auto& h : hs) {
          const int l = label_at(F[std::size_t(h.first)], h.second);
          if (l0 < 0) l0 = l;
          consistent = consistent && l == l0;
          if (h.first == int(p)) mine = h.second;
        }
        (end == 0 ? v1 : v2) = mine;
      }
      if (!consistent || v1 < 0 || v2 < 0) continue;
      const Eigen::Matrix<Scalar, 2, 1> a = pm.vertices.row(v1).transpose(),
                                        b = pm.vertices.row(v2).transpose(),
                                        x = pm.vertices.row(v).transpose();
      const Scalar len = (b - a).norm();
      if (!(len > 0)) continue;
      const Scalar t = std::clamp((x - a).norm() / len, Scalar(0), Scalar(1));
      const int i = label_at(Fp, v1), j = label_at(Fp, v2);
      for (Eigen::Index k = 0; k < Fp.cols(); ++k)
        if (std::isfinite(double(Fp(v, k)))) Fp(v, k) = (Scalar(1) - t) * Fp(v1, k) + t * Fp(v2, k);
      const Scalar top = std::max(Fp(v, i), Fp(v, j));
      const Scalar below = top - Scalar(1e-12) * (Scalar(1) + std::abs(top));
      for (Eigen::Index k = 0; k < Fp.cols(); ++k)
        if (k != i && k != j && std::isfinite(double(Fp(v, k))))
          Fp(v, k) = std::min(Fp(v, k), below);
    }
  }
  return left;
}

/// The common crossing points of the curves with the lines, from functions made equal on the
/// shared vertices (`agree_on_shared_vertices`): on each line edge `(g1, g2)` whose ends carry
/// labels `i ≠ j`, the zero of the linear interpolation of `F_i − F_j`, with the values of the
/// planes holding both ends averaged (they are equal after `agree_on_shared_vertices`, except for
/// labels absent on a third plane through one end), clamped to `[min_fraction, 1 − min_fraction]`
/// of the segment so that a crossing never sits on a shared vertex (which other planes hold too).
///
/// \param disc the discretisation (`lines`, `holders`, `points`)
/// \param F per plane, the functions (`#V × n`)
/// \param min_fraction smallest distance of a crossing from either end, relative to the segment
/// \param steiner `line_steiner_points(disc)` if already computed (else computed here); stored
///        in the result
template <class Scalar, class Matrix>
LineCrossingPoints<Scalar> line_crossing_points(
    const Discretization<Scalar>& disc, const std::vector<Matrix>& F,
    Scalar min_fraction = Scalar(1e-5),
    const std::vector<std::vector<std::pair<int, int>>>* steiner = nullptr) {
  LineCrossingPoints<Scalar> out;
  auto label = [&](int plane, int v) {
    const auto& Fp = F[std::size_t(plane)];
    int best = 0;
    for (Eigen::Index i = 1; i < Fp.cols(); ++i)
      if (Fp(v, i) > Fp(v, best)) best = int(i);
    return best;
  };
  for (const auto& line : disc.lines)
    for (std::size_t k = 0; k + 1 < line.points.size(); ++k) {
      const int g1 = std::min(line.points[k], line.points[k + 1]);
      const int g2 = std::max(line.points[k], line.points[k + 1]);
      if (g1 == g2 || out.points.count({g1, g2})) continue;
      // the planes holding both ends, with their vertices
      std::vector<std::pair<int, int>> v1, v2;  // (plane vertex at g1, at g2)
      for (const auto& h1 : disc.holders[std::size_t(g1)])
        for (const auto& h2 : disc.holders[std::size_t(g2)])
          if (h1.first == h2.first) {
            v1.push_back(h1);
            v2.push_back(h2);
          }
      if (v1.size() < 2) continue;
      const int i = label(v1[0].first, v1[0].second), j = label(v2[0].first, v2[0].second);
      bool same = true;
      for (std::size_t h = 0; h < v1.size(); ++h)
        same =
            same && label(v1[h].first, v1[h].second) == i && label(v2[h].first, v2[h].second) == j;
      if (!same) {
        ++out.skipped;
        continue;
      }
      if (i == j) continue;
      Scalar d1 = 0, d2 = 0;
      for (std::size_t h = 0; h < v1.size(); ++h) {
        const auto& Fp = F[std::size_t(v1[h].first)];
        d1 += Fp(v1[h].second, i) - Fp(v1[h].second, j);
        d2 += Fp(v2[h].second, i) - Fp(v2[h].second, j);
      }
      Scalar t = Scalar(0.5);
      if (d1 - d2 > Scalar(0) && std::isfinite(double(d1 - d2))) t = d1 / (d1 - d2);
      t = std::clamp(t, min_fraction, Scalar(1) - min_fraction);
      const Eigen::Matrix<Scalar, 3, 1> a = disc.points.row(g1).transpose();
      const Eigen::Matrix<Scalar, 3, 1> b = disc.points.row(g2).transpose();
      out.points[{g1, g2}] = (Scalar(1) - t) * a + t * b;
    }
  out.steiner = steiner ? *steiner : line_steiner_points(disc);
  return out;
}

/// The faired PL interface of one plane's function (as `CurveNetworkRepair::extract_curves`),
/// with its crossings of the intersection lines at the common points of `crossings` (the same
/// coordinates in every plane through the line) and no other curve point on a line: a point
/// that the interface or the fairing puts on a shared vertex or a line edge from off the line
/// (a curve touching the line) is moved `min_fraction` of the way towards the centre of its
/// primal edge or triangle.
///
/// This overload takes the complex of the plane mesh built once by the caller (e.g.
/// `CurveNetworkRepair::plane_complex`); the one without it builds it on every call.
///
/// \param disc the discretisation
/// \param plane the plane
/// \param cx `SimplicialComplex(disc.planes[plane])`
/// \param F its function (`#V × n`, `−∞` for absent labels), e.g. after
///        `agree_on_shared_vertices`
/// \param crossings `line_crossing_points` of the same functions
/// \param fairing_iterations Taubin fairing steps, >= 0
/// \param min_fraction as in `line_crossing_points`
/// \return the curves in space (`labels(e, 0)` on the left seen from `+normal`); coincident
///         points are not merged here (`CurveNetworkRepair::collapse_coincident`)
/// \throws loft::InvalidInput if `cx` is not the complex of the plane mesh
template <class Scalar, class Matrix>
CurvePlane<Scalar> extract_agreeing_curves(const Discretization<Scalar>& disc, int plane,
                                           const SimplicialComplex& cx, const Matrix& F,
                                           const LineCrossingPoints<Scalar>& crossings,
                                           int fairing_iterations,
                                           Scalar min_fraction = Scalar(1e-5)) {
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const auto& pm = disc.planes[std::size_t(plane)];
  Matrix Ff = F;
  Scalar lo = 0;
  for (Eigen::Index i = 0; i < Ff.size(); ++i)
    if (std::isfinite(double(Ff.data()[i]))) lo = std::min(lo, -std::abs(Ff.data()[i]));
  for (Eigen::Index i = 0; i < Ff.size(); ++i)
    if (!std::isfinite(double(Ff.data()[i]))) Ff.data()[i] = 10 * lo - 1;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> c =
      Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(Ff.cols());
  auto iface = pl_interface(pm, cx, Ff, c);
  const Eigen::Index nq = iface.vertices.rows();
  // the common crossing of each point on a line edge
  std::vector<const Vec3*> common(std::size_t(nq), nullptr);
  auto shared = [&](int v) { return pm.shared[std::size_t(v)]; };
  const std::pair<int, int> none(-1, -1);
  auto steiner = [&](int v) {
    const auto& st = crossings.steiner;
    return std::size_t(plane) < st.size() && std::size_t(v) < st[std::size_t(plane)].size()
               ? st[std::size_t(plane)][std::size_t(v)]
               : none;
  };
  // the line edge (g1, g2) that holds the mesh edge (a, b), through unshared line vertices
  auto line_edge = [&](int a, int b) {
    const int ga = shared(a), gb = shared(b);
    if (ga >= 0 && gb >= 0) return std::make_pair(std::min(ga, gb), std::max(ga, gb));
    const auto sa = steiner(a), sb = steiner(b);
    if (ga >= 0 && sb.first >= 0) return ga == sb.first || ga == sb.second ? sb : none;
    if (gb >= 0 && sa.first >= 0) return gb == sa.first || gb == sa.second ? sa : none;
    if (sa.first >= 0 && sa == sb) return sa;
    return none;
  };
  for (Eigen::Index q = 0; q < nq; ++q) {
    const auto& pr = iface.primal[std::size_t(q)];
    if (pr.dimension != 1) continue;
    const auto key = line_edge(pr.vertices[0], pr.vertices[1]);
    if (key.first < 0) continue;
    auto it = crossings.points.find(key);
    if (it == crossings.points.end()) continue;
    common[std::size_t(q)] = &it->second;
    iface.vertices.row(q) = pm.to_plane(it->second).transpose();
  }
  if (fairing_iterations > 0 && nq > 0) {
    FairingParams fo;
    fo.iterations = fairing_iterations;
    taubin_fair(pm, iface, fo);
  }
  // whether two shared vertices lie on one line
  auto same_line = [&](int ga, int gb) {
    for (int l : disc.point_lines[std::size_t(ga)])
      for (int m : disc.point_lines[std::size_t(gb)])
        if (l == m) return true;
    return false;
  };
  for (Eigen::Index q = 0; q < nq; ++q) {
    if (common[std::size_t(q)]) continue;
    const auto& pr = iface.primal[std::size_t(q)];
    const int m = pr.dimension + 1;
    if (m < 2 || m > 3) continue;
    Vec2 P[3];
    for (int k = 0; k < m; ++k) P[k] = pm.vertices.row(pr.vertices[std::size_t(k)]).transpose();
    const Vec2 x = iface.vertices.row(q).transpose();
    Scalar w[3] = {0, 0, 0};
    if (m == 2) {
      const Vec2 ab = P[1] - P[0];
      const Scalar l2 = ab.squaredNorm();
      w[1] = l2 > 0 ? std::clamp((x - P[0]).dot(ab) / l2, Scalar(0), Scalar(1)) : Scalar(0);
      w[0] = 1 - w[1];
    } else {
      const Vec2 e1 = P[1] - P[0], e2 = P[2] - P[0], r = x - P[0];
      const Scalar den = e1.x() * e2.y() - e1.y() * e2.x();
      if (den == 0) continue;
      w[1] = (r.x() * e2.y() - r.y() * e2.x()) / den;
      w[2] = (e1.x() * r.y() - e1.y() * r.x()) / den;
      w[0] = 1 - w[1] - w[2];
    }
    // the vertices carrying the point; on a line if they are on one line (shared, or unshared
    // points of a line)
    int sup[3], ns = 0;
    for (int k = 0; k < m; ++k)
      if (w[k] > min_fraction / 10) sup[ns++] = pr.vertices[std::size_t(k)];
    bool on_line = ns >= 1 && ns <= 2;
    for (int k = 0; k < ns; ++k)
      on_line = on_line && (shared(sup[k]) >= 0 || steiner(sup[k]).first >= 0);
    if (on_line && ns == 2)
      on_line = shared(sup[0]) >= 0 && shared(sup[1]) >= 0
                    ? same_line(shared(sup[0]), shared(sup[1]))
                    : line_edge(sup[0], sup[1]).first >= 0;
    if (!on_line) continue;
    Vec2 centre = Vec2::Zero();
    for (int k = 0; k < m; ++k) centre += P[k];
    centre /= Scalar(m);
    iface.vertices.row(q) = (x + min_fraction * (centre - x)).transpose();
  }
  CurvePlane<Scalar> out;
  out.normal = pm.normal;
  out.vertices.resize(nq, 3);
  for (Eigen::Index q = 0; q < nq; ++q) {
    if (common[std::size_t(q)]) {
      out.vertices.row(q) = common[std::size_t(q)]->transpose();
      continue;
    }
    const Vec3 x = pm.origin + iface.vertices(q, 0) * pm.axis_u + iface.vertices(q, 1) * pm.axis_v;
    out.vertices.row(q) = x.transpose();
  }
  out.edges = iface.cells;
  out.labels = iface.cell_labels;
  out.offset = pm.normal.dot(pm.origin);
  return out;
}

/// The faired PL interface of one plane's function, as the overload above, with the complex of
/// the plane mesh built here.
template <class Scalar, class Matrix>
CurvePlane<Scalar> extract_agreeing_curves(const Discretization<Scalar>& disc, int plane,
                                           const Matrix& F,
                                           const LineCrossingPoints<Scalar>& crossings,
                                           int fairing_iterations,
                                           Scalar min_fraction = Scalar(1e-5)) {
  return extract_agreeing_curves(disc, plane, SimplicialComplex(disc.planes.at(std::size_t(plane))),
                                 F, crossings, fairing_iterations, min_fraction);
}

}  // namespace loft

#endif  // LOFT_REPAIR_LINE_AGREEMENT_HPP
