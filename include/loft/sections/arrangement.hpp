/// \file
/// \brief `loft::PlaneArrangement`: the convex cells into which the cross-section planes cut a
/// padded bounding box (dissertation 2.4), with faces, edges, vertices, adjacency and the arcs
/// of each plane's curves on each of its faces.
#ifndef LOFT_SECTIONS_ARRANGEMENT_HPP
#define LOFT_SECTIONS_ARRANGEMENT_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/curves/curve_network.hpp"
#include "loft/sections/section_input.hpp"

namespace loft {

/// Parameters of `PlaneArrangement::compute`.
///
/// **Padding rule.** With the curves' bounding box of centre `c`, half extents `h_i` and
/// longest side `L`, the box of the arrangement has centre `c` and half extents
/// `H_i = max(scale · (h_i + padding_i · L), h_i + min_margin · L)`. The defaults (`padding =
/// (0, 0, 0.15)`, `scale = 1.25`) are Multitopo's rule (curves scaled so that `L = 80`, the box
/// extended by 12 along z, then enlarged ×1.25 about its centre), so the cells are those of the
/// published program; `min_margin` (default 0.05) keeps every side of the box at least
/// `0.05 L` beyond the outermost curve point also where the curves are flat (a single plane
/// `x = 0` has `h_x = 0`), so every cell beyond the outermost plane has that much room across
/// it. `ArrangementCell::room` reports, per cell, the radius of a ball it contains.
template <class Scalar = double>
struct ArrangementParams {
  /// Per axis, the half extent grows by `padding(i) ·` longest side before the scaling; >= 0.
  Eigen::Matrix<Scalar, 3, 1> padding = Eigen::Matrix<Scalar, 3, 1>(0, 0, Scalar(0.15));
  Scalar scale = Scalar(1.25);       ///< the box is scaled by this about its centre, >= 1
  Scalar min_margin = Scalar(0.05);  ///< least margin beyond the curves, times `L`, >= 0
  /// Points closer than `tolerance ·` box diagonal are one point; a plane closer than that to
  /// every point of a cell on one side does not cut it. In (0, 1e-2].
  Scalar tolerance = Scalar(1e-7);

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!padding.allFinite() || !(padding.minCoeff() >= 0))
      throw InvalidInput("loft::ArrangementParams::padding", "must be >= 0 and finite");
    if (!(scale >= 1) || !std::isfinite(double(scale)))
      throw InvalidInput("loft::ArrangementParams::scale", "must be >= 1 and finite");
    if (!(min_margin >= 0) || !std::isfinite(double(min_margin)))
      throw InvalidInput("loft::ArrangementParams::min_margin", "must be >= 0 and finite");
    if (!(tolerance > 0) || !(tolerance <= Scalar(1e-2)))
      throw InvalidInput("loft::ArrangementParams::tolerance", "must be in (0, 1e-2]");
  }
};

/// The box of the arrangement for a curve bounding box `[lo, hi]` (see `ArrangementParams`).
/// \return the lower and upper corner
/// \throws loft::InvalidInput if the curves' box is a point (no room can be derived)
template <class Scalar>
std::pair<Eigen::Matrix<Scalar, 3, 1>, Eigen::Matrix<Scalar, 3, 1>> padded_box(
    const Eigen::Matrix<Scalar, 3, 1>& lo, const Eigen::Matrix<Scalar, 3, 1>& hi,
    const ArrangementParams<Scalar>& params) {
  params.check();
  const Eigen::Matrix<Scalar, 3, 1> c = (lo + hi) / 2, h = (hi - lo) / 2;
  const Scalar len = (hi - lo).maxCoeff();
  if (!(len > 0) || !std::isfinite(double(len)))
    throw InvalidInput("loft::padded_box", "the curves' bounding box is empty or not finite");
  Eigen::Matrix<Scalar, 3, 1> H;
  for (int i = 0; i < 3; ++i)
    H(i) =
        std::max(params.scale * (h(i) + params.padding(i) * len), h(i) + params.min_margin * len);
  return {c - H, c + H};
}

/// A wall of the arrangement: a plane index `k >= 0`, or a face of the box, numbered
/// `-1 - (2 · axis + side)` (`-1`: x = min, `-2`: x = max, `-3`: y = min, ..., `-6`: z = max).
inline int box_wall(int axis, int side) {
  return -1 - (2 * axis + side);
}

/// A vertex of the arrangement.
template <class Scalar = double>
struct ArrangementVertex {
  Eigen::Matrix<Scalar, 3, 1> position;  ///< its position
  std::vector<int> walls;                ///< the walls through it, ascending (see `box_wall`)
};

/// An edge of the arrangement (a segment of a line where two or more walls meet).
struct ArrangementEdge {
  int v0 = -1;             ///< first vertex (the smaller id)
  int v1 = -1;             ///< second vertex
  std::vector<int> walls;  ///< the walls that contain it, ascending
  std::vector<int> faces;  ///< the faces it bounds, ascending
};

/// A face of the arrangement: a convex polygon on one wall.
struct ArrangementFace {
  int wall = 0;  ///< plane index (>= 0) or box wall (< 0, see `box_wall`)
  /// Vertices counter-clockwise seen from the positive side: from `+normal` for a plane, from
  /// outside for a box wall.
  std::vector<int> vertices;
  std::vector<int> edges;  ///< `edges[i]` joins `vertices[i]` and `vertices[i + 1]`
  int negative_cell = -1;  ///< the cell behind the face (on a box wall: the cell inside)
  int positive_cell = -1;  ///< the cell in front (-1 on a box wall)
  std::vector<int> arcs;   ///< the arcs of the plane's curves on this face
};

/// A cell of the arrangement: a convex polyhedron.
template <class Scalar = double>
struct ArrangementCell {
  /// Its side of every plane: `+1` where `normal · x > offset`, `-1` below. Cells are numbered
  /// in lexicographic order of these vectors (`-1` before `+1`), so the ids depend only on the
  /// planes and the box, not on the order of the computation.
  std::vector<signed char> signs;
  std::vector<int> faces;                ///< its faces, ascending
  std::vector<int> vertices;             ///< its vertices, ascending
  std::vector<int> neighbours;           ///< the cells across its plane faces, ascending
  Eigen::Matrix<Scalar, 3, 1> centroid;  ///< the mean of its vertices
  Scalar volume = 0;                     ///< its volume
  /// The smallest distance from `centroid` to the plane of one of its faces: a ball of this
  /// radius about the centroid lies in the cell.
  Scalar room = 0;
  bool touches_box = false;  ///< whether it has a face on the box
  /// The sign vector as text, e.g. `"+-+"`.
  std::string sign_string() const {
    std::string s;
    for (signed char c : signs) s += c > 0 ? '+' : '-';
    return s;
  }
};

/// Where an arc of a curve ends.
struct ArcEnd {
  int edge = -1;    ///< the arrangement edge it lies on, or -1
  int vertex = -1;  ///< the arrangement vertex it lies on (then also `edge` is one of its edges)
  int curve_vertex = -1;  ///< the curve vertex it lies on, or -1 (a junction inside the face)
  bool on_boundary() const { return edge >= 0; }  ///< whether it lies on the face's boundary
};

/// A maximal piece of one plane's curve network inside one face of the arrangement: a polyline
/// whose interior vertices are curve vertices of degree 2 inside the face, with one label on
/// each side. Its points are projected onto the plane (input vertices may lie off it within
/// the input tolerance).
template <class Scalar = double>
struct FaceArc {
  int face = -1;   ///< the arrangement face
  int plane = -1;  ///< the plane (the face's wall)
  /// The points in order: clipped end points and curve vertices (`#P × 3`).
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> points;
  std::vector<int> curve_edges;  ///< the curve edge of each segment (`#P − 1`)
  int left = 0;                  ///< the label on its left (as `CurvePlane::labels`)
  int right = 0;                 ///< the label on its right
  bool closed = false;           ///< a closed loop inside the face (then `start`, `end` unset)
  ArcEnd start;                  ///< where the first point lies
  ArcEnd end;                    ///< where the last point lies
};

/// The arrangement of planes in a padded box.
///
/// `compute` cuts the box by one plane after the other (each convex cell that a plane crosses
/// is split in two, its faces by Sutherland–Hodgman, the new face sorted by angle), merges the
/// points of all cells within the tolerance into vertices, identifies each face by its wall and
/// its vertex set (so the two cells on either side of a plane face share it), and numbers the
/// cells by their sign vectors. Planes in any directions are handled: parallel planes, several
/// through one line or point, planes whose intersections lie outside the box, and planes that
/// miss the box (they cut nothing; their sign is then the same in every cell). Then each
/// plane's curve edges are clipped to each of its faces and chained into arcs.
///
/// Convention for a curve piece that lies along an arrangement edge (within the tolerance): it
/// belongs to the face on its left.
template <class Scalar = double>
class PlaneArrangement {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;  ///< a point
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a point in a plane frame

  /// Computes the arrangement of a validated input in the box given by `padded_box` of its
  /// curves' bounding box.
  /// \throws loft::InvalidInput on bad parameters
  PlaneArrangement& compute(const SectionInput<Scalar>& in,
                            const ArrangementParams<Scalar>& params = {}) {
    params.check();
    const auto box = padded_box(in.lo, in.hi, params);
    return compute(in.network.planes, box.first, box.second, params);
  }

  /// Computes the arrangement of `planes` (unit normals; their curves, possibly none, give the
  /// arcs) in the box `[lo, hi]` as it is (`params.padding` and `scale` are not used).
  /// \throws loft::InvalidInput on bad parameters, an empty box or a non-unit normal
  PlaneArrangement& compute(const std::vector<CurvePlane<Scalar>>& planes, const Vec3& lo,
                            const Vec3& hi, const ArrangementParams<Scalar>& params = {}) {
    const std::string where = "loft::PlaneArrangement";
    m_info = Info::NotComputed;  // until this compute returns
    m_has_input = false;
    params.check();
    if (!lo.allFinite() || !hi.allFinite() || !((hi - lo).minCoeff() > 0))
      throw InvalidInput(where, "the box is empty or not finite");
    for (std::size_t k = 0; k < planes.size(); ++k)
      if (!planes[k].normal.allFinite() ||
          std::abs(planes[k].normal.norm() - Scalar(1)) > Scalar(1e-6) ||
          !std::isfinite(double(planes[k].offset)))
        throw InvalidInput(where + ": plane " + std::to_string(k),
                           "the normal is not a unit vector or the offset is not finite");
    *this = PlaneArrangement();
    m_lo = lo;
    m_hi = hi;
    m_eps = params.tolerance * (hi - lo).norm();
    m_planes.clear();
    for (const auto& p : planes) m_planes.push_back({p.normal, p.offset});
    m_has_input = true;  // the walls are known from here on
    cut_cells();
    build_complex();
    build_arcs(planes);
    m_info = Info::Success;
    return *this;
  }

  /// `Success` after `compute`, `NotComputed` before (or when it threw). Every other accessor
  /// and query throws loft::LogicError while it is `NotComputed` (docs/concepts.md, section 1).
  Info info() const noexcept { return m_info; }
  /// The cells. \throws loft::LogicError before `compute`
  const std::vector<ArrangementCell<Scalar>>& cells() const { return computed(m_cells); }
  /// The faces. \throws loft::LogicError before `compute`
  const std::vector<ArrangementFace>& faces() const { return computed(m_faces); }
  /// The edges. \throws loft::LogicError before `compute`
  const std::vector<ArrangementEdge>& edges() const { return computed(m_edges); }
  /// The vertices. \throws loft::LogicError before `compute`
  const std::vector<ArrangementVertex<Scalar>>& vertices() const { return computed(m_vertices); }
  /// The curve arcs on the faces. \throws loft::LogicError before `compute`
  const std::vector<FaceArc<Scalar>>& arcs() const { return computed(m_arcs); }
  /// The lower corner of the box. \throws loft::LogicError before `compute`
  const Vec3& box_lo() const { return computed(m_lo); }
  /// The upper corner of the box. \throws loft::LogicError before `compute`
  const Vec3& box_hi() const { return computed(m_hi); }
  /// The absolute tolerance used. \throws loft::LogicError before `compute`
  Scalar tolerance() const { return computed(m_eps); }
  /// The number of planes. \throws loft::LogicError before `compute`
  std::size_t num_planes() const { return computed(m_planes).size(); }
  /// Whether plane `k` crosses the interior of the box (planes that do not cut no cell).
  /// \throws loft::InvalidInput if there is no plane `k`; loft::LogicError before `compute`
  bool crosses_box(int k) const {
    if (k < 0 || std::size_t(k) >= computed(m_planes).size())
      throw InvalidInput(
          "loft::PlaneArrangement::crosses_box",
          "no plane " + std::to_string(k) + " (" + std::to_string(m_planes.size()) + " planes)");
    return m_crosses[std::size_t(k)] != 0;
  }

  /// The cell that contains the point `x` (by its sign vector; a point within the tolerance of
  /// a plane is put on its positive side), or -1 if `x` is outside the box.
  /// \throws loft::LogicError before `compute`
  int cell_of(const Vec3& x) const {
    require_computed();
    for (int d = 0; d < 3; ++d)
      if (x(d) < m_lo(d) - m_eps || x(d) > m_hi(d) + m_eps) return -1;
    std::vector<signed char> s(m_planes.size());
    for (std::size_t k = 0; k < m_planes.size(); ++k)
      s[k] = m_crosses[k] ? (side(k, x) >= -m_eps ? 1 : -1) : m_const_sign[k];
    return find_cell(s);
  }

  /// The cell with the given sign vector (one entry per plane, as `ArrangementCell::signs`),
  /// or -1 if there is none. \throws loft::LogicError before `compute`
  int find_cell(const std::vector<signed char>& signs) const {
    require_computed();
    auto it = std::lower_bound(m_cells.begin(), m_cells.end(), signs,
                               [](const ArrangementCell<Scalar>& c,
                                  const std::vector<signed char>& v) { return c.signs < v; });
    return it != m_cells.end() && it->signs == signs ? int(it - m_cells.begin()) : -1;
  }

  /// The unit normal of a wall pointing to its positive side (outwards for box walls).
  /// \throws loft::InvalidInput for a wall that does not exist; loft::LogicError before
  ///         `compute`
  Vec3 wall_normal(int wall) const {
    check_wall(wall);
    if (wall >= 0) return m_planes[std::size_t(wall)].n;
    const int a = (-1 - wall) / 2, sd = (-1 - wall) % 2;
    Vec3 n = Vec3::Zero();
    n(a) = sd ? Scalar(1) : Scalar(-1);
    return n;
  }
  /// The offset of a wall: `wall_normal(w) · x = wall_offset(w)` on it.
  /// \throws as `wall_normal`
  Scalar wall_offset(int wall) const {
    check_wall(wall);
    if (wall >= 0) return m_planes[std::size_t(wall)].c;
    const int a = (-1 - wall) / 2, sd = (-1 - wall) % 2;
    return sd ? m_hi(a) : -m_lo(a);
  }

 private:
  struct Plane {
    Vec3 n;
    Scalar c;
  };
  struct Polygon {
    int wall;
    std::vector<Vec3> pts;  // counter-clockwise about the cell's outward normal
  };
  struct Poly {
    std::vector<Polygon> faces;
    std::vector<signed char> signs;
  };

  void require_computed() const {
    if (m_info == Info::NotComputed)
      throw LogicError("loft::PlaneArrangement", "compute() has not run");
  }
  template <class T>
  const T& computed(const T& value) const {
    require_computed();
    return value;
  }
  // walls are planes 0..n-1 and the box walls -1..-6 (known once compute has its input)
  void check_wall(int wall) const {
    if (!m_has_input) throw LogicError("loft::PlaneArrangement", "compute() has not run");
    if (wall < -6 || wall >= int(m_planes.size()))
      throw InvalidInput("loft::PlaneArrangement", "no wall " + std::to_string(wall) + " (" +
                                                       std::to_string(m_planes.size()) +
                                                       " planes and the box walls -1 to -6)");
  }

  Scalar side(std::size_t k, const Vec3& x) const { return m_planes[k].n.dot(x) - m_planes[k].c; }

  void dedupe(std::vector<Vec3>& pts) const {
    std::vector<Vec3> out;
    for (const auto& p : pts)
      if (out.empty() || (p - out.back()).norm() > m_eps) out.push_back(p);
    while (out.size() > 1 && (out.front() - out.back()).norm() <= m_eps) out.pop_back();
    pts.swap(out);
  }

  void cut_cells() {
    const std::size_t np = m_planes.size();
    // the box, faces counter-clockwise seen from outside
    Poly box;
    box.signs.assign(np, 0);
    for (int a = 0; a < 3; ++a)
      for (int sd = 0; sd < 2; ++sd) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        Vec3 x;
        x(a) = sd ? m_hi(a) : m_lo(a);
        std::vector<Vec3> pts;
        for (const auto& uv :
             std::array<std::pair<int, int>, 4>{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}) {
          x(b) = uv.first ? m_hi(b) : m_lo(b);
          x(c) = uv.second ? m_hi(c) : m_lo(c);
          pts.push_back(x);
        }
        // (b, c) is counter-clockwise about +a; reverse for the min side
        if (!sd) std::reverse(pts.begin(), pts.end());
        box.faces.push_back({box_wall(a, sd), pts});
      }
    std::vector<Poly> cells{box};
    m_crosses.assign(np, 0);
    m_const_sign.assign(np, 1);
    for (std::size_t k = 0; k < np; ++k) {
      // does the plane cross the box?
      Scalar smin = std::numeric_limits<Scalar>::max(), smax = -smin;
      for (int i = 0; i < 8; ++i) {
        const Vec3 x((i & 1) ? m_hi(0) : m_lo(0), (i & 2) ? m_hi(1) : m_lo(1),
                     (i & 4) ? m_hi(2) : m_lo(2));
        smin = std::min(smin, side(k, x));
        smax = std::max(smax, side(k, x));
      }
      if (!(smin < -m_eps && smax > m_eps)) {
        m_const_sign[k] = smin >= -m_eps ? 1 : -1;
        for (auto& c : cells) c.signs[k] = m_const_sign[k];
        continue;
      }
      m_crosses[k] = 1;
      std::vector<Poly> next;
      for (auto& cell : cells) {
        bool has_pos = false, has_neg = false;
        for (const auto& f : cell.faces)
          for (const auto& p : f.pts) {
            const Scalar s = side(k, p);
            has_pos |= s > m_eps;
            has_neg |= s < -m_eps;
          }
        if (!has_neg || !has_pos) {
          cell.signs[k] = has_neg ? -1 : 1;
          next.push_back(std::move(cell));
          continue;
        }
        Poly pos, neg;
        pos.signs = neg.signs = cell.signs;
        pos.signs[k] = 1;
        neg.signs[k] = -1;
        std::vector<Vec3> cut;
        for (const auto& f : cell.faces) {
          Polygon fp{f.wall, {}}, fn{f.wall, {}};
          const std::size_t m = f.pts.size();
          for (std::size_t i = 0; i < m; ++i) {
            const Vec3& a = f.pts[i];
            const Vec3& b = f.pts[(i + 1) % m];
            const Scalar sa = side(k, a), sb = side(k, b);
            const int ca = sa > m_eps ? 1 : sa < -m_eps ? -1 : 0;
            const int cb = sb > m_eps ? 1 : sb < -m_eps ? -1 : 0;
            if (ca >= 0) fp.pts.push_back(a);
            if (ca <= 0) fn.pts.push_back(a);
            if (ca == 0) cut.push_back(a);
            if (ca * cb < 0) {
              const Vec3 x = a + (sa / (sa - sb)) * (b - a);
              fp.pts.push_back(x);
              fn.pts.push_back(x);
              cut.push_back(x);
            }
          }
          dedupe(fp.pts);
          dedupe(fn.pts);
          if (fp.pts.size() >= 3) pos.faces.push_back(std::move(fp));
          if (fn.pts.size() >= 3) neg.faces.push_back(std::move(fn));
        }
        // the new face: the cut points sorted by angle about their mean
        const PlaneFrame<Scalar> fr(m_planes[k].n);
        Vec3 mean = Vec3::Zero();
        for (const auto& p : cut) mean += p;
        mean /= Scalar(cut.size());
        std::vector<std::pair<Scalar, Vec3>> byang;
        for (const auto& p : cut) {
          const Vec2 d = fr.project(p - mean);
          byang.push_back({std::atan2(d(1), d(0)), p});
        }
        std::sort(byang.begin(), byang.end(),
                  [](const std::pair<Scalar, Vec3>& x, const std::pair<Scalar, Vec3>& y) {
                    return x.first < y.first;
                  });
        std::vector<Vec3> ring;
        for (const auto& q : byang) {
          bool dup = false;
          for (const auto& r : ring) dup |= (r - q.second).norm() <= m_eps;
          if (!dup) ring.push_back(q.second);
        }
        if (ring.size() >= 3) {
          neg.faces.push_back({int(k), ring});  // outward normal +n: counter-clockwise
          std::reverse(ring.begin(), ring.end());
          pos.faces.push_back({int(k), ring});
        }
        next.push_back(std::move(pos));
        next.push_back(std::move(neg));
      }
      cells.swap(next);
    }
    std::sort(cells.begin(), cells.end(),
              [](const Poly& a, const Poly& b) { return a.signs < b.signs; });
    m_polys.swap(cells);
  }

  int vertex_id(const Vec3& x) {
    // grid hashing with a cell of 4 eps; look in the 27 neighbouring buckets
    const Scalar h = 4 * m_eps;
    const std::array<long long, 3> key{(long long)std::floor((x(0) - m_lo(0)) / h),
                                       (long long)std::floor((x(1) - m_lo(1)) / h),
                                       (long long)std::floor((x(2) - m_lo(2)) / h)};
    for (long long i = -1; i <= 1; ++i)
      for (long long j = -1; j <= 1; ++j)
        for (long long l = -1; l <= 1; ++l) {
          auto it = m_grid.find({key[0] + i, key[1] + j, key[2] + l});
          if (it == m_grid.end()) continue;
          for (int v : it->second)
            if ((m_vertices[std::size_t(v)].position - x).norm() <= m_eps) return v;
        }
    const int id = int(m_vertices.size());
    m_vertices.push_back({x, {}});
    m_grid[key].push_back(id);
    return id;
  }

  Scalar wall_distance(int wall, const Vec3& x) const {
    return wall_normal(wall).dot(x) - wall_offset(wall);
  }

  // The complex of the cells from their polygons: vertices, faces, edges and cells.
  void build_complex() {
    std::vector<std::vector<std::vector<int>>> ids = polygon_vertex_ids();
    vertex_walls();
    insert_t_junctions(ids);
    const std::vector<std::vector<int>> cell_faces = build_faces(ids);
    build_edges();
    build_cells(cell_faces);
    m_polys.clear();
  }

  // The vertex ids of every cell polygon's corners (per cell, per face), the vertices merged
  // within the tolerance and numbered in lexicographic order of their positions.
  std::vector<std::vector<std::vector<int>>> polygon_vertex_ids() {
    const std::size_t nc = m_polys.size();
    // vertices
    std::vector<std::vector<std::vector<int>>> ids(nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (const auto& f : m_polys[c].faces) {
        std::vector<int> v;
        for (const auto& p : f.pts) v.push_back(vertex_id(p));
        ids[c].push_back(v);
      }
    // renumber the vertices in lexicographic order of their positions
    const std::size_t nv = m_vertices.size();
    std::vector<int> order(nv);
    for (std::size_t i = 0; i < nv; ++i) order[i] = int(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const Vec3& x = m_vertices[std::size_t(a)].position;
      const Vec3& y = m_vertices[std::size_t(b)].position;
      return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3);
    });
    std::vector<int> rank(nv);
    std::vector<ArrangementVertex<Scalar>> sorted(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      rank[std::size_t(order[i])] = int(i);
      sorted[i] = m_vertices[std::size_t(order[i])];
    }
    m_vertices.swap(sorted);
    m_grid.clear();
    for (auto& cell : ids)
      for (auto& f : cell)
        for (int& v : f) v = rank[std::size_t(v)];
    return ids;
  }

  // The walls (planes that cross the box, box walls) through every vertex, ascending.
  void vertex_walls() {
    // walls through each vertex
    std::vector<int> walls;
    for (std::size_t k = 0; k < m_planes.size(); ++k)
      if (m_crosses[k]) walls.push_back(int(k));
    for (int w = -6; w <= -1; ++w) walls.push_back(w);
    for (auto& v : m_vertices) {
      for (int w : walls)
        if (std::abs(wall_distance(w, v.position)) <= m_eps) v.walls.push_back(w);
      std::sort(v.walls.begin(), v.walls.end());
    }
  }

  // T-junctions: a vertex lying inside a polygon edge is inserted into it (ids per cell, face).
  void insert_t_junctions(std::vector<std::vector<std::vector<int>>>& ids) const {
    const std::size_t nc = m_polys.size();
    const std::size_t nv = m_vertices.size();
    // T-junctions: a vertex lying inside a polygon edge is inserted into it
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t fi = 0; fi < ids[c].size(); ++fi) {
        const int wall = m_polys[c].faces[fi].wall;
        auto& f = ids[c][fi];
        std::vector<int> out;
        for (std::size_t i = 0; i < f.size(); ++i) {
          const int a = f[i], b = f[(i + 1) % f.size()];
          out.push_back(a);
          const Vec3 pa = m_vertices[std::size_t(a)].position;
          const Vec3 ab = m_vertices[std::size_t(b)].position - pa;
          const Scalar l2 = ab.squaredNorm();
          std::vector<std::pair<Scalar, int>> mids;
          for (std::size_t v = 0; v < nv; ++v) {
            if (int(v) == a || int(v) == b) continue;
            const auto& vw = m_vertices[v].walls;
            if (!std::binary_search(vw.begin(), vw.end(), wall)) continue;
            const Vec3 d = m_vertices[v].position - pa;
            const Scalar t = d.dot(ab) / l2;
            if (t <= 0 || t >= 1) continue;
            if ((d - t * ab).norm() <= m_eps) mids.push_back({t, int(v)});
          }
          std::sort(mids.begin(), mids.end());
          for (const auto& q : mids) out.push_back(q.second);
        }
        f.swap(out);
      }
  }

  // The faces (one per wall and vertex set, both cells' sides), in a stable order, and the
  // faces of every cell.
  std::vector<std::vector<int>> build_faces(const std::vector<std::vector<std::vector<int>>>& ids) {
    const std::size_t nc = m_polys.size();
    // faces by (wall, vertex set)
    std::map<std::pair<int, std::vector<int>>, int> face_of;
    std::vector<ArrangementFace> faces;
    std::vector<std::vector<int>> cell_faces(nc);
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t fi = 0; fi < ids[c].size(); ++fi) {
        std::vector<int> f;
        for (int v : ids[c][fi])
          if (f.empty() || f.back() != v) f.push_back(v);
        while (f.size() > 1 && f.front() == f.back()) f.pop_back();
        if (f.size() < 3) continue;
        const int wall = m_polys[c].faces[fi].wall;
        std::vector<int> key = f;
        std::sort(key.begin(), key.end());
        auto it = face_of.find({wall, key});
        // this cell's polygon is counter-clockwise about its outward normal; on a plane, the
        // cell on the negative side sees it from +normal
        const bool negative = wall < 0 || m_polys[c].signs[std::size_t(wall)] < 0;
        if (it == face_of.end()) {
          ArrangementFace af;
          af.wall = wall;
          af.vertices = f;
          if (!negative) std::reverse(af.vertices.begin(), af.vertices.end());
          (negative ? af.negative_cell : af.positive_cell) = int(c);
          face_of[{wall, key}] = int(faces.size());
          faces.push_back(af);
        } else {
          ArrangementFace& af = faces[std::size_t(it->second)];
          int& slot = negative ? af.negative_cell : af.positive_cell;
          if (slot >= 0)
            throw NumericalError(
                "loft::PlaneArrangement",
                "two cells on the same side of a face of wall " + std::to_string(wall));
          slot = int(c);
        }
      }
    // stable face order: wall (planes first, then box walls), then cells
    std::vector<int> forder(faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i) forder[i] = int(i);
    auto fkey = [&](int i) {
      const auto& f = faces[std::size_t(i)];
      return std::make_tuple(f.wall < 0, f.wall < 0 ? -f.wall : f.wall, f.negative_cell,
                             f.positive_cell, f.vertices.front());
    };
    std::sort(forder.begin(), forder.end(), [&](int a, int b) { return fkey(a) < fkey(b); });
    m_faces.clear();
    for (int i : forder) m_faces.push_back(faces[std::size_t(i)]);
    for (std::size_t f = 0; f < m_faces.size(); ++f) {
      const auto& af = m_faces[f];
      if (af.wall >= 0 && (af.negative_cell < 0 || af.positive_cell < 0))
        throw NumericalError("loft::PlaneArrangement",
                             "a face of plane " + std::to_string(af.wall) +
                                 " has a cell on one side only (tolerance too small?)");
      if (af.negative_cell >= 0) cell_faces[std::size_t(af.negative_cell)].push_back(int(f));
      if (af.positive_cell >= 0) cell_faces[std::size_t(af.positive_cell)].push_back(int(f));
    }
    return cell_faces;
  }

  // The edges of the faces, with their walls and faces.
  void build_edges() {
    // edges
    std::map<std::pair<int, int>, int> edge_of;
    for (std::size_t f = 0; f < m_faces.size(); ++f) {
      auto& af = m_faces[f];
      const std::size_t m = af.vertices.size();
      for (std::size_t i = 0; i < m; ++i) {
        int a = af.vertices[i], b = af.vertices[(i + 1) % m];
        if (a > b) std::swap(a, b);
        auto it = edge_of.find({a, b});
        if (it == edge_of.end()) it = edge_of.emplace(std::make_pair(a, b), -1).first;
        af.edges.push_back(-1);
      }
    }
    {
      int e = 0;
      for (auto& kv : edge_of) {
        kv.second = e++;
        ArrangementEdge ae;
        ae.v0 = kv.first.first;
        ae.v1 = kv.first.second;
        const auto& w0 = m_vertices[std::size_t(ae.v0)].walls;
        const auto& w1 = m_vertices[std::size_t(ae.v1)].walls;
        std::set_intersection(w0.begin(), w0.end(), w1.begin(), w1.end(),
                              std::back_inserter(ae.walls));
        m_edges.push_back(ae);
      }
    }
    for (std::size_t f = 0; f < m_faces.size(); ++f) {
      auto& af = m_faces[f];
      const std::size_t m = af.vertices.size();
      for (std::size_t i = 0; i < m; ++i) {
        int a = af.vertices[i], b = af.vertices[(i + 1) % m];
        if (a > b) std::swap(a, b);
        af.edges[i] = edge_of[{a, b}];
        m_edges[std::size_t(af.edges[i])].faces.push_back(int(f));
      }
    }
    for (auto& e : m_edges) std::sort(e.faces.begin(), e.faces.end());
  }

  // The cells: signs, faces, vertices, neighbours, centroid, room and volume.
  void build_cells(const std::vector<std::vector<int>>& cell_faces) {
    const std::size_t nc = m_polys.size();
    // cells
    m_cells.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      auto& cell = m_cells[c];
      cell.signs = m_polys[c].signs;
      cell.faces = cell_faces[c];
      std::sort(cell.faces.begin(), cell.faces.end());
      for (int f : cell.faces) {
        const auto& af = m_faces[std::size_t(f)];
        cell.vertices.insert(cell.vertices.end(), af.vertices.begin(), af.vertices.end());
        if (af.wall < 0) cell.touches_box = true;
        const int other = af.negative_cell == int(c) ? af.positive_cell : af.negative_cell;
        if (other >= 0) cell.neighbours.push_back(other);
      }
      std::sort(cell.vertices.begin(), cell.vertices.end());
      cell.vertices.erase(std::unique(cell.vertices.begin(), cell.vertices.end()),
                          cell.vertices.end());
      std::sort(cell.neighbours.begin(), cell.neighbours.end());
      cell.neighbours.erase(std::unique(cell.neighbours.begin(), cell.neighbours.end()),
                            cell.neighbours.end());
      cell.centroid = Vec3::Zero();
      for (int v : cell.vertices) cell.centroid += m_vertices[std::size_t(v)].position;
      cell.centroid /= Scalar(std::max<std::size_t>(cell.vertices.size(), 1));
      cell.room = std::numeric_limits<Scalar>::max();
      cell.volume = 0;
      for (int f : cell.faces) {
        const auto& af = m_faces[std::size_t(f)];
        const Vec3 n = wall_normal(af.wall);
        const Scalar dist = std::abs(wall_distance(af.wall, cell.centroid));
        cell.room = std::min(cell.room, dist);
        // volume: cone from the centroid over the face, height dist
        Vec3 area = Vec3::Zero();
        const std::size_t m = af.vertices.size();
        const Vec3 p0 = m_vertices[std::size_t(af.vertices[0])].position;
        for (std::size_t i = 1; i + 1 < m; ++i)
          area += (m_vertices[std::size_t(af.vertices[i])].position - p0)
                      .cross(m_vertices[std::size_t(af.vertices[i + 1])].position - p0);
        cell.volume += std::abs(n.dot(area)) / 2 * dist / 3;
      }
    }
  }

  // --- arcs -------------------------------------------------------------------------------
  void build_arcs(const std::vector<CurvePlane<Scalar>>& planes) {
    for (std::size_t f = 0; f < m_faces.size(); ++f) {
      const int k = m_faces[f].wall;
      if (k < 0 || planes[std::size_t(k)].edges.rows() == 0) continue;
      face_arcs(int(f), planes[std::size_t(k)]);
    }
  }

  // A curve edge clipped to a face: its part between the parameters t0 < t1.
  struct Piece {
    int edge;
    Scalar t0, t1;
  };

  // The signed distance of q inside edge i of a counter-clockwise polygon.
  static Scalar polygon_inside_dist(const std::vector<Vec2>& poly, std::size_t i, const Vec2& q) {
    auto cross2 = [](const Vec2& a, const Vec2& b) { return a(0) * b(1) - a(1) * b(0); };
    const std::size_t m = poly.size();
    const Vec2 a = poly[i], b = poly[(i + 1) % m];
    return cross2(b - a, q - a) / (b - a).norm();
  }

  // The distance of q to the boundary of a polygon; its nearest edge in *edge.
  static Scalar polygon_boundary_dist(const std::vector<Vec2>& poly, const Vec2& q,
                                      std::size_t* edge) {
    const std::size_t m = poly.size();
    Scalar best = std::numeric_limits<Scalar>::max();
    for (std::size_t i = 0; i < m; ++i) {
      const Vec2 a = poly[i], ab = poly[(i + 1) % m] - a;
      const Scalar t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), Scalar(0), Scalar(1));
      const Scalar d = (a + t * ab - q).norm();
      if (d < best) best = d, *edge = i;
    }
    return best;
  }

  // The pieces of the curve edges of p inside a face (its polygon poly and the curve vertices
  // q in the plane frame); piece_of: per curve edge, its piece or -1.
  std::vector<Piece> clip_pieces(const std::vector<Vec2>& poly, const CurvePlane<Scalar>& p,
                                 const std::vector<Vec2>& q, std::vector<int>& piece_of) const {
    // clip every curve edge to the face
    const std::size_t m = poly.size();
    const Eigen::Index ne = p.edges.rows();
    std::vector<Piece> pieces;
    piece_of.assign(static_cast<std::size_t>(ne), -1);
    for (Eigen::Index e = 0; e < ne; ++e) {
      const Vec2 a = q[std::size_t(p.edges(e, 0))], b = q[std::size_t(p.edges(e, 1))];
      Scalar t0 = 0, t1 = 1;
      bool empty = false;
      for (std::size_t i = 0; i < m && !empty; ++i) {
        // points within the tolerance outside count as inside; crossings are exact
        const Scalar da = polygon_inside_dist(poly, i, a), db = polygon_inside_dist(poly, i, b);
        if (da < -m_eps && db < -m_eps)
          empty = true;
        else if (da < -m_eps)
          t0 = std::max(t0, da / (da - db));
        else if (db < -m_eps)
          t1 = std::min(t1, da / (da - db));
      }
      if (empty || (t1 - t0) * (b - a).norm() <= m_eps) continue;
      // a piece along the boundary belongs to the face on its left
      const Vec2 mid = a + ((t0 + t1) / 2) * (b - a);
      std::size_t be = 0;
      if (polygon_boundary_dist(poly, mid, &be) <= m_eps) {
        const Vec2 dir = (b - a).normalized();
        const Vec2 left(-dir(1), dir(0));
        const Vec2 probe = mid + 100 * m_eps * left;
        bool in = true;
        for (std::size_t i = 0; i < m; ++i) in &= polygon_inside_dist(poly, i, probe) > 0;
        if (!in) continue;
      }
      piece_of[std::size_t(e)] = int(pieces.size());
      pieces.push_back({int(e), t0, t1});
    }
    return pieces;
  }

  // The arcs of the curve p in face f (appended to `m_arcs` and the face's `arcs`).
  void face_arcs(int f, const CurvePlane<Scalar>& p) {
    ArrangementFace& af = m_faces[std::size_t(f)];
    const PlaneFrame<Scalar> fr(m_planes[std::size_t(af.wall)].n);
    const Vec3 pn = m_planes[std::size_t(af.wall)].n;
    const Scalar pc_offset = m_planes[std::size_t(af.wall)].c;
    const std::size_t m = af.vertices.size();
    std::vector<Vec2> poly(m);
    for (std::size_t i = 0; i < m; ++i)
      poly[i] = fr.project(m_vertices[std::size_t(af.vertices[i])].position);
    const Eigen::Index ne = p.edges.rows(), nvc = p.vertices.rows();
    std::vector<Vec2> q(static_cast<std::size_t>(nvc));
    for (Eigen::Index i = 0; i < nvc; ++i)
      q[std::size_t(i)] = fr.project(p.vertices.row(i).transpose());
    std::vector<int> degree(static_cast<std::size_t>(nvc), 0);
    for (Eigen::Index e = 0; e < ne; ++e)
      ++degree[std::size_t(p.edges(e, 0))], ++degree[std::size_t(p.edges(e, 1))];
    std::vector<int> piece_of;
    const std::vector<Piece> pieces = clip_pieces(poly, p, q, piece_of);
    if (pieces.empty()) return;
    // end of a piece at its curve vertex: continue through interior degree-2 vertices
    auto point_of = [&](const Piece& pc, bool at_end) -> Vec3 {
      const Vec3 a = p.vertices.row(p.edges(pc.edge, 0)).transpose();
      const Vec3 b = p.vertices.row(p.edges(pc.edge, 1)).transpose();
      const Vec3 x = a + (at_end ? pc.t1 : pc.t0) * (b - a);
      return Vec3(x - (pn.dot(x) - pc_offset) * pn);  // onto the plane
    };
    auto classify = [&](const Piece& pc, bool at_end) {
      ArcEnd end;
      const Vec3 x = point_of(pc, at_end);
      std::size_t be = 0;
      if (polygon_boundary_dist(poly, fr.project(x), &be) <= 2 * m_eps) {
        end.edge = af.edges[be];
        for (int v : {af.vertices[be], af.vertices[(be + 1) % m]})
          if ((m_vertices[std::size_t(v)].position - x).norm() <= 2 * m_eps) end.vertex = v;
      }
      const Scalar t = at_end ? pc.t1 : pc.t0;
      if (t == (at_end ? Scalar(1) : Scalar(0)))
        end.curve_vertex = p.edges(pc.edge, at_end ? 1 : 0);
      return end;
    };
    // incident edges of each curve vertex
    std::vector<std::vector<int>> incident(static_cast<std::size_t>(nvc));
    for (Eigen::Index e = 0; e < ne; ++e)
      for (int s = 0; s < 2; ++s) incident[std::size_t(p.edges(e, s))].push_back(int(e));
    std::vector<char> used(pieces.size(), 0);
    // an end continues if it is an interior curve vertex of degree 2 whose other edge has a piece
    auto continuation = [&](const Piece& pc, const ArcEnd& end) -> int {
      if (end.on_boundary() || end.curve_vertex < 0) return -1;
      if (degree[std::size_t(end.curve_vertex)] != 2) return -1;
      for (int e2 : incident[std::size_t(end.curve_vertex)])
        if (e2 != pc.edge && piece_of[std::size_t(e2)] >= 0) return piece_of[std::size_t(e2)];
      return -1;
    };
    auto walk = [&](int first, bool forward, FaceArc<Scalar>& arc) {
      // forward: traverse the first piece from t0 to t1
      std::vector<Vec3> pts;
      int cur = first;
      bool fw = forward;
      arc.left = fw ? p.labels(pieces[std::size_t(first)].edge, 0)
                    : p.labels(pieces[std::size_t(first)].edge, 1);
      arc.right = fw ? p.labels(pieces[std::size_t(first)].edge, 1)
                     : p.labels(pieces[std::size_t(first)].edge, 0);
      arc.start = classify(pieces[std::size_t(first)], !fw);
      pts.push_back(point_of(pieces[std::size_t(first)], !fw));
      while (true) {
        used[std::size_t(cur)] = 1;
        const Piece& pc = pieces[std::size_t(cur)];
        arc.curve_edges.push_back(pc.edge);
        pts.push_back(point_of(pc, fw));
        const ArcEnd end = classify(pc, fw);
        const int nxt = continuation(pc, end);
        if (nxt < 0 || used[std::size_t(nxt)]) {
          if (nxt >= 0 && nxt == first) {
            arc.closed = true;
            pts.pop_back();
          } else {
            arc.end = end;
          }
          break;
        }
        const int v = end.curve_vertex;
        fw = p.edges(pieces[std::size_t(nxt)].edge, 0) == v;
        cur = nxt;
      }
      arc.points.resize(Eigen::Index(pts.size()), 3);
      for (std::size_t i = 0; i < pts.size(); ++i)
        arc.points.row(Eigen::Index(i)) = pts[i].transpose();
      if (arc.closed) arc.start = arc.end = ArcEnd();
    };
    // open arcs start at pieces with a terminal end (boundary, junction, or a dead end)
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (used[i]) continue;
      for (int s = 0; s < 2 && !used[i]; ++s) {
        const bool at_end = s == 1;
        const ArcEnd e = classify(pieces[i], at_end);
        if (continuation(pieces[i], e) >= 0) continue;
        FaceArc<Scalar> arc;
        arc.face = f;
        arc.plane = af.wall;
        walk(int(i), !at_end, arc);  // start from this terminal end
        af.arcs.push_back(int(m_arcs.size()));
        m_arcs.push_back(std::move(arc));
      }
    }
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (used[i]) continue;
      FaceArc<Scalar> arc;
      arc.face = f;
      arc.plane = af.wall;
      walk(int(i), true, arc);
      af.arcs.push_back(int(m_arcs.size()));
      m_arcs.push_back(std::move(arc));
    }
  }

  Info m_info = Info::NotComputed;
  bool m_has_input = false;
  Vec3 m_lo = Vec3::Zero(), m_hi = Vec3::Zero();
  Scalar m_eps = 0;
  std::vector<Plane> m_planes;
  std::vector<char> m_crosses;
  std::vector<signed char> m_const_sign;
  std::vector<Poly> m_polys;
  std::map<std::array<long long, 3>, std::vector<int>> m_grid;
  std::vector<ArrangementVertex<Scalar>> m_vertices;
  std::vector<ArrangementEdge> m_edges;
  std::vector<ArrangementFace> m_faces;
  std::vector<ArrangementCell<Scalar>> m_cells;
  std::vector<FaceArc<Scalar>> m_arcs;
};

}  // namespace loft

#endif  // LOFT_SECTIONS_ARRANGEMENT_HPP
