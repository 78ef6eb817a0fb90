/// \file
/// \brief `loft::SectionMesh` (one tetrahedral mesh of the arrangement's box that conforms to
/// every plane, each tet knowing its cell) and `loft::NativeMesher`, the default mesher: a Kuhn
/// lattice cut by the planes (dissertation 2.4.1, step 2).
#ifndef LOFT_SECTIONS_SECTION_MESH_HPP
#define LOFT_SECTIONS_SECTION_MESH_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"
#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/sections/arrangement.hpp"

namespace loft {

/// What a mesher left out when it was asked to embed the points where the curves meet the
/// arrangement edges (the crossing points of two planes' curves on their common line) and could
/// not: `TetgenMesher` with `embed_crossings` falls back to the PLC without them when TetGen
/// fails on it (TetGen 1.5.0 aborts on liver's). Inactive for the native mesher, whose curves
/// are never mesh edges, and whenever the points were embedded or not asked for.
struct CrossingFallback {
  bool active = false;      ///< whether the crossing points were asked for and left out
  std::vector<int> planes;  ///< the planes with curve pieces that reach an arrangement edge
  int points = 0;           ///< the distinct crossing points (PLC points) that were left out
  std::string reason;       ///< the error of the attempt with them (e.g. TetGen's abort)
};

/// A tetrahedral mesh of the arrangement's box that conforms to the planes: every plane inside
/// the box is a union of mesh triangles (listed in `plane_triangles`), no tetrahedron crosses a
/// plane, and each tetrahedron lies in one arrangement cell.
template <class Scalar = double>
struct SectionMesh {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> V;   ///< `#V × 3` vertex positions
  Eigen::Matrix<int, Eigen::Dynamic, 4> T;      ///< `#T × 4` positively oriented tetrahedra
  Eigen::VectorXi tet_cell;                     ///< `#T` arrangement cell of each tetrahedron
  std::vector<std::vector<int>> vertex_planes;  ///< per vertex, the planes through it, ascending
  std::vector<bool> on_box;                     ///< per vertex, whether it lies on the box
  /// `#P × 3` triangles on the planes, counter-clockwise seen from `+normal` of their plane.
  Eigen::Matrix<int, Eigen::Dynamic, 3> plane_triangles;
  Eigen::VectorXi triangle_plane;  ///< `#P` the plane of each triangle
  int zero_volume_tets = 0;        ///< tetrahedra whose orientation determinant is exactly 0
  /// `#V` the one label of each vertex on a plane or on the box (the Dirichlet value of the
  /// harmonic functions), -1 for a free interior vertex; empty until `label_section_mesh`.
  Eigen::VectorXi vertex_label;
  /// Vertices on two or more planes whose planes gave different labels (they take the label of
  /// the lowest-numbered plane); set by `label_section_mesh`.
  int label_conflicts = 0;
  /// Set by a mesher that could not embed the crossing points it was asked for (`TetgenMesher`).
  CrossingFallback crossing_fallback;

  int num_vertices() const { return int(V.rows()); }  ///< `#V`
  int num_tets() const { return int(T.rows()); }      ///< `#T`
  /// A `mesh_traits` view of the tetrahedra (no copy; valid while this object lives).
  SimplexMesh<Scalar, 3, 3, int> view() const { return SimplexMesh<Scalar, 3, 3, int>(V, T); }
};

/// The parameter that every mesher policy of `mesh_and_check` has (`NativeMesherParams` and
/// `TetgenMesherParams` derive from it): the size scale `longest box side / resolution`. The
/// native mesher's lattice has `resolution` cubes along the longest side; for both meshers the
/// local refinement of `mesh_and_check` starts at `curve_resolution = 2 · resolution`.
template <class Scalar = double>
struct MesherResolutionParams {
  /// In [1, 4096]. The default 16 with the local refinement of `mesh_and_check` passes the
  /// per-plane check on every shipped input with fewer tetrahedra than a finer lattice
  /// (docs/sections.md).
  int resolution = 16;

  /// \param where the parameter struct, for the message
  /// \throws loft::InvalidInput if `resolution` is out of range
  void check_resolution(const std::string& where) const {
    if (resolution < 1 || resolution > 4096)
      throw InvalidInput(where + "::resolution", "must be in [1, 4096]");
  }
};

/// Parameters of `NativeMesher`: `resolution` (from `MesherResolutionParams`) is the number of
/// lattice cubes along the longest side of the box (the other sides get as many cubes as keep
/// them closest to cubic).
template <class Scalar = double>
struct NativeMesherParams : MesherResolutionParams<Scalar> {
  /// Near the curves the mesh is refined until its edges are at most `longest box side /
  /// curve_resolution` long; 0: no refinement (a uniform lattice). 0 or >= `resolution`.
  int curve_resolution = 0;
  /// Grading of the refinement: a tetrahedron whose refinement edge (of length `l`) is longer
  /// than the curve size is bisected while its centroid lies within `(1 + 1 / grading) · l` of
  /// a curve, so a larger value gives a narrower band of fine tetrahedra. In (0, 16].
  Scalar grading = Scalar(16);
  /// A lattice or cut vertex closer than `snap ·` box diagonal to a plane counts as on it (no
  /// cut there). In (0, 1e-3].
  Scalar snap = Scalar(1e-9);

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    this->check_resolution("loft::NativeMesherParams");
    if (curve_resolution != 0 && (curve_resolution < this->resolution || curve_resolution > 65536))
      throw InvalidInput("loft::NativeMesherParams::curve_resolution",
                         "must be 0 or in [resolution, 65536]");
    if (!(grading > 0) || !(grading <= 16))
      throw InvalidInput("loft::NativeMesherParams::grading", "must be in (0, 16]");
    if (!(snap > 0) || !(snap <= Scalar(1e-3)))
      throw InvalidInput("loft::NativeMesherParams::snap", "must be in (0, 1e-3]");
  }
};

/// The native mesher (MIT, deterministic): the Kuhn tetrahedralisation of a uniform lattice of
/// the box (`grid_tetrahedralization`), then cut by one plane after the other. A tetrahedron
/// with vertices strictly on both sides of a plane is split at one new point per crossed edge
/// (shared by all tetrahedra on that edge) into a tetrahedron and a prism, a tetrahedron and a
/// pyramid, two tetrahedra, or two prisms; prisms and pyramids are split into tetrahedra by
/// the minimum-vertex-id rule for their quadrilateral faces (Dompierre et al. 1999), which
/// depends only on the face, so the two tetrahedra sharing a face split it alike and the mesh
/// stays conforming. Each tetrahedron's cell is found from the sides of its vertices.
///
/// Mesher policy: a type with `SectionMesh<Scalar> operator()(const PlaneArrangement<Scalar>&)
/// const`, `mesh(arrangement, planes, curve_resolution)` and `params` derived from
/// `MesherResolutionParams` (the other model: `TetgenMesher` in `adapters/tetgen_mesher.hpp`).
template <class Scalar = double>
class NativeMesher {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;  ///< a point
  NativeMesherParams<Scalar> params;         ///< the parameters

  NativeMesher() = default;
  /// \param p the parameters (checked when meshing)
  explicit NativeMesher(const NativeMesherParams<Scalar>& p) : params(p) {}

  /// Meshes the box of the arrangement, conforming to its planes.
  /// \throws loft::InvalidInput on bad parameters; loft::LogicError if the arrangement is not
  ///         computed; loft::NumericalError if a tetrahedron has no cell
  SectionMesh<Scalar> operator()(const PlaneArrangement<Scalar>& arr) const {
    std::vector<int> all;
    if (params.curve_resolution > 0)
      for (std::size_t k = 0; k < arr.num_planes(); ++k) all.push_back(int(k));
    return mesh(arr, all, params.curve_resolution);
  }

  /// Meshes the box, refining only near the curves (arcs) of the planes `refine_planes` until
  /// the edges there are at most `longest side / curve_resolution` (0: no refinement); the
  /// per-plane check uses this to refine where it fails.
  /// \throws as `operator()`
  SectionMesh<Scalar> mesh(const PlaneArrangement<Scalar>& arr,
                           const std::vector<int>& refine_planes, int curve_resolution) const {
    params.check();
    if (curve_resolution != 0 && curve_resolution < params.resolution)
      throw InvalidInput("loft::NativeMesher", "curve_resolution must be 0 or >= resolution");
    if (arr.info() != Info::Success)
      throw LogicError("loft::NativeMesher", "the arrangement is not computed");
    const Vec3 lo = arr.box_lo(), hi = arr.box_hi(), ext = hi - lo;
    const Scalar h = ext.maxCoeff() / Scalar(params.resolution);
    std::array<int, 3> n;
    for (int d = 0; d < 3; ++d) n[std::size_t(d)] = std::max(1, int(std::lround(ext(d) / h)));
    kuhn_lattice(n, lo, hi);
    if (curve_resolution > 0 && !refine_planes.empty())
      refine(arr, refine_planes, ext.maxCoeff() / Scalar(curve_resolution), h);
    m_tets.clear();
    for (const auto& bt : m_btets) {
      Tet t = bt.v;
      if (orient(t) < 0) std::swap(t[2], t[3]);
      m_tets.push_back(t);
    }
    m_btets.clear();
    m_planes.assign(m_pos.size(), {});
    const Scalar eps = params.snap * ext.norm();
    const std::size_t np = arr.cells().empty() ? 0 : arr.cells()[0].signs.size();
    for (std::size_t k = 0; k < np; ++k)
      if (arr.crosses_box(int(k)))
        cut(arr.wall_normal(int(k)), arr.wall_offset(int(k)), int(k), eps);
    return finish(arr, eps);
  }

 private:
  using Tet = std::array<int, 4>;
  // a tetrahedron for bisection: vertices in Maubach order, refinement edge (v[0], v[tag])
  struct BTet {
    Tet v;
    int tag;
    bool settled = false;  // checked against the size rule and kept; children start unsettled
  };

  // the Kuhn tetrahedra of the lattice, vertices along the monotone path of each cube, tag 3
  void kuhn_lattice(const std::array<int, 3>& n, const Vec3& lo, const Vec3& hi) const {
    const int sx = 1, sy = n[0] + 1, sz = (n[0] + 1) * (n[1] + 1);
    m_pos.assign(std::size_t(sz) * std::size_t(n[2] + 1), Vec3::Zero());
    for (int k = 0; k <= n[2]; ++k)
      for (int j = 0; j <= n[1]; ++j)
        for (int i = 0; i <= n[0]; ++i)
          m_pos[std::size_t(i * sx + j * sy + k * sz)] =
              Vec3(lo(0) + (hi(0) - lo(0)) * Scalar(i) / Scalar(n[0]),
                   lo(1) + (hi(1) - lo(1)) * Scalar(j) / Scalar(n[1]),
                   lo(2) + (hi(2) - lo(2)) * Scalar(k) / Scalar(n[2]));
    static constexpr int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                        {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    const int step[3] = {sx, sy, sz};
    m_btets.clear();
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          for (const auto& p : perms) {
            BTet t;
            t.v[0] = i * sx + j * sy + k * sz;
            for (int a = 0; a < 3; ++a) t.v[std::size_t(a + 1)] = t.v[std::size_t(a)] + step[p[a]];
            t.tag = 3;
            m_btets.push_back(t);
          }
  }

  static std::uint64_t ekey(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
  }

  // Maubach bisection of t into two children appended to out
  void bisect(const BTet& t, std::vector<BTet>& out,
              std::unordered_map<std::uint64_t, int>& mid) const {
    const int k = t.tag;
    const int a = t.v[0], b = t.v[std::size_t(k)];
    auto it = mid.find(ekey(a, b));
    int z;
    if (it != mid.end()) {
      z = it->second;
    } else {
      z = int(m_pos.size());
      const int lo = std::min(a, b), hi = std::max(a, b);
      m_pos.push_back((m_pos[std::size_t(lo)] + m_pos[std::size_t(hi)]) / 2);
      mid.emplace(ekey(a, b), z);
    }
    // the children and the tets around (a, b) may have bisected edges: check them next
    m_touched.resize(m_pos.size(), 0);
    m_touched[std::size_t(z)] = 1;
    for (int v : t.v) m_touched[std::size_t(v)] = 1;
    const int nt = k > 1 ? k - 1 : 3;
    BTet c1, c2;
    // c1 = (x0, ..., x_{k-1}, z, x_{k+1}, ..., x3); c2 = (x1, ..., x_k, z, x_{k+1}, ..., x3)
    for (int i = 0; i < 4; ++i) {
      c1.v[std::size_t(i)] = i < k ? t.v[std::size_t(i)] : i == k ? z : t.v[std::size_t(i)];
      c2.v[std::size_t(i)] = i < k ? t.v[std::size_t(i + 1)] : i == k ? z : t.v[std::size_t(i)];
    }
    c1.tag = c2.tag = nt;
    out.push_back(c1);
    out.push_back(c2);
  }

  // bisects the tetrahedra near the arcs of the arrangement until their refinement edges are
  // at most hc there (graded), keeping the mesh conforming (no edge of a tet is bisected)
  void refine(const PlaneArrangement<Scalar>& arr, const std::vector<int>& planes, Scalar hc,
              Scalar h0) const {
    // the curve segments in buckets of side h0
    std::vector<std::pair<Vec3, Vec3>> segs;
    for (const auto& arc : arr.arcs()) {
      if (std::find(planes.begin(), planes.end(), arc.plane) == planes.end()) continue;
      const Eigen::Index np = arc.points.rows();
      for (Eigen::Index r = 0; r + (arc.closed ? 0 : 1) < np; ++r)
        segs.push_back({arc.points.row(r).transpose(), arc.points.row((r + 1) % np).transpose()});
    }
    if (segs.empty()) return;
    const Vec3 lo = arr.box_lo();
    const Vec3 ext = arr.box_hi() - lo;
    std::array<int, 3> nb;
    for (int d = 0; d < 3; ++d) nb[std::size_t(d)] = std::max(1, int(std::ceil(ext(d) / h0)));
    auto cell = [&](const Vec3& x, int d) {
      return std::clamp(int(std::floor((x(d) - lo(d)) / h0)), 0, nb[std::size_t(d)] - 1);
    };
    const std::size_t nbuckets = static_cast<std::size_t>(nb[0]) * static_cast<std::size_t>(nb[1]) *
                                 static_cast<std::size_t>(nb[2]);
    std::vector<std::vector<int>> bucket(nbuckets);
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const Vec3 a = segs[i].first.cwiseMin(segs[i].second);
      const Vec3 b = segs[i].first.cwiseMax(segs[i].second);
      for (int z = cell(a, 2); z <= cell(b, 2); ++z)
        for (int y = cell(a, 1); y <= cell(b, 1); ++y)
          for (int x = cell(a, 0); x <= cell(b, 0); ++x)
            bucket[std::size_t(x + nb[0] * (y + nb[1] * z))].push_back(int(i));
    }
    auto near = [&](const Vec3& p, Scalar r) {
      const Vec3 a = p - Vec3::Constant(r), b = p + Vec3::Constant(r);
      for (int z = cell(a, 2); z <= cell(b, 2); ++z)
        for (int y = cell(a, 1); y <= cell(b, 1); ++y)
          for (int x = cell(a, 0); x <= cell(b, 0); ++x)
            for (int i : bucket[std::size_t(x + nb[0] * (y + nb[1] * z))]) {
              const Vec3& s0 = segs[std::size_t(i)].first;
              const Vec3 ab = segs[std::size_t(i)].second - s0;
              const Scalar l2 = ab.squaredNorm();
              const Scalar t =
                  l2 > 0 ? std::clamp((p - s0).dot(ab) / l2, Scalar(0), Scalar(1)) : Scalar(0);
              if ((s0 + t * ab - p).norm() <= r) return true;
            }
      return false;
    };
    std::unordered_map<std::uint64_t, int> mid;
    for (int level = 0; level < 64; ++level) {
      // mark by the size rule
      std::vector<BTet> next;
      next.reserve(m_btets.size() + m_btets.size() / 2);
      bool any = false;
      for (const BTet& t : m_btets) {
        const Vec3& a = m_pos[std::size_t(t.v[0])];
        const Scalar len = (m_pos[std::size_t(t.v[std::size_t(t.tag)])] - a).norm();
        bool split = false;
        if (!t.settled && len > hc * Scalar(1.0001)) {
          Vec3 c = Vec3::Zero();
          for (int v : t.v) c += m_pos[std::size_t(v)];
          c /= 4;
          split = near(c, len / params.grading + len);
        }
        if (split) {
          bisect(t, next, mid);
          any = true;
        } else {
          next.push_back(t);
          next.back().settled = true;  // same size and place: the rule keeps it later too
        }
      }
      m_btets.swap(next);
      if (!any) break;
      // closure: bisect every tetrahedron that has a bisected edge, in place (a child replaces
      // its parent and is checked again at once; the other child is appended)
      std::vector<BTet> kids;
      for (int pass = 0;; ++pass) {
        if (pass > 1000)
          throw NumericalError("loft::NativeMesher", "the bisection closure does not terminate");
        bool changed = false;
        std::vector<char> touched;
        touched.swap(m_touched);
        touched.resize(m_pos.size(), 0);
        // vertices made by this pass's bisections are beyond `touched` (fuzz finding:
        // tests/fuzz_regressions/tool_sections/)
        auto flagged = [&](int v) {
          return (std::size_t(v) < touched.size() && touched[std::size_t(v)]) ||
                 (std::size_t(v) < m_touched.size() && m_touched[std::size_t(v)]);
        };
        for (std::size_t i = 0; i < m_btets.size(); ++i) {
          const BTet t = m_btets[i];
          if (!flagged(t.v[0]) && !flagged(t.v[1]) && !flagged(t.v[2]) && !flagged(t.v[3]))
            continue;
          bool hanging = false;
          for (int x = 0; x < 4 && !hanging; ++x)
            for (int y = x + 1; y < 4 && !hanging; ++y)
              hanging = mid.count(ekey(t.v[std::size_t(x)], t.v[std::size_t(y)])) > 0;
          if (!hanging) continue;
          kids.clear();
          bisect(t, kids, mid);
          m_btets[i] = kids[0];
          m_btets.push_back(kids[1]);
          changed = true;
          --i;  // check the first child again
        }
        if (!changed) break;
      }
      m_touched.assign(m_pos.size(), 0);
    }
  }

  Scalar orient(const Tet& t) const {
    const Vec3& a = m_pos[std::size_t(t[0])];
    return (m_pos[std::size_t(t[1])] - a)
        .cross(m_pos[std::size_t(t[2])] - a)
        .dot(m_pos[std::size_t(t[3])] - a);
  }
  void emit(std::vector<Tet>& out, Tet t) const {
    if (orient(t) < 0) std::swap(t[2], t[3]);
    out.push_back(t);
  }
  // the prism a0 a1 a2 / b0 b1 b2 (ai - bi edges) into 3 tetrahedra, quad diagonals from the
  // smallest vertex id of each quad
  void prism(std::vector<Tet>& out, std::array<int, 6> v) const {
    // rotate / reflect so that the smallest id is v[0]
    int m = 0;
    for (int i = 1; i < 6; ++i)
      if (v[std::size_t(i)] < v[std::size_t(m)]) m = i;
    if (m >= 3) {  // swap top and bottom
      std::swap(v[0], v[3]);
      std::swap(v[1], v[4]);
      std::swap(v[2], v[5]);
      m -= 3;
    }
    for (int r = 0; r < m; ++r) {  // rotate the triangles
      std::rotate(v.begin(), v.begin() + 1, v.begin() + 3);
      std::rotate(v.begin() + 3, v.begin() + 4, v.end());
    }
    if (std::min(v[1], v[5]) < std::min(v[2], v[4])) {
      emit(out, {v[0], v[1], v[2], v[5]});
      emit(out, {v[0], v[1], v[5], v[4]});
    } else {
      emit(out, {v[0], v[1], v[2], v[4]});
      emit(out, {v[0], v[4], v[2], v[5]});
    }
    emit(out, {v[0], v[4], v[5], v[3]});
  }
  // the pyramid with quad q0 q1 q2 q3 (cyclic) and apex t
  void pyramid(std::vector<Tet>& out, const std::array<int, 4>& q, int t) const {
    if (std::min(q[0], q[2]) < std::min(q[1], q[3])) {
      emit(out, {q[0], q[1], q[2], t});
      emit(out, {q[0], q[2], q[3], t});
    } else {
      emit(out, {q[1], q[2], q[3], t});
      emit(out, {q[1], q[3], q[0], t});
    }
  }

  void cut(const Vec3& nrm, Scalar off, int k, Scalar eps) const {
    std::vector<Scalar> s(m_pos.size());
    std::vector<signed char> c(m_pos.size());
    for (std::size_t v = 0; v < m_pos.size(); ++v) {
      s[v] = nrm.dot(m_pos[v]) - off;
      c[v] = s[v] > eps ? 1 : s[v] < -eps ? -1 : 0;
      if (c[v] == 0) m_planes[v].push_back(k);
    }
    std::unordered_map<std::uint64_t, int> cutv;
    auto point = [&](int a, int b) {
      const std::uint64_t key = a < b ? (std::uint64_t(a) << 32) | std::uint32_t(b)
                                      : (std::uint64_t(b) << 32) | std::uint32_t(a);
      auto it = cutv.find(key);
      if (it != cutv.end()) return it->second;
      const int lo = std::min(a, b), hi = std::max(a, b);  // the same point from both ends
      const Scalar sl = s[std::size_t(lo)], sh = s[std::size_t(hi)];
      const Vec3 x = m_pos[std::size_t(lo)] +
                     (sl / (sl - sh)) * (m_pos[std::size_t(hi)] - m_pos[std::size_t(lo)]);
      const int id = int(m_pos.size());
      m_pos.push_back(x);
      // on k, and on every earlier plane that contains the whole edge
      std::vector<int> on;
      const auto& pa = m_planes[std::size_t(lo)];
      const auto& pb = m_planes[std::size_t(hi)];
      for (int j : pa)
        if (j != k && std::find(pb.begin(), pb.end(), j) != pb.end()) on.push_back(j);
      on.push_back(k);
      m_planes.push_back(on);
      cutv.emplace(key, id);
      return id;
    };
    std::vector<Tet> out;
    out.reserve(m_tets.size() + m_tets.size() / 4);
    for (const Tet& t : m_tets) {
      std::vector<int> pos, neg, zero;
      for (int v : t) {
        const signed char cv = c[std::size_t(v)];
        (cv > 0 ? pos : cv < 0 ? neg : zero).push_back(v);
      }
      if (pos.empty() || neg.empty()) {
        out.push_back(t);
        continue;
      }
      if (pos.size() > neg.size()) std::swap(pos, neg);  // pos is the smaller side
      if (pos.size() == 1 && neg.size() == 1) {          // two on the plane
        const int x = point(pos[0], neg[0]);
        emit(out, {zero[0], zero[1], pos[0], x});
        emit(out, {zero[0], zero[1], x, neg[0]});
      } else if (pos.size() == 1 && neg.size() == 2) {  // one on the plane
        const int x0 = point(pos[0], neg[0]), x1 = point(pos[0], neg[1]);
        emit(out, {pos[0], x0, x1, zero[0]});
        pyramid(out, {neg[0], neg[1], x1, x0}, zero[0]);
      } else if (pos.size() == 1 && neg.size() == 3) {
        const int x0 = point(pos[0], neg[0]), x1 = point(pos[0], neg[1]),
                  x2 = point(pos[0], neg[2]);
        emit(out, {pos[0], x0, x1, x2});
        prism(out, {neg[0], neg[1], neg[2], x0, x1, x2});
      } else {  // 2 | 2
        const int a = pos[0], b = pos[1], p = neg[0], q = neg[1];
        const int xap = point(a, p), xaq = point(a, q), xbp = point(b, p), xbq = point(b, q);
        prism(out, {a, xap, xaq, b, xbp, xbq});
        prism(out, {p, xap, xbp, q, xaq, xbq});
      }
    }
    m_tets.swap(out);
  }

  SectionMesh<Scalar> finish(const PlaneArrangement<Scalar>& arr, Scalar eps) const {
    SectionMesh<Scalar> m;
    const std::size_t nv = m_pos.size(), nt = m_tets.size();
    m.V.resize(Eigen::Index(nv), 3);
    for (std::size_t v = 0; v < nv; ++v) m.V.row(Eigen::Index(v)) = m_pos[v].transpose();
    m.vertex_planes = m_planes;
    for (auto& p : m.vertex_planes) {
      std::sort(p.begin(), p.end());
      p.erase(std::unique(p.begin(), p.end()), p.end());
    }
    m.on_box.assign(nv, false);
    for (std::size_t v = 0; v < nv; ++v)
      for (int d = 0; d < 3; ++d)
        if (std::abs(m_pos[v](d) - arr.box_lo()(d)) <= eps ||
            std::abs(m_pos[v](d) - arr.box_hi()(d)) <= eps)
          m.on_box[v] = true;
    m.T.resize(Eigen::Index(nt), 4);
    m.tet_cell.resize(Eigen::Index(nt));
    const std::size_t np = arr.cells()[0].signs.size();
    std::vector<signed char> signs(np);
    for (std::size_t t = 0; t < nt; ++t) {
      const Tet& tt = m_tets[t];
      for (int i = 0; i < 4; ++i) m.T(Eigen::Index(t), i) = tt[std::size_t(i)];
      if (orient(tt) == 0) ++m.zero_volume_tets;
      for (std::size_t k = 0; k < np; ++k) {
        if (!arr.crosses_box(int(k))) {
          signs[k] = arr.cells()[0].signs[k];
          continue;
        }
        const Vec3 nrm = arr.wall_normal(int(k));
        const Scalar off = arr.wall_offset(int(k));
        Scalar best = 0;
        for (int v : tt) {
          const Scalar sv = nrm.dot(m_pos[std::size_t(v)]) - off;
          if (std::abs(sv) > std::abs(best)) best = sv;
        }
        signs[k] = best >= 0 ? 1 : -1;
      }
      const int cell = arr.find_cell(signs);
      if (cell < 0)
        throw NumericalError("loft::NativeMesher",
                             "tetrahedron " + std::to_string(t) + " lies in no cell");
      m.tet_cell(Eigen::Index(t)) = cell;
    }
    // plane triangles: tet faces whose three vertices lie on one plane
    std::unordered_map<std::uint64_t, std::vector<std::array<int, 4>>> seen;
    std::vector<std::array<int, 4>> tris;  // a, b, c, plane
    static constexpr int fv[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    for (const Tet& tt : m_tets)
      for (const auto& f : fv) {
        const int a = tt[std::size_t(f[0])], b = tt[std::size_t(f[1])], c = tt[std::size_t(f[2])];
        const auto& pa = m.vertex_planes[std::size_t(a)];
        if (pa.empty()) continue;
        for (int k : pa) {
          const auto& pb = m.vertex_planes[std::size_t(b)];
          const auto& pc = m.vertex_planes[std::size_t(c)];
          if (!std::binary_search(pb.begin(), pb.end(), k) ||
              !std::binary_search(pc.begin(), pc.end(), k))
            continue;
          std::array<int, 3> srt{a, b, c};
          std::sort(srt.begin(), srt.end());
          const std::uint64_t key = (std::uint64_t(std::uint32_t(srt[0])) * 0x9E3779B97F4A7C15ull) ^
                                    (std::uint64_t(std::uint32_t(srt[1])) << 21) ^
                                    std::uint64_t(std::uint32_t(srt[2])) ^ (std::uint64_t(k) << 58);
          auto& bucket = seen[key];
          bool dup = false;
          for (const auto& x : bucket)
            dup |= x[0] == srt[0] && x[1] == srt[1] && x[2] == srt[2] && x[3] == k;
          if (dup) continue;
          bucket.push_back({srt[0], srt[1], srt[2], k});
          // counter-clockwise about the plane normal
          const Vec3 nrm = arr.wall_normal(k);
          const Scalar o = (m_pos[std::size_t(b)] - m_pos[std::size_t(a)])
                               .cross(m_pos[std::size_t(c)] - m_pos[std::size_t(a)])
                               .dot(nrm);
          tris.push_back(o >= 0 ? std::array<int, 4>{a, b, c, k} : std::array<int, 4>{a, c, b, k});
        }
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
    m_pos.clear();
    m_tets.clear();
    m_planes.clear();
    return m;
  }

  // scratch state of one call (the mesher is not reentrant across threads)
  mutable std::vector<Vec3> m_pos;
  mutable std::vector<BTet> m_btets;
  mutable std::vector<char> m_touched;
  mutable std::vector<Tet> m_tets;
  mutable std::vector<std::vector<int>> m_planes;
};

}  // namespace loft

#endif  // LOFT_SECTIONS_SECTION_MESH_HPP
