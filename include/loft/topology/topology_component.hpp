/// \file
/// \brief `loft::TopologyComponent`: one connected component of the topology of a label
/// (dissertation 2.3.2; appendix A for the Euler characteristic and genus of a surface with
/// boundary). Included by `loft/topology/label_topology.hpp`.
#ifndef LOFT_TOPOLOGY_TOPOLOGY_COMPONENT_HPP
#define LOFT_TOPOLOGY_TOPOLOGY_COMPONENT_HPP

#include <tuple>

namespace loft {

/// One connected component of the topology of a label.
///
/// - K = 3: a connected component of the surface bounding the label's region, taken as the
///   marching-tetrahedra surface of the label's indicator (so non-manifold touching of the region
///   is resolved consistently). `vertices/edges/faces` count its cells (edge points, segments on
///   primal faces, one triangle or quad per primal tetrahedron), `boundary_loops` the closed
///   curves where it meets the boundary of the complex, and
///   \f$g = (2 - \chi - b)/2\f$.
/// - K = 2: a connected component of the label's region (the union of the label's vertices,
///   edges and triangles, which the region deformation-retracts onto). `euler` is its Euler
///   characteristic; for a planar complex (a triangulated polygon) the region component has
///   `holes = 1 − χ` holes and `boundary_loops = holes + 1`; `genus` is 0.
struct TopologyComponent {
  int vertices = 0;        ///< number of vertices of the component's cell complex
  int edges = 0;           ///< number of edges
  int faces = 0;           ///< number of faces (K = 3: polygons; K = 2: triangles)
  int euler = 0;           ///< Euler characteristic V − E + F
  int boundary_loops = 0;  ///< boundary curves (see above)
  int genus = 0;           ///< genus (K = 3), 0 for K = 2
  /// Holes of a planar region component (K = 2): `1 − euler`. For K = 3: 0.
  int holes = 0;
  /// Orders components by (genus, boundary_loops, holes).
  bool operator<(const TopologyComponent& o) const {
    return std::tie(genus, boundary_loops, holes) < std::tie(o.genus, o.boundary_loops, o.holes);
  }
};

}  // namespace loft

#endif  // LOFT_TOPOLOGY_TOPOLOGY_COMPONENT_HPP
