/// \file
/// \brief `loft::repair_report` (per plane: Hausdorff distance between the input and output
/// curves, and which labels changed topology). The two measures live in `loft/curves/`.
#ifndef LOFT_REPAIR_REPAIR_REPORT_HPP
#define LOFT_REPAIR_REPAIR_REPORT_HPP

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/curves/curve_distance.hpp"
#include "loft/curves/curve_network.hpp"
#include "loft/curves/curve_topology.hpp"
#include "loft/topology/label_topology.hpp"

namespace loft {

/// What the repair did to one plane.
struct PlaneRepairReport {
  double hausdorff = 0;             ///< Hausdorff distance between input and output curves
  LabelTopology before;             ///< `curve_plane_topology` of the input curves
  LabelTopology after;              ///< the same of the output curves
  std::vector<int> changed_labels;  ///< labels whose components/holes differ, ascending
  /// Empty if both topologies were computed; otherwise why not (`curve_plane_topology`'s
  /// message, naming the side: "input: ..." or "output: ..."). Then `before`/`after` are empty
  /// (the side that failed, or both) and `changed_labels` is empty; `hausdorff` is still valid.
  std::string topology_error;
  bool changed() const { return !changed_labels.empty(); }        ///< some label changed topology
  bool topology_known() const { return topology_error.empty(); }  ///< both topologies computed
};

/// What the repair did to a network: one entry per plane.
struct RepairReport {
  std::vector<PlaneRepairReport> planes;  ///< per plane, in order
  int topology_changes = 0;               ///< number of (plane, label) pairs whose topology changed
  double max_hausdorff = 0;               ///< largest per-plane Hausdorff distance
  /// Number of planes whose topology could not be computed (`PlaneRepairReport::topology_error`);
  /// their labels are not counted in `topology_changes`.
  int topology_unknown = 0;
  /// Whether every plane's topology was computed (the report is complete).
  bool complete() const { return topology_unknown == 0; }
  /// The (plane, label) pairs whose topology changed, plane by plane, labels ascending.
  std::vector<std::pair<int, int>> changed_pairs() const {
    std::vector<std::pair<int, int>> out;
    for (std::size_t p = 0; p < planes.size(); ++p)
      for (int l : planes[p].changed_labels) out.push_back({int(p), l});
    return out;
  }
};

/// Compares a network before and after the repair, plane by plane: the Hausdorff distance of the
/// curves (`curve_hausdorff`, certified to `rel_tolerance` of each plane's curve diagonal) and
/// the per-label topology (`curve_plane_topology`) of both.
///
/// The report is optional information about a repair, so it does not fail on a plane whose
/// region topology cannot be computed (e.g. an open curve, whose boundary cycle changes label):
/// that plane gets its `topology_error` (and still its Hausdorff distance), the others are
/// complete, and `RepairReport::complete()` is false.
///
/// \param input the (normalised) input network
/// \param output the repaired network (`CurveNetworkRepair::result()`), same planes in order
/// \param num_labels n; <= 0 takes the largest of both networks' `num_labels()`
/// \param rel_tolerance accuracy of the Hausdorff distances
/// \throws loft::InvalidInput if the plane counts differ, or as `curve_hausdorff`
template <class Scalar>
RepairReport repair_report(const CurveNetwork<Scalar>& input, const CurveNetwork<Scalar>& output,
                           int num_labels = 0, Scalar rel_tolerance = Scalar(1e-6)) {
  if (input.planes.size() != output.planes.size())
    throw InvalidInput("loft::repair_report", "input has " + std::to_string(input.planes.size()) +
                                                  " planes, output " +
                                                  std::to_string(output.planes.size()));
  const int n =
      num_labels > 0 ? num_labels : std::max({input.num_labels(), output.num_labels(), 1});
  RepairReport r;
  r.planes.resize(input.planes.size());
  for (std::size_t k = 0; k < input.planes.size(); ++k) {
    auto& pr = r.planes[k];
    pr.hausdorff = double(curve_hausdorff(input.planes[k], output.planes[k], rel_tolerance));
    auto topology = [&](const CurvePlane<Scalar>& plane, const char* side, LabelTopology& t) {
      try {
        t = curve_plane_topology(plane, n);
      } catch (const InvalidInput& e) {
        pr.topology_error += std::string(pr.topology_error.empty() ? "" : "; ") + side + e.what();
        t = LabelTopology{};
      }
    };
    topology(input.planes[k], "input: ", pr.before);
    topology(output.planes[k], "output: ", pr.after);
    r.max_hausdorff = std::max(r.max_hausdorff, pr.hausdorff);
    if (!pr.topology_known()) {
      ++r.topology_unknown;
      continue;
    }
    const auto sb = pr.before.signature(), sa = pr.after.signature();
    for (int l = 0; l < n; ++l)
      if (sb[std::size_t(l)] != sa[std::size_t(l)]) pr.changed_labels.push_back(l);
    r.topology_changes += int(pr.changed_labels.size());
  }
  return r;
}

}  // namespace loft

#endif  // LOFT_REPAIR_REPAIR_REPORT_HPP
