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
  const int dim = T::ambient_dimension(mesh);
  DualInterface<Scalar, Dim, K> out;
  std::vector<Scalar> coords;
  auto add_bary = [&](const int* v, int count, int s) {
    for (int d = 0; d < dim; ++d) {
      Scalar sum = 0;
      for (int k = 0; k < count; ++k) sum += static_cast<Scalar>(T::coordinate(mesh, v[k], d));
      coords.push_back(sum / Scalar(count));
    }
    PrimalSimplex p;
    p.dimension = count - 1;
    for (int k = 0; k < count; ++k) p.vertices[static_cast<std::size_t>(k)] = v[k];
    std::sort(p.vertices.begin(), p.vertices.begin() + count);
    p.simplex = s;
    out.primal.push_back(p);
    return static_cast<int>(out.primal.size()) - 1;
  };
  std::vector<int> simplex_dual(static_cast<std::size_t>(cx.num_simplices()), -1);
  std::vector<int> edge_dual(static_cast<std::size_t>(cx.num_edges()), -1);
  std::vector<int> face_dual(static_cast<std::size_t>(K == 3 ? cx.num_faces() : 0), -1);
  auto simplex_point = [&](int s) {
    int& d = simplex_dual[static_cast<std::size_t>(s)];
    if (d < 0) {
      int v[4];
      for (int k = 0; k <= K; ++k) v[k] = cx.vertex(s, k);
      d = add_bary(v, K + 1, s);
    }
    return d;
  };
  auto edge_point = [&](int e, int s) {
    int& d = edge_dual[static_cast<std::size_t>(e)];
    if (d < 0) d = add_bary(cx.edge(e).data(), 2, s);
    return d;
  };
  // Incident top simplices of every edge (CSR).
  const int ne_local = cx.edges_per_simplex();
  std::vector<int> off(static_cast<std::size_t>(cx.num_edges()) + 1, 0);
  for (int s = 0; s < cx.num_simplices(); ++s)
    for (int l = 0; l < ne_local; ++l) ++off[static_cast<std::size_t>(cx.simplex_edge(s, l)) + 1];
  for (int e = 0; e < cx.num_edges(); ++e) off[e + 1] += off[e];
  std::vector<int> inc(static_cast<std::size_t>(off.back()));
  {
    std::vector<int> fill(off.begin(), off.end() - 1);
    for (int s = 0; s < cx.num_simplices(); ++s)
      for (int l = 0; l < ne_local; ++l)
        inc[static_cast<std::size_t>(fill[static_cast<std::size_t>(cx.simplex_edge(s, l))]++)] = s;
  }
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
      if (count == 2) {
        poly = {simplex_point(first[0]), simplex_point(first[1])};
      } else {
        poly = {simplex_point(first[0]), edge_point(e, first[0])};
      }
      if (dim == 2) {
        const int q0 = poly[0], q1 = poly[1];
        const Scalar dx =
            coords[static_cast<std::size_t>(q1 * dim)] - coords[static_cast<std::size_t>(q0 * dim)];
        const Scalar dy = coords[static_cast<std::size_t>(q1 * dim + 1)] -
                          coords[static_cast<std::size_t>(q0 * dim + 1)];
        const Scalar rx = static_cast<Scalar>(T::coordinate(mesh, a, 0)) -
                          coords[static_cast<std::size_t>(q0 * dim)];
        const Scalar ry = static_cast<Scalar>(T::coordinate(mesh, a, 1)) -
                          coords[static_cast<std::size_t>(q0 * dim + 1)];
        if (dx * ry - dy * rx < 0) std::swap(poly[0], poly[1]);
      }
    } else {
      // Order the tetrahedra around the edge through their shared faces.
      auto faces_of = [&](int s, int f[2]) {
        int n = 0;
        for (int k = 0; k < 4; ++k) {
          const int v = cx.vertex(s, k);
          if (v != a && v != b) f[n++] = cx.simplex_face(s, k);
        }
      };
      std::vector<std::array<int, 3>> ring(static_cast<std::size_t>(count));  // tet, face0, face1
      for (int k = 0; k < count; ++k) {
        int f[2];
        faces_of(first[k], f);
        ring[static_cast<std::size_t>(k)] = {first[k], f[0], f[1]};
      }
      int start = 0, start_face = ring[0][1];
      bool boundary = false;
      for (int k = 0; k < count && !boundary; ++k)
        for (int j = 1; j <= 2; ++j)
          if (cx.face_simplex_count(
                  ring[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)]) == 1) {
            start = k;
            start_face = ring[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
            boundary = true;
            break;
          }
      auto face_point = [&](int f, int s) {
        int& d = face_dual[static_cast<std::size_t>(f)];
        if (d < 0) d = add_bary(cx.face(f).data(), 3, s);
        return d;
      };
      std::vector<char> used(static_cast<std::size_t>(count), 0);
      int cur = start, entry = start_face, last_face = -1;
      if (boundary)
        poly.push_back(face_point(start_face, ring[static_cast<std::size_t>(start)][0]));
      for (int step = 0; step < count; ++step) {
        used[static_cast<std::size_t>(cur)] = 1;
        const auto& r = ring[static_cast<std::size_t>(cur)];
        poly.push_back(simplex_point(r[0]));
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
          throw InvalidInput(where, "the tetrahedra around edge (" + std::to_string(a) + ", " +
                                        std::to_string(b) + ") do not form a manifold fan");
      const int mid_needed = boundary ? 1 : 0;
      if (boundary) {
        poly.push_back(face_point(last_face, ring[static_cast<std::size_t>(cur)][0]));
        poly.push_back(edge_point(e, first[0]));
      }
      if (dim == 3) {
        // Orient the ring so that its (Newell) normal points from a to b. Reversing all but
        // the closing edge midpoint of a boundary chain reverses the cycle and keeps the
        // midpoint last.
        Scalar nrm[3] = {0, 0, 0};
        const std::size_t m = poly.size();
        for (std::size_t k = 0; k < m; ++k) {
          const Scalar* p0 = &coords[static_cast<std::size_t>(poly[k] * dim)];
          const Scalar* p1 = &coords[static_cast<std::size_t>(poly[(k + 1) % m] * dim)];
          nrm[0] += (p0[1] - p1[1]) * (p0[2] + p1[2]);
          nrm[1] += (p0[2] - p1[2]) * (p0[0] + p1[0]);
          nrm[2] += (p0[0] - p1[0]) * (p0[1] + p1[1]);
        }
        Scalar dot = 0;
        for (int d = 0; d < 3; ++d)
          dot += nrm[d] * (static_cast<Scalar>(T::coordinate(mesh, b, d)) -
                           static_cast<Scalar>(T::coordinate(mesh, a, d)));
        if (dot < 0) std::reverse(poly.begin(), poly.end() - mid_needed);
      }
      if (opts.triangulate) {
        const int m = edge_point(e, first[0]);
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
  const int nd = static_cast<int>(out.primal.size());
  out.vertices.resize(nd, dim);
  for (int q = 0; q < nd; ++q)
    for (int d = 0; d < dim; ++d)
      out.vertices(q, d) = coords[static_cast<std::size_t>(q * dim + d)];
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
