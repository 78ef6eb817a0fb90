/// \file
/// \brief Umbrella header of the repair module (dissertation ch. 3): plane discretisation, signed
/// distances, deformation energy, Schur reduction, initial labels, greedy label updates and the
/// whole pipeline, the topology site analysis, the repair report, the exact predicates and the
/// native triangulator, the QP backends, the synthetic networks of the tests and benchmarks, with
/// the curve data model of `loft/curves.hpp`. The CGAL triangulator lives in
/// `loft/adapters/cgal_triangulation.hpp` (GPL-3), the `.contour` I/O in `loft/io/contour.hpp`.
#ifndef LOFT_REPAIR_HPP
#define LOFT_REPAIR_HPP

#include "loft/curves.hpp"
#include "loft/repair/branch_and_bound.hpp"
#include "loft/repair/curve_network_repair.hpp"
#include "loft/repair/deformation_energy.hpp"
#include "loft/repair/discretize_planes.hpp"
#include "loft/repair/greedy_label_solver.hpp"
#include "loft/repair/initial_labels.hpp"
#include "loft/repair/label_problem.hpp"
#include "loft/repair/label_qp.hpp"
#include "loft/repair/line_agreement.hpp"
#include "loft/repair/native_triangulation.hpp"
#include "loft/repair/planar_triangulation.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/admm_qp.hpp"
#include "loft/repair/qp/qp_backend.hpp"
#include "loft/repair/qp/qp_problem.hpp"
#include "loft/repair/repair_report.hpp"
#include "loft/repair/robust_predicates.hpp"
#include "loft/repair/schur_reduction.hpp"
#include "loft/repair/signed_distances.hpp"
#include "loft/repair/synthetic_network.hpp"
#include "loft/repair/topology_sites.hpp"

#endif  // LOFT_REPAIR_HPP
