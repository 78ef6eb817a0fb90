/// \file
/// \brief `loft::section_consistency`: do the curve networks of every two planes agree on the
/// labels along their intersection line? The raw-input check of the reconstruction from
/// cross-sections (dissertation 2.4; inconsistent input is what `loft-repair` fixes, ch. 3).
#ifndef LOFT_SECTIONS_CONSISTENCY_HPP
#define LOFT_SECTIONS_CONSISTENCY_HPP

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"
#include "loft/curves/curve_network.hpp"
#include "loft/sections/section_input.hpp"

namespace loft {

/// Parameters of `section_consistency`.
template <class Scalar = double>
struct ConsistencyParams {
  /// Two planes may disagree along their line over stretches no longer than this, relative to
  /// the bounding-box diagonal of all curve vertices (crossing points of the two planes' curves
  /// with the line that differ by less than this are taken as the same).
  Scalar tolerance = Scalar(1e-3);

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(tolerance >= 0) || !std::isfinite(double(tolerance)))
      throw InvalidInput("loft::ConsistencyParams::tolerance", "must be >= 0 and finite");
  }
};

/// One stretch of an intersection line on which two planes give different labels.
template <class Scalar = double>
struct LineDisagreement {
  int plane_a = 0;  ///< the first plane (the lower index)
  int plane_b = 0;  ///< the second plane
  Eigen::Matrix<Scalar, 3, 1> from = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< start of the stretch
  Eigen::Matrix<Scalar, 3, 1> to = Eigen::Matrix<Scalar, 3, 1>::Zero();    ///< end of the stretch
  int label_a = 0;                                      ///< the label of `plane_a` on the stretch
  int label_b = 0;                                      ///< the label of `plane_b` on the stretch
  Scalar length() const { return (to - from).norm(); }  ///< length of the stretch
};

/// The agreement of one pair of non-parallel planes along their intersection line.
template <class Scalar = double>
struct LineConsistency {
  int plane_a = 0;        ///< the first plane (the lower index)
  int plane_b = 0;        ///< the second plane
  int crossings_a = 0;    ///< points where `plane_a`'s curves meet the line
  int crossings_b = 0;    ///< points where `plane_b`'s curves meet the line
  Scalar max_length = 0;  ///< longest stretch of disagreement (also those within tolerance)
  std::vector<LineDisagreement<Scalar>> disagreements;       ///< the stretches beyond tolerance
  bool consistent() const { return disagreements.empty(); }  ///< no stretch beyond tolerance
};

/// The consistency of a whole network: one entry per pair of non-parallel planes.
template <class Scalar = double>
struct ConsistencyReport {
  std::vector<LineConsistency<Scalar>> lines;  ///< pairs (a < b) in lexicographic order
  Scalar tolerance = 0;                        ///< the absolute tolerance that was used
  /// Whether every line is consistent.
  bool consistent() const {
    for (const auto& l : lines)
      if (!l.consistent()) return false;
    return true;
  }
  /// Number of disagreements beyond tolerance over all lines.
  std::size_t num_disagreements() const {
    std::size_t n = 0;
    for (const auto& l : lines) n += l.disagreements.size();
    return n;
  }
  /// Longest stretch of disagreement over all lines (within tolerance or not).
  Scalar max_length() const {
    Scalar m = 0;
    for (const auto& l : lines) m = std::max(m, l.max_length);
    return m;
  }
};

namespace detail {
// parameters along the line x0 + t d where the curves of p meet the plane (m, c)
template <class Scalar>
void line_crossings(const CurvePlane<Scalar>& p, const Eigen::Matrix<Scalar, 3, 1>& m, Scalar c,
                    const Eigen::Matrix<Scalar, 3, 1>& x0, const Eigen::Matrix<Scalar, 3, 1>& d,
                    std::vector<Scalar>& out) {
  for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
    const Eigen::Matrix<Scalar, 3, 1> a = p.vertices.row(p.edges(e, 0)).transpose();
    const Eigen::Matrix<Scalar, 3, 1> b = p.vertices.row(p.edges(e, 1)).transpose();
    const Scalar sa = m.dot(a) - c, sb = m.dot(b) - c;
    if (sa == 0) out.push_back(d.dot(a - x0));
    if (sb == 0) out.push_back(d.dot(b - x0));
    if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) {
      const Eigen::Matrix<Scalar, 3, 1> x = a + (sa / (sa - sb)) * (b - a);
      out.push_back(d.dot(x - x0));
    }
  }
}
}  // namespace detail

/// The consistency report of the raw input: for every two non-parallel planes `a < b`, the
/// points where the curves of either plane cross their common line split it into stretches; on
/// each stretch both planes' labels are found by point location (`plane_label_at`) at its
/// midpoint. A stretch where they differ and that is longer than the tolerance is listed (with
/// its end points and the two labels); shorter ones only enter `max_length`. Beyond the outermost
/// crossing both planes are label 0 (checked by `validate_sections_input`). Cost per line:
/// O((\#E_a + \#E_b) · \#crossings).
///
/// \param in a validated input (`validate_sections_input`)
/// \param params the tolerance
template <class Scalar>
ConsistencyReport<Scalar> section_consistency(const SectionInput<Scalar>& in,
                                              const ConsistencyParams<Scalar>& params = {}) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  params.check();
  ConsistencyReport<Scalar> rep;
  const Scalar diag = (in.hi - in.lo).norm();
  rep.tolerance = params.tolerance * diag;
  const auto& planes = in.network.planes;
  for (std::size_t a = 0; a < planes.size(); ++a)
    for (std::size_t b = a + 1; b < planes.size(); ++b) {
      const auto& pa = planes[a];
      const auto& pb = planes[b];
      Vec3 d = pa.normal.cross(pb.normal);
      if (d.norm() < Scalar(1e-9)) continue;  // parallel planes do not meet
      d.normalize();
      // the point of the line closest to the origin
      const Scalar ab = pa.normal.dot(pb.normal);
      const Scalar det = 1 - ab * ab;
      const Vec3 x0 = ((pa.offset - ab * pb.offset) / det) * pa.normal +
                      ((pb.offset - ab * pa.offset) / det) * pb.normal;
      LineConsistency<Scalar> lc;
      lc.plane_a = int(a);
      lc.plane_b = int(b);
      std::vector<Scalar> ta, tb;
      detail::line_crossings(pa, pb.normal, pb.offset, x0, d, ta);
      detail::line_crossings(pb, pa.normal, pa.offset, x0, d, tb);
      lc.crossings_a = int(ta.size());
      lc.crossings_b = int(tb.size());
      std::vector<Scalar> t(ta);
      t.insert(t.end(), tb.begin(), tb.end());
      std::sort(t.begin(), t.end());
      t.erase(std::unique(t.begin(), t.end()), t.end());
      // stretches between consecutive crossings; a run of disagreeing stretches with the same
      // two labels is one disagreement
      bool open = false;
      LineDisagreement<Scalar> cur;
      auto close = [&]() {
        if (!open) return;
        lc.max_length = std::max(lc.max_length, cur.length());
        if (cur.length() > rep.tolerance) lc.disagreements.push_back(cur);
        open = false;
      };
      for (std::size_t i = 0; i + 1 < t.size(); ++i) {
        const Vec3 mid = x0 + ((t[i] + t[i + 1]) / 2) * d;
        const int la = plane_label_at(pa, mid), lb = plane_label_at(pb, mid);
        if (la == lb) {
          close();
          continue;
        }
        if (open && (cur.label_a != la || cur.label_b != lb)) close();
        if (!open) {
          open = true;
          cur = LineDisagreement<Scalar>();
          cur.plane_a = int(a);
          cur.plane_b = int(b);
          cur.label_a = la;
          cur.label_b = lb;
          cur.from = x0 + t[i] * d;
        }
        cur.to = x0 + t[i + 1] * d;
      }
      close();
      rep.lines.push_back(std::move(lc));
    }
  return rep;
}

/// Throws unless the report is consistent: the message lists the offending stretches (at most
/// `max_listed`, then how many more) and advises running `loft-repair`.
/// \param rep a report from `section_consistency`
/// \param where prefix of the error (e.g. the file name)
/// \param max_listed how many stretches the message lists
/// \throws loft::InvalidInput if `!rep.consistent()`
template <class Scalar>
void require_consistent(const ConsistencyReport<Scalar>& rep,
                        const std::string& where = "loft::sections input",
                        std::size_t max_listed = 5) {
  if (rep.consistent()) return;
  std::string msg = "the curves of two planes disagree on their intersection line at " +
                    std::to_string(rep.num_disagreements()) + " place(s):";
  std::size_t listed = 0;
  char buf[256];
  for (const auto& l : rep.lines)
    for (const auto& d : l.disagreements) {
      if (listed++ >= max_listed) continue;
      std::snprintf(buf, sizeof buf,
                    " planes %d/%d from (%.6g, %.6g, %.6g) to (%.6g, %.6g, %.6g), labels %d/%d;",
                    d.plane_a, d.plane_b, double(d.from(0)), double(d.from(1)), double(d.from(2)),
                    double(d.to(0)), double(d.to(1)), double(d.to(2)), d.label_a, d.label_b);
      msg += buf;
    }
  if (listed > max_listed) msg += " and " + std::to_string(listed - max_listed) + " more;";
  msg += " run loft-repair on the input first";
  throw InvalidInput(where, msg);
}

}  // namespace loft

#endif  // LOFT_SECTIONS_CONSISTENCY_HPP
