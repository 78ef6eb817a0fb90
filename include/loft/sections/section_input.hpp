/// \file
/// \brief `loft::validate_sections_input`: the checks that the reconstruction from
/// cross-sections (dissertation 2.4) makes on its input curve network, and point location in a
/// plane's curve network (`loft::plane_label_at`).
#ifndef LOFT_SECTIONS_SECTION_INPUT_HPP
#define LOFT_SECTIONS_SECTION_INPUT_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"
#include "loft/curves/curve_network.hpp"

namespace loft {

/// A right-handed orthonormal frame `(u, v, normal)` of a plane: 2D coordinates of a point `x`
/// are `(u · x, v · x)`, and "left of `a → b`" in these coordinates is the side of
/// `normal × (b − a)` (the convention of `CurvePlane::labels`).
template <class Scalar = double>
struct PlaneFrame {
  Eigen::Matrix<Scalar, 3, 1> u;  ///< first in-plane axis
  Eigen::Matrix<Scalar, 3, 1> v;  ///< second in-plane axis, `normal × u`

  /// The frame of a plane with the given (non-zero) normal; the same rule as
  /// `curve_plane_topology` (u = normal × X, or normal × Y when the normal is close to X).
  explicit PlaneFrame(const Eigen::Matrix<Scalar, 3, 1>& normal) {
    const Eigen::Matrix<Scalar, 3, 1> n = normal.normalized();
    const Eigen::Matrix<Scalar, 3, 1> ax = std::abs(n(0)) < Scalar(0.9)
                                               ? Eigen::Matrix<Scalar, 3, 1>::UnitX()
                                               : Eigen::Matrix<Scalar, 3, 1>::UnitY();
    u = n.cross(ax).normalized();
    v = n.cross(u);
  }
  /// 2D coordinates of a 3D point.
  Eigen::Matrix<Scalar, 2, 1> project(const Eigen::Matrix<Scalar, 3, 1>& x) const {
    return Eigen::Matrix<Scalar, 2, 1>(u.dot(x), v.dot(x));
  }
};

/// Point location in the plane frame with a chosen ray direction: the label on `q`'s side of
/// the first curve edge hit by the ray `q + s · dir` (s > 0), or `none` if the ray hits no edge.
/// \param p the plane
/// \param fr its frame
/// \param q the query point in frame coordinates
/// \param dir the ray direction in frame coordinates (need not be unit)
/// \param none the value returned when no edge is hit
template <class Scalar>
int plane_label_at_2d(const CurvePlane<Scalar>& p, const PlaneFrame<Scalar>& fr,
                      const Eigen::Matrix<Scalar, 2, 1>& q, const Eigen::Matrix<Scalar, 2, 1>& dir,
                      int none) {
  using V2 = Eigen::Matrix<Scalar, 2, 1>;
  auto cross2 = [](const V2& a, const V2& b) { return a(0) * b(1) - a(1) * b(0); };
  Scalar best = std::numeric_limits<Scalar>::infinity();
  int label = none;
  for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
    const V2 a = fr.project(p.vertices.row(p.edges(e, 0)).transpose());
    const V2 b = fr.project(p.vertices.row(p.edges(e, 1)).transpose());
    const V2 ab = b - a;
    const Scalar den = cross2(dir, ab);
    if (den == Scalar(0)) continue;  // parallel to the ray
    // q + s dir = a + t ab  ->  s = cross2(a - q, ab) / den, t = cross2(a - q, dir) / den
    const V2 aq = a - q;
    const Scalar s = cross2(aq, ab) / den;
    const Scalar t = cross2(aq, dir) / den;
    if (!(s > 0) || t < 0 || t >= 1) continue;
    if (s < best) {
      best = s;
      label = cross2(ab, q - a) > 0 ? p.labels(e, 0) : p.labels(e, 1);
    }
  }
  return label;
}

/// `plane_label_at_2d` for many points of one plane: the curve edges are projected into the
/// plane frame once. Gives exactly the labels of `plane_label_at_2d`.
template <class Scalar = double>
class PlaneLocator {
 public:
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a point in the plane frame
  /// \param p the plane (kept by reference: it must outlive the locator)
  explicit PlaneLocator(const CurvePlane<Scalar>& p) : m_plane(p), m_frame(p.normal) {
    for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
      m_a.push_back(m_frame.project(p.vertices.row(p.edges(e, 0)).transpose()));
      m_b.push_back(m_frame.project(p.vertices.row(p.edges(e, 1)).transpose()));
    }
  }
  const PlaneFrame<Scalar>& frame() const { return m_frame; }  ///< the plane frame
  /// The label at `q` (frame coordinates) seen along `dir`, or `none` if no edge is hit.
  int label(const Vec2& q, const Vec2& dir, int none) const {
    auto cross2 = [](const Vec2& a, const Vec2& b) { return a(0) * b(1) - a(1) * b(0); };
    Scalar best = std::numeric_limits<Scalar>::infinity();
    int label = none;
    for (std::size_t e = 0; e < m_a.size(); ++e) {
      const Vec2 ab = m_b[e] - m_a[e];
      const Scalar den = cross2(dir, ab);
      if (den == Scalar(0)) continue;
      const Vec2 aq = m_a[e] - q;
      const Scalar s = cross2(aq, ab) / den;
      const Scalar t = cross2(aq, dir) / den;
      if (!(s > 0) || t < 0 || t >= 1) continue;
      if (s < best) {
        best = s;
        label = cross2(ab, q - m_a[e]) > 0 ? m_plane.labels(Eigen::Index(e), 0)
                                           : m_plane.labels(Eigen::Index(e), 1);
      }
    }
    return label;
  }

 private:
  const CurvePlane<Scalar>& m_plane;
  PlaneFrame<Scalar> m_frame;
  std::vector<Vec2> m_a, m_b;
};

/// The label of the curve-network region of plane `p` that contains the point `q` (a 3D point,
/// projected onto the plane): a ray from `q` in the plane, in the fixed direction
/// `(cos 0.3, sin 0.3)` of the plane frame, finds the first curve edge, and the label on `q`'s
/// side of that edge is returned; with no edge hit, the label is 0 (the outside, as
/// `validate_sections_input` requires). A point exactly on a curve gets the label of one of the
/// two sides. Cost O(\#edges).
///
/// \param p a plane of a normalised network (edges that do not cross)
/// \param q the query point
template <class Scalar>
int plane_label_at(const CurvePlane<Scalar>& p, const Eigen::Matrix<Scalar, 3, 1>& q) {
  const PlaneFrame<Scalar> fr(p.normal);
  return plane_label_at_2d(
      p, fr, fr.project(q),
      Eigen::Matrix<Scalar, 2, 1>(std::cos(Scalar(0.3)), std::sin(Scalar(0.3))), 0);
}

/// Parameters of `validate_sections_input`.
template <class Scalar = double>
struct SectionInputParams {
  /// Largest distance of a curve vertex from its plane, relative to the bounding-box diagonal
  /// of all curve vertices (as in `normalize_curve_network`).
  Scalar plane_tolerance = Scalar(1e-4);

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(plane_tolerance > 0) || !std::isfinite(double(plane_tolerance)))
      throw InvalidInput("loft::SectionInputParams::plane_tolerance", "must be > 0 and finite");
  }
};

/// A checked, normalised input of the reconstruction from cross-sections.
template <class Scalar = double>
struct SectionInput {
  CurveNetwork<Scalar> network;  ///< the planes in input order, normalised (unit normals)
  int num_labels = 0;            ///< n: labels are `0..n-1`, 0 the outside
  std::vector<bool> empty;       ///< per plane: it has no curves (all label 0)
  std::vector<bool> flipped;     ///< per plane: its labels were swapped by normalisation
  Eigen::Matrix<Scalar, 3, 1> lo =
      Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< curves' box, lower corner
  Eigen::Matrix<Scalar, 3, 1> hi =
      Eigen::Matrix<Scalar, 3, 1>::Zero();                          ///< curves' box, upper corner
  std::size_t num_planes() const { return network.planes.size(); }  ///< number of planes
};

/// Checks a curve network for the reconstruction from cross-sections and normalises it.
///
/// Planes with curves are checked and oriented by `normalize_curve_network` (closed curves,
/// consistent labels around every vertex, vertices on their plane, no duplicate planes). A plane
/// without edges is valid and **empty**: all of it is label 0; its vertices, if any, are dropped,
/// its normal is made unit and its offset is `offset / |normal|` (the `n · x = offset`
/// convention of `CurvePlane`). In addition:
/// - labels must be exactly `0..n-1` (every label in that range occurs on some curve), 0 the
///   outside;
/// - on every plane the region outside all its curves must be label 0: a label other than 0 there
///   would touch the padded box of the arrangement;
/// - at least one plane has curves.
///
/// \param net the network (for example from `read_contour`; already normalised networks pass
///        unchanged)
/// \param params tolerances
/// \param where prefix of error messages (e.g. the file name)
/// \throws loft::InvalidInput naming the plane (and edge, vertex or label) on any violation
template <class Scalar>
SectionInput<Scalar> validate_sections_input(const CurveNetwork<Scalar>& net,
                                             const SectionInputParams<Scalar>& params = {},
                                             const std::string& where = "loft::sections input") {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  params.check();
  if (net.planes.empty()) throw InvalidInput(where, "the network has no planes");
  SectionInput<Scalar> in;
  in.network = net;
  const std::size_t np = net.planes.size();
  in.empty.assign(np, false);
  in.flipped.assign(np, false);
  CurveNetwork<Scalar> curves;  // the planes with curves
  std::vector<std::size_t> index;
  for (std::size_t k = 0; k < np; ++k) {
    auto& p = in.network.planes[k];
    if (p.edges.rows() == 0) {
      in.empty[k] = true;
      const std::string pn = where + ": plane " + std::to_string(k);
      const Scalar len = p.normal.norm();
      if (!p.normal.allFinite() || !(len > 0))
        throw InvalidInput(pn, "the plane normal is zero or not finite");
      if (!std::isfinite(double(p.offset)))
        throw InvalidInput(pn, "the plane offset is not finite");
      p.normal /= len;
      p.offset /= len;
      p.vertices.resize(0, 3);
      p.labels.resize(0, 2);
    } else {
      curves.planes.push_back(p);
      index.push_back(k);
    }
  }
  if (curves.planes.empty()) throw InvalidInput(where, "no plane has curves");
  std::vector<bool> flipped;
  try {
    flipped = normalize_curve_network(curves, where, params.plane_tolerance);
  } catch (const InvalidInput& e) {
    // normalize_curve_network numbers the planes with curves only: name the input plane
    std::string w = e.where(), msg = e.message();
    const std::string key = where + ": plane ";
    if (w.compare(0, key.size(), key) == 0) {
      const std::size_t k = std::stoul(w.substr(key.size()));
      if (k < index.size()) w = key + std::to_string(index[k]);
    }
    throw InvalidInput(w, msg);
  }
  for (std::size_t j = 0; j < index.size(); ++j) {
    in.network.planes[index[j]] = curves.planes[j];
    in.flipped[index[j]] = flipped[j];
  }
  // bounding box of the curve vertices
  in.lo = Vec3::Constant(std::numeric_limits<Scalar>::max());
  in.hi = -in.lo;
  for (const auto& p : curves.planes)
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      in.lo = in.lo.cwiseMin(p.vertices.row(i).transpose());
      in.hi = in.hi.cwiseMax(p.vertices.row(i).transpose());
    }
  const Scalar diag = std::max((in.hi - in.lo).norm(), Scalar(1e-30));
  // empty planes must not duplicate another plane
  for (std::size_t a = 0; a < np; ++a)
    for (std::size_t b = 0; b < np; ++b) {
      if (a == b || !in.empty[a] || (in.empty[b] && b < a)) continue;
      const auto& pa = in.network.planes[a];
      const auto& pb = in.network.planes[b];
      if (pa.normal.cross(pb.normal).norm() < Scalar(1e-9) &&
          std::abs(pa.offset - pa.normal.dot(pb.normal) * pb.offset) <= Scalar(1e-6) * diag)
        throw InvalidInput(where, "planes " + std::to_string(std::min(a, b)) + " and " +
                                      std::to_string(std::max(a, b)) + " are the same plane");
    }
  // labels 0..n-1 without gaps
  in.num_labels = in.network.num_labels();
  std::vector<bool> seen(std::size_t(in.num_labels), false);
  for (const auto& p : curves.planes)
    for (Eigen::Index e = 0; e < p.labels.rows(); ++e)
      for (int s = 0; s < 2; ++s) seen[std::size_t(p.labels(e, s))] = true;
  for (int l = 0; l < in.num_labels; ++l)
    if (!seen[std::size_t(l)])
      throw InvalidInput(where, "label " + std::to_string(l) +
                                    " occurs on no curve: labels must be 0.." +
                                    std::to_string(in.num_labels - 1) + " without gaps");
  // the outside of every plane is label 0: a ray from beyond the plane's curves towards the
  // midpoint of its first edge meets an outermost curve first
  for (std::size_t k = 0; k < np; ++k) {
    if (in.empty[k]) continue;
    const auto& p = in.network.planes[k];
    const PlaneFrame<Scalar> fr(p.normal);
    const Eigen::Matrix<Scalar, 2, 1> mid =
        (fr.project(p.vertices.row(p.edges(0, 0)).transpose()) +
         fr.project(p.vertices.row(p.edges(0, 1)).transpose())) /
        2;
    // every curve point is within diag of mid, so q (2 diag away) lies outside their hull
    const Eigen::Matrix<Scalar, 2, 1> dir =
        Eigen::Matrix<Scalar, 2, 1>(1, Scalar(1) / 7).normalized();
    const Eigen::Matrix<Scalar, 2, 1> q = mid - 2 * diag * dir;
    const int outer = plane_label_at_2d(p, fr, q, dir, -1);
    if (outer != 0)
      throw InvalidInput(where + ": plane " + std::to_string(k),
                         "label " + std::to_string(outer) +
                             " lies outside the plane's curves, so it would touch the padded "
                             "box (the region outside all curves must be label 0)");
  }
  return in;
}

}  // namespace loft

#endif  // LOFT_SECTIONS_SECTION_INPUT_HPP
