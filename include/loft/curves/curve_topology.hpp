/// \file
/// \brief `loft::curve_plane_topology`: components and holes of each label's region on a plane,
/// computed from its curves (no mesh).
#ifndef LOFT_CURVES_CURVE_TOPOLOGY_HPP
#define LOFT_CURVES_CURVE_TOPOLOGY_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/curves/curve_network.hpp"
#include "loft/topology/label_topology.hpp"

namespace loft {

/// The topology of every label's region on one plane, computed from its curves (no mesh).
///
/// The curve edges are split into half-edges (edge `a → b` carries `labels(e, 0)` on its left,
/// `b → a` carries `labels(e, 1)`); the boundary cycles of the faces of the planar graph are
/// traced (at each vertex, the next half-edge is the first one clockwise after the reverse of
/// the incoming one) and must keep one label on their left. A cycle of positive signed area is
/// the outer boundary of one bounded region component; a cycle of negative area is a hole,
/// assigned to the smallest positive cycle of the same label that contains it, or else to the
/// unbounded component of its label (label 0 on valid input). Coincident vertices are merged
/// and edges of zero length ignored.
///
/// The result uses the K = 2 convention of `loft::label_topology`: per label, its components
/// with `holes`, `euler = 1 − holes` and `boundary_loops = holes + 1` (the unbounded component
/// taken inside a large disk around all curves); `vertices`, `edges`, `faces` and `genus` are 0.
/// So it compares equal to `label_topology` of a fine triangulation of such a disk labelled by
/// the curves (what the tests check).
///
/// \param p a plane whose edges do not cross (a normalised network, or a repair output)
/// \param num_labels n (labels must lie in `[0, n)`)
/// \throws loft::InvalidInput naming the edge if a label is out of range, an index is out of
///         range, or a traced cycle changes label (crossing edges or inconsistent labels)
template <class Scalar>
LabelTopology curve_plane_topology(const CurvePlane<Scalar>& p, int num_labels) {
  using V2 = Eigen::Matrix<Scalar, 2, 1>;
  const std::string where = "loft::curve_plane_topology";
  if (num_labels < 1) throw InvalidInput(where, "num_labels must be >= 1");
  const Eigen::Index ne = p.edges.rows();
  if (p.labels.rows() != ne) throw InvalidInput(where, "labels and edges differ in number");
  // plane frame, right-handed with the normal
  Eigen::Matrix<Scalar, 3, 1> n = p.normal;
  if (!(n.norm() > 0)) throw InvalidInput(where, "the plane normal is zero");
  n.normalize();
  const Eigen::Matrix<Scalar, 3, 1> ax = std::abs(n(0)) < Scalar(0.9)
                                             ? Eigen::Matrix<Scalar, 3, 1>::UnitX()
                                             : Eigen::Matrix<Scalar, 3, 1>::UnitY();
  const Eigen::Matrix<Scalar, 3, 1> fu = n.cross(ax).normalized(), fv = n.cross(fu);
  // merged vertices in 2D
  std::map<std::array<Scalar, 3>, int> ids;
  std::vector<int> vid(static_cast<std::size_t>(p.vertices.rows()));
  std::vector<V2> pts;
  for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
    const std::array<Scalar, 3> key{p.vertices(i, 0), p.vertices(i, 1), p.vertices(i, 2)};
    auto it = ids.find(key);
    if (it == ids.end()) {
      it = ids.emplace(key, int(pts.size())).first;
      const Eigen::Matrix<Scalar, 3, 1> x = p.vertices.row(i).transpose();
      pts.push_back(V2(x.dot(fu), x.dot(fv)));
    }
    vid[static_cast<std::size_t>(i)] = it->second;
  }
  // half-edges: 2e = a -> b (left label labels(e,0)), 2e+1 = b -> a (left label labels(e,1))
  std::vector<int> from(static_cast<std::size_t>(2 * ne)), to(from.size()), left(from.size());
  for (Eigen::Index e = 0; e < ne; ++e) {
    for (int s = 0; s < 2; ++s) {
      if (p.edges(e, s) < 0 || p.edges(e, s) >= p.vertices.rows())
        throw InvalidInput(where, "edge " + std::to_string(e) + " refers to a vertex out of range");
      if (p.labels(e, s) < 0 || p.labels(e, s) >= num_labels)
        throw InvalidInput(where, "edge " + std::to_string(e) + " has label " +
                                      std::to_string(p.labels(e, s)) + " outside [0, " +
                                      std::to_string(num_labels) + ")");
    }
    const int a = vid[static_cast<std::size_t>(p.edges(e, 0))],
              b = vid[static_cast<std::size_t>(p.edges(e, 1))];
    if (a == b) {  // zero length: no part of any boundary; both half-edges stay unused
      from[std::size_t(2 * e)] = to[std::size_t(2 * e)] = -1;
      from[std::size_t(2 * e + 1)] = to[std::size_t(2 * e + 1)] = -1;
      continue;
    }
    from[std::size_t(2 * e)] = a;
    to[std::size_t(2 * e)] = b;
    left[std::size_t(2 * e)] = p.labels(e, 0);
    from[std::size_t(2 * e + 1)] = b;
    to[std::size_t(2 * e + 1)] = a;
    left[std::size_t(2 * e + 1)] = p.labels(e, 1);
  }
  // outgoing half-edges around each vertex, by angle
  std::vector<std::vector<std::pair<Scalar, int>>> around(pts.size());
  for (std::size_t h = 0; h < from.size(); ++h) {
    if (from[h] < 0) continue;
    const V2 d = pts[std::size_t(to[h])] - pts[std::size_t(from[h])];
    around[std::size_t(from[h])].push_back({std::atan2(d(1), d(0)), int(h)});
  }
  std::vector<int> pos(from.size());
  for (auto& list : around) {
    std::sort(list.begin(), list.end());
    for (std::size_t k = 0; k < list.size(); ++k) pos[std::size_t(list[k].second)] = int(k);
  }
  auto next = [&](int h) {
    const int twin = h ^ 1;
    const auto& list = around[std::size_t(to[std::size_t(h)])];
    const int k = pos[std::size_t(twin)];
    return list[std::size_t((k + int(list.size()) - 1) % int(list.size()))].second;
  };
  // cycles
  struct Cycle {
    int label;
    Scalar area;
    std::vector<int> verts;
  };
  std::vector<Cycle> cycles;
  std::vector<char> used(from.size(), 0);
  for (std::size_t h0 = 0; h0 < from.size(); ++h0) {
    if (used[h0] || from[h0] < 0) continue;
    Cycle c;
    c.label = left[h0];
    c.area = 0;
    int h = int(h0);
    while (!used[std::size_t(h)]) {
      used[std::size_t(h)] = 1;
      if (left[std::size_t(h)] != c.label)
        throw InvalidInput(where, "the boundary cycle through edge " + std::to_string(h0 / 2) +
                                      " changes label from " + std::to_string(c.label) + " to " +
                                      std::to_string(left[std::size_t(h)]) +
                                      " (crossing edges or inconsistent labels)");
      const V2& x0 = pts[std::size_t(from[std::size_t(h)])];
      const V2& x1 = pts[std::size_t(to[std::size_t(h)])];
      c.area += (x0(0) * x1(1) - x1(0) * x0(1)) / 2;
      c.verts.push_back(from[std::size_t(h)]);
      h = next(h);
    }
    if (h != int(h0))
      throw InvalidInput(where, "the boundary cycle through edge " + std::to_string(h0 / 2) +
                                    " does not close (crossing edges)");
    cycles.push_back(std::move(c));
  }
  auto inside = [&](const V2& q, const Cycle& c) {  // crossing-number test
    bool in = false;
    const std::size_t m = c.verts.size();
    for (std::size_t i = 0; i < m; ++i) {
      const V2& a = pts[std::size_t(c.verts[i])];
      const V2& b = pts[std::size_t(c.verts[(i + 1) % m])];
      if ((a(1) > q(1)) != (b(1) > q(1))) {
        const Scalar x = a(0) + (q(1) - a(1)) / (b(1) - a(1)) * (b(0) - a(0));
        if (x > q(0)) in = !in;
      }
    }
    return in;
  };
  // components: one per positive cycle, plus an unbounded one per label with unassigned holes
  std::vector<int> holes(cycles.size(), 0);
  std::vector<int> unbounded(static_cast<std::size_t>(num_labels), 0);
  for (std::size_t c = 0; c < cycles.size(); ++c) {
    if (cycles[c].area > 0) continue;
    const auto& cv = cycles[c].verts;
    const V2 q = (pts[std::size_t(cv[0])] + pts[std::size_t(cv[1 % cv.size()])]) / 2;
    int owner = -1;
    for (std::size_t o = 0; o < cycles.size(); ++o)
      if (cycles[o].area > 0 && cycles[o].label == cycles[c].label &&
          (owner < 0 || cycles[o].area < cycles[std::size_t(owner)].area) && inside(q, cycles[o]))
        owner = int(o);
    if (owner >= 0)
      ++holes[std::size_t(owner)];
    else
      ++unbounded[std::size_t(cycles[c].label)];
  }
  LabelTopology t;
  t.labels.resize(static_cast<std::size_t>(num_labels));
  auto add = [&](int label, int h) {
    TopologyComponent k;
    k.holes = h;
    k.euler = 1 - h;
    k.boundary_loops = h + 1;
    t.labels[std::size_t(label)].push_back(k);
  };
  for (std::size_t c = 0; c < cycles.size(); ++c)
    if (cycles[c].area > 0) add(cycles[c].label, holes[c]);
  for (int l = 0; l < num_labels; ++l)
    if (unbounded[std::size_t(l)] > 0) add(l, unbounded[std::size_t(l)]);
  for (auto& v : t.labels) std::sort(v.begin(), v.end());
  return t;
}

}  // namespace loft

#endif  // LOFT_CURVES_CURVE_TOPOLOGY_HPP
