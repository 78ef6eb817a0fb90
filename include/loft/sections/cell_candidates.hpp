/// \file
/// \brief The per-cell topology candidates of the reconstruction from cross-sections
/// (dissertation 2.4.1) and the frontier network they are expressed in: the contract between
/// the enumeration (part 2, which fills these types) and the selection (part 3, which reads
/// them). Plain data only; the computations live in other headers of the module.
///
/// The model (2.4.2, "overlapping loops"): the labelled plane triangles of a `SectionMesh`
/// carry, on each arrangement face, a *frontier* between vertices of different labels (dual
/// edges crossing the bichromatic mesh edges, through the barycentre of a three-label
/// triangle). The frontier is cut into **segments** at **points** where it meets an
/// arrangement edge or where three or more labels meet inside a face. Points and segments are
/// global: a face is shared by the two cells on either side of it, an arrangement edge by all
/// the cells around it, so neighbouring cells see the same ids. On the boundary of one cell,
/// the region of each label is bounded by closed **loops**, each a cyclic sequence of segments;
/// every segment of the cell's boundary lies in exactly one loop of each of its two labels.
/// A **candidate** of a cell is one interface set inside it, identified per label by how it
/// groups the cell's loops into connected surface **patches** and the Euler characteristic of
/// each patch.
#ifndef LOFT_SECTIONS_CELL_CANDIDATES_HPP
#define LOFT_SECTIONS_CELL_CANDIDATES_HPP

#include <algorithm>
#include <array>
#include <vector>

#include <Eigen/Core>

namespace loft {

/// A point of the frontier network: where the frontier meets an arrangement edge, or a junction
/// of three or more labels inside a face.
struct FrontierPoint {
  int edge = -1;  ///< the arrangement edge it lies on, or -1 for a junction inside a face
  int face = -1;  ///< for a junction inside a face: that face; else -1
  /// Where it is in the mesh: on an arrangement edge, the two `SectionMesh` vertices of the
  /// bichromatic mesh edge it halves (ascending; `{-1, -1}` for a junction); a junction lies at
  /// the barycentre of `triangle`.
  std::array<int, 2> mesh_edge{{-1, -1}};
  int triangle = -1;  ///< for a junction: the row of `SectionMesh::plane_triangles`; else -1
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< its position
};

/// A maximal piece of the frontier inside one arrangement face between two labels: a polyline
/// from one `FrontierPoint` to another, or a closed curve inside the face.
struct FrontierSegment {
  int face = -1;  ///< the arrangement face
  /// The two global labels on its sides, ascending (`labels[0] < labels[1]`).
  std::array<int, 2> labels{{0, 0}};
  int start = -1;       ///< the point it starts at (-1 when `closed`)
  int end = -1;         ///< the point it ends at (-1 when `closed`); may equal `start`
  bool closed = false;  ///< a closed curve inside the face without any point
  /// The bichromatic mesh edges it crosses, in order (pairs of `SectionMesh` vertex ids,
  /// ascending within a pair): its geometry, and the key that makes the two cells on either
  /// side of the face agree.
  std::vector<std::array<int, 2>> mesh_edges;
};

/// The frontier of a labelled `SectionMesh`, cut at arrangement edges and junctions.
struct FrontierNetwork {
  std::vector<FrontierPoint> points;      ///< all points
  std::vector<FrontierSegment> segments;  ///< all segments
  /// Per arrangement face, the ids of its segments, ascending (faces of the box have none: the
  /// box is labelled 0).
  std::vector<std::vector<int>> face_segments;
  /// Per plane triangle (row of `SectionMesh::plane_triangles`), its arrangement face (added by
  /// part 2: `frontier_network` fills it; empty when not computed).
  Eigen::VectorXi triangle_face;
};

/// A closed loop on the boundary of a cell: a boundary curve of one label's region there.
struct CellLoop {
  int label = 0;  ///< the cell-local label whose region it bounds (see `CellCandidates::labels`)
  /// Its segments (ids into `FrontierNetwork::segments`) in cyclic order. A closed segment is a
  /// loop of its own (one id).
  std::vector<int> segments;
};

/// One connected surface of one label inside a cell: a component of the boundary, relative to
/// the cell's interior, of that label's region.
struct CandidatePatch {
  std::vector<int> loops;  ///< the cell loops it is bounded by (ids into `CellCandidates::loops`),
                           ///< ascending, non-empty
  /// Its Euler characteristic as a surface with boundary (`2 − 2·genus − loops.size()`): a disk
  /// 1, an annulus 0.
  int euler = 1;
};

/// One candidate interface set of a cell.
struct CellCandidate {
  double score = 0;        ///< eq. 2.4, higher is better
  Eigen::VectorXd offset;  ///< the offset vector it was sampled at (cell-local labels, size K)
  int rank = 0;            ///< its place in the cell's ranking, 0 = best score
  /// Per cell-local label, its patches, ordered by their smallest loop id. The identity of the
  /// candidate is this grouping (with each patch's `euler`): two candidates of one cell with
  /// equal `patches` are the same candidate.
  std::vector<std::vector<CandidatePatch>> patches;
  /// Per cell-local label, the genera of its **closed components** inside the cell (surfaces
  /// that touch no loop: an island or a cavity of the label), ascending. Empty (or all lists
  /// empty) for an admissible candidate; only a `fallback` has entries. The selection counts each
  /// as a closed surface of its label. Part of the identity, like `patches`.
  std::vector<std::vector<int>> closed_genera;
  /// The zero-offset sample kept although it is not admissible (every sample of the cell was
  /// dropped by the first pruning of 2.4.2): it may contain a patch of genus > 0 (in `patches`)
  /// or closed components (in `closed_genera`); the selection sees both.
  bool fallback = false;

  /// The closed genera of local label `k` (empty when `closed_genera` has no entry for it).
  const std::vector<int>& closed_of(int k) const {
    static const std::vector<int> none;
    return k >= 0 && static_cast<std::size_t>(k) < closed_genera.size()
               ? closed_genera[static_cast<std::size_t>(k)]
               : none;
  }
};

/// Everything the selection needs of one arrangement cell.
struct CellCandidates {
  int cell = -1;  ///< the arrangement cell
  /// Cell-local label → global label, ascending: the labels present on the cell's boundary.
  std::vector<int> labels;
  std::vector<CellLoop> loops;  ///< the loops on its boundary
  /// Its candidates by rank (`candidates[r].rank == r`). Empty for a cell with one label (no
  /// interface inside: the selection treats it as one choice without patches).
  std::vector<CellCandidate> candidates;

  /// Number of cell-local labels `K`.
  int num_labels() const { return static_cast<int>(labels.size()); }
  /// Whether the cell has a single label (then there is nothing to choose).
  bool single_label() const { return labels.size() == 1; }
  /// The cell-local index of a global label, or -1 if the label is not on this cell's boundary.
  int local_label(int global) const {
    const auto it = std::lower_bound(labels.begin(), labels.end(), global);
    return it != labels.end() && *it == global ? static_cast<int>(it - labels.begin()) : -1;
  }
};

}  // namespace loft

#endif  // LOFT_SECTIONS_CELL_CANDIDATES_HPP
