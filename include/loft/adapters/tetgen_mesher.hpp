/// \file
/// \brief `loft::TetgenMesher`: a *mesher policy* of the sections module (as
/// `loft::NativeMesher`) that builds the tetrahedral mesh with TetGen 1.5 the way the published
/// program (Multitopo) does: a piecewise linear complex with one facet per arrangement face and
/// every curve edge embedded as a segment, one region per arrangement cell.
///
/// **Licence: TetGen is AGPL-3+.** This header needs the optional CMake target `loft::tetgen`
/// (`-DLOFT_WITH_TETGEN=ON`, off by default; Debian `libtet1.5-dev`); a program that links it
/// is bound by the AGPL. The MIT default is `loft::NativeMesher`.
///
/// **Macros.** This header includes `<tetgen.h>` (defining `TETLIBRARY` first if the build did
/// not), which defines the macros `REAL`, `FILENAMESIZE`, `INPUTLINESIZE`, `fastlookup`,
/// `fsymself`, `fnextself`, `setvertices`, `setshvertices`, `issubface`, `isshtet`,
/// `isshsubseg` and `issubseg` and the global classes `tetgenio`, `tetgenbehavior` and
/// `tetgenmesh`. Include it only in the translation units that mesh with TetGen.
#ifndef LOFT_ADAPTERS_TETGEN_MESHER_HPP
#define LOFT_ADAPTERS_TETGEN_MESHER_HPP

#if defined(tetgenH) && !defined(TETLIBRARY)
#error "tetgen.h was included without TETLIBRARY; loft::TetgenMesher needs the library mode"
#endif
#ifndef TETLIBRARY
#define TETLIBRARY
#endif
#include <tetgen.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"
#include "loft/sections/arrangement.hpp"
#include "loft/sections/section_mesh.hpp"

namespace loft {

/// Parameters of `TetgenMesher`.
template <class Scalar = double>
struct TetgenMesherParams {
  /// Radius–edge ratio bound of TetGen's quality refinement (switch `q`). Default 1.714, the
  /// published program's value. In [1, 100].
  Scalar radius_edge = Scalar(1.714);
  /// Global bound on the tetrahedron volume as a fraction of the box volume (switch `a`); 0 (the
  /// default): no bound, as the published program with TetGen 1.4 (its commented TetGen 1.5
  /// variant used `a50` in a box of about 3.5·10⁵, i.e. a fraction of about 1.4·10⁻⁴). In
  /// [0, 1].
  Scalar max_volume = Scalar(0);
  /// Base of the local refinement of `mesh_and_check` (as `NativeMesherParams::resolution`):
  /// its refinement round 1 asks for `curve_resolution = 2 · resolution`, i.e. curve segments
  /// and facet triangles of the failing planes at most `longest box side / (2 · resolution)`
  /// long. Round 0 does not use it. In [1, 4096].
  int resolution = 32;
  /// Curve points closer than `boundary_margin ·` box diagonal to the boundary of their face
  /// are left out of the PLC (with their segments), and so are the points where curves meet
  /// the arrangement edges (see `TetgenMesher`). In (0, 0.1].
  Scalar boundary_margin = Scalar(1e-3);

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(radius_edge >= 1) || !(radius_edge <= 100))
      throw InvalidInput("loft::TetgenMesherParams::radius_edge", "must be in [1, 100]");
    if (!(max_volume >= 0) || !(max_volume <= 1))
      throw InvalidInput("loft::TetgenMesherParams::max_volume", "must be in [0, 1]");
    if (resolution < 1 || resolution > 4096)
      throw InvalidInput("loft::TetgenMesherParams::resolution", "must be in [1, 4096]");
    if (!(boundary_margin > 0) || !(boundary_margin <= Scalar(0.1)))
      throw InvalidInput("loft::TetgenMesherParams::boundary_margin", "must be in (0, 0.1]");
  }
};

/// The TetGen mesher (AGPL-3+ through TetGen; see the file comment). The PLC is built like the
/// published program's: points are the arrangement vertices and the curve points inside the
/// faces; one facet per arrangement face (marker `face + 1`) made of its polygon and each curve
/// segment in it as a 2-vertex polygon; one region per cell, seeded at the cell's centroid (the
/// mean of its vertices, inside since cells are convex), attribute `cell + 1`.
///
/// **Difference from the published program:** the curve pieces that reach an arrangement edge
/// are not embedded, nor are curve points within `boundary_margin` of their face's boundary
/// (the segments end at the last curve vertex inside the face). Inserting the points where the
/// curves cross the plane–plane lines into the polygons of the (up to four) faces on each line
/// makes TetGen 1.5.0 abort (an `assert` in `sscoutsegment` on mug) or loop forever (liver) in
/// its surface triangulation: the points are collinear only up to rounding. The labels do not
/// depend on it: plane vertices are labelled by point location (`label_section_mesh`).
/// TetGen 1.5 runs with the switches `pzQAq<radius_edge>` (+ `a<volume>` when `max_volume >
/// 0`); tetrahedra get their cell from the region attribute, the plane triangles are the
/// boundary triangles whose facet marker is a plane face, and a vertex lies on the walls of
/// the facets of its boundary triangles (so Steiner points on facets and segments know their
/// planes and get labelled like any plane vertex). Vertices that no tetrahedron uses are
/// dropped.
///
/// Local refinement (`mesh(arr, planes, curve_resolution)`): the faces of the chosen planes get
/// a facet constraint (triangle area at most `h² / 2`) and their curve segments a segment
/// constraint (length at most `h`), `h = longest box side / curve_resolution`.
///
/// Deterministic for a given TetGen build; the mesher keeps no state between calls.
template <class Scalar = double>
class TetgenMesher {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;  ///< a point
  TetgenMesherParams<Scalar> params;         ///< the parameters

  TetgenMesher() = default;
  /// \param p the parameters (checked when meshing)
  explicit TetgenMesher(const TetgenMesherParams<Scalar>& p) : params(p) {}

  /// Meshes the box of the arrangement, conforming to its planes and curves.
  /// \throws loft::InvalidInput on bad parameters; loft::LogicError if the arrangement is not
  ///         computed; loft::NumericalError if TetGen fails (with its error code) or its output
  ///         does not map onto the cells
  SectionMesh<Scalar> operator()(const PlaneArrangement<Scalar>& arr) const {
    return mesh(arr, {}, 0);
  }

  /// Meshes the box, with the curves and faces of the planes `refine_planes` refined to size
  /// `longest side / curve_resolution` (0: no refinement; then `refine_planes` is ignored).
  /// \throws as `operator()`, and loft::InvalidInput if `curve_resolution < 0`
  SectionMesh<Scalar> mesh(const PlaneArrangement<Scalar>& arr,
                           const std::vector<int>& refine_planes, int curve_resolution) const {
    const std::string where = "loft::TetgenMesher";
    params.check();
    if (curve_resolution < 0) throw InvalidInput(where, "curve_resolution must be >= 0");
    if (arr.info() != Info::Success) throw LogicError(where, "the arrangement is not computed");
    const Vec3 lo = arr.box_lo(), hi = arr.box_hi(), ext = hi - lo;
    const Scalar diag = ext.norm();
    const Scalar hc = curve_resolution > 0 ? ext.maxCoeff() / Scalar(curve_resolution) : 0;
    std::vector<char> refine(arr.num_planes(), 0);
    if (curve_resolution > 0)
      for (int k : refine_planes)
        if (k >= 0 && std::size_t(k) < arr.num_planes()) refine[std::size_t(k)] = 1;

    // --- the PLC --------------------------------------------------------------------------
    std::vector<Vec3> pts;
    for (const auto& v : arr.vertices()) pts.push_back(v.position);
    // curve points strictly inside their face (farther than the margin from its boundary);
    // junctions inside a face are one point per (plane, curve vertex)
    const Scalar margin = params.boundary_margin * diag;
    auto boundary_distance = [&](const ArrangementFace& af, const Vec3& x) {
      Scalar best = std::numeric_limits<Scalar>::max();
      const std::size_t m = af.vertices.size();
      for (std::size_t i = 0; i < m; ++i) {
        const Vec3 a = arr.vertices()[std::size_t(af.vertices[i])].position;
        const Vec3 ab = arr.vertices()[std::size_t(af.vertices[(i + 1) % m])].position - a;
        const Scalar t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), Scalar(0), Scalar(1));
        best = std::min(best, (a + t * ab - x).norm());
      }
      return best;
    };
    std::map<std::pair<int, int>, int> junction;  // (plane, curve vertex) -> point
    std::vector<std::vector<std::array<int, 2>>> segs(arr.faces().size());
    for (const auto& arc : arr.arcs()) {
      const Eigen::Index n = arc.points.rows();
      if (n < 2) continue;
      const auto& af = arr.faces()[std::size_t(arc.face)];
      std::vector<int> ids(static_cast<std::size_t>(n), -1);
      for (Eigen::Index r = 0; r < n; ++r) {
        const Vec3 x = arc.points.row(r).transpose();
        const bool first = !arc.closed && r == 0, last = !arc.closed && r == n - 1;
        const ArcEnd* end = first ? &arc.start : last ? &arc.end : nullptr;
        if (end && end->on_boundary()) continue;
        if (boundary_distance(af, x) <= margin) continue;
        if (end && end->curve_vertex >= 0) {
          const auto key = std::make_pair(arc.plane, end->curve_vertex);
          auto it = junction.find(key);
          if (it != junction.end()) {
            ids[std::size_t(r)] = it->second;
            continue;
          }
          junction.emplace(key, int(pts.size()));
        }
        ids[std::size_t(r)] = int(pts.size());
        pts.push_back(x);
      }
      auto& fs = segs[std::size_t(arc.face)];
      for (Eigen::Index r = 0; r + 1 < n + (arc.closed ? 1 : 0); ++r) {
        const int a = ids[std::size_t(r)], b = ids[std::size_t((r + 1) % n)];
        if (a >= 0 && b >= 0 && a != b) fs.push_back({a, b});
      }
    }

    tetgenio in, out;
    in.firstnumber = 0;
    in.numberofpoints = int(pts.size());
    in.pointlist = new REAL[3 * pts.size()];
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (int d = 0; d < 3; ++d) in.pointlist[3 * i + std::size_t(d)] = REAL(pts[i](d));
    const std::size_t nf = arr.faces().size();
    in.numberoffacets = int(nf);
    in.facetlist = new tetgenio::facet[nf];
    in.facetmarkerlist = new int[nf];
    for (std::size_t f = 0; f < nf; ++f) tetgenio::init(&in.facetlist[f]);
    std::vector<REAL> facet_constraints, segment_constraints;
    for (std::size_t f = 0; f < nf; ++f) {
      const auto& af = arr.faces()[f];
      const std::vector<int>& poly = af.vertices;
      const auto& fs = segs[f];
      tetgenio::facet& tf = in.facetlist[f];
      tf.numberofpolygons = int(1 + fs.size());
      tf.polygonlist = new tetgenio::polygon[1 + fs.size()];
      for (std::size_t i = 0; i < 1 + fs.size(); ++i) tetgenio::init(&tf.polygonlist[i]);
      tf.polygonlist[0].numberofvertices = int(poly.size());
      tf.polygonlist[0].vertexlist = new int[poly.size()];
      std::copy(poly.begin(), poly.end(), tf.polygonlist[0].vertexlist);
      for (std::size_t i = 0; i < fs.size(); ++i) {
        tf.polygonlist[i + 1].numberofvertices = 2;
        tf.polygonlist[i + 1].vertexlist = new int[2];
        tf.polygonlist[i + 1].vertexlist[0] = fs[i][0];
        tf.polygonlist[i + 1].vertexlist[1] = fs[i][1];
      }
      in.facetmarkerlist[f] = int(f) + 1;
      if (af.wall >= 0 && refine[std::size_t(af.wall)]) {
        facet_constraints.push_back(REAL(f + 1));
        facet_constraints.push_back(REAL(hc * hc / 2));
        for (const auto& s : fs) {
          segment_constraints.push_back(REAL(s[0]));
          segment_constraints.push_back(REAL(s[1]));
          segment_constraints.push_back(REAL(hc));
        }
      }
    }
    if (!facet_constraints.empty()) {
      in.numberoffacetconstraints = int(facet_constraints.size() / 2);
      in.facetconstraintlist = new REAL[facet_constraints.size()];
      std::copy(facet_constraints.begin(), facet_constraints.end(), in.facetconstraintlist);
    }
    if (!segment_constraints.empty()) {
      in.numberofsegmentconstraints = int(segment_constraints.size() / 3);
      in.segmentconstraintlist = new REAL[segment_constraints.size()];
      std::copy(segment_constraints.begin(), segment_constraints.end(), in.segmentconstraintlist);
    }
    const std::size_t nc = arr.cells().size();
    in.numberofregions = int(nc);
    in.regionlist = new REAL[5 * nc];
    for (std::size_t c = 0; c < nc; ++c) {
      for (int d = 0; d < 3; ++d)
        in.regionlist[5 * c + std::size_t(d)] = REAL(arr.cells()[c].centroid(d));
      in.regionlist[5 * c + 3] = REAL(c + 1);
      in.regionlist[5 * c + 4] = REAL(-1);  // no regional volume bound
    }

    // --- TetGen -----------------------------------------------------------------------------
    char sw[128];
    if (params.max_volume > 0)
      std::snprintf(sw, sizeof sw, "pzQAq%.6ga%.9g", double(params.radius_edge),
                    double(params.max_volume * ext.prod()));
    else
      std::snprintf(sw, sizeof sw, "pzQAq%.6g", double(params.radius_edge));
    try {
      tetrahedralize(sw, &in, &out);
    } catch (int code) {
      throw NumericalError(where, "TetGen failed with code " + std::to_string(code) + " (" +
                                      tetgen_error(code) + ") on switches '" + sw + "'");
    }
    return convert(arr, out, where);
  }

 private:
  static const char* tetgen_error(int code) {
    switch (code) {
      case 1:
        return "out of memory";
      case 2:
        return "internal error";
      case 3:
        return "a self-intersection of the PLC";
      case 4:
        return "a very small input feature";
      case 5:
        return "two very close input facets";
      case 10:
        return "an input error";
      default:
        return "unknown";
    }
  }

  static SectionMesh<Scalar> convert(const PlaneArrangement<Scalar>& arr, const tetgenio& out,
                                     const std::string& where) {
    const int nt = out.numberoftetrahedra, np = out.numberofpoints;
    if (nt <= 0 || out.numberofcorners != 4 || out.numberoftetrahedronattributes < 1)
      throw NumericalError(where, "TetGen returned no tetrahedra with region attributes");
    // compact: only the points used by tetrahedra
    std::vector<int> remap(std::size_t(np), -1);
    int nv = 0;
    for (int i = 0; i < 4 * nt; ++i) {
      const int v = out.tetrahedronlist[i];
      if (v < 0 || v >= np) throw NumericalError(where, "TetGen returned a bad vertex index");
      if (remap[std::size_t(v)] < 0) remap[std::size_t(v)] = nv++;
    }
    SectionMesh<Scalar> m;
    m.V.resize(nv, 3);
    for (int v = 0; v < np; ++v)
      if (remap[std::size_t(v)] >= 0)
        for (int d = 0; d < 3; ++d)
          m.V(remap[std::size_t(v)], d) = Scalar(out.pointlist[3 * v + d]);
    m.T.resize(nt, 4);
    m.tet_cell.resize(nt);
    const int ncells = int(arr.cells().size());
    const int na = out.numberoftetrahedronattributes;
    for (int t = 0; t < nt; ++t) {
      std::array<int, 4> q;
      for (int i = 0; i < 4; ++i)
        q[std::size_t(i)] = remap[std::size_t(out.tetrahedronlist[4 * t + i])];
      const Vec3 a = m.V.row(q[0]).transpose();
      const Scalar o = (m.V.row(q[1]).transpose() - a)
                           .cross(m.V.row(q[2]).transpose() - a)
                           .dot(m.V.row(q[3]).transpose() - a);
      if (o < 0) std::swap(q[2], q[3]);
      if (o == 0) ++m.zero_volume_tets;
      for (int i = 0; i < 4; ++i) m.T(t, i) = q[std::size_t(i)];
      const int cell = int(std::lround(out.tetrahedronattributelist[na * t])) - 1;
      if (cell < 0 || cell >= ncells)
        throw NumericalError(where, "tetrahedron " + std::to_string(t) + " lies in no region");
      m.tet_cell(t) = cell;
    }
    // walls of each vertex from the facets of its boundary triangles; plane triangles
    m.vertex_planes.assign(std::size_t(nv), {});
    m.on_box.assign(std::size_t(nv), false);
    if (!out.trifacelist || !out.trifacemarkerlist)
      throw NumericalError(where, "TetGen returned no boundary triangles");
    const int nfaces = int(arr.faces().size());
    std::vector<std::array<int, 4>> tris;  // a, b, c, plane
    for (int i = 0; i < out.numberoftrifaces; ++i) {
      const int marker = out.trifacemarkerlist[i];
      if (marker < 1 || marker > nfaces) continue;  // not on a facet
      const int wall = arr.faces()[std::size_t(marker - 1)].wall;
      std::array<int, 3> v;
      for (int c = 0; c < 3; ++c) {
        const int p = out.trifacelist[3 * i + c];
        if (p < 0 || p >= np || remap[std::size_t(p)] < 0)
          throw NumericalError(where, "a boundary triangle of TetGen has an unused vertex");
        v[std::size_t(c)] = remap[std::size_t(p)];
      }
      for (int x : v) {
        if (wall < 0)
          m.on_box[std::size_t(x)] = true;
        else
          m.vertex_planes[std::size_t(x)].push_back(wall);
      }
      if (wall < 0) continue;
      const Vec3 x0 = m.V.row(v[0]).transpose();
      const Scalar o = (m.V.row(v[1]).transpose() - x0)
                           .cross(m.V.row(v[2]).transpose() - x0)
                           .dot(arr.wall_normal(wall));
      tris.push_back(o >= 0 ? std::array<int, 4>{v[0], v[1], v[2], wall}
                            : std::array<int, 4>{v[0], v[2], v[1], wall});
    }
    for (auto& p : m.vertex_planes) {
      std::sort(p.begin(), p.end());
      p.erase(std::unique(p.begin(), p.end()), p.end());
    }
    std::sort(tris.begin(), tris.end(),
              [](const std::array<int, 4>& x, const std::array<int, 4>& y) {
                return std::make_pair(x[3], x) < std::make_pair(y[3], y);
              });
    m.plane_triangles.resize(Eigen::Index(tris.size()), 3);
    m.triangle_plane.resize(Eigen::Index(tris.size()));
    for (std::size_t i = 0; i < tris.size(); ++i) {
      m.plane_triangles.row(Eigen::Index(i)) << tris[i][0], tris[i][1], tris[i][2];
      m.triangle_plane(Eigen::Index(i)) = tris[i][3];
    }
    return m;
  }
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_TETGEN_MESHER_HPP
