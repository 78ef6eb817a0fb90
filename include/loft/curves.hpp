/// \file
/// \brief Umbrella header of the curves module: the cross-section data model shared by the
/// repair (ch. 3), the reconstruction from cross-sections (ch. 2.4) and the `.contour` I/O —
/// `CurvePlane`, `CurveNetwork`, `normalize_curve_network`, `flood_labels`,
/// `curve_plane_topology` and `curve_hausdorff`.
#ifndef LOFT_CURVES_HPP
#define LOFT_CURVES_HPP

#include "loft/curves/curve_distance.hpp"
#include "loft/curves/curve_network.hpp"
#include "loft/curves/curve_topology.hpp"
#include "loft/curves/flood_labels.hpp"
#include "loft/curves/topology_constraints.hpp"

#endif  // LOFT_CURVES_HPP
