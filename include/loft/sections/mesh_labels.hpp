/// \file
/// \brief `loft::label_section_mesh` (the one label of every plane and box vertex of a
/// `SectionMesh`, by point location in the plane's curves) and `loft::section_plane_check` (each
/// plane's labelled triangulation has the region topology of its input curves).
#ifndef LOFT_SECTIONS_MESH_LABELS_HPP
#define LOFT_SECTIONS_MESH_LABELS_HPP

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/simplex_mesh.hpp"
#include "loft/curves/curve_topology.hpp"
#include "loft/sections/section_input.hpp"
#include "loft/sections/section_mesh.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/simplicial_complex.hpp"

namespace loft {

/// Labels the vertices of a section mesh: a vertex on a plane gets the label of the region of
/// that plane's curve network that contains it (`plane_label_at`; an empty plane is all 0); a
/// vertex on several planes gets the label of the lowest-numbered one (`label_conflicts`
/// counts those where the planes disagree, which the consistency tolerance allows near crossing
/// points); a vertex on the box and on no plane gets 0; every other vertex is free (-1). A
/// vertex exactly on a curve gets the label of one of its two sides (the side the ray of
/// `plane_label_at` leaves from).
///
/// \param m the mesh (its `vertex_label` and `label_conflicts` are set)
/// \param in the validated input the mesh was built for (same planes)
/// \param threads worker threads for the point location (`parallel_for`; `<= 0`: all cores);
///        the result does not depend on it
/// \throws loft::InvalidInput if a vertex refers to a plane the input does not have
template <class Scalar>
void label_section_mesh(SectionMesh<Scalar>& m, const SectionInput<Scalar>& in, int threads = 1) {
  const auto& planes = in.network.planes;
  m.vertex_label = Eigen::VectorXi::Constant(m.V.rows(), -1);
  m.label_conflicts = 0;
  std::vector<PlaneLocator<Scalar>> locators;
  for (const auto& p : planes) locators.emplace_back(p);
  const Eigen::Matrix<Scalar, 2, 1> dir(std::cos(Scalar(0.3)), std::sin(Scalar(0.3)));
  std::vector<char> conflict(std::size_t(m.V.rows()), 0);
  parallel_for(
      0, m.V.rows(),
      [&](std::ptrdiff_t b, std::ptrdiff_t e) {
        for (Eigen::Index v = b; v < e; ++v) {
          const auto& vp = m.vertex_planes[std::size_t(v)];
          if (vp.empty()) {
            if (m.on_box[std::size_t(v)]) m.vertex_label(v) = 0;
            continue;
          }
          const Eigen::Matrix<Scalar, 3, 1> x = m.V.row(v).transpose();
          int label = -1;
          for (int k : vp) {
            if (k < 0 || std::size_t(k) >= planes.size())
              throw InvalidInput(
                  "loft::label_section_mesh",
                  "a vertex lies on plane " + std::to_string(k) + " that the input does not have");
            const auto& p = planes[std::size_t(k)];
            const auto& loc = locators[std::size_t(k)];
            const int l = p.edges.rows() == 0 ? 0 : loc.label(loc.frame().project(x), dir, 0);
            if (label < 0)
              label = l;
            else if (l != label) {
              conflict[std::size_t(v)] = 1;
              break;
            }
          }
          m.vertex_label(v) = label;
        }
      },
      threads, 1024);
  for (char c : conflict) m.label_conflicts += c;
}

/// The result of the per-plane check for one plane.
struct PlaneCheck {
  int plane = 0;               ///< the plane
  bool ok = true;              ///< the mesh has the region topology of the curves
  LabelTopology input;         ///< `curve_plane_topology` of the input curves
  LabelTopology mesh;          ///< `label_topology` (K = 2) of the plane's labelled triangles
  std::vector<int> differing;  ///< labels whose components or holes differ, ascending
  std::string place;           ///< where a differing label lies on the input (empty if ok)
};

/// The per-plane check: for each plane, the triangles of the mesh on it, labelled by
/// `vertex_label`, must have per label the same components and holes (`label_topology` of the
/// triangulated section of the box, K = 2) as the plane's input curves (`curve_plane_topology`,
/// whose unbounded component is taken inside a disk around all curves, here the section of the
/// box). Intersection lines need no check of their own: a vertex has one label for all its
/// planes.
///
/// \param m a labelled mesh (`label_section_mesh`)
/// \param in the input
/// \return one entry per plane
/// \throws loft::LogicError if the mesh is not labelled
template <class Scalar>
std::vector<PlaneCheck> section_plane_check(const SectionMesh<Scalar>& m,
                                            const SectionInput<Scalar>& in) {
  if (m.vertex_label.size() != m.V.rows())
    throw LogicError("loft::section_plane_check", "the mesh is not labelled");
  const int n = std::max(in.num_labels, 1);
  std::vector<PlaneCheck> out;
  for (std::size_t k = 0; k < in.network.planes.size(); ++k) {
    const auto& p = in.network.planes[k];
    PlaneCheck pc;
    pc.plane = int(k);
    // the plane's triangles with local vertex numbers
    std::vector<int> local(std::size_t(m.V.rows()), -1), global;
    std::vector<int> tri;
    for (Eigen::Index t = 0; t < m.plane_triangles.rows(); ++t) {
      if (m.triangle_plane(t) != int(k)) continue;
      for (int c = 0; c < 3; ++c) {
        const int v = m.plane_triangles(t, c);
        if (local[std::size_t(v)] < 0) {
          local[std::size_t(v)] = int(global.size());
          global.push_back(v);
        }
        tri.push_back(local[std::size_t(v)]);
      }
    }
    if (tri.empty()) {  // the plane misses the box
      out.push_back(pc);
      continue;
    }
    Eigen::Matrix<Scalar, Eigen::Dynamic, 3> V(Eigen::Index(global.size()), 3);
    Eigen::VectorXi L(Eigen::Index(global.size()));
    for (std::size_t i = 0; i < global.size(); ++i) {
      V.row(Eigen::Index(i)) = m.V.row(global[i]);
      L(Eigen::Index(i)) = m.vertex_label(global[i]);
    }
    Eigen::Matrix<int, Eigen::Dynamic, 3> F(Eigen::Index(tri.size() / 3), 3);
    for (std::size_t i = 0; i < tri.size(); ++i)
      F(Eigen::Index(i / 3), Eigen::Index(i % 3)) = tri[i];
    const SimplexMesh<Scalar, 3, 2, int> sm(V, F);
    const SimplicialComplex cx(sm);
    pc.mesh = label_topology(cx, L, n);
    if (p.edges.rows() == 0) {
      pc.input.labels.resize(std::size_t(n));
      TopologyComponent disk;
      disk.euler = 1;
      disk.boundary_loops = 1;
      pc.input.labels[0].push_back(disk);
    } else {
      pc.input = curve_plane_topology(p, n);
    }
    const auto si = pc.input.signature(), sm2 = pc.mesh.signature();
    for (int l = 0; l < n; ++l)
      if (si[std::size_t(l)] != sm2[std::size_t(l)]) pc.differing.push_back(l);
    pc.ok = pc.differing.empty();
    if (!pc.ok) {
      const int l = pc.differing[0];
      for (Eigen::Index e = 0; e < p.edges.rows(); ++e)
        if (p.labels(e, 0) == l || p.labels(e, 1) == l) {
          const Eigen::Matrix<Scalar, 3, 1> x =
              (p.vertices.row(p.edges(e, 0)) + p.vertices.row(p.edges(e, 1))).transpose() / 2;
          char buf[160];
          std::snprintf(buf, sizeof buf, "label %d near (%.6g, %.6g, %.6g)", l, double(x(0)),
                        double(x(1)), double(x(2)));
          pc.place = buf;
          break;
        }
      if (pc.place.empty()) pc.place = "label " + std::to_string(l);
    }
    out.push_back(std::move(pc));
  }
  return out;
}

/// A labelled, checked section mesh (the result of `mesh_and_check`).
template <class Scalar = double>
struct SectionMeshing {
  SectionMesh<Scalar> mesh;         ///< the labelled mesh of the last round
  std::vector<PlaneCheck> checks;   ///< the per-plane check of the last round
  int rounds = 0;                   ///< refinement rounds that were run (0: none needed)
  int curve_resolution = 0;         ///< the curve resolution of the last round (0: none)
  std::vector<int> refined_planes;  ///< planes whose curves were refined, ascending
  double time_mesh = 0;             ///< seconds spent meshing, over all rounds
  double time_labelling = 0;        ///< seconds spent labelling and checking, all rounds
  /// Whether every plane passed the check.
  bool ok() const {
    for (const auto& c : checks)
      if (!c.ok) return false;
    return true;
  }
};

/// Meshes, labels and checks, refining locally where the per-plane check fails: round 0 meshes
/// with the mesher's parameters; after a failing round the curves of every failing plane (so
/// far) are refined, to `curve_resolution = 2 · resolution` in round 1 and twice the previous
/// value in each further round, and the mesh is rebuilt and re-checked.
///
/// \tparam Mesher a mesher policy with `mesh(arrangement, planes, curve_resolution)` and
///         `params.resolution` (as `NativeMesher`)
/// \param arr the arrangement of the input
/// \param in the input
/// \param mesher the mesher
/// \param max_rounds refinement rounds at most (>= 0)
/// \param threads worker threads of the labelling (`label_section_mesh`); the meshers run on
///        one thread
/// \return the mesh and checks of the last round (`ok()` may be false: see `require_plane_check`)
/// \throws loft::InvalidInput if `max_rounds < 0`; as the mesher
template <class Scalar, class Mesher>
SectionMeshing<Scalar> mesh_and_check(const PlaneArrangement<Scalar>& arr,
                                      const SectionInput<Scalar>& in, const Mesher& mesher,
                                      int max_rounds = 2, int threads = 1) {
  if (max_rounds < 0) throw InvalidInput("loft::mesh_and_check", "max_rounds must be >= 0");
  SectionMeshing<Scalar> r;
  for (int round = 0;; ++round) {
    const auto t0 = std::chrono::steady_clock::now();
    r.mesh = mesher.mesh(arr, r.refined_planes, r.curve_resolution);
    const auto t1 = std::chrono::steady_clock::now();
    label_section_mesh(r.mesh, in, threads);
    r.checks = section_plane_check(r.mesh, in);
    const auto t2 = std::chrono::steady_clock::now();
    r.time_mesh += std::chrono::duration<double>(t1 - t0).count();
    r.time_labelling += std::chrono::duration<double>(t2 - t1).count();
    r.rounds = round;
    if (r.ok() || round == max_rounds) return r;
    for (const auto& c : r.checks)
      if (!c.ok && std::find(r.refined_planes.begin(), r.refined_planes.end(), c.plane) ==
                       r.refined_planes.end())
        r.refined_planes.push_back(c.plane);
    std::sort(r.refined_planes.begin(), r.refined_planes.end());
    r.curve_resolution =
        r.curve_resolution == 0 ? 2 * mesher.params.resolution : 2 * r.curve_resolution;
  }
}

/// Throws unless every plane passed the check: the message names the first failing plane and
/// the place.
/// \param r a result of `mesh_and_check`
/// \param where prefix of the error (e.g. the file name)
/// \throws loft::NumericalError naming the plane, the differing labels and the place
template <class Scalar>
void require_plane_check(const SectionMeshing<Scalar>& r,
                         const std::string& where = "loft::sections mesh") {
  for (const auto& c : r.checks)
    if (!c.ok)
      throw NumericalError(where + ": plane " + std::to_string(c.plane),
                           "the mesh does not have the region topology of the curves (" + c.place +
                               ") after " + std::to_string(r.rounds) +
                               " refinement round(s); raise the resolution");
}

}  // namespace loft

#endif  // LOFT_SECTIONS_MESH_LABELS_HPP
