/// \file
/// \brief `loft::CurveNetwork`: labelled curve networks on planes (the input of the repair, ch. 3,
/// and of the reconstruction from cross-sections, ch. 2.4) and their validation.
#ifndef LOFT_CURVES_CURVE_NETWORK_HPP
#define LOFT_CURVES_CURVE_NETWORK_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"

namespace loft {

/// One cross-section plane with its curve network.
///
/// The plane is `{x : normal · x = offset}` with a unit `normal`. Each curve edge `a → b` has two
/// labels: `labels(e, 0)` lies on the LEFT of the edge, i.e. on the side of
/// `normal × (x_b − x_a)`, and `labels(e, 1)` on the right. Label 0 is the background.
template <class Scalar = double>
struct CurvePlane {
  Eigen::Matrix<Scalar, 3, 1> normal = Eigen::Matrix<Scalar, 3, 1>::UnitZ();  ///< unit normal
  Scalar offset = 0;                                  ///< plane offset, `normal · x = offset`
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> vertices;  ///< `#V × 3` curve vertices on the plane
  Eigen::Matrix<int, Eigen::Dynamic, 2> edges;        ///< `#E × 2` 0-based vertex indices
  Eigen::Matrix<int, Eigen::Dynamic, 2> labels;       ///< `#E × 2` (left, right) labels
};

/// A set of planes with labelled curve networks (the input and output of the repair).
template <class Scalar = double>
struct CurveNetwork {
  std::vector<CurvePlane<Scalar>> planes;  ///< the planes, in file order

  /// `max label + 1` over all planes (0 when there are no edges).
  int num_labels() const {
    int n = 0;
    for (const auto& p : planes)
      if (p.labels.size() > 0) n = std::max(n, p.labels.maxCoeff() + 1);
    return n;
  }
};

namespace detail {
/// Signed area of each label's region on a plane, from the curve edges (shoelace formula in a
/// plane frame). Entry `l` is the area enclosed by label `l` with the stored orientation.
template <class Scalar>
std::vector<Scalar> label_signed_areas(const CurvePlane<Scalar>& p, int num_labels) {
  std::vector<Scalar> area(static_cast<std::size_t>(std::max(num_labels, 1)), Scalar(0));
  const Eigen::Matrix<Scalar, 3, 1> n = p.normal;
  for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
    const Eigen::Matrix<Scalar, 3, 1> a = p.vertices.row(p.edges(e, 0)).transpose();
    const Eigen::Matrix<Scalar, 3, 1> b = p.vertices.row(p.edges(e, 1)).transpose();
    const Scalar c = n.dot(a.cross(b)) / 2;  // twice-area contribution in the plane frame
    area[static_cast<std::size_t>(p.labels(e, 0))] += c;
    area[static_cast<std::size_t>(p.labels(e, 1))] -= c;
  }
  return area;
}
}  // namespace detail

/// Checks a curve network and normalises it in place: normals made unit, offsets recomputed
/// from the vertex centroid, and on each plane whose loops run clockwise around the bounded
/// labels (seen from `+normal`), the two labels of every edge swapped so that the bounded
/// labels have positive area.
///
/// \param net the network to check and normalise
/// \param where prefix for error messages (e.g. the file name)
/// \param plane_tolerance largest distance of a vertex from its plane, relative to the bounding
///        box diagonal of all vertices
/// \return for each plane, whether its labels were swapped
/// \throws loft::InvalidInput naming the plane and record on: a zero or non-finite normal,
///         non-finite coordinates, a vertex off its plane, an edge index out of range, a
///         degenerate edge, a negative label, equal labels on both sides, a plane without
///         curves, an open curve (a vertex of odd degree), a vertex whose edges do not agree on
///         the labels around it, bounded labels with both orientations, and duplicate planes.
template <class Scalar>
std::vector<bool> normalize_curve_network(CurveNetwork<Scalar>& net, const std::string& where,
                                          Scalar plane_tolerance = Scalar(1e-4)) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  auto plane_name = [&](std::size_t k) { return where + ": plane " + std::to_string(k); };
  if (net.planes.empty()) throw InvalidInput(where, "the network has no planes");
  // global bounding box for tolerances
  Vec3 lo = Vec3::Constant(std::numeric_limits<Scalar>::max()), hi = -lo;
  for (std::size_t k = 0; k < net.planes.size(); ++k) {
    const auto& p = net.planes[k];
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      for (int d = 0; d < 3; ++d)
        if (!std::isfinite(static_cast<double>(p.vertices(i, d))))
          throw InvalidInput(plane_name(k),
                             "vertex " + std::to_string(i) + " has a non-finite coordinate");
      lo = lo.cwiseMin(p.vertices.row(i).transpose());
      hi = hi.cwiseMax(p.vertices.row(i).transpose());
    }
  }
  const Scalar diag = (hi - lo).norm();
  const int nl = net.num_labels();
  std::vector<bool> flipped(net.planes.size(), false);
  for (std::size_t k = 0; k < net.planes.size(); ++k) {
    auto& p = net.planes[k];
    const std::string pn = plane_name(k);
    if (!p.normal.allFinite() || p.normal.norm() == Scalar(0))
      throw InvalidInput(pn, "the plane normal is zero or not finite");
    p.normal.normalize();
    if (p.edges.rows() == 0 || p.vertices.rows() == 0)
      throw InvalidInput(pn, "the plane has no curves");
    if (p.labels.rows() != p.edges.rows())
      throw InvalidInput(pn, "the number of label pairs differs from the number of edges");
    Vec3 centroid = Vec3::Zero();
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) centroid += p.vertices.row(i).transpose();
    centroid /= static_cast<Scalar>(p.vertices.rows());
    p.offset = p.normal.dot(centroid);
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      const Scalar dist = std::abs(p.normal.dot(p.vertices.row(i).transpose()) - p.offset);
      if (dist > plane_tolerance * std::max(diag, Scalar(1e-30)))
        throw InvalidInput(pn, "vertex " + std::to_string(i) + " lies " + std::to_string(dist) +
                                   " away from the plane");
    }
    std::vector<int> degree(static_cast<std::size_t>(p.vertices.rows()), 0);
    for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
      const std::string en = "edge " + std::to_string(e);
      for (int s = 0; s < 2; ++s) {
        if (p.edges(e, s) < 0 || p.edges(e, s) >= p.vertices.rows())
          throw InvalidInput(pn, en + " refers to vertex " + std::to_string(p.edges(e, s)) +
                                     " outside [0, " + std::to_string(p.vertices.rows()) + ")");
        if (p.labels(e, s) < 0) throw InvalidInput(pn, en + " has a negative label");
      }
      if (p.edges(e, 0) == p.edges(e, 1) ||
          (p.vertices.row(p.edges(e, 0)) - p.vertices.row(p.edges(e, 1))).norm() == Scalar(0))
        throw InvalidInput(pn, en + " is degenerate (both ends at the same point)");
      if (p.labels(e, 0) == p.labels(e, 1))
        throw InvalidInput(
            pn, en + " has the same label " + std::to_string(p.labels(e, 0)) + " on both sides");
      ++degree[static_cast<std::size_t>(p.edges(e, 0))];
      ++degree[static_cast<std::size_t>(p.edges(e, 1))];
    }
    for (std::size_t i = 0; i < degree.size(); ++i)
      if (degree[i] == 1)
        throw InvalidInput(
            pn, "vertex " + std::to_string(i) + " ends an open curve (it has a single edge)");
    // around each vertex, the sector between two consecutive edges has one label
    {
      const Vec3 ax = std::abs(p.normal(0)) < Scalar(0.9) ? Vec3::UnitX() : Vec3::UnitY();
      const Vec3 fu = p.normal.cross(ax).normalized();
      const Vec3 fv = p.normal.cross(fu);
      struct Dir {
        Scalar angle;
        int ccw, cw;
        Eigen::Index edge;
      };
      std::vector<std::vector<Dir>> around(static_cast<std::size_t>(p.vertices.rows()));
      for (Eigen::Index e = 0; e < p.edges.rows(); ++e)
        for (int s = 0; s < 2; ++s) {
          const int a = p.edges(e, s), b = p.edges(e, 1 - s);
          Vec3 d = Vec3::Zero();
          for (int c = 0; c < 3; ++c) d(c) = p.vertices(b, c) - p.vertices(a, c);
          const Scalar ang = std::atan2(d.dot(fv), d.dot(fu));
          // outgoing (s == 0): left label on the ccw side
          around[static_cast<std::size_t>(a)].push_back(
              {ang, s == 0 ? p.labels(e, 0) : p.labels(e, 1),
               s == 0 ? p.labels(e, 1) : p.labels(e, 0), e});
        }
      for (std::size_t v = 0; v < around.size(); ++v) {
        auto& dirs = around[v];
        std::sort(dirs.begin(), dirs.end(),
                  [](const Dir& x, const Dir& y) { return x.angle < y.angle; });
        for (std::size_t i = 0; i < dirs.size(); ++i) {
          const Dir& x = dirs[i];
          const Dir& y = dirs[(i + 1) % dirs.size()];
          if (x.ccw != y.cw)
            throw InvalidInput(pn, "the labels around vertex " + std::to_string(v) +
                                       " disagree: edge " + std::to_string(x.edge) + " puts " +
                                       std::to_string(x.ccw) + " and edge " +
                                       std::to_string(y.edge) + " puts " + std::to_string(y.cw) +
                                       " in the same region (labels on both orientations)");
        }
      }
    }
    // orientation: bounded labels (!= 0) must enclose positive area
    auto area = detail::label_signed_areas(p, nl);
    Scalar pos = 0, neg = 0;
    for (std::size_t l = 1; l < area.size(); ++l) (area[l] > 0 ? pos : neg) += std::abs(area[l]);
    if (neg > pos) {
      p.labels.col(0).swap(p.labels.col(1));
      flipped[k] = true;
      area = detail::label_signed_areas(p, nl);
    }
    for (std::size_t l = 1; l < area.size(); ++l)
      if (area[l] < -Scalar(1e-9) * diag * diag)
        throw InvalidInput(pn, "label " + std::to_string(l) +
                                   " has loops of both orientations (the labels on the two sides "
                                   "of its curves disagree)");
  }
  // duplicate planes
  for (std::size_t a = 0; a < net.planes.size(); ++a)
    for (std::size_t b = a + 1; b < net.planes.size(); ++b) {
      const auto& pa = net.planes[a];
      const auto& pb = net.planes[b];
      if (pa.normal.cross(pb.normal).norm() < Scalar(1e-9) &&
          std::abs(pa.offset - pa.normal.dot(pb.normal) * pb.offset) <= Scalar(1e-6) * diag)
        throw InvalidInput(where, "planes " + std::to_string(a) + " and " + std::to_string(b) +
                                      " are the same plane");
    }
  return flipped;
}

}  // namespace loft

#endif  // LOFT_CURVES_CURVE_NETWORK_HPP
