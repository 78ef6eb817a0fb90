/// \file
/// \brief `loft::pl_interface`: the piecewise-linear interface set of a labelled triangulation or
/// tetrahedral mesh (dissertation 3.3.1, "Interface set reconstruction").
#ifndef LOFT_INTERFACE_PL_INTERFACE_HPP
#define LOFT_INTERFACE_PL_INTERFACE_HPP

#include <algorithm>
#include <array>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/labels.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/core/simplicial_complex.hpp"

namespace loft {

/// Where a vertex of a PL interface set lies in the primal complex.
struct PrimalSimplex {
  /// 1: an edge point, 2: a face point (on a triangle), 3: a cell point (inside a tetrahedron).
  int dimension = 0;
  /// The `dimension + 1` primal vertices of the simplex, sorted; unused entries are -1.
  std::array<int, 4> vertices{{-1, -1, -1, -1}};
  /// Index of a top simplex of the mesh that contains the point.
  int simplex = -1;
};

/// Parameters of `loft::pl_interface` (no field can be out of range, so there is no `check()`).
struct PLInterfaceParams {
  /// Validate `F` and `c` (sizes, finiteness). Turn off only for inputs already checked.
  bool check_input = true;
};

/// The former name of `loft::PLInterfaceParams`.
using PLInterfaceOptions [[deprecated("use loft::PLInterfaceParams")]] = PLInterfaceParams;

/// A piecewise-linear interface set: a curve network (K = 2) or a triangle complex (K = 3).
///
/// \tparam Scalar coordinate type
/// \tparam Dim ambient dimension (or `loft::Dynamic`)
/// \tparam K simplex dimension of the primal mesh: 2 gives segments, 3 gives triangles
template <class Scalar, int Dim, int K>
struct PLInterface {
  static_assert(K == 2 || K == 3, "loft::PLInterface: K must be 2 or 3");
  /// `#I × Dim` positions of the interface vertices (edge, face and cell points).
  Eigen::Matrix<Scalar, Eigen::Dynamic, Dim> vertices;
  /// K = 2: `#C × 2` segments; K = 3: `#C × 3` triangles (indices into `vertices`).
  Eigen::Matrix<int, Eigen::Dynamic, K> cells;
  /// `#C × 2`: the two labels each cell separates. Orientation conventions:
  /// - K = 2 in Dim = 2 (planar triangulations, the orientation of each triangle taken into
  ///   account): label `cell_labels(c, 0)` lies to the LEFT of the segment
  ///   `cells(c,0) -> cells(c,1)`.
  /// - K = 3 in Dim = 3: `cell_labels(c, 0) < cell_labels(c, 1)`, and the normal
  ///   \f$(x_1 - x_0) \times (x_2 - x_0)\f$ of triangle `c` points from the region of the
  ///   smaller label `cell_labels(c, 0)` into the region of the larger one. So the triangles
  ///   with label i, flipped where i is the larger label, bound the region of i with outward
  ///   normals. (In other ambient dimensions the labels are still sorted; the vertex order is
  ///   not oriented.)
  Eigen::Matrix<int, Eigen::Dynamic, 2> cell_labels;
  /// `#I` records: the primal simplex each interface vertex lies on.
  std::vector<PrimalSimplex> primal;
  /// `#V` labels of the primal vertices (eq. 2.2, lowest index wins ties).
  Eigen::VectorXi vertex_labels;
};

namespace detail {
/// Collects the points, cells and cell labels of a PL interface set under construction.
template <class Scalar, int Dim>
struct PLBuilder {
  std::vector<Scalar> coords;  // flat, dim per point
  std::vector<PrimalSimplex> primal;
  std::vector<int> cells;
  std::vector<int> cell_labels;
  std::vector<int> edge_point;  // per edge of the complex: its edge point, or -1
  std::vector<Scalar> tmp;      // dim scratch coordinates
  int dim = 0;
  int add_point(const Scalar* x, const PrimalSimplex& p) {
    coords.insert(coords.end(), x, x + dim);
    primal.push_back(p);
    return static_cast<int>(primal.size()) - 1;
  }
  const Scalar* point(int i) const { return coords.data() + static_cast<std::size_t>(i) * dim; }
  /// Adds the centroid of the points `pts[0 .. count)`.
  int centroid_point(const int* pts, int count, const PrimalSimplex& p) {
    for (int d = 0; d < dim; ++d) {
      Scalar sum = 0;
      for (int k = 0; k < count; ++k) sum += point(pts[k])[d];
      tmp[static_cast<std::size_t>(d)] = sum / Scalar(count);
    }
    return add_point(tmp.data(), p);
  }
  /// Adds the cell with the points `pts`, separating labels `l0` and `l1`.
  void emit(std::initializer_list<int> pts, int l0, int l1) {
    for (int q : pts) cells.push_back(q);
    cell_labels.push_back(l0);
    cell_labels.push_back(l1);
  }
  /// Moves the collected points and cells into `out`.
  template <int K>
  void finish(PLInterface<Scalar, Dim, K>& out) {
    const int ni = static_cast<int>(primal.size());
    out.vertices.resize(ni, dim);
    for (int q = 0; q < ni; ++q)
      for (int d = 0; d < dim; ++d) out.vertices(q, d) = point(q)[d];
    const int nc = static_cast<int>(cell_labels.size() / 2);
    out.cells.resize(nc, K);
    out.cell_labels.resize(nc, 2);
    for (int q = 0; q < nc; ++q) {
      for (int k = 0; k < K; ++k) out.cells(q, k) = cells[static_cast<std::size_t>(q) * K + k];
      out.cell_labels(q, 0) = cell_labels[static_cast<std::size_t>(q) * 2];
      out.cell_labels(q, 1) = cell_labels[static_cast<std::size_t>(q) * 2 + 1];
    }
    out.primal = std::move(primal);
  }
};

/// The primal simplex `v[0 .. dimension]` (sorted) of top simplex `s`.
inline PrimalSimplex pl_sorted_primal(int dimension, std::array<int, 4> v, int s) {
  PrimalSimplex p;
  p.dimension = dimension;
  std::sort(v.begin(), v.begin() + dimension + 1);
  p.vertices = v;
  p.simplex = s;
  return p;
}

/// Coordinate `d` of vertex `v` of `mesh` as `Scalar`.
template <class Scalar, class Mesh>
Scalar pl_coord(const Mesh& mesh, int v, int d) {
  return static_cast<Scalar>(mesh_traits<Mesh>::coordinate(mesh, v, d));
}

/// The edge points of `pl_interface`: one on each edge whose end labels differ, at the zero of
/// the linear interpolation of the difference of the two offset functions.
template <class Mesh, class DerivedF, class DerivedC, class Scalar, int Dim>
void pl_edge_points(const Mesh& mesh, const SimplicialComplex& cx,
                    const Eigen::MatrixBase<DerivedF>& F, const Eigen::MatrixBase<DerivedC>& c,
                    const Eigen::VectorXi& L, PLBuilder<Scalar, Dim>& b) {
  const int dim = b.dim;
  b.edge_point.assign(static_cast<std::size_t>(cx.num_edges()), -1);
  std::vector<int> edge_simplex(static_cast<std::size_t>(cx.num_edges()), -1);
  for (int s = 0; s < cx.num_simplices(); ++s)
    for (int l = 0; l < cx.edges_per_simplex(); ++l) edge_simplex[cx.simplex_edge(s, l)] = s;
  for (int e = 0; e < cx.num_edges(); ++e) {
    const int a = cx.edge(e)[0], bb = cx.edge(e)[1];
    const int i = L(a), j = L(bb);
    if (i == j) continue;
    const Scalar da = (F(a, i) + c(i)) - (F(a, j) + c(j));
    const Scalar db = (F(bb, i) + c(i)) - (F(bb, j) + c(j));
    Scalar t = Scalar(0.5);
    if (da - db > Scalar(0)) t = da / (da - db);
    t = std::min(Scalar(1), std::max(Scalar(0), t));
    for (int d = 0; d < dim; ++d)
      b.tmp[static_cast<std::size_t>(d)] =
          (Scalar(1) - t) * pl_coord<Scalar>(mesh, a, d) + t * pl_coord<Scalar>(mesh, bb, d);
    PrimalSimplex p;
    p.dimension = 1;
    p.vertices = {{a, bb, -1, -1}};
    p.simplex = edge_simplex[static_cast<std::size_t>(e)];
    b.edge_point[static_cast<std::size_t>(e)] = b.add_point(b.tmp.data(), p);
  }
}

/// The cells of `pl_interface` for K = 2: a segment per two-label triangle, a junction of three
/// segments per three-label triangle.
template <class Mesh, class Scalar, int Dim>
void pl_triangle_cells(const Mesh& mesh, const SimplicialComplex& cx, const Eigen::VectorXi& L,
                       PLBuilder<Scalar, Dim>& b) {
  auto pos = [&](int v, int d) { return pl_coord<Scalar>(mesh, v, d); };
  for (int s = 0; s < cx.num_simplices(); ++s) {
    const int v[3] = {cx.vertex(s, 0), cx.vertex(s, 1), cx.vertex(s, 2)};
    const int l[3] = {L(v[0]), L(v[1]), L(v[2])};
    if (l[0] == l[1] && l[1] == l[2]) continue;
    bool ccw = true;
    if (b.dim == 2) {
      const Scalar ux = pos(v[1], 0) - pos(v[0], 0), uy = pos(v[1], 1) - pos(v[0], 1);
      const Scalar wx = pos(v[2], 0) - pos(v[0], 0), wy = pos(v[2], 1) - pos(v[0], 1);
      ccw = ux * wy - uy * wx >= Scalar(0);
    }
    // Local edge k joins v[k] and v[(k+1)%3].
    int ep[3];
    for (int k = 0; k < 3; ++k) ep[k] = b.edge_point[cx.simplex_edge(s, k)];
    if (l[0] != l[1] && l[1] != l[2] && l[0] != l[2]) {
      const int fp = b.centroid_point(ep, 3, pl_sorted_primal(2, {{v[0], v[1], v[2], -1}}, s));
      for (int k = 0; k < 3; ++k) {
        const int u = k, w = (k + 1) % 3;
        // In a ccw triangle, the segment face point -> edge point of (u, w) has w on its left.
        if (ccw)
          b.emit({fp, ep[k]}, l[w], l[u]);
        else
          b.emit({fp, ep[k]}, l[u], l[w]);
      }
    } else {
      int lone = 0;
      if (l[1] != l[0] && l[1] != l[2])
        lone = 1;
      else if (l[2] != l[0] && l[2] != l[1])
        lone = 2;
      const int x = (lone + 1) % 3, y = (lone + 2) % 3;
      // Edge (lone, x) is local edge `lone`; edge (y, lone) is local edge `y`.
      const int e_wx = ep[lone], e_wy = ep[y];
      if (ccw)
        b.emit({e_wx, e_wy}, l[lone], l[x]);
      else
        b.emit({e_wx, e_wy}, l[x], l[lone]);
    }
  }
}

/// Emits the K = 3 triangle (q0, q1, q2) that crosses the primal edge (va, vb), labels sorted.
/// Orientation (dim == 3): the normal (q1 - q0) x (q2 - q0) points from the region of the
/// smaller label to the region of the larger one; the triangle crosses the edge at its edge
/// point, so the side of the larger label is the side of that edge's endpoint.
template <class Mesh, class Scalar, int Dim>
void pl_emit_oriented(const Mesh& mesh, const Eigen::VectorXi& L, PLBuilder<Scalar, Dim>& b, int q0,
                      int q1, int q2, int va, int vb) {
  int la = L(va), lb = L(vb);
  if (la > lb) {
    std::swap(la, lb);
    std::swap(va, vb);
  }
  if (b.dim == 3) {
    const Scalar* x0 = b.point(q0);
    const Scalar* x1 = b.point(q1);
    const Scalar* x2 = b.point(q2);
    const Scalar u[3] = {x1[0] - x0[0], x1[1] - x0[1], x1[2] - x0[2]};
    const Scalar w[3] = {x2[0] - x0[0], x2[1] - x0[1], x2[2] - x0[2]};
    const Scalar n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    Scalar dot = 0;
    for (int d = 0; d < 3; ++d)
      dot += n[d] * (pl_coord<Scalar>(mesh, vb, d) - pl_coord<Scalar>(mesh, va, d));
    if (dot < Scalar(0)) std::swap(q1, q2);
  }
  b.emit({q0, q1, q2}, la, lb);
}

/// The cells of `pl_interface` for K = 3: marching tetrahedra in two-label tetrahedra, a fan
/// around a cell point in tetrahedra with three or four labels.
template <class Mesh, class Scalar, int Dim>
void pl_tetrahedron_cells(const Mesh& mesh, const SimplicialComplex& cx, const Eigen::VectorXi& L,
                          PLBuilder<Scalar, Dim>& b) {
  auto emit3 = [&](int q0, int q1, int q2, int va, int vb) {
    pl_emit_oriented(mesh, L, b, q0, q1, q2, va, vb);
  };
  std::vector<int> face_point(static_cast<std::size_t>(cx.num_faces()), -1);
  for (int s = 0; s < cx.num_simplices(); ++s) {
    const int v[4] = {cx.vertex(s, 0), cx.vertex(s, 1), cx.vertex(s, 2), cx.vertex(s, 3)};
    const int l[4] = {L(v[0]), L(v[1]), L(v[2]), L(v[3])};
    int distinct = 1;
    for (int a = 1; a < 4; ++a) {
      bool seen = false;
      for (int bb = 0; bb < a; ++bb) seen = seen || l[bb] == l[a];
      if (!seen) ++distinct;
    }
    if (distinct == 1) continue;
    auto EP = [&](int i, int j) {
      return b.edge_point[cx.simplex_edge(s, SimplicialComplex::local_edge_index3(i, j))];
    };
    if (distinct == 2) {
      int inA[4], nA = 0, inB[4], nB = 0;
      for (int a = 0; a < 4; ++a) {
        if (l[a] == l[0])
          inA[nA++] = a;
        else
          inB[nB++] = a;
      }
      if (nA == 1 || nB == 1) {
        const int w = nA == 1 ? inA[0] : inB[0];
        int o[3], no = 0;
        for (int a = 0; a < 4; ++a)
          if (a != w) o[no++] = a;
        emit3(EP(w, o[0]), EP(w, o[1]), EP(w, o[2]), v[w], v[o[0]]);
      } else {
        const int a0 = inA[0], a1 = inA[1], b0 = inB[0], b1 = inB[1];
        emit3(EP(a0, b0), EP(a0, b1), EP(a1, b1), v[a0], v[b0]);
        emit3(EP(a0, b0), EP(a1, b1), EP(a1, b0), v[a0], v[b0]);
      }
      continue;
    }
    int pts[6], np = 0;
    for (int le = 0; le < 6; ++le) {
      const int q = b.edge_point[cx.simplex_edge(s, le)];
      if (q >= 0) pts[np++] = q;
    }
    const int cp = b.centroid_point(pts, np, pl_sorted_primal(3, {{v[0], v[1], v[2], v[3]}}, s));
    for (int k = 0; k < 4; ++k) {
      int fv[3], nf = 0;
      for (int a = 0; a < 4; ++a)
        if (a != k) fv[nf++] = a;
      const int la = l[fv[0]], lb = l[fv[1]], lc = l[fv[2]];
      if (la == lb && lb == lc) continue;
      if (la != lb && lb != lc && la != lc) {
        const int f = cx.simplex_face(s, k);
        int& fp = face_point[static_cast<std::size_t>(f)];
        if (fp < 0) {
          const int e3[3] = {EP(fv[0], fv[1]), EP(fv[1], fv[2]), EP(fv[0], fv[2])};
          fp =
              b.centroid_point(e3, 3, pl_sorted_primal(2, {{v[fv[0]], v[fv[1]], v[fv[2]], -1}}, s));
        }
        emit3(EP(fv[0], fv[1]), fp, cp, v[fv[0]], v[fv[1]]);
        emit3(EP(fv[1], fv[2]), fp, cp, v[fv[1]], v[fv[2]]);
        emit3(EP(fv[0], fv[2]), fp, cp, v[fv[0]], v[fv[2]]);
      } else {
        // Two labels on the face: the lone vertex and its two bichromatic edges.
        int lone = 0;
        if (lb != la && lb != lc)
          lone = 1;
        else if (lc != la && lc != lb)
          lone = 2;
        const int x = (lone + 1) % 3, y = (lone + 2) % 3;
        emit3(EP(fv[lone], fv[x]), EP(fv[lone], fv[y]), cp, v[fv[lone]], v[fv[x]]);
      }
    }
  }
}
}  // namespace detail

/// The piecewise-linear interface set of the labelling of `mesh` by `F` at offset `c`
/// (dissertation 3.3.1, "Interface set reconstruction"; labels by eq. 2.2).
///
/// - Edge points: on each primal edge `(a, b)` whose labels `i = L(a)`, `j = L(b)` differ, at the
///   zero crossing of the linear interpolation of \f$(F_i + c_i) - (F_j + c_j)\f$ along the edge.
/// - Face points: the centroid of the three edge points of each triangle whose three vertices
///   carry three different labels (no common label).
/// - K = 2: in a triangle with two labels the two edge points are joined by a segment; in a
///   triangle with three labels the face point is joined to each edge point (a junction).
/// - K = 3: a tetrahedron with two labels gives the marching-tetrahedra triangle or quad (split in
///   two triangles); a tetrahedron with three or four labels gets a cell point at the centroid of
///   its edge points and a fan of triangles to it: for each face, the triangle `(edge point, face
///   point, cell point)` per edge of a three-label face, `(edge point, edge point, cell point)`
///   for a two-label face.
///
/// Edge and face points are shared between neighbouring simplices, so the output is watertight
/// wherever the primal complex is closed: every interface edge inside the complex is shared by
/// at least two cells (exactly two away from junctions).
///
/// This overload takes the complex `cx` of `mesh` built once by the caller
/// (`loft::SimplicialComplex(mesh)`), for callers that extract interfaces of one mesh repeatedly;
/// the overload without it builds the complex on every call and gives the same result.
///
/// \tparam Mesh a model of `loft::mesh_traits` with `simplex_dimension` 2 or 3
/// \param mesh the primal complex (`#V` vertices)
/// \param cx `SimplicialComplex(mesh)`
/// \param F `#V × n` per-vertex vector function (n = `NumLabels`, fixed or `loft::Dynamic`)
/// \param c n offsets
/// \param opts options
/// \return the interface set; its `primal` records name the edge/face/cell of each point
/// \throws loft::InvalidInput if `F` has not `#V` rows, sizes disagree or values are not finite,
/// or `cx` is not the complex of `mesh`
template <class Mesh, class DerivedF, class DerivedC>
PLInterface<typename mesh_traits<Mesh>::Scalar, mesh_traits<Mesh>::dimension,
            mesh_traits<Mesh>::simplex_dimension>
pl_interface(const Mesh& mesh, const SimplicialComplex& cx, const Eigen::MatrixBase<DerivedF>& F,
             const Eigen::MatrixBase<DerivedC>& c, const PLInterfaceParams& opts = {}) {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  using Scalar = typename T::Scalar;
  constexpr int Dim = T::dimension;
  constexpr int K = T::simplex_dimension;
  static_assert(K == 2 || K == 3, "loft::pl_interface: simplex_dimension must be 2 or 3");
  const char* where = "loft::pl_interface";
  detail::check_complex_of(cx, mesh, where);
  if (F.rows() != static_cast<Eigen::Index>(T::num_vertices(mesh)))
    throw InvalidInput(where, "F has " + std::to_string(F.rows()) + " rows, the mesh has " +
                                  std::to_string(T::num_vertices(mesh)) + " vertices");
  if (opts.check_input)
    detail::check_labels_input(F, c, where);
  else if (c.size() != F.cols())
    throw InvalidInput(where, "offset vector c and F disagree in size");

  const int nv = cx.num_vertices();
  PLInterface<Scalar, Dim, K> out;
  out.vertex_labels.resize(nv);
  for (int v = 0; v < nv; ++v) out.vertex_labels(v) = detail::label_of(F, c, v);
  const Eigen::VectorXi& L = out.vertex_labels;

  detail::PLBuilder<Scalar, Dim> b;
  b.dim = T::ambient_dimension(mesh);
  b.tmp.resize(static_cast<std::size_t>(b.dim));
  detail::pl_edge_points(mesh, cx, F, c, L, b);
  if constexpr (K == 2)
    detail::pl_triangle_cells(mesh, cx, L, b);
  else
    detail::pl_tetrahedron_cells(mesh, cx, L, b);
  b.finish(out);
  return out;
}

/// The piecewise-linear interface set of the labelling of `mesh` by `F` at offset `c`: as the
/// overload above, with the complex built here (`SimplicialComplex(mesh)`).
/// \throws loft::InvalidInput if `F` has not `#V` rows, sizes disagree or values are not finite,
/// or a simplex of `mesh` repeats a vertex
template <class Mesh, class DerivedF, class DerivedC>
PLInterface<typename mesh_traits<Mesh>::Scalar, mesh_traits<Mesh>::dimension,
            mesh_traits<Mesh>::simplex_dimension>
pl_interface(const Mesh& mesh, const Eigen::MatrixBase<DerivedF>& F,
             const Eigen::MatrixBase<DerivedC>& c, const PLInterfaceParams& opts = {}) {
  LOFT_ASSERT_MESH(Mesh);
  return pl_interface(mesh, SimplicialComplex(mesh), F, c, opts);
}

}  // namespace loft

#endif  // LOFT_INTERFACE_PL_INTERFACE_HPP
