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

#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/core/error.hpp"
#include "loft/sections/arrangement.hpp"
#include "loft/sections/section_mesh.hpp"

namespace loft {

namespace detail {

/// Runs `work(bytes)` in a forked child process and returns the bytes it produced, so that a
/// crash of `work` (e.g. a failed `assert` of TetGen 1.5.0, which aborts) cannot kill the
/// caller. The child restores the default handlers of `SIGABRT`, `SIGSEGV`, `SIGBUS`, `SIGFPE`
/// and `SIGILL`, runs `work`, writes its bytes (or the message of an exception it threw) into a
/// pipe and leaves with `_exit`; the caller reads the pipe until the child closes it or the
/// time is up. The child's stderr goes into a second pipe, not to the caller's stderr: when the
/// child fails, the last line it wrote there (e.g. the text of a failed `assert`) ends the
/// error message, so a failure is one message and nothing else reaches the terminal. POSIX only
/// (`fork`, `pipe`, `poll`, `waitpid`).
/// \param work a callable `void(std::vector<char>&)`; it runs in the child only
/// \param timeout_s seconds the child may take (<= 0: no limit); then it is killed (`SIGKILL`)
/// \param where the `where()` of the errors
/// \throws loft::NumericalError if the child dies by a signal (naming it), does not finish in
///         time, exits otherwise than through `run_in_child`, or `work` threw (with its
///         message); or if the pipe or the child cannot be created
template <class Work>
std::vector<char> run_in_child(const Work& work, double timeout_s, const std::string& where) {
  int fd[2], ef[2];
  if (::pipe(fd) != 0) throw NumericalError(where, "cannot create a pipe for the child process");
  if (::pipe(ef) != 0) {
    ::close(fd[0]);
    ::close(fd[1]);
    throw NumericalError(where, "cannot create a pipe for the child process");
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int f : {fd[0], fd[1], ef[0], ef[1]}) ::close(f);
    throw NumericalError(where, "cannot start a child process (fork failed)");
  }
  if (pid == 0) {  // the child: never returns
    ::close(fd[0]);
    ::close(ef[0]);
    ::dup2(ef[1], 2);  // its stderr (assert messages) goes to the caller's error message
    ::close(ef[1]);
    for (int s : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(s, SIG_DFL);
    std::vector<char> bytes;
    char status = 0;
    try {
      work(bytes);
    } catch (const std::exception& e) {
      status = 1;
      const std::string msg = e.what();
      bytes.assign(msg.begin(), msg.end());
    } catch (...) {
      status = 1;
      const std::string msg = "an unknown exception";
      bytes.assign(msg.begin(), msg.end());
    }
    std::vector<char> frame(1 + bytes.size());
    frame[0] = status;
    std::copy(bytes.begin(), bytes.end(), frame.begin() + 1);
    std::size_t done = 0;
    while (done < frame.size()) {
      const ssize_t w = ::write(fd[1], frame.data() + done, frame.size() - done);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) ::_exit(3);
      done += std::size_t(w);
    }
    ::close(fd[1]);
    ::_exit(0);
  }
  ::close(fd[1]);
  ::close(ef[1]);
  std::vector<char> data;
  std::string err;  // the child's stderr (the last 4 KiB)
  const auto start = std::chrono::steady_clock::now();
  bool timed_out = false, data_open = true, err_open = true;
  std::vector<char> chunk(1 << 16);
  while (data_open || err_open) {
    int wait_ms = -1;
    if (timeout_s > 0) {
      const double left =
          timeout_s -
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (left <= 0) {
        timed_out = true;
        break;
      }
      wait_ms = int(std::min(left * 1000 + 1, 1e9));
    }
    pollfd p[2] = {{data_open ? fd[0] : -1, POLLIN, 0}, {err_open ? ef[0] : -1, POLLIN, 0}};
    const int r = ::poll(p, 2, wait_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    if (r == 0) continue;  // the deadline is checked above
    for (int i = 0; i < 2; ++i) {
      if (p[i].fd < 0 || p[i].revents == 0) continue;
      const ssize_t n = ::read(p[i].fd, chunk.data(), chunk.size());
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {  // end of file: the child is done (or died)
        (i == 0 ? data_open : err_open) = false;
        continue;
      }
      if (i == 0) {
        data.insert(data.end(), chunk.begin(), chunk.begin() + n);
      } else {
        err.append(chunk.data(), std::size_t(n));
        if (err.size() > 4096) err.erase(0, err.size() - 4096);
      }
    }
  }
  ::close(fd[0]);
  ::close(ef[0]);
  // the last non-empty line of the child's stderr, appended to its error messages
  while (!err.empty() && (err.back() == '\n' || err.back() == '\r' || err.back() == ' '))
    err.pop_back();
  const std::size_t eol = err.find_last_of('\n');
  const std::string said = eol == std::string::npos ? err : err.substr(eol + 1);
  const std::string tail = said.empty() ? std::string() : "; it wrote: " + said;
  if (timed_out) ::kill(pid, SIGKILL);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "the child process did not finish within %g s and was killed",
                  timeout_s);
    throw NumericalError(where, buf);
  }
  if (WIFSIGNALED(st)) {
    const int sig = WTERMSIG(st);
    const char* name = sig == SIGABRT   ? "SIGABRT, e.g. a failed assert"
                       : sig == SIGSEGV ? "SIGSEGV"
                       : sig == SIGKILL ? "SIGKILL, e.g. out of memory"
                                        : "a signal";
    throw NumericalError(where, "the child process died by signal " + std::to_string(sig) + " (" +
                                    name + ")" + tail);
  }
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0 || data.empty())
    throw NumericalError(where, "the child process failed (exit status " +
                                    std::to_string(WIFEXITED(st) ? WEXITSTATUS(st) : -1) + ")" +
                                    tail);
  if (data[0] != 0)
    throw NumericalError(where,
                         "in the child process: " + std::string(data.begin() + 1, data.end()));
  return std::vector<char>(data.begin() + 1, data.end());
}

// appends / reads plain values and arrays (the child's TetGen output)
template <class T>
void put_bytes(std::vector<char>& b, const T* x, std::size_t n) {
  const char* c = reinterpret_cast<const char*>(x);
  b.insert(b.end(), c, c + n * sizeof(T));
}
template <class T>
void get_bytes(const std::vector<char>& b, std::size_t& at, T* x, std::size_t n,
               const std::string& where) {
  if (at + n * sizeof(T) > b.size())
    throw NumericalError(where, "the child process returned truncated TetGen output");
  std::memcpy(static_cast<void*>(x), b.data() + at, n * sizeof(T));
  at += n * sizeof(T);
}

}  // namespace detail

/// Parameters of `TetgenMesher`. `resolution` (from `MesherResolutionParams`, default 16) is the
/// base of the local refinement of `mesh_and_check`: its refinement round 1 asks for
/// `curve_resolution = 2 · resolution`, i.e. curve segments and facet triangles of the failing
/// planes at most `longest box side / (2 · resolution)` long. Round 0 does not use it.
template <class Scalar = double>
struct TetgenMesherParams : MesherResolutionParams<Scalar> {
  /// Radius–edge ratio bound of TetGen's quality refinement (switch `q`). Default 1.714, the
  /// published program's value. In [1, 100].
  Scalar radius_edge = Scalar(1.714);
  /// Global bound on the tetrahedron volume as a fraction of the box volume (switch `a`); 0 (the
  /// default): no bound, as the published program with TetGen 1.4 (its commented TetGen 1.5
  /// variant used `a50` in a box of about 3.5·10⁵, i.e. a fraction of about 1.4·10⁻⁴). In
  /// [0, 1].
  Scalar max_volume = Scalar(0);
  /// Curve points closer than `boundary_margin ·` box diagonal to the boundary of their face
  /// are left out of the PLC (with `embed_crossings` the segments bridge them; without, their
  /// segments are left out too), and crossing points on an edge closer than it to each other or
  /// to an end of the edge are one point. In (0, 0.1].
  Scalar boundary_margin = Scalar(1e-3);
  /// Embed the curve pieces that reach the arrangement edges too, as issue 12 and the
  /// published program do: the points where they meet an edge are inserted into the polygons of
  /// every face on that edge (those within `boundary_margin ·` diagonal of each other or of an
  /// end of the edge are one point), and the segments reach them. TetGen 1.5.0 aborts on some
  /// such PLCs (the points are collinear with the edge only up to rounding; liver): with
  /// `isolate`, the mesher then meshes the PLC without them (the pieces end at the last curve
  /// point inside the face farther than the margin from its boundary) and says so in the
  /// mesh's `crossing_fallback` (planes, point count, TetGen's error); without `isolate` an
  /// abort would kill the caller. Default true.
  bool embed_crossings = true;
  /// Curve points of one face closer than `merge_distance ·` box diagonal to each other are one
  /// PLC point (ringc has curve vertices 7e-7 of the diagonal apart, a feature far below any
  /// mesh size). In [0, 1e-2].
  Scalar merge_distance = Scalar(1e-5);
  /// Run TetGen in a forked child process (`detail::run_in_child`; POSIX), so that TetGen
  /// 1.5.0's failed `assert`s (it aborts on some near-degenerate PLCs) and endless loops become
  /// a `loft::NumericalError` instead of killing or hanging the caller. Default true; false
  /// runs it in the calling process (faster by the copy of the output, a few ms).
  bool isolate = true;
  /// Seconds TetGen may take in the child process (`isolate`) before it is killed and
  /// `loft::NumericalError` is thrown; 0: no limit. Default 300. In [0, 1e6].
  Scalar timeout = Scalar(300);

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(radius_edge >= 1) || !(radius_edge <= 100))
      throw InvalidInput("loft::TetgenMesherParams::radius_edge", "must be in [1, 100]");
    if (!(max_volume >= 0) || !(max_volume <= 1))
      throw InvalidInput("loft::TetgenMesherParams::max_volume", "must be in [0, 1]");
    this->check_resolution("loft::TetgenMesherParams");
    if (!(boundary_margin > 0) || !(boundary_margin <= Scalar(0.1)))
      throw InvalidInput("loft::TetgenMesherParams::boundary_margin", "must be in (0, 0.1]");
    if (!(merge_distance >= 0) || !(merge_distance <= Scalar(1e-2)))
      throw InvalidInput("loft::TetgenMesherParams::merge_distance", "must be in [0, 1e-2]");
    if (!(timeout >= 0) || !(timeout <= Scalar(1e6)))
      throw InvalidInput("loft::TetgenMesherParams::timeout", "must be in [0, 1e6] seconds");
  }
};

/// The TetGen mesher (AGPL-3+ through TetGen; see the file comment). The PLC is built like the
/// published program's: points are the arrangement vertices and the curve points inside the
/// faces; one facet per arrangement face (marker `face + 1`) made of its polygon and each curve
/// segment in it as a 2-vertex polygon; one region per cell, seeded at the cell's centroid (the
/// mean of its vertices, inside since cells are convex), attribute `cell + 1`.
///
/// **Crossing points** (`embed_crossings`, default): the curve pieces that reach an
/// arrangement edge are embedded up to the edge, the points where they meet it inserted into the
/// polygons of the (up to four) faces on the edge; curve points within `boundary_margin` of
/// their face's boundary are left out. TetGen 1.5.0 aborts on some of these PLCs (an `assert`
/// in `sscoutsegment` on liver: the inserted points are collinear with the edge only up to
/// rounding); in the child process (`isolate`) that failure makes the mesher fall back to the
/// PLC without crossing points, whose pieces end at the last curve point inside the face (the
/// published program's difference), and records it in `SectionMesh::crossing_fallback`. The labels
/// do not depend on it: plane vertices are labelled by point location (`label_section_mesh`). After
/// TetGen, `separate_curves` makes the embedded curves a full subcomplex of each plane's
/// triangulation (see there). TetGen 1.5 runs with the switches `pzQAq<radius_edge>` (+ `a<volume>`
/// when `max_volume > 0`); tetrahedra get their cell from the region attribute, the plane triangles
/// are the boundary triangles whose facet marker is a plane face, and a vertex lies on the walls of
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
    params.check();
    if (curve_resolution < 0)
      throw InvalidInput("loft::TetgenMesher", "curve_resolution must be >= 0");
    CrossingFallback fb;
    if (params.embed_crossings && params.isolate) {
      try {
        return mesh_plc(arr, refine_planes, curve_resolution, true, &fb);
      } catch (const NumericalError& e) {
        // TetGen failed on the crossing points: the PLC without them, reported in the mesh
        fb.active = true;
        fb.reason = e.what();
      }
    }
    auto m = mesh_plc(arr, refine_planes, curve_resolution,
                      params.embed_crossings && !params.isolate, nullptr);
    if (fb.active && fb.points > 0) m.crossing_fallback = std::move(fb);
    return m;
  }

 private:
  // The points and curve segments of a PLC (`mesh_plc`).
  struct Plc {
    std::vector<Vec3> pts;                                     // the PLC points
    std::vector<std::vector<std::array<int, 2>>> segs;         // per face: its curve segments
    std::vector<std::vector<std::pair<Scalar, int>>> on_edge;  // per edge: (t from v0, point)
  };

  // the mesh of one PLC: with the crossing points on the arrangement edges or without
  SectionMesh<Scalar> mesh_plc(const PlaneArrangement<Scalar>& arr,
                               const std::vector<int>& refine_planes, int curve_resolution,
                               bool crossings, CrossingFallback* asked) const {
    const std::string where = "loft::TetgenMesher";
    if (arr.info() != Info::Success) throw LogicError(where, "the arrangement is not computed");
    const Vec3 lo = arr.box_lo(), hi = arr.box_hi(), ext = hi - lo;
    const Scalar diag = ext.norm();
    const Scalar hc = curve_resolution > 0 ? ext.maxCoeff() / Scalar(curve_resolution) : 0;
    std::vector<char> refine(arr.num_planes(), 0);
    if (curve_resolution > 0)
      for (int k : refine_planes)
        if (k >= 0 && std::size_t(k) < arr.num_planes()) refine[std::size_t(k)] = 1;

    // --- the PLC --------------------------------------------------------------------------
    const Plc plc = plc_points(arr, diag, crossings, asked);
    const auto& pts = plc.pts;
    const auto& segs = plc.segs;
    const std::size_t nf = arr.faces().size();
    tetgenio in, out;
    tetgen_input(arr, plc, refine, hc, in);

    // --- TetGen -----------------------------------------------------------------------------
    char sw[128];
    if (params.max_volume > 0)
      std::snprintf(sw, sizeof sw, "pzQAq%.6ga%.9g", double(params.radius_edge),
                    double(params.max_volume * ext.prod()));
    else
      std::snprintf(sw, sizeof sw, "pzQAq%.6g", double(params.radius_edge));
    const int code = run_tetgen(sw, in, out, where);
    if (code != 0)
      throw NumericalError(where, "TetGen failed with code " + std::to_string(code) + " (" +
                                      tetgen_error(code) + ") on switches '" + sw + "'");
    // the embedded curve segments of each plane, for `separate_curves`
    std::vector<std::vector<std::array<Vec3, 2>>> plane_segs(arr.num_planes());
    for (std::size_t f = 0; f < nf; ++f) {
      const int wall = arr.faces()[f].wall;
      if (wall < 0) continue;
      for (const auto& sg : segs[f])
        plane_segs[std::size_t(wall)].push_back({pts[std::size_t(sg[0])], pts[std::size_t(sg[1])]});
    }
    return convert(arr, out, plane_segs, where);
  }

  // The PLC points (the arrangement vertices, the curve points strictly inside their faces,
  // with `crossings` those where arcs meet arrangement edges) and the curve segments per face;
  // `asked`: the crossing points and their planes, for the fallback report.
  Plc plc_points(const PlaneArrangement<Scalar>& arr, Scalar diag, bool crossings,
                 CrossingFallback* asked) const {
    Plc plc;
    auto& pts = plc.pts;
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
    auto& segs = plc.segs;
    segs.resize(arr.faces().size());
    std::vector<std::vector<int>> face_points(arr.faces().size());
    // embed_crossings: the points where arcs meet arrangement edges, on the edge (parameter t
    // from v0), shared by every face on the edge; within boundary_margin of another one (or of
    // an end of the edge) they are that point
    auto& on_edge = plc.on_edge;
    on_edge.resize(arr.edges().size());
    auto crossing_point = [&](const ArcEnd& e, const Vec3& x) {
      if (e.vertex >= 0) return e.vertex;
      const auto& ae = arr.edges()[std::size_t(e.edge)];
      const Vec3 a = arr.vertices()[std::size_t(ae.v0)].position;
      const Vec3 ab = arr.vertices()[std::size_t(ae.v1)].position - a;
      const Scalar len = ab.norm();
      const Scalar t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), Scalar(0), Scalar(1));
      if (t * len <= margin) return ae.v0;
      if ((1 - t) * len <= margin) return ae.v1;
      for (const auto& q : on_edge[std::size_t(e.edge)])
        if (std::abs(q.first - t) * len <= margin) return q.second;
      on_edge[std::size_t(e.edge)].push_back({t, int(pts.size())});
      pts.push_back(a + t * ab);
      return int(pts.size()) - 1;
    };
    const Scalar merge = params.merge_distance * diag;
    std::set<int> crossing_ids, crossing_planes;  // for `asked` (the fallback report)
    for (const auto& arc : arr.arcs()) {
      const Eigen::Index n = arc.points.rows();
      if (n < 2) continue;
      const auto& af = arr.faces()[std::size_t(arc.face)];
      std::vector<int> ids(static_cast<std::size_t>(n), -1);
      for (Eigen::Index r = 0; r < n; ++r) {
        const Vec3 x = arc.points.row(r).transpose();
        const bool first = !arc.closed && r == 0, last = !arc.closed && r == n - 1;
        const ArcEnd* end = first ? &arc.start : last ? &arc.end : nullptr;
        if (end && end->on_boundary()) {
          if (crossings) ids[std::size_t(r)] = crossing_point(*end, x);
          if (crossings && asked) {
            crossing_ids.insert(ids[std::size_t(r)]);
            crossing_planes.insert(arc.plane);
          }
          continue;
        }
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
        // a point within `merge_distance` of one already in this face's PLC is that point
        auto& placed = face_points[std::size_t(arc.face)];
        int near = -1;
        for (int q : placed)
          if ((pts[std::size_t(q)] - x).norm() <= merge) {
            near = q;
            break;
          }
        if (near >= 0) {
          ids[std::size_t(r)] = near;
          if (end && end->curve_vertex >= 0)
            junction[std::make_pair(arc.plane, end->curve_vertex)] = near;
          continue;
        }
        ids[std::size_t(r)] = int(pts.size());
        placed.push_back(int(pts.size()));
        pts.push_back(x);
      }
      auto& fs = segs[std::size_t(arc.face)];
      if (crossings) {  // the points left out near the boundary are bridged
        std::vector<int> kept;
        for (int id : ids)
          if (id >= 0) kept.push_back(id);
        const std::size_t nk = kept.size();
        for (std::size_t r = 0; nk > 1 && r + 1 < nk + (arc.closed ? 1 : 0); ++r)
          if (kept[r] != kept[(r + 1) % nk]) fs.push_back({kept[r], kept[(r + 1) % nk]});
        continue;
      }
      for (Eigen::Index r = 0; r + 1 < n + (arc.closed ? 1 : 0); ++r) {
        const int a = ids[std::size_t(r)], b = ids[std::size_t((r + 1) % n)];
        if (a >= 0 && b >= 0 && a != b) fs.push_back({a, b});
      }
    }

    if (asked) {  // filled before TetGen runs, so that a failure can report it
      asked->planes.assign(crossing_planes.begin(), crossing_planes.end());
      asked->points = int(crossing_ids.size());
    }
    return plc;
  }

  // The TetGen input of a PLC: points, one facet per face (its polygon with the crossing points,
  // its curve segments), the refinement constraints of the planes `refine` (size hc), regions.
  static void tetgen_input(const PlaneArrangement<Scalar>& arr, const Plc& plc,
                           const std::vector<char>& refine, Scalar hc, tetgenio& in) {
    const auto& pts = plc.pts;
    const auto& segs = plc.segs;
    const auto& on_edge = plc.on_edge;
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
      std::vector<int> poly;  // the face's polygon with the crossing points on its edges
      for (std::size_t i = 0; i < af.vertices.size(); ++i) {
        const int u = af.vertices[i];
        poly.push_back(u);
        const int e = i < af.edges.size() ? af.edges[i] : -1;
        if (e < 0 || on_edge[std::size_t(e)].empty()) continue;
        auto q = on_edge[std::size_t(e)];
        std::sort(q.begin(), q.end());
        if (arr.edges()[std::size_t(e)].v0 != u) std::reverse(q.begin(), q.end());
        for (const auto& x : q) poly.push_back(x.second);
      }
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
  }

  // Runs TetGen on `in` (in a child process with `isolate`); its error code, 0 on success.
  int run_tetgen(char* sw, tetgenio& in, tetgenio& out, const std::string& where) const {
    int code = 0;
    if (params.isolate) {
      const std::vector<char> bytes = detail::run_in_child(
          [&](std::vector<char>& b) {
            tetgenio o;
            int c = 0;
            try {
              tetrahedralize(sw, &in, &o);
            } catch (int e) {
              c = e;
            }
            put_output(o, c, b);
          },
          double(params.timeout), where + " (TetGen on switches '" + sw + "')");
      code = get_output(bytes, out, where);
    } else {
      try {
        tetrahedralize(sw, &in, &out);
      } catch (int c) {
        code = c;
      }
    }
    return code;
  }

  // the parts of TetGen's output that `convert` reads, with TetGen's error code first
  static void put_output(const tetgenio& o, int code, std::vector<char>& b) {
    const bool ok = code == 0 && o.pointlist && o.tetrahedronlist && o.trifacelist;
    const int h[7] = {code,
                      ok ? o.numberofpoints : 0,
                      ok ? o.numberofcorners : 0,
                      ok ? o.numberoftetrahedra : 0,
                      ok && o.tetrahedronattributelist ? o.numberoftetrahedronattributes : 0,
                      ok ? o.numberoftrifaces : 0,
                      ok && o.trifacemarkerlist ? 1 : 0};
    detail::put_bytes(b, h, 7);
    if (!ok) return;
    detail::put_bytes(b, o.pointlist, 3 * std::size_t(h[1]));
    detail::put_bytes(b, o.tetrahedronlist, std::size_t(h[2]) * std::size_t(h[3]));
    if (h[4] > 0)
      detail::put_bytes(b, o.tetrahedronattributelist, std::size_t(h[4]) * std::size_t(h[3]));
    detail::put_bytes(b, o.trifacelist, 3 * std::size_t(h[5]));
    if (h[6]) detail::put_bytes(b, o.trifacemarkerlist, std::size_t(h[5]));
  }
  static int get_output(const std::vector<char>& b, tetgenio& o, const std::string& where) {
    std::size_t at = 0;
    int h[7];
    detail::get_bytes(b, at, h, 7, where);
    for (int i = 1; i < 6; ++i)
      if (h[i] < 0) throw NumericalError(where, "the child process returned bad TetGen output");
    if (h[0] != 0) return h[0];
    o.numberofpoints = h[1];
    o.numberofcorners = h[2];
    o.numberoftetrahedra = h[3];
    o.numberoftetrahedronattributes = h[4];
    o.numberoftrifaces = h[5];
    o.pointlist = new REAL[3 * std::size_t(h[1])];
    detail::get_bytes(b, at, o.pointlist, 3 * std::size_t(h[1]), where);
    o.tetrahedronlist = new int[std::size_t(h[2]) * std::size_t(h[3])];
    detail::get_bytes(b, at, o.tetrahedronlist, std::size_t(h[2]) * std::size_t(h[3]), where);
    if (h[4] > 0) {
      o.tetrahedronattributelist = new REAL[std::size_t(h[4]) * std::size_t(h[3])];
      detail::get_bytes(b, at, o.tetrahedronattributelist, std::size_t(h[4]) * std::size_t(h[3]),
                        where);
    }
    o.trifacelist = new int[3 * std::size_t(h[5])];
    detail::get_bytes(b, at, o.trifacelist, 3 * std::size_t(h[5]), where);
    if (h[6]) {
      o.trifacemarkerlist = new int[std::size_t(h[5])];
      detail::get_bytes(b, at, o.trifacemarkerlist, std::size_t(h[5]), where);
    }
    return 0;
  }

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
                                     const std::vector<std::vector<std::array<Vec3, 2>>>& psegs,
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
    Pieces g;
    g.pos.resize(std::size_t(nv));
    for (int v = 0; v < np; ++v)
      if (remap[std::size_t(v)] >= 0)
        for (int d = 0; d < 3; ++d)
          g.pos[std::size_t(remap[std::size_t(v)])](d) = Scalar(out.pointlist[3 * v + d]);
    const int ncells = int(arr.cells().size());
    const int na = out.numberoftetrahedronattributes;
    int zero_volume = 0;
    for (int t = 0; t < nt; ++t) {
      std::array<int, 4> q;
      for (int i = 0; i < 4; ++i)
        q[std::size_t(i)] = remap[std::size_t(out.tetrahedronlist[4 * t + i])];
      const Scalar o = g.orient(q);
      if (o < 0) std::swap(q[2], q[3]);
      if (o == 0) ++zero_volume;
      const int cell = int(std::lround(out.tetrahedronattributelist[na * t])) - 1;
      if (cell < 0 || cell >= ncells)
        throw NumericalError(where, "tetrahedron " + std::to_string(t) + " lies in no region");
      g.tets.push_back(q);
      g.cells.push_back(cell);
    }
    // walls of each vertex from the facets of its boundary triangles; plane triangles
    g.planes.assign(std::size_t(nv), {});
    std::vector<char> on_box(std::size_t(nv), 0);
    if (!out.trifacelist || !out.trifacemarkerlist)
      throw NumericalError(where, "TetGen returned no boundary triangles");
    const int nfaces = int(arr.faces().size());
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
          on_box[std::size_t(x)] = 1;
        else
          g.planes[std::size_t(x)].push_back(wall);
      }
      if (wall < 0) continue;
      const Scalar o = (g.pos[std::size_t(v[1])] - g.pos[std::size_t(v[0])])
                           .cross(g.pos[std::size_t(v[2])] - g.pos[std::size_t(v[0])])
                           .dot(arr.wall_normal(wall));
      g.tris.push_back(o >= 0 ? std::array<int, 3>{v[0], v[1], v[2]}
                              : std::array<int, 3>{v[0], v[2], v[1]});
      g.tri_plane.push_back(wall);
    }
    for (auto& p : g.planes) {
      std::sort(p.begin(), p.end());
      p.erase(std::unique(p.begin(), p.end()), p.end());
    }
    separate_curves(arr, psegs, g);

    SectionMesh<Scalar> m;
    nv = int(g.pos.size());
    m.V.resize(nv, 3);
    for (int v = 0; v < nv; ++v) m.V.row(v) = g.pos[std::size_t(v)].transpose();
    m.T.resize(Eigen::Index(g.tets.size()), 4);
    m.tet_cell.resize(Eigen::Index(g.tets.size()));
    for (std::size_t t = 0; t < g.tets.size(); ++t) {
      for (int i = 0; i < 4; ++i) m.T(Eigen::Index(t), i) = g.tets[t][std::size_t(i)];
      m.tet_cell(Eigen::Index(t)) = g.cells[t];
    }
    m.zero_volume_tets = zero_volume;
    m.vertex_planes = g.planes;
    // on the box: TetGen's box facets, and the new points of separate_curves on a box wall
    const Scalar eps = Scalar(1e-12) * (arr.box_hi() - arr.box_lo()).norm();
    m.on_box.assign(std::size_t(nv), false);
    for (int v = 0; v < nv; ++v) {
      bool b = std::size_t(v) < on_box.size() && on_box[std::size_t(v)];
      for (int d = 0; d < 3 && !b && std::size_t(v) >= on_box.size(); ++d)
        b = std::abs(g.pos[std::size_t(v)](d) - arr.box_lo()(d)) <= eps ||
            std::abs(g.pos[std::size_t(v)](d) - arr.box_hi()(d)) <= eps;
      m.on_box[std::size_t(v)] = b;
    }
    std::vector<std::array<int, 4>> tris;  // a, b, c, plane
    for (std::size_t i = 0; i < g.tris.size(); ++i)
      tris.push_back({g.tris[i][0], g.tris[i][1], g.tris[i][2], g.tri_plane[i]});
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

  // The mesh while `separate_curves` edits it: positions, tetrahedra with their cells, plane
  // triangles with their planes, the planes of each vertex, and which simplices use a vertex.
  struct Pieces {
    std::vector<Vec3> pos;
    std::vector<std::array<int, 4>> tets;
    std::vector<int> cells;
    std::vector<std::array<int, 3>> tris;
    std::vector<int> tri_plane;
    std::vector<std::vector<int>> planes;
    std::vector<std::vector<int>> tets_of, tris_of;  // per vertex

    Scalar orient(const std::array<int, 4>& t) const {
      const Vec3& a = pos[std::size_t(t[0])];
      return (pos[std::size_t(t[1])] - a)
          .cross(pos[std::size_t(t[2])] - a)
          .dot(pos[std::size_t(t[3])] - a);
    }
    void index() {
      tets_of.assign(pos.size(), {});
      tris_of.assign(pos.size(), {});
      for (std::size_t t = 0; t < tets.size(); ++t)
        for (int v : tets[t]) tets_of[std::size_t(v)].push_back(int(t));
      for (std::size_t t = 0; t < tris.size(); ++t)
        for (int v : tris[t]) tris_of[std::size_t(v)].push_back(int(t));
    }
    // a new vertex at x on the planes common to all of `from`
    int add_vertex(const Vec3& x, const std::vector<int>& from) {
      std::vector<int> common = planes[std::size_t(from[0])];
      for (std::size_t i = 1; i < from.size(); ++i) {
        const auto& o = planes[std::size_t(from[i])];
        std::vector<int> keep;
        std::set_intersection(common.begin(), common.end(), o.begin(), o.end(),
                              std::back_inserter(keep));
        common.swap(keep);
      }
      pos.push_back(x);
      planes.push_back(common);
      tets_of.emplace_back();
      tris_of.emplace_back();
      return int(pos.size()) - 1;
    }
    template <std::size_t N>
    static bool has(const std::array<int, N>& s, int v) {
      return std::find(s.begin(), s.end(), v) != s.end();
    }
    static void drop(std::vector<int>& list, int x) {
      list.erase(std::find(list.begin(), list.end(), x));
    }
    // every simplex (of `simp`, incidence `of`) that contains all of `face` is replaced by the
    // copies with one vertex of `face` replaced by `z` each (orientation is kept: `z` is a
    // convex combination of `face`)
    template <std::size_t N>
    static void split(std::vector<std::array<int, N>>& simp, std::vector<std::vector<int>>& of,
                      const std::vector<int>& face, int z, std::vector<int>* tag) {
      std::vector<int> hit;
      for (int s : of[std::size_t(face[0])]) {
        bool all = true;
        for (int v : face) all &= has(simp[std::size_t(s)], v);
        if (all) hit.push_back(s);
      }
      for (int s : hit) {
        const std::array<int, N> orig = simp[std::size_t(s)];
        for (std::size_t i = 0; i < face.size(); ++i) {
          std::array<int, N> c = orig;
          *std::find(c.begin(), c.end(), face[i]) = z;
          int id = s;
          if (i == 0) {
            simp[std::size_t(s)] = c;
          } else {
            id = int(simp.size());
            simp.push_back(c);
            if (tag) {
              const int value = (*tag)[std::size_t(s)];
              tag->push_back(value);
            }
          }
          for (int v : c)
            if (v != face[i] || i != 0) {
              auto& l = of[std::size_t(v)];
              if (std::find(l.begin(), l.end(), id) == l.end()) l.push_back(id);
            }
        }
        // orig's face vertex face[0] left simplex s (replaced by z)
        drop(of[std::size_t(face[0])], s);
      }
    }
  };

  // Makes the embedded curves a full subcomplex of every plane's triangulation, so that each
  // region of a plane's curve network deformation-retracts onto the triangles spanned by its
  // vertices off the curves (and a vertex on a curve, whichever side's label it takes, is a
  // cone over an arc of its link): a plane edge that joins two points on the plane's curves
  // without being a curve edge (a chord, e.g. across a thin wall) is bisected, and a plane
  // triangle whose three edges are curve edges (a triangular region) is split at its centroid;
  // each split divides every tetrahedron around the edge or face, so the mesh stays
  // conforming. The new points lie off the curves and get their label by point location.
  static void separate_curves(const PlaneArrangement<Scalar>& arr,
                              const std::vector<std::vector<std::array<Vec3, 2>>>& psegs,
                              Pieces& g) {
    const Vec3 lo = arr.box_lo(), ext = arr.box_hi() - lo;
    const Scalar tol = Scalar(1e-9) * ext.norm();
    // the segments in buckets (per plane) of side `cs`
    const int nb = 64;
    const Scalar cs = ext.maxCoeff() / Scalar(nb);
    auto bucket_of = [&](const Vec3& x, int d) {
      return std::clamp(int(std::floor((x(d) - lo(d)) / cs)), 0, nb - 1);
    };
    std::map<std::array<int, 4>, std::vector<int>> buckets;  // (plane, i, j, k) -> segments
    for (std::size_t k = 0; k < psegs.size(); ++k)
      for (std::size_t s = 0; s < psegs[k].size(); ++s) {
        const Vec3 a = psegs[k][s][0].cwiseMin(psegs[k][s][1]) - Vec3::Constant(tol);
        const Vec3 b = psegs[k][s][0].cwiseMax(psegs[k][s][1]) + Vec3::Constant(tol);
        for (int i = bucket_of(a, 0); i <= bucket_of(b, 0); ++i)
          for (int j = bucket_of(a, 1); j <= bucket_of(b, 1); ++j)
            for (int l = bucket_of(a, 2); l <= bucket_of(b, 2); ++l)
              buckets[{int(k), i, j, l}].push_back(int(s));
      }
    auto on_curve = [&](const Vec3& x, int k) {
      const auto it = buckets.find({k, bucket_of(x, 0), bucket_of(x, 1), bucket_of(x, 2)});
      if (it == buckets.end()) return false;
      for (int s : it->second) {
        const Vec3& a = psegs[std::size_t(k)][std::size_t(s)][0];
        const Vec3 ab = psegs[std::size_t(k)][std::size_t(s)][1] - a;
        const Scalar t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), Scalar(0), Scalar(1));
        if ((a + t * ab - x).norm() <= tol) return true;
      }
      return false;
    };
    // per plane triangle, which of its vertices lie on its plane's curves
    std::map<std::pair<int, int>, bool> vertex_on;  // (vertex, plane)
    auto v_on = [&](int v, int k) {
      const auto key = std::make_pair(v, k);
      auto it = vertex_on.find(key);
      if (it != vertex_on.end()) return it->second;
      const bool r = on_curve(g.pos[std::size_t(v)], k);
      vertex_on.emplace(key, r);
      return r;
    };
    std::vector<std::array<int, 2>> chords;
    std::vector<std::array<int, 3>> closed;
    {
      std::map<std::array<int, 2>, char> seen;
      for (std::size_t t = 0; t < g.tris.size(); ++t) {
        const int k = g.tri_plane[t];
        const auto& tr = g.tris[t];
        if (!v_on(tr[0], k) || !v_on(tr[1], k) || !v_on(tr[2], k)) {
          for (int e = 0; e < 3; ++e) {
            const int a = std::min(tr[std::size_t(e)], tr[std::size_t((e + 1) % 3)]);
            const int b = std::max(tr[std::size_t(e)], tr[std::size_t((e + 1) % 3)]);
            if (!v_on(a, k) || !v_on(b, k) || seen.count({a, b})) continue;
            seen[{a, b}] = 1;
            if (!on_curve((g.pos[std::size_t(a)] + g.pos[std::size_t(b)]) / 2, k))
              chords.push_back({a, b});
          }
          continue;
        }
        int curve_edges = 0;
        for (int e = 0; e < 3; ++e) {
          const int a = std::min(tr[std::size_t(e)], tr[std::size_t((e + 1) % 3)]);
          const int b = std::max(tr[std::size_t(e)], tr[std::size_t((e + 1) % 3)]);
          if (on_curve((g.pos[std::size_t(a)] + g.pos[std::size_t(b)]) / 2, k)) {
            ++curve_edges;
          } else if (!seen.count({a, b})) {
            seen[{a, b}] = 1;
            chords.push_back({a, b});
          }
        }
        if (curve_edges == 3) closed.push_back(tr);
      }
    }
    if (chords.empty() && closed.empty()) return;
    std::sort(chords.begin(), chords.end());
    g.index();
    for (const auto& c : closed) {
      const int z = g.add_vertex(
          (g.pos[std::size_t(c[0])] + g.pos[std::size_t(c[1])] + g.pos[std::size_t(c[2])]) / 3,
          {c[0], c[1], c[2]});
      Pieces::split(g.tets, g.tets_of, {c[0], c[1], c[2]}, z, &g.cells);
      Pieces::split(g.tris, g.tris_of, {c[0], c[1], c[2]}, z, &g.tri_plane);
    }
    for (const auto& c : chords) {
      const int z =
          g.add_vertex((g.pos[std::size_t(c[0])] + g.pos[std::size_t(c[1])]) / 2, {c[0], c[1]});
      Pieces::split(g.tets, g.tets_of, {c[0], c[1]}, z, &g.cells);
      Pieces::split(g.tris, g.tris_of, {c[0], c[1]}, z, &g.tri_plane);
    }
  }
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_TETGEN_MESHER_HPP
