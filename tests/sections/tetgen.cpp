// TetgenMesher (adapters/tetgen_mesher.hpp, AGPL TetGen): the same invariants as the native
// mesher (mesh_checks.hpp: volumes, shared faces, no tet across a plane, planes covered by
// their triangles, tets in their cells), labels at plane vertices equal the input labels, and
// the curves embedded as mesh vertices and a full subcomplex of each plane's triangulation (no
// plane edge joins two curve points without being a curve edge), the per-plane check on the
// shipped inputs, and TetGen in a child process (an abort or a hang is a loft:: error).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "loft/adapters/tetgen_mesher.hpp"
#include "loft/io/contour.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "mesh_checks.hpp"
#include "sections_fixture.hpp"

namespace {
using TV3 = Eigen::Vector3d;
using TArr = loft::PlaneArrangement<double>;

double curve_distance(const loft::SectionInput<double>& in, int k, const TV3& x);

// every plane vertex carries the input label at its point (lowest plane on lines), and
// `label_conflicts` counts the vertices whose planes disagree; returns the number of those that
// lie on none of their planes' curves (on a curve, e.g. an embedded crossing point of two
// planes' curves on their line, either side's label is right)
int check_plane_labels(const loft::SectionMesh<double>& m, const loft::SectionInput<double>& in) {
  int disagree = 0, wrong = 0, off_curve = 0;
  const double tol = 1e-9 * (in.hi - in.lo).norm();
  for (int v = 0; v < m.num_vertices(); ++v) {
    const auto& vp = m.vertex_planes[std::size_t(v)];
    const TV3 x = m.V.row(v).transpose();
    if (vp.empty()) {
      wrong += m.vertex_label(v) != (m.on_box[std::size_t(v)] ? 0 : -1);
      continue;
    }
    wrong += m.vertex_label(v) != loft::plane_label_at(in.network.planes[std::size_t(vp[0])], x);
    bool differs = false, near = false;
    for (std::size_t i = 1; i < vp.size(); ++i)
      differs |=
          loft::plane_label_at(in.network.planes[std::size_t(vp[i])], x) != m.vertex_label(v);
    for (int k : vp) near |= differs && curve_distance(in, k, x) <= tol;
    disagree += differs;
    off_curve += differs && !near;
  }
  CHECK(wrong == 0);
  CHECK(disagree == m.label_conflicts);
  return off_curve;
}

// the number of curve vertices of the planes that are no mesh vertex but lie inside a face
// farther than `margin` from its boundary (they must all be mesh vertices)
int missing_curve_vertices(const TArr& a, const loft::SectionInput<double>& in,
                           const loft::SectionMesh<double>& m, double margin) {
  int missing = 0;
  const double tol = 1e-9 * (a.box_hi() - a.box_lo()).norm();
  for (const auto& arc : a.arcs())
    for (Eigen::Index r = 1; r + 1 < arc.points.rows(); ++r) {
      const TV3 x = arc.points.row(r).transpose();
      const auto& f = a.faces()[std::size_t(arc.face)];
      double d = 1e300;
      for (std::size_t i = 0; i < f.vertices.size(); ++i) {
        const TV3 p = a.vertices()[std::size_t(f.vertices[i])].position;
        const TV3 q = a.vertices()[std::size_t(f.vertices[(i + 1) % f.vertices.size()])].position;
        const double t = std::clamp((x - p).dot(q - p) / (q - p).squaredNorm(), 0.0, 1.0);
        d = std::min(d, (p + t * (q - p) - x).norm());
      }
      if (d <= 2 * margin) continue;
      bool found = false;
      for (int v = 0; v < m.num_vertices() && !found; ++v)
        found = (m.V.row(v).transpose() - x).norm() <= tol;
      missing += !found;
    }
  (void)in;
  return missing;
}

// distance of x to the input curves of plane k
double curve_distance(const loft::SectionInput<double>& in, int k, const TV3& x) {
  const auto& p = in.network.planes[std::size_t(k)];
  const TV3 n = p.normal.normalized();
  const TV3 y = x - (n.dot(x) - p.offset) * n;  // the curve points are on the plane up to 1e-4
  double d = 1e300;
  for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
    TV3 a = p.vertices.row(p.edges(e, 0)).transpose(),
        b = p.vertices.row(p.edges(e, 1)).transpose();
    a -= (n.dot(a) - p.offset) * n;
    b -= (n.dot(b) - p.offset) * n;
    const double t = std::clamp((y - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    d = std::min(d, (a + t * (b - a) - y).norm());
  }
  return d;
}

// the plane edges whose two end points lie on their plane's input curves (within `tol`) but
// whose midpoint is farther than `mid_tol` from them (chords: the curves would not be a full
// subcomplex of the plane's triangulation; `mid_tol` allows for the embedded curves leaving
// out the curve points within the boundary margin)
int plane_chords(const loft::SectionMesh<double>& m, const loft::SectionInput<double>& in,
                 double tol, double mid_tol) {
  int chords = 0;
  // whether vertex v lies on plane k's curves, computed once per (vertex, plane): -1 unknown
  const std::size_t np = in.network.planes.size();
  std::vector<signed char> on(std::size_t(m.num_vertices()) * np, -1);
  auto on_curve = [&](int v, int k) {
    signed char& o = on[std::size_t(v) * np + std::size_t(k)];
    if (o < 0) o = curve_distance(in, k, m.V.row(v).transpose()) <= tol;
    return o == 1;
  };
  for (Eigen::Index t = 0; t < m.plane_triangles.rows(); ++t) {
    const int k = m.triangle_plane(t);
    for (int e = 0; e < 3; ++e) {
      const int va = m.plane_triangles(t, e), vb = m.plane_triangles(t, (e + 1) % 3);
      const TV3 a = m.V.row(va).transpose(), b = m.V.row(vb).transpose();
      if (on_curve(va, k) && on_curve(vb, k) && curve_distance(in, k, (a + b) / 2) > mid_tol)
        ++chords;
    }
  }
  return chords;
}
}  // namespace

TEST_CASE("TetgenMesher: oblique planes without curves conform", "[sections][tetgen]") {
  TArr a;
  a.compute(
      {sections_test::bare_plane(TV3(1, 0.2, 0.1), 0.65),
       sections_test::bare_plane(TV3(-0.3, 1, 0.2), 0.45),
       sections_test::bare_plane(TV3(0.1, 0.3, 1), 0.7),
       sections_test::bare_plane(TV3(1, 1, 1), 1.5), sections_test::bare_plane(TV3(1, -1, 0), 0)},
      TV3::Zero(), TV3(1, 0.8, 1.2));
  const loft::TetgenMesher<double> mesher;
  const auto m = mesher(a);
  REQUIRE(m.num_tets() > 0);
  sections_test::check_mesh(a, m);
  // every cell has tetrahedra (one region per cell)
  std::vector<int> per_cell(a.cells().size(), 0);
  for (int t = 0; t < m.num_tets(); ++t) ++per_cell[std::size_t(m.tet_cell(t))];
  for (int c : per_cell) CHECK(c > 0);
  // deterministic
  const auto again = mesher(a);
  CHECK(again.T == m.T);
  CHECK(again.V == m.V);
}

TEST_CASE("TetgenMesher: two squares, curves embedded, labels and check", "[sections][tetgen]") {
  loft::CurveNetwork<double> net;
  net.planes.push_back(sections_test::square_z(0.1, 0.9, 0.1, 0.9, 0));
  net.planes.push_back(sections_test::square_x(0.5, 0.1, 0.9, -0.5, 0.5));
  const auto in = loft::validate_sections_input(net);
  TArr a;
  a.compute(in);
  const loft::TetgenMesher<double> mesher;
  auto m = mesher(a);
  sections_test::check_mesh(a, m);
  loft::label_section_mesh(m, in);
  CHECK(check_plane_labels(m, in) == 0);
  CHECK(missing_curve_vertices(
            a, in, m, mesher.params.boundary_margin * (a.box_hi() - a.box_lo()).norm()) == 0);
  for (const auto& c : loft::section_plane_check(m, in)) {
    CHECK(c.ok);
    CHECK(c.mesh == c.input);
  }
  // local refinement of plane 1 only: more vertices on plane 1, the same on plane 0's interior
  const auto fine = mesher.mesh(a, {1}, 16);
  sections_test::check_mesh(a, fine);
  auto on_plane = [](const loft::SectionMesh<double>& mm, int k) {
    int n = 0;
    for (const auto& vp : mm.vertex_planes) n += vp == std::vector<int>{k};
    return n;
  };
  CHECK(on_plane(fine, 1) > 2 * on_plane(m, 1));
  // analytic, on a mesh refined on both planes (the unrefined one has no vertex inside the
  // square off its curve): plane 0 vertices strictly inside its square are 1, outside 0
  auto both = mesher.mesh(a, {0, 1}, 16);
  sections_test::check_mesh(a, both);
  loft::label_section_mesh(both, in);
  CHECK(check_plane_labels(both, in) == 0);
  int inside = 0, outside = 0;
  for (int v = 0; v < both.num_vertices(); ++v) {
    const auto& vp = both.vertex_planes[std::size_t(v)];
    if (vp != std::vector<int>{0}) continue;
    const TV3 x = both.V.row(v).transpose();
    const double d = std::min({x(0) - 0.1, 0.9 - x(0), x(1) - 0.1, 0.9 - x(1)});
    if (std::abs(d) < 1e-9) continue;
    CHECK(both.vertex_label(v) == (d > 0 ? 1 : 0));
    (d > 0 ? inside : outside)++;
  }
  CHECK(inside > 0);
  CHECK(outside > 0);
  // every plane-1 triangle within the refined faces is at most the requested area (h^2 / 2)
  const double h = (a.box_hi() - a.box_lo()).maxCoeff() / 16;
  double largest = 0;
  for (Eigen::Index t = 0; t < fine.plane_triangles.rows(); ++t) {
    if (fine.triangle_plane(t) != 1) continue;
    const TV3 x0 = fine.V.row(fine.plane_triangles(t, 0)).transpose();
    const TV3 x1 = fine.V.row(fine.plane_triangles(t, 1)).transpose();
    const TV3 x2 = fine.V.row(fine.plane_triangles(t, 2)).transpose();
    largest = std::max(largest, (x1 - x0).cross(x2 - x0).norm() / 2);
  }
  // (TetGen leaves a few triangles slightly larger at the acute corners where a curve segment
  // meets an arrangement edge: 0.0052 for the bound 0.00516)
  CHECK(largest <= h * h / 2 * 1.05);
}

TEST_CASE("TetgenMesher: bad parameters and an uncomputed arrangement", "[sections][tetgen]") {
  TArr a;
  CHECK_THROWS_AS(loft::TetgenMesher<double>()(a), loft::LogicError);
  a.compute({}, TV3::Zero(), TV3::Ones());
  loft::TetgenMesherParams<double> p;
  p.radius_edge = 0.5;
  CHECK_THROWS_AS(loft::TetgenMesher<double>(p)(a), loft::InvalidInput);
  p = {};
  p.max_volume = 2;
  CHECK_THROWS_AS(loft::TetgenMesher<double>(p)(a), loft::InvalidInput);
  p = {};
  CHECK_THROWS_AS(loft::TetgenMesher<double>(p).mesh(a, {}, -1), loft::InvalidInput);
  // a global volume bound gives more, smaller tetrahedra
  p.max_volume = 1e-3;
  const auto bounded = loft::TetgenMesher<double>(p)(a);
  sections_test::check_mesh(a, bounded);
  double vmax = 0;
  for (int t = 0; t < bounded.num_tets(); ++t)
    vmax = std::max(vmax, sections_test::tet_volume(bounded, t));
  CHECK(vmax <= 1e-3 * (1 + 1e-9));
}

namespace {
// the shipped input at the defaults: mesh_and_check passes, the mesh conforms, the labels are
// the input labels and no plane edge is a chord between curve points
sections_test::ShippedMeshing tetgen_shipped(const char* name) {
  auto s = sections_test::shipped_meshing(sections_test::multitopo_contour(name), name,
                                          loft::TetgenMesher<double>());
  if (!s.in) return s;
  const auto& a = s.arr;
  sections_test::check_mesh(a, s.r.mesh);
  CHECK(check_plane_labels(s.r.mesh, *s.in) <= 3);
  CHECK(plane_chords(s.r.mesh, *s.in, 1e-9 * (a.box_hi() - a.box_lo()).norm(),
                     1e-3 * (a.box_hi() - a.box_lo()).norm()) == 0);
  return s;
}
}  // namespace

namespace {
// the arc ends on arrangement edges that have a mesh vertex on the edge's walls within `margin`
int ends_embedded(const TArr& a, const loft::SectionMesh<double>& m, double margin) {
  int found = 0;
  for (const auto& arc : a.arcs())
    for (const loft::ArcEnd* e : {&arc.start, &arc.end}) {
      if (arc.closed || !e->on_boundary()) continue;
      const TV3 x =
          (e == &arc.start ? arc.points.row(0) : arc.points.row(arc.points.rows() - 1)).transpose();
      const auto& walls = a.edges()[std::size_t(e->edge)].walls;
      bool hit = false;
      for (int v = 0; v < m.num_vertices() && !hit; ++v) {
        if ((m.V.row(v).transpose() - x).norm() > margin) continue;
        const auto& vp = m.vertex_planes[std::size_t(v)];
        bool all = true;
        for (int w : walls) all &= w < 0 || std::find(vp.begin(), vp.end(), w) != vp.end();
        hit = all;
      }
      found += hit;
    }
  return found;
}
}  // namespace

TEST_CASE("TetgenMesher: shipped mug passes the per-plane check", "[sections][tetgen][data]") {
  const auto s = tetgen_shipped("mug");
  if (!s.in) return;
  const auto& r = s.r;
  const auto& a = s.arr;
  CHECK(r.rounds == 0);  // no refinement needed
  // the curve pieces reach the arrangement edges (embed_crossings): every arc end on an edge
  // is a mesh vertex on the edge (within the merge margin); without them far fewer are
  int ends = 0;
  for (const auto& arc : a.arcs())
    ends += arc.closed ? 0 : int(arc.start.on_boundary()) + int(arc.end.on_boundary());
  const double margin = 1e-3 * (a.box_hi() - a.box_lo()).norm();
  REQUIRE(ends > 0);
  CHECK(ends_embedded(a, r.mesh, margin) == ends);
  // exactly at the arc ends (not merged with a nearby point): more with than without
  loft::TetgenMesherParams<double> p;
  p.embed_crossings = false;
  const double tight = 1e-9 * (a.box_hi() - a.box_lo()).norm();
  CHECK(ends_embedded(a, r.mesh, tight) >
        ends_embedded(a, loft::TetgenMesher<double>(p)(a), tight));
  CHECK_FALSE(r.mesh.crossing_fallback.active);  // embedded: nothing to report
}

TEST_CASE("TetgenMesher: shipped liver passes the per-plane check", "[sections][tetgen][data]") {
  const auto s = tetgen_shipped("liver");
  if (!s.in) return;
  const auto& r = s.r;
  // the dissertation's TetGen mesh of liver (table 2.1) has 69 819 tets; ours differs by the
  // curve pieces near the plane-plane lines (TetGen 1.5.0 aborts on liver's crossing points,
  // so they are not embedded) and the chords split by separate_curves
  CHECK(std::abs(r.mesh.num_tets() - 69819) < 69819 / 5);
  // the fallback is reported exactly when it happened: TetGen 1.5.0 aborts on liver's crossing
  // points in the Release -march=native build (the arrangement's last bits decide; the -O1
  // sanitizer build embeds them). Reported: the planes whose arcs reach an arrangement edge
  // (recomputed here from the arcs), at least one crossing point and at most one per such arc
  // end, and TetGen's abort (signal 6) as the reason; not reported: every arc end is embedded
  std::vector<int> planes;
  int ends = 0;
  for (const auto& arc : s.arr.arcs())
    for (const loft::ArcEnd* e : {&arc.start, &arc.end})
      if (!arc.closed && e->on_boundary()) {
        planes.push_back(arc.plane);
        ++ends;
      }
  std::sort(planes.begin(), planes.end());
  planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
  const auto& fb = r.mesh.crossing_fallback;
  INFO("reason: " << fb.reason);
  const double margin = 1e-3 * (s.arr.box_hi() - s.arr.box_lo()).norm();
  const int embedded = ends_embedded(s.arr, r.mesh, margin);
  if (fb.active) {
    CHECK(fb.planes == planes);
    CHECK(fb.points > 0);
    CHECK(fb.points <= ends);
    CHECK(fb.reason.find("signal 6") != std::string::npos);
    CHECK(embedded < ends);
  } else {
    WARN("TetGen embedded liver's crossing points in this build: no fallback to report");
    CHECK(fb.planes.empty());
    CHECK(fb.points == 0);
    CHECK(embedded == ends);
  }
}

// TetGen 1.5.0 aborted (a failed assert in fillregion) on ringc's PLC without the crossing
// points (pieces ending short of the arrangement edges); with them it meshes. An abort in
// another build would be a loft::NumericalError from the child process (tested below with
// run_in_child), which fails this test without killing the executable.
TEST_CASE("TetgenMesher: shipped ringc passes the per-plane check", "[sections][tetgen][data]") {
  const auto s = tetgen_shipped("ringc");
  if (s.in) CHECK(s.r.rounds == 0);
}

TEST_CASE("TetgenMesher: a thin strip passes at round 0 (chords across it are split)",
          "[sections][tetgen]") {
  // a 1 x 0.01 strip: TetGen's triangles inside it join the two long curves directly
  loft::CurveNetwork<double> net;
  net.planes.push_back(sections_test::square_z(0, 1, 0.5, 0.51, 0.3));
  net.planes.push_back(sections_test::square_z(0, 1, 0, 1, 0.6));
  const auto in = loft::validate_sections_input(net);
  TArr a;
  a.compute(in);
  const auto r = loft::mesh_and_check(a, in, loft::TetgenMesher<double>(), 0);
  sections_test::check_mesh(a, r.mesh);
  CHECK(r.ok());
  CHECK(r.checks[0].mesh.num_components(1) == 1);
  CHECK(plane_chords(r.mesh, in, 1e-9 * (a.box_hi() - a.box_lo()).norm(),
                     1e-3 * (a.box_hi() - a.box_lo()).norm()) == 0);
  CHECK(check_plane_labels(r.mesh, in) == 0);
  // plane 0 vertices strictly inside the strip are label 1 (analytic), and there are some
  int inside = 0;
  for (int v = 0; v < r.mesh.num_vertices(); ++v) {
    if (r.mesh.vertex_planes[std::size_t(v)] != std::vector<int>{0}) continue;
    const TV3 x = r.mesh.V.row(v).transpose();
    const double d = std::min({x(0), 1 - x(0), x(1) - 0.5, 0.51 - x(1)});
    if (d > 1e-9) {
      CHECK(r.mesh.vertex_label(v) == 1);
      ++inside;
    }
  }
  CHECK(inside > 0);
  // in the calling process: the same mesh
  loft::TetgenMesherParams<double> p;
  p.isolate = false;
  const auto same = loft::TetgenMesher<double>(p)(a);
  CHECK(same.T == r.mesh.T);
  CHECK(same.V == r.mesh.V);
}

TEST_CASE("run_in_child: bytes back, or a loft error on abort, timeout and exceptions",
          "[sections][tetgen]") {
  const auto bytes = loft::detail::run_in_child(
      [](std::vector<char>& b) {
        b.assign({'o', 'k', '\0', 'x'});
      },
      10, "t");
  CHECK(bytes == std::vector<char>{'o', 'k', '\0', 'x'});
  // a large payload (more than the pipe buffer)
  const auto big = loft::detail::run_in_child(
      [](std::vector<char>& b) { b.assign(std::size_t(5) << 20, 'z'); }, 30, "t");
  CHECK(big.size() == std::size_t(5) << 20);
  try {
    loft::detail::run_in_child([](std::vector<char>&) { std::abort(); }, 10, "abort");
    FAIL("no error");
  } catch (const loft::NumericalError& e) {
    CHECK(e.where() == "abort");
    CHECK(std::string(e.what()).find("signal " + std::to_string(SIGABRT)) != std::string::npos);
  }
  // the child's stderr does not reach ours: its last line ends the message (an assert's text)
  try {
    loft::detail::run_in_child(
        [](std::vector<char>&) {
          std::fputs("first line\nfile.cxx:12: f: Assertion `0' failed.\n", stderr);
          std::abort();
        },
        10, "assert");
    FAIL("no error");
  } catch (const loft::NumericalError& e) {
    const std::string w = e.what();
    CHECK(w.find("it wrote: file.cxx:12: f: Assertion `0' failed.") != std::string::npos);
    CHECK(w.find("first line") == std::string::npos);
  }
  {  // more stderr than a pipe holds, then bytes: read while the child writes (no deadlock)
    const auto b = loft::detail::run_in_child(
        [](std::vector<char>& out) {
          const std::string line(1023, 'e');
          for (int i = 0; i < 256; ++i) std::fprintf(stderr, "%s\n", line.c_str());
          out.assign({'k'});
        },
        30, "noisy");
    CHECK(b == std::vector<char>{'k'});
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    loft::detail::run_in_child(
        [](std::vector<char>&) { std::this_thread::sleep_for(std::chrono::seconds(20)); }, 0.2,
        "hang");
    FAIL("no error");
  } catch (const loft::NumericalError& e) {
    CHECK(std::string(e.what()).find("did not finish within 0.2 s") != std::string::npos);
  }
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10);
  try {
    loft::detail::run_in_child(
        [](std::vector<char>&) { throw loft::InvalidInput("x", "thrown in the child"); }, 10,
        "throws");
    FAIL("no error");
  } catch (const loft::NumericalError& e) {
    CHECK(std::string(e.what()).find("thrown in the child") != std::string::npos);
  }
  loft::TetgenMesherParams<double> p;
  p.timeout = -1;
  TArr a;
  a.compute({}, TV3::Zero(), TV3::Ones());
  CHECK_THROWS_AS(loft::TetgenMesher<double>(p)(a), loft::InvalidInput);
}
