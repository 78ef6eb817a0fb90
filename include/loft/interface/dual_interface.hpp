/// \file
/// \brief `loft::dual_interface`: the piecewise-constant interface set of a labelled complex, made
/// of the cells of the dual complex that separate differently labelled vertices (dissertation
/// 2.3.2, "Discretization", fig. 2.4b).
#ifndef LOFT_INTERFACE_DUAL_INTERFACE_HPP
#define LOFT_INTERFACE_DUAL_INTERFACE_HPP

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/interface/pl_interface.hpp"

namespace loft {

/// Parameters of `loft::dual_interface` (no field can be out of range, so there is no `check()`).
struct DualInterfaceParams {
  /// K = 3: also split every dual polygon into triangles (a fan around the midpoint of its primal
  /// edge), filling `triangles` and `triangle_labels`.
  bool triangulate = false;
};

/// The former name of `loft::DualInterfaceParams`.
using DualInterfaceOptions [[deprecated("use loft::DualInterfaceParams")]] = DualInterfaceParams;

/// A piecewise-constant (dual) interface set: one dual cell per primal edge whose endpoints carry
/// different labels. K = 2: segments (polylines dual to triangle edges); K = 3: polygons dual to
/// tetrahedron edges.
template <class Scalar, int Dim, int K>
struct DualInterface {
  /// `#D × Dim` dual vertices: barycentres of primal simplices (K-simplices inside the complex;
  /// on its boundary also barycentres of boundary (K−1)-faces and midpoints of boundary edges).
  Eigen::Matrix<Scalar, Eigen::Dynamic, Dim> vertices;
  /// `#D` records: the primal simplex each dual vertex is the barycentre of.
  std::vector<PrimalSimplex> primal;
  /// `#P + 1` offsets into `polygon_vertices` (CSR): polygon p is made of the entries
  /// `polygon_vertices[k]` for `polygon_offsets[p] <= k < polygon_offsets[p+1]`, in cyclic order.
  /// For K = 3 in Dim = 3 the order is such that the polygon's normal (right-hand rule) points from
  /// the primal edge's first vertex `a` to `b`, i.e. from the region of `polygon_labels(p, 0)` into
  /// that of `polygon_labels(p, 1)`.
  std::vector<int> polygon_offsets{0};
  /// Concatenated vertex indices of all polygons (segments when K = 2).
  std::vector<int> polygon_vertices;
  /// `#P × 2`: the primal edge `(a, b)`, `a < b`, each polygon is dual to.
  Eigen::Matrix<int, Eigen::Dynamic, 2> polygon_edges;
  /// `#P × 2`: the labels `(L(a), L(b))` the polygon separates. For K = 2 in Dim = 2 each segment
  /// is oriented so that `a`, hence label `polygon_labels(p, 0)`, lies on its LEFT.
  Eigen::Matrix<int, Eigen::Dynamic, 2> polygon_labels;
  /// K = 3 with `triangulate`: `#T × 3` triangles of the polygons, oriented as their polygons
  /// (Dim = 3: normal from `polygon_labels(p, 0)` to `polygon_labels(p, 1)`).
  Eigen::Matrix<int, Eigen::Dynamic, 3> triangles;
  /// K = 3 with `triangulate`: `#T × 2` labels of each triangle (those of its polygon).
  Eigen::Matrix<int, Eigen::Dynamic, 2> triangle_labels;
  /// Number of polygons `#P`.
  int num_polygons() const { return static_cast<int>(polygon_offsets.size()) - 1; }
};

namespace detail {
/// The dual vertices of `dual_interface` under construction: barycentres of primal simplices,
/// each made once and shared.
template <class Mesh, int K>
struct DualBuilder {
  using T = mesh_traits<Mesh>;
  using Scalar = typename T::Scalar;
  const Mesh& mesh;
  const SimplicialComplex& cx;
  DualInterface<Scalar, T::dimension, K>& out;
  int dim;
  std::vector<Scalar> coords;  // flat, dim per dual vertex
  std::vector<int> simplex_dual, edge_dual, face_dual;

  DualBuilder(const Mesh& m, const SimplicialComplex& c, DualInterface<Scalar, T::dimension, K>& o)
      : mesh(m),
        cx(c),
        out(o),
        dim(T::ambient_dimension(m)),
        simplex_dual(static_cast<std::size_t>(c.num_simplices()), -1),
        edge_dual(static_cast<std::size_t>(c.num_edges()), -1),
        face_dual(static_cast<std::size_t>(K == 3 ? c.num_faces() : 0), -1) {}
  Scalar coord(int v, int d) const { return static_cast<Scalar>(T::coordinate(mesh, v, d)); }
  const Scalar* point(int q) const { return &coords[static_cast<std::size_t>(q * dim)]; }
  /// Adds the barycentre of the primal vertices `v[0 .. count)`, in top simplex `s`.
  int add_bary(const int* v, int count, int s) {
    for (int d = 0; d < dim; ++d) {
      Scalar sum = 0;
      for (int k = 0; k < count; ++k) sum += coord(v[k], d);
      coords.push_back(sum / Scalar(count));
    }
    PrimalSimplex p;
    p.dimension = count - 1;
    for (int k = 0; k < count; ++k) p.vertices[static_cast<std::size_t>(k)] = v[k];
    std::sort(p.vertices.begin(), p.vertices.begin() + count);
    p.simplex = s;
    out.primal.push_back(p);
    return static_cast<int>(out.primal.size()) - 1;
  }
  int simplex_point(int s) {
    int& d = simplex_dual[static_cast<std::size_t>(s)];
    if (d < 0) {
      int v[4];
      for (int k = 0; k <= K; ++k) v[k] = cx.vertex(s, k);
      d = add_bary(v, K + 1, s);
    }
    return d;
  }
  int edge_point(int e, int s) {
    int& d = edge_dual[static_cast<std::size_t>(e)];
    if (d < 0) d = add_bary(cx.edge(e).data(), 2, s);
    return d;
  }
  int face_point(int f, int s) {
    int& d = face_dual[static_cast<std::size_t>(f)];
    if (d < 0) d = add_bary(cx.face(f).data(), 3, s);
    return d;
  }
};

/// The top simplices incident to every edge of `cx`, as CSR (`off`, `inc`).
inline void dual_edge_simplices(const SimplicialComplex& cx, std::vector<int>& off,
                                std::vector<int>& inc) {
  const int ne_local = cx.edges_per_simplex();
  off.assign(static_cast<std::size_t>(cx.num_edges()) + 1, 0);
  for (int s = 0; s < cx.num_simplices(); ++s)
    for (int l = 0; l < ne_local; ++l) ++off[static_cast<std::size_t>(cx.simplex_edge(s, l)) + 1];
  for (int e = 0; e < cx.num_edges(); ++e) off[e + 1] += off[e];
  inc.assign(static_cast<std::size_t>(off.back()), 0);
  std::vector<int> fill(off.begin(), off.end() - 1);
  for (int s = 0; s < cx.num_simplices(); ++s)
    for (int l = 0; l < ne_local; ++l)
      inc[static_cast<std::size_t>(fill[static_cast<std::size_t>(cx.simplex_edge(s, l))]++)] = s;
}

/// K = 2: the segment dual to edge `e` = (a, b) with incident triangles `first[0 .. count)`,
/// with `a` on its left in Dim = 2.
template <class Mesh>
std::vector<int> dual_segment(DualBuilder<Mesh, 2>& B, int e, int a, const int* first, int count) {
  using Scalar = typename DualBuilder<Mesh, 2>::Scalar;
  std::vector<int> poly;
  if (count == 2) {
    poly = {B.simplex_point(first[0]), B.simplex_point(first[1])};
  } else {
    poly = {B.simplex_point(first[0]), B.edge_point(e, first[0])};
  }
  if (B.dim == 2) {
    const Scalar* p0 = B.point(poly[0]);
    const Scalar* p1 = B.point(poly[1]);
    const Scalar dx = p1[0] - p0[0];
    const Scalar dy = p1[1] - p0[1];
    const Scalar rx = B.coord(a, 0) - p0[0];
    const Scalar ry = B.coord(a, 1) - p0[1];
    if (dx * ry - dy * rx < 0) std::swap(poly[0], poly[1]);
  }
  return poly;
}

/// K = 3: the polygon dual to edge `e` = (a, b): the barycentres of its tetrahedra
/// `first[0 .. count)` in cyclic order through their shared faces, closed on the boundary by
/// two face barycentres and the edge midpoint (then last); sets `boundary`.
template <class Mesh>
std::vector<int> dual_ring(DualBuilder<Mesh, 3>& B, int e, int a, int b, const int* first,
                           int count, bool& boundary) {
  const SimplicialComplex& cx = B.cx;
  std::vector<std::array<int, 3>> ring(static_cast<std::size_t>(count));  // tet, face0, face1
  for (int k = 0; k < count; ++k) {
    int f[2], n = 0;
    for (int j = 0; j < 4; ++j) {
      const int v = cx.vertex(first[k], j);
      if (v != a && v != b) f[n++] = cx.simplex_face(first[k], j);
    }
    ring[static_cast<std::size_t>(k)] = {first[k], f[0], f[1]};
  }
  int start = 0, start_face = ring[0][1];
  boundary = false;
  for (int k = 0; k < count && !boundary; ++k)
    for (int j = 1; j <= 2; ++j)
      if (cx.face_simplex_count(ring[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)]) ==
          1) {
        start = k;
        start_face = ring[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
        boundary = true;
        break;
      }
  std::vector<int> poly;
  std::vector<char> used(static_cast<std::size_t>(count), 0);
  int cur = start, entry = start_face, last_face = -1;
  if (boundary) poly.push_back(B.face_point(start_face, ring[static_cast<std::size_t>(start)][0]));
  for (int step = 0; step < count; ++step) {
    used[static_cast<std::size_t>(cur)] = 1;
    const auto& r = ring[static_cast<std::size_t>(cur)];
    poly.push_back(B.simplex_point(r[0]));
    const int exit = r[1] == entry ? r[2] : r[1];
    last_face = exit;
    int next = -1;
    for (int k = 0; k < count; ++k)
      if (!used[static_cast<std::size_t>(k)] && (ring[static_cast<std::size_t>(k)][1] == exit ||
                                                 ring[static_cast<std::size_t>(k)][2] == exit))
        next = k;
    if (next < 0) break;
    entry = exit;
    cur = next;
  }
  for (int k = 0; k < count; ++k)
    if (!used[static_cast<std::size_t>(k)])
      throw InvalidInput("loft::dual_interface", "the tetrahedra around edge (" +
                                                     std::to_string(a) + ", " + std::to_string(b) +
                                                     ") do not form a manifold fan");
  if (boundary) {
    poly.push_back(B.face_point(last_face, ring[static_cast<std::size_t>(cur)][0]));
    poly.push_back(B.edge_point(e, first[0]));
  }
  return poly;
}

/// K = 3, Dim = 3: reverses the ring `poly` (all but the closing edge midpoint of a boundary
/// chain, which stays last) when its Newell normal does not point from `a` to `b`.
template <class Mesh>
void dual_orient_ring(const DualBuilder<Mesh, 3>& B, int a, int b, int mid_needed,
                      std::vector<int>& poly) {
  using Scalar = typename DualBuilder<Mesh, 3>::Scalar;
  Scalar nrm[3] = {0, 0, 0};
  const std::size_t m = poly.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Scalar* p0 = B.point(poly[k]);
    const Scalar* p1 = B.point(poly[(k + 1) % m]);
    nrm[0] += (p0[1] - p1[1]) * (p0[2] + p1[2]);
    nrm[1] += (p0[2] - p1[2]) * (p0[0] + p1[0]);
    nrm[2] += (p0[0] - p1[0]) * (p0[1] + p1[1]);
  }
  Scalar dot = 0;
  for (int d = 0; d < 3; ++d) dot += nrm[d] * (B.coord(b, d) - B.coord(a, d));
  if (dot < 0) std::reverse(poly.begin(), poly.end() - mid_needed);
}

/// Copies the flat polygon labels / edges and triangles into `out`, and the dual vertices.
template <class Mesh, int K>
void dual_finish(const DualBuilder<Mesh, K>& B, const std::vector<int>& pl,
                 const std::vector<int>& pe, const std::vector<int>& tris,
                 const std::vector<int>& tl) {
  auto& out = B.out;
  const int dim = B.dim;
  const int nd = static_cast<int>(out.primal.size());
  out.vertices.resize(nd, dim);
  for (int q = 0; q < nd; ++q)
    for (int d = 0; d < dim; ++d)
      out.vertices(q, d) = B.coords[static_cast<std::size_t>(q * dim + d)];
  const int np = out.num_polygons();
  out.polygon_labels.resize(np, 2);
  out.polygon_edges.resize(np, 2);
  for (int p = 0; p < np; ++p) {
    out.polygon_labels(p, 0) = pl[static_cast<std::size_t>(2 * p)];
    out.polygon_labels(p, 1) = pl[static_cast<std::size_t>(2 * p + 1)];
    out.polygon_edges(p, 0) = pe[static_cast<std::size_t>(2 * p)];
    out.polygon_edges(p, 1) = pe[static_cast<std::size_t>(2 * p + 1)];
  }
  const int nt = static_cast<int>(tl.size() / 2);
  out.triangles.resize(nt, 3);
  out.triangle_labels.resize(nt, 2);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) out.triangles(t, k) = tris[static_cast<std::size_t>(3 * t + k)];
    out.triangle_labels(t, 0) = tl[static_cast<std::size_t>(2 * t)];
    out.triangle_labels(t, 1) = tl[static_cast<std::size_t>(2 * t + 1)];
  }
}
}  // namespace detail

/// The dual (piecewise-constant) interface set of the labelling `L` of `mesh` (2.3.2, fig. 2.4b):
/// the union of the dual cells that are faces of two dual cells (of primal vertices) with
/// different labels. Dual vertices lie at the barycentres of their primal simplices.
///
/// For K = 3 the polygon dual to an interior edge joins the barycentres of the tetrahedra around
/// the edge in cyclic order; for a boundary edge the chain is closed by the barycentres of the two
/// boundary faces and the edge midpoint. For K = 2 the segment dual to an interior edge joins the
/// barycentres of its two triangles; a boundary edge gives the segment from its triangle's
/// barycentre to its midpoint.
///
/// This overload takes the complex `cx` of `mesh` built once by the caller
/// (`loft::SimplicialComplex(mesh)`); the overload without it builds the complex on every call
/// and gives the same result.
///
/// \tparam Mesh a model of `loft::mesh_traits` with `simplex_dimension` 2 or 3
/// \param cx `SimplicialComplex(mesh)`
/// \param L `#V` vertex labels (for example `loft::labels(F, c)`)
/// \throws loft::InvalidInput if `L` has the wrong size, `cx` is not the complex of `mesh`, or
/// (K = 3) an edge's tetrahedra do not form a manifold fan
template <class Mesh>
DualInterface<typename mesh_traits<Mesh>::Scalar, mesh_traits<Mesh>::dimension,
              mesh_traits<Mesh>::simplex_dimension>
dual_interface(const Mesh& mesh, const SimplicialComplex& cx, const Eigen::VectorXi& L,
               const DualInterfaceParams& opts = {}) {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  using Scalar = typename T::Scalar;
  constexpr int Dim = T::dimension;
  constexpr int K = T::simplex_dimension;
  static_assert(K == 2 || K == 3, "loft::dual_interface: simplex_dimension must be 2 or 3");
  const char* where = "loft::dual_interface";
  detail::check_complex_of(cx, mesh, where);
  if (L.size() != cx.num_vertices())
    throw InvalidInput(where, "labels have " + std::to_string(L.size()) + " entries, the mesh " +
                                  std::to_string(cx.num_vertices()) + " vertices");
  DualInterface<Scalar, Dim, K> out;
  detail::DualBuilder<Mesh, K> B(mesh, cx, out);
  std::vector<int> off, inc;
  detail::dual_edge_simplices(cx, off, inc);
  std::vector<int> pl;  // polygon labels, flattened
  std::vector<int> pe;  // polygon edges, flattened
  std::vector<int> tris, tl;
  for (int e = 0; e < cx.num_edges(); ++e) {
    const int a = cx.edge(e)[0], b = cx.edge(e)[1];
    if (L(a) == L(b)) continue;
    const int* first = inc.data() + off[e];
    const int count = off[e + 1] - off[e];
    std::vector<int> poly;
    if constexpr (K == 2) {
      poly = detail::dual_segment(B, e, a, first, count);
    } else {
      bool boundary = false;
      poly = detail::dual_ring(B, e, a, b, first, count, boundary);
      const int mid_needed = boundary ? 1 : 0;
      if (B.dim == 3) detail::dual_orient_ring(B, a, b, mid_needed, poly);
      if (opts.triangulate) {  // a fan around the edge midpoint
        const int m = B.edge_point(e, first[0]);
        const int np = static_cast<int>(poly.size()) - mid_needed;
        for (int k = 0; k < np; ++k) {
          const int k1 = k + 1;
          if (k1 == np && mid_needed) break;
          tris.insert(tris.end(), {m, poly[static_cast<std::size_t>(k)],
                                   poly[static_cast<std::size_t>(k1 % np)]});
          tl.insert(tl.end(), {L(a), L(b)});
        }
      }
    }
    out.polygon_vertices.insert(out.polygon_vertices.end(), poly.begin(), poly.end());
    out.polygon_offsets.push_back(static_cast<int>(out.polygon_vertices.size()));
    pl.insert(pl.end(), {L(a), L(b)});
    pe.insert(pe.end(), {a, b});
  }
  detail::dual_finish(B, pl, pe, tris, tl);
  return out;
}

/// The dual interface set of the labelling `L` of `mesh`: as the overload above, with the
/// complex built here (`SimplicialComplex(mesh)`).
/// \throws loft::InvalidInput if `L` has the wrong size, a simplex repeats a vertex, or (K = 3)
/// an edge's tetrahedra do not form a manifold fan
template <class Mesh>
DualInterface<typename mesh_traits<Mesh>::Scalar, mesh_traits<Mesh>::dimension,
              mesh_traits<Mesh>::simplex_dimension>
dual_interface(const Mesh& mesh, const Eigen::VectorXi& L, const DualInterfaceParams& opts = {}) {
  LOFT_ASSERT_MESH(Mesh);
  return dual_interface(mesh, SimplicialComplex(mesh), L, opts);
}

}  // namespace loft

#endif  // LOFT_INTERFACE_DUAL_INTERFACE_HPP
