/// \file
/// \brief Per arrangement cell: its local labels, the harmonic vector indicator function on its
/// tetrahedra (dissertation 2.4.1, the random walker of Zou et al. / Grady) with scribbles as
/// extra Dirichlet constraints (2.5), and its boundary loops (`CellLoop`, 2.4.2).
#ifndef LOFT_SECTIONS_CELL_FIELD_HPP
#define LOFT_SECTIONS_CELL_FIELD_HPP

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "loft/core/error.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/simplex_mesh.hpp"
#include "loft/sections/arrangement.hpp"
#include "loft/sections/cell_candidates.hpp"
#include "loft/sections/frontier.hpp"
#include "loft/sections/section_mesh.hpp"
#include "loft/topology/simplicial_complex.hpp"

namespace loft {

/// A labelled point that the user scribbled inside a cell (2.5): it becomes a Dirichlet
/// constraint of that cell's function.
struct Scribble {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< where (must lie strictly inside a cell)
  int label = 0;                                    ///< its global label (>= 0)
};

/// One cell's mesh, labels, harmonic vector function and loops.
///
/// The cell's tetrahedra are copied with local vertex numbers (`vertices` maps back). Its
/// **labels** are those of its boundary vertices (plane and box vertices, `vertex_label`) and
/// of its scribbles, ascending, renumbered 0..K−1. `fixed` holds the local label of every
/// Dirichlet vertex (all boundary vertices and the snapped scribble vertices), -1 for a free
/// vertex. `F` (after `solve_cell_field`) is `#v × K`: one-hot on fixed vertices, harmonic for
/// the unit-weight graph Laplacian of the tetrahedra's edges at free vertices.
struct CellField {
  int cell = -1;                            ///< the arrangement cell
  std::vector<int> labels;                  ///< local label → global label, ascending
  std::vector<int> vertices;                ///< local vertex → `SectionMesh` vertex
  Eigen::MatrixX3d V;                       ///< `#v × 3` local vertex positions
  Eigen::Matrix<int, Eigen::Dynamic, 4> T;  ///< `#t × 4` local tetrahedra
  Eigen::VectorXi fixed;                    ///< `#v` local label of a Dirichlet vertex, -1 if free
  /// Scribble vertices (local ids, ascending): free vertices the scribbles were snapped to.
  std::vector<int> scribble_vertices;
  Eigen::MatrixXd F;  ///< `#v × K` harmonic vector function (empty before solving)
  /// `#v` weights of eq. 2.4: the volume of the tetrahedra incident on a free vertex, 0 on a
  /// fixed one.
  Eigen::VectorXd weights;
  /// The combinatorics of the local tetrahedra (its boundary is the cell's boundary).
  SimplicialComplex complex;
  /// The cell's loops (`cell_loops`), ordered by (label, first segment).
  std::vector<CellLoop> loops;
  /// Number of free (interior, unconstrained) vertices.
  int num_free() const {
    int n = 0;
    for (Eigen::Index v = 0; v < fixed.size(); ++v) n += fixed(v) < 0;
    return n;
  }
  int num_labels() const { return int(labels.size()); }  ///< K
  /// The local index of a global label, or -1.
  int local_label(int global) const {
    const auto it = std::lower_bound(labels.begin(), labels.end(), global);
    return it != labels.end() && *it == global ? int(it - labels.begin()) : -1;
  }
};

/// The loops on the boundary of a cell (see `CellLoop`): for each local label, the segments of
/// the cell's plane faces that have that label on one side, chained at their points (at a point
/// on an arrangement edge the two faces of the cell there continue each other; at a junction
/// the two segments that share the label do). Each loop starts at its smallest segment id and
/// leaves it through its `end` point; loops are ordered by (label, first segment).
///
/// \param arr the arrangement
/// \param net the frontier network of the mesh
/// \param cell the cell
/// \param labels the cell's labels (local → global, ascending)
/// \throws loft::NumericalError if a point of the cell does not have exactly two segment ends
///         of a label (the frontier does not close up into loops)
template <class Scalar>
std::vector<CellLoop> cell_loops(const PlaneArrangement<Scalar>& arr, const FrontierNetwork& net,
                                 int cell, const std::vector<int>& labels) {
  const char* where = "loft::cell_loops";
  std::vector<int> segs;
  for (int f : arr.cells().at(std::size_t(cell)).faces)
    if (std::size_t(f) < net.face_segments.size())
      segs.insert(segs.end(), net.face_segments[std::size_t(f)].begin(),
                  net.face_segments[std::size_t(f)].end());
  std::sort(segs.begin(), segs.end());
  std::vector<CellLoop> out;
  for (std::size_t li = 0; li < labels.size(); ++li) {
    const int g = labels[li];
    // point -> the (segment, end) pairs of label g at it (end 0: start, 1: end)
    std::map<int, std::vector<std::pair<int, int>>> at;
    std::vector<int> mine;
    for (int s : segs) {
      const auto& seg = net.segments[std::size_t(s)];
      if (seg.labels[0] != g && seg.labels[1] != g) continue;
      mine.push_back(s);
      if (seg.closed) continue;
      at[seg.start].push_back({s, 0});
      at[seg.end].push_back({s, 1});
    }
    for (const auto& kv : at)
      if (kv.second.size() != 2)
        throw NumericalError(where, "cell " + std::to_string(cell) + ": point " +
                                        std::to_string(kv.first) + " has " +
                                        std::to_string(kv.second.size()) +
                                        " segment ends of label " + std::to_string(g));
    std::map<int, char> used;
    for (int s : mine) {
      if (used[s]) continue;
      CellLoop loop;
      loop.label = int(li);
      const auto& seg = net.segments[std::size_t(s)];
      if (seg.closed) {
        used[s] = 1;
        loop.segments.push_back(s);
        out.push_back(std::move(loop));
        continue;
      }
      int cur = s, leave = 1;  // leave through the end point
      for (;;) {
        used[cur] = 1;
        loop.segments.push_back(cur);
        const auto& cs = net.segments[std::size_t(cur)];
        const int p = leave ? cs.end : cs.start;
        const auto& ends = at[p];
        const auto other = ends[0] == std::make_pair(cur, leave) ? ends[1] : ends[0];
        if (other.first == s) break;
        if (used[other.first])
          throw NumericalError(where, "cell " + std::to_string(cell) + ": the segments of label " +
                                          std::to_string(g) + " do not close up into loops");
        cur = other.first;
        leave = 1 - other.second;
      }
      out.push_back(std::move(loop));
    }
  }
  return out;
}

/// Copies the tetrahedra of one cell with local numbering, finds its labels (those of its
/// boundary vertices and of `scribbles` in it), sets the Dirichlet labels and the weights, and
/// the loops when `net` is given. The function is not solved yet (`solve_cell_field`).
///
/// **Scribbles** are snapped to the nearest free vertex of the cell (no tetrahedron is split, so
/// the cell's boundary mesh, and its neighbours, stay as they are); a scribble that lies
/// outside the cell, or within `1e-9 ·` box diagonal of its boundary, is rejected. Two scribbles
/// snapped to the same vertex must agree on the label. Scribbles of other cells are ignored.
///
/// \throws loft::InvalidInput on a scribble on the cell's boundary, with a negative label, two
///         disagreeing scribbles on one vertex, or a cell without free vertices to snap to;
///         loft::NumericalError if a boundary vertex of the cell has no label
template <class Scalar>
CellField make_cell_field(const PlaneArrangement<Scalar>& arr, const SectionMesh<Scalar>& m,
                          int cell, const FrontierNetwork* net = nullptr,
                          const std::vector<Scribble>& scribbles = {}) {
  const char* where = "loft::make_cell_field";
  if (m.vertex_label.size() != m.V.rows()) throw LogicError(where, "the mesh is not labelled");
  CellField c;
  c.cell = cell;
  std::vector<int> local(std::size_t(m.V.rows()), -1);
  std::vector<int> tets;
  for (int t = 0; t < m.num_tets(); ++t)
    if (m.tet_cell(t) == cell) tets.push_back(t);
  c.T.resize(Eigen::Index(tets.size()), 4);
  for (std::size_t i = 0; i < tets.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      const int v = m.T(tets[i], k);
      if (local[std::size_t(v)] < 0) {
        local[std::size_t(v)] = int(c.vertices.size());
        c.vertices.push_back(v);
      }
      c.T(Eigen::Index(i), k) = local[std::size_t(v)];
    }
  const Eigen::Index nv = Eigen::Index(c.vertices.size());
  c.V.resize(nv, 3);
  for (Eigen::Index v = 0; v < nv; ++v)
    c.V.row(v) = m.V.row(c.vertices[std::size_t(v)]).template cast<double>();
  // boundary vertices: on a tet face that belongs to one tet of the cell
  c.complex = SimplicialComplex(SimplexMesh<double, 3, 3, int>(c.V, c.T));
  std::vector<char> boundary(std::size_t(nv), 0);
  for (Eigen::Index v = 0; v < nv; ++v)
    boundary[std::size_t(v)] = c.complex.is_boundary_vertex(int(v));
  std::vector<int> glabel(std::size_t(nv), -1);
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (!boundary[std::size_t(v)]) continue;
    const int l = m.vertex_label(c.vertices[std::size_t(v)]);
    if (l < 0)
      throw NumericalError(where, "cell " + std::to_string(cell) + ": boundary vertex " +
                                      std::to_string(c.vertices[std::size_t(v)]) + " has no label");
    glabel[std::size_t(v)] = l;
  }
  // scribbles of this cell, snapped to the nearest free vertex
  const double eps = 1e-9 * double((arr.box_hi() - arr.box_lo()).norm());
  for (std::size_t k = 0; k < scribbles.size(); ++k) {
    const Scribble& s = scribbles[k];
    const std::string ws = std::string(where) + ": scribble " + std::to_string(k);
    if (s.label < 0) throw InvalidInput(ws, "label must be >= 0");
    const Eigen::Matrix<Scalar, 3, 1> x = s.point.template cast<Scalar>();
    if (arr.cell_of(x) != cell) continue;
    for (int f : arr.cells()[std::size_t(cell)].faces) {
      const int wall = arr.faces()[std::size_t(f)].wall;
      if (std::abs(double(arr.wall_normal(wall).dot(x) - arr.wall_offset(wall))) <= eps)
        throw InvalidInput(ws, "lies on the boundary of cell " + std::to_string(cell));
    }
    int best = -1;
    double bd = std::numeric_limits<double>::max();
    for (Eigen::Index v = 0; v < nv; ++v) {
      if (boundary[std::size_t(v)]) continue;
      const double d = (c.V.row(v).transpose() - s.point).squaredNorm();
      if (d < bd) bd = d, best = int(v);
    }
    if (best < 0)
      throw InvalidInput(ws, "cell " + std::to_string(cell) + " has no free vertex to snap to");
    if (glabel[std::size_t(best)] >= 0 && glabel[std::size_t(best)] != s.label)
      throw InvalidInput(ws, "snaps to the vertex of another scribble with a different label");
    glabel[std::size_t(best)] = s.label;
    c.scribble_vertices.push_back(best);
  }
  std::sort(c.scribble_vertices.begin(), c.scribble_vertices.end());
  c.scribble_vertices.erase(std::unique(c.scribble_vertices.begin(), c.scribble_vertices.end()),
                            c.scribble_vertices.end());
  for (int l : glabel)
    if (l >= 0) c.labels.push_back(l);
  std::sort(c.labels.begin(), c.labels.end());
  c.labels.erase(std::unique(c.labels.begin(), c.labels.end()), c.labels.end());
  c.fixed = Eigen::VectorXi::Constant(nv, -1);
  for (Eigen::Index v = 0; v < nv; ++v)
    if (glabel[std::size_t(v)] >= 0) c.fixed(v) = c.local_label(glabel[std::size_t(v)]);
  c.weights = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index t = 0; t < c.T.rows(); ++t) {
    const Eigen::Vector3d a = c.V.row(c.T(t, 0)).transpose();
    const double vol = std::abs((c.V.row(c.T(t, 1)).transpose() - a)
                                    .cross(c.V.row(c.T(t, 2)).transpose() - a)
                                    .dot(c.V.row(c.T(t, 3)).transpose() - a)) /
                       6;
    for (int k = 0; k < 4; ++k) c.weights(c.T(t, k)) += vol;
  }
  for (Eigen::Index v = 0; v < nv; ++v)
    if (c.fixed(v) >= 0) c.weights(v) = 0;
  if (net) c.loops = cell_loops(arr, *net, cell, c.labels);
  return c;
}

/// Solves the harmonic vector function of a cell (2.4.1): the graph Laplacian of the cell's
/// tetrahedron edges with unit weights (each edge once), Dirichlet on the fixed vertices (the
/// one-hot vector of their label), one sparse LDLᵀ factorisation (Eigen `SimplicialLDLT`) of
/// the free block and K−1 solves (labels 1..K−1); `f_0 = 1 − Σ_{i≥1} f_i`. A cell with one
/// label gets the constant function; a cell without free vertices needs no solve.
/// \throws loft::NumericalError if the factorisation fails (a free vertex set not connected to
///         any fixed vertex)
inline void solve_cell_field(CellField& c) {
  const Eigen::Index nv = c.V.rows();
  const int K = c.num_labels();
  c.F = Eigen::MatrixXd::Zero(nv, std::max(K, 1));
  std::vector<int> idx(std::size_t(nv), -1);
  int nfree = 0;
  for (Eigen::Index v = 0; v < nv; ++v)
    if (c.fixed(v) < 0)
      idx[std::size_t(v)] = nfree++;
    else
      c.F(v, c.fixed(v)) = 1;
  if (K <= 1) {
    c.F.col(0).setOnes();
    return;
  }
  if (nfree == 0) return;
  // the edges of the complex, each once
  if (c.complex.num_vertices() != int(nv))
    c.complex = SimplicialComplex(SimplexMesh<double, 3, 3, int>(c.V, c.T));
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(std::size_t(c.complex.num_edges()) * 2);
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(nfree);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(nfree, K - 1);
  for (int ei = 0; ei < c.complex.num_edges(); ++ei) {
    const std::pair<int, int> e(c.complex.edge(ei)[0], c.complex.edge(ei)[1]);
    const int a = idx[std::size_t(e.first)], b = idx[std::size_t(e.second)];
    if (a >= 0) diag(a) += 1;
    if (b >= 0) diag(b) += 1;
    if (a >= 0 && b >= 0) {
      trip.emplace_back(std::max(a, b), std::min(a, b), -1.0);  // lower triangle
    } else if (a >= 0) {
      const int l = c.fixed(e.second);
      if (l > 0) B(a, l - 1) += 1;
    } else if (b >= 0) {
      const int l = c.fixed(e.first);
      if (l > 0) B(b, l - 1) += 1;
    }
  }
  for (int i = 0; i < nfree; ++i) trip.emplace_back(i, i, diag(i));
  Eigen::SparseMatrix<double> A(nfree, nfree);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt(A);
  if (ldlt.info() != Eigen::Success)
    throw NumericalError("loft::solve_cell_field",
                         "cell " + std::to_string(c.cell) +
                             ": the Laplacian of the free vertices could not be factorised");
  const Eigen::MatrixXd X = ldlt.solve(B);
  for (Eigen::Index v = 0; v < nv; ++v) {
    const int i = idx[std::size_t(v)];
    if (i < 0) continue;
    double sum = 0;
    for (int l = 1; l < K; ++l) {
      c.F(v, l) = X(i, l - 1);
      sum += X(i, l - 1);
    }
    c.F(v, 0) = 1 - sum;
  }
}

/// The fields of all cells (`make_cell_field` + `solve_cell_field`), cells in parallel (largest
/// first, each on one thread).
/// \param threads worker threads (0: all cores)
/// \throws as `make_cell_field` and `solve_cell_field`
template <class Scalar>
std::vector<CellField> cell_fields(const PlaneArrangement<Scalar>& arr,
                                   const SectionMesh<Scalar>& m, const FrontierNetwork& net,
                                   const std::vector<Scribble>& scribbles = {}, int threads = 0) {
  const std::size_t nc = arr.cells().size();
  std::vector<CellField> out(nc);
  std::vector<int> size(nc, 0);
  for (int t = 0; t < m.num_tets(); ++t) ++size[std::size_t(m.tet_cell(t))];
  std::vector<int> order(nc);
  for (std::size_t i = 0; i < nc; ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return size[std::size_t(a)] > size[std::size_t(b)]; });
  if (threads <= 0) threads = default_thread_count();
  std::atomic<std::size_t> next(0);
  parallel_for(
      0, std::min<std::ptrdiff_t>(threads, std::ptrdiff_t(nc)),
      [&](std::ptrdiff_t, std::ptrdiff_t) {
        for (std::size_t k = next++; k < nc; k = next++) {
          const int c = order[k];
          out[std::size_t(c)] = make_cell_field(arr, m, c, &net, scribbles);
          solve_cell_field(out[std::size_t(c)]);
        }
      },
      threads, 1);
  return out;
}

}  // namespace loft

#endif  // LOFT_SECTIONS_CELL_FIELD_HPP
