// PlaneArrangement: cell counts that geometry gives, combinatorial invariants (Euler relations,
// volumes, shared faces, sign vectors), arcs on faces, and the shipped inputs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "loft/io/contour.hpp"
#include "loft/sections/arrangement.hpp"
#include "sections_fixture.hpp"

using Arr = loft::PlaneArrangement<double>;
using V3 = Eigen::Vector3d;

namespace {

Arr unit_box(const std::vector<loft::CurvePlane<double>>& planes) {
  Arr a;
  a.compute(planes, V3::Zero(), V3::Ones());
  return a;
}

// Everything that must hold for any arrangement.
void check_invariants(const Arr& a) {
  const auto& cells = a.cells();
  const auto& faces = a.faces();
  const auto& edges = a.edges();
  const auto& verts = a.vertices();
  const double diag = (a.box_hi() - a.box_lo()).norm();
  const double tol = 1e-6 * diag;
  REQUIRE(a.info() == loft::Info::Success);
  // volumes add up to the box
  double vol = 0;
  for (const auto& c : cells) {
    CHECK(c.volume > 0);
    vol += c.volume;
  }
  CHECK(vol == Approx((a.box_hi() - a.box_lo()).prod()).epsilon(1e-9));
  // Euler: the complex of the box is a ball
  CHECK(int(verts.size()) - int(edges.size()) + int(faces.size()) - int(cells.size()) == 1);
  // cells: strictly increasing sign vectors, convex polyhedra (V - E + F = 2), the centroid in
  // the cell and on the right side of every plane
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const auto& cell = cells[c];
    if (c > 0) CHECK(cells[c - 1].signs < cell.signs);
    std::set<int> ce;
    for (int f : cell.faces)
      for (int e : faces[std::size_t(f)].edges) ce.insert(e);
    CHECK(int(cell.vertices.size()) - int(ce.size()) + int(cell.faces.size()) == 2);
    CHECK(a.cell_of(cell.centroid) == int(c));
    CHECK(cell.room > 0);
    for (int n : cell.neighbours) {
      const auto& nb = cells[std::size_t(n)].neighbours;
      CHECK(std::binary_search(nb.begin(), nb.end(), int(c)));
    }
  }
  // faces: counter-clockwise about the wall's normal, on the wall; a plane face between two
  // cells whose signs differ at that plane only; a box face with one cell
  for (const auto& f : faces) {
    const V3 n = a.wall_normal(f.wall);
    V3 area = V3::Zero();
    const V3 p0 = verts[std::size_t(f.vertices[0])].position;
    for (std::size_t i = 1; i + 1 < f.vertices.size(); ++i)
      area += (verts[std::size_t(f.vertices[i])].position - p0)
                  .cross(verts[std::size_t(f.vertices[i + 1])].position - p0);
    CHECK(n.dot(area) > 0);
    CHECK(area.normalized().dot(n) == Approx(1).epsilon(1e-9));
    for (int v : f.vertices)
      CHECK(std::abs(n.dot(verts[std::size_t(v)].position) - a.wall_offset(f.wall)) <= tol);
    REQUIRE(f.negative_cell >= 0);
    if (f.wall < 0) {
      CHECK(f.positive_cell == -1);
    } else {
      REQUIRE(f.positive_cell >= 0);
      const auto& sn = cells[std::size_t(f.negative_cell)].signs;
      const auto& sp = cells[std::size_t(f.positive_cell)].signs;
      for (std::size_t k = 0; k < sn.size(); ++k) CHECK((sn[k] == sp[k]) == (int(k) != f.wall));
      CHECK(sn[std::size_t(f.wall)] == -1);
    }
  }
  // edges: on all their walls (at least two), bounding at least two faces; vertices on >= 3
  for (const auto& e : edges) {
    CHECK(e.walls.size() >= 2);
    CHECK(e.faces.size() >= 2);
    for (int w : e.walls)
      for (int v : {e.v0, e.v1})
        CHECK(std::abs(a.wall_normal(w).dot(verts[std::size_t(v)].position) - a.wall_offset(w)) <=
              tol);
  }
  for (const auto& v : verts) CHECK(v.walls.size() >= 3);
}

double segment_point_distance(const V3& a, const V3& b, const V3& x) {
  const V3 ab = b - a;
  const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - x).norm();
}

// Arcs: they cover each plane's curves once, lie on their face, end on the face's boundary
// edges or at junctions, and the ends on an edge between two faces of a plane match.
void check_arcs(const Arr& a, const std::vector<loft::CurvePlane<double>>& planes) {
  const double tol = 1e-6 * (a.box_hi() - a.box_lo()).norm();
  std::vector<double> length(planes.size(), 0);
  // (edge, plane) -> end points with their label pair
  std::map<std::pair<int, int>, std::vector<std::pair<int, std::vector<double>>>> ends;
  for (std::size_t i = 0; i < a.arcs().size(); ++i) {
    const auto& arc = a.arcs()[i];
    const auto& face = a.faces()[std::size_t(arc.face)];
    CHECK(face.wall == arc.plane);
    CHECK(std::count(face.arcs.begin(), face.arcs.end(), int(i)) == 1);
    CHECK(arc.left != arc.right);
    const auto& cell = a.cells()[std::size_t(face.negative_cell)];
    for (Eigen::Index r = 0; r < arc.points.rows(); ++r) {
      const V3 x = arc.points.row(r).transpose();
      if (r + 1 < arc.points.rows())
        length[std::size_t(arc.plane)] += (arc.points.row(r + 1) - arc.points.row(r)).norm();
      // on the face: on its plane, and on the cells' side of every other plane
      for (std::size_t k = 0; k < planes.size(); ++k) {
        const double s = planes[k].normal.dot(x) - planes[k].offset;
        if (int(k) == arc.plane)
          CHECK(std::abs(s) <= 1e-4 * (a.box_hi() - a.box_lo()).norm());
        else if (a.crosses_box(int(k)))
          CHECK(s * cell.signs[k] >= -tol);
      }
    }
    if (arc.closed) {
      CHECK(arc.curve_edges.size() == std::size_t(arc.points.rows()));
      length[std::size_t(arc.plane)] += (arc.points.row(0) - arc.points.bottomRows(1)).norm();
      continue;
    }
    CHECK(arc.curve_edges.size() + 1 == std::size_t(arc.points.rows()));
    for (int s = 0; s < 2; ++s) {
      const auto& end = s ? arc.end : arc.start;
      const V3 x = arc.points.row(s ? arc.points.rows() - 1 : 0).transpose();
      CHECK((end.on_boundary() || end.curve_vertex >= 0));
      if (!end.on_boundary()) continue;
      CHECK(std::count(face.edges.begin(), face.edges.end(), end.edge) == 1);
      const auto& e = a.edges()[std::size_t(end.edge)];
      CHECK(segment_point_distance(a.vertices()[std::size_t(e.v0)].position,
                                   a.vertices()[std::size_t(e.v1)].position, x) <= 2 * tol);
      if (end.vertex >= 0) CHECK((end.vertex == e.v0 || end.vertex == e.v1));
      const int lo = std::min(arc.left, arc.right), hi = std::max(arc.left, arc.right);
      ends[{end.edge, arc.plane}].push_back({lo * 1000 + hi, {x(0), x(1), x(2)}});
    }
  }
  // the arcs cover the curves (projected onto their plane) once: a piece counted twice or
  // missed would be far longer than the overlaps within the tolerance at the cuts
  std::vector<int> narcs(planes.size(), 0);
  for (const auto& arc : a.arcs()) ++narcs[std::size_t(arc.plane)];
  for (std::size_t k = 0; k < planes.size(); ++k) {
    double total = 0;
    const auto& p = planes[k];
    auto proj = [&](int v) {
      const V3 x = p.vertices.row(v).transpose();
      return V3(x - (p.normal.dot(x) - p.offset) * p.normal);
    };
    for (Eigen::Index e = 0; e < p.edges.rows(); ++e)
      total += (proj(p.edges(e, 0)) - proj(p.edges(e, 1))).norm();
    CHECK(length[k] == Approx(total).margin(4 * tol * (narcs[k] + 1)));
  }
  // labels: just left of every segment the plane's label is `left`, just right `right`
  for (const auto& arc : a.arcs()) {
    const auto& p = planes[std::size_t(arc.plane)];
    const Eigen::Index np = arc.points.rows();
    for (Eigen::Index r = 0; r + (arc.closed ? 0 : 1) < np; ++r) {
      const V3 x0 = arc.points.row(r).transpose(), x1 = arc.points.row((r + 1) % np).transpose();
      const V3 mid = (x0 + x1) / 2, side = p.normal.cross(x1 - x0).normalized();
      const double d = std::min(1e-3 * (x1 - x0).norm(), 1e-5 * (a.box_hi() - a.box_lo()).norm());
      CHECK(loft::plane_label_at(p, V3(mid + d * side)) == arc.left);
      CHECK(loft::plane_label_at(p, V3(mid - d * side)) == arc.right);
    }
  }
  // gluing: on an edge between two faces of the same plane, the ends from both sides agree
  for (const auto& kv : ends) {
    const auto& e = a.edges()[std::size_t(kv.first.first)];
    int plane_faces = 0;
    for (int f : e.faces) plane_faces += a.faces()[std::size_t(f)].wall == kv.first.second;
    if (plane_faces != 2) continue;
    // every end point appears an even number of times (once from each face)
    for (const auto& x : kv.second) {
      int same = 0;
      for (const auto& y : kv.second)
        if (x.first == y.first && (V3(x.second.data()) - V3(y.second.data())).norm() <= 2 * tol)
          ++same;
      CHECK(same % 2 == 0);
    }
  }
}

}  // namespace

TEST_CASE("PlaneArrangement: cell counts of synthetic cases", "[sections][arrangement]") {
  SECTION("no plane: the box") {
    const auto a = unit_box({});
    CHECK(a.cells().size() == 1);
    CHECK(a.faces().size() == 6);
    CHECK(a.edges().size() == 12);
    CHECK(a.vertices().size() == 8);
    check_invariants(a);
  }
  SECTION("one plane") {
    const auto a = unit_box({sections_test::bare_plane(V3(0, 0, 1), 0.25)});
    REQUIRE(a.cells().size() == 2);
    CHECK(a.faces().size() == 11);
    CHECK(a.cells()[0].volume == Approx(0.25));
    CHECK(a.cells()[0].sign_string() == "-");
    CHECK(a.cells()[1].volume == Approx(0.75));
    check_invariants(a);
  }
  SECTION("two parallel planes") {
    const auto a = unit_box({sections_test::bare_plane(V3(0, 0, 1), 0.3),
                             sections_test::bare_plane(V3(0, 0, -2), -1.4)});
    REQUIRE(a.cells().size() == 3);
    // signs: below 0.3 is (-, +) (plane 1 is -z . x = -0.7), the middle (+, +), the top (+, -)
    CHECK(a.cells()[0].sign_string() == "-+");
    CHECK(a.cells()[1].sign_string() == "+-");
    CHECK(a.cells()[2].sign_string() == "++");
    CHECK(a.cells()[0].volume == Approx(0.3));
    CHECK(a.cells()[1].volume == Approx(0.3));
    CHECK(a.cells()[2].volume == Approx(0.4));
    CHECK(a.cells()[2].neighbours == std::vector<int>{0, 1});
    check_invariants(a);
  }
  SECTION("three mutually orthogonal planes") {
    const auto a = unit_box({sections_test::bare_plane(V3::UnitX(), 0.5),
                             sections_test::bare_plane(V3::UnitY(), 0.5),
                             sections_test::bare_plane(V3::UnitZ(), 0.5)});
    REQUIRE(a.cells().size() == 8);
    for (const auto& c : a.cells()) {
      CHECK(c.volume == Approx(0.125));
      CHECK(c.faces.size() == 6);
      CHECK(c.neighbours.size() == 3);
    }
    CHECK(a.faces().size() == 12 + 24);
    CHECK(a.vertices().size() == 27);
    check_invariants(a);
  }
  SECTION("three planes through one line") {
    const auto a = unit_box({sections_test::bare_plane(V3::UnitX(), 0.5),
                             sections_test::bare_plane(V3::UnitY(), 0.5),
                             sections_test::bare_plane(V3(1, -1, 0), 0)});
    REQUIRE(a.cells().size() == 6);
    // the line x = y = 0.5 is one edge chain of all three planes: two vertices on the box
    int on_all = 0;
    for (const auto& v : a.vertices())
      on_all += std::count_if(v.walls.begin(), v.walls.end(), [](int w) { return w >= 0; }) == 3;
    CHECK(on_all == 2);
    check_invariants(a);
  }
  SECTION("three oblique planes in general position meeting inside the box") {
    const auto a = unit_box({sections_test::bare_plane(V3(1, 0.2, 0.1), 0.65),
                             sections_test::bare_plane(V3(-0.3, 1, 0.2), 0.45),
                             sections_test::bare_plane(V3(0.1, 0.3, 1), 0.7)});
    CHECK(a.cells().size() == 8);
    check_invariants(a);
  }
  SECTION("two planes whose line lies outside the box") {
    const auto a = unit_box({sections_test::bare_plane(V3::UnitX(), 0.2),
                             sections_test::bare_plane(V3(1, 0, 0.1), 0.9)});
    CHECK(a.cells().size() == 3);
    check_invariants(a);
  }
  SECTION("a plane that misses the box cuts nothing") {
    const auto a = unit_box(
        {sections_test::bare_plane(V3::UnitZ(), 0.5), sections_test::bare_plane(V3::UnitZ(), 2)});
    REQUIRE(a.cells().size() == 2);
    CHECK(!a.crosses_box(1));
    CHECK(a.cells()[0].sign_string() == "--");
    CHECK(a.cells()[1].sign_string() == "+-");
    check_invariants(a);
  }
  SECTION("four planes with a triple point on a fourth plane") {
    // x = 0.5, y = 0.5, z = 0.5 and x + y + z = 1.5 through their common point
    const auto a = unit_box(
        {sections_test::bare_plane(V3::UnitX(), 0.5), sections_test::bare_plane(V3::UnitY(), 0.5),
         sections_test::bare_plane(V3::UnitZ(), 0.5), sections_test::bare_plane(V3(1, 1, 1), 1.5)});
    // the oblique plane splits the 6 octants it crosses (not (---) nor (+++)): 8 + 6
    CHECK(a.cells().size() == 14);
    check_invariants(a);
  }
}

TEST_CASE("PlaneArrangement: ids depend on the planes, not on their order",
          "[sections][arrangement]") {
  const std::vector<loft::CurvePlane<double>> planes{
      sections_test::bare_plane(V3(1, 0.2, 0.1), 0.65),
      sections_test::bare_plane(V3(-0.3, 1, 0.2), 0.45),
      sections_test::bare_plane(V3(0.1, 0.3, 1), 0.7), sections_test::bare_plane(V3(0, 0, 1), 0.2)};
  const auto a = unit_box(planes);
  const std::vector<int> perm{2, 0, 3, 1};  // plane perm[i] of `planes` is plane i of `b`
  std::vector<loft::CurvePlane<double>> shuffled;
  for (int i : perm) shuffled.push_back(planes[std::size_t(i)]);
  const auto b = unit_box(shuffled);
  REQUIRE(a.cells().size() == b.cells().size());
  for (const auto& c : a.cells()) {
    std::vector<signed char> s;
    for (int i : perm) s.push_back(c.signs[std::size_t(i)]);
    const int j = b.cell_of(c.centroid);
    REQUIRE(j >= 0);
    CHECK(b.cells()[std::size_t(j)].signs == s);
    CHECK(b.cells()[std::size_t(j)].volume == Approx(c.volume));
  }
  const auto again = unit_box(planes);
  for (std::size_t c = 0; c < a.cells().size(); ++c)
    CHECK(again.cells()[c].centroid == a.cells()[c].centroid);
}

TEST_CASE("PlaneArrangement: arcs on faces", "[sections][arrangement]") {
  SECTION("two orthogonal squares: one open arc per face, ends on the shared line") {
    const auto in = loft::validate_sections_input(sections_test::two_squares());
    Arr a;
    a.compute(in);
    check_invariants(a);
    check_arcs(a, in.network.planes);
    CHECK(a.cells().size() == 4);
    REQUIRE(a.arcs().size() == 4);
    for (const auto& arc : a.arcs()) {
      CHECK(!arc.closed);
      CHECK(arc.points.rows() == 4);  // a U of three pieces
      CHECK(std::min(arc.left, arc.right) == 0);
      CHECK(std::max(arc.left, arc.right) == 1);
      for (const auto* e : {&arc.start, &arc.end}) {
        REQUIRE(e->on_boundary());
        const auto& w = a.edges()[std::size_t(e->edge)].walls;
        CHECK(w == std::vector<int>{0, 1});  // the line of the two planes
        CHECK(e->curve_vertex == -1);        // the line cuts the curve edges in the middle
      }
    }
  }
  SECTION("a closed loop and junctions inside one face") {
    loft::CurveNetwork<double> net;
    net.planes.push_back(sections_test::split_rectangle_and_square());
    const auto in = loft::validate_sections_input(net);
    Arr a;
    a.compute(in);
    check_invariants(a);
    check_arcs(a, in.network.planes);
    REQUIRE(a.cells().size() == 2);
    REQUIRE(a.arcs().size() == 4);
    int closed = 0, junction_arcs = 0;
    for (const auto& arc : a.arcs()) {
      if (arc.closed) {
        ++closed;
        CHECK(arc.points.rows() == 4);
        continue;
      }
      CHECK(!arc.start.on_boundary());
      CHECK(!arc.end.on_boundary());
      CHECK((arc.start.curve_vertex == 1 || arc.start.curve_vertex == 4));
      CHECK((arc.end.curve_vertex == 1 || arc.end.curve_vertex == 4));
      ++junction_arcs;
    }
    CHECK(closed == 1);
    CHECK(junction_arcs == 3);
  }
}

TEST_CASE("padded_box: the documented rule", "[sections][arrangement]") {
  loft::ArrangementParams<double> prm;
  // curves in [0, 2] x [0, 1] x {0}: L = 2, half extents (1, 0.5, 0)
  auto box = loft::padded_box(V3(0, 0, 0), V3(2, 1, 0), prm);
  CHECK(box.first.isApprox(V3(1 - 1.25, 0.5 - 0.625, -0.375)));
  CHECK(box.second.isApprox(V3(1 + 1.25, 0.5 + 0.625, 0.375)));
  // flat along x: the margin 0.05 L
  box = loft::padded_box(V3(0, 0, 0), V3(0, 1, 1), prm);
  CHECK(box.first(0) == Approx(-0.05));
  CHECK(box.second(0) == Approx(0.05));
  CHECK(box.second(2) == Approx(0.5 + 1.25 * (0.5 + 0.15)));
  CHECK_THROWS_AS(loft::padded_box(V3(1, 1, 1), V3(1, 1, 1), prm), loft::InvalidInput);
}

TEST_CASE("PlaneArrangement: bad input", "[sections][arrangement]") {
  Arr a;
  CHECK(a.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(a.compute({sections_test::bare_plane(V3::UnitZ(), 0.5)}, V3::Ones(), V3::Zero()),
                  loft::InvalidInput);
  loft::CurvePlane<double> bad;
  bad.normal = V3(0, 0, 2);
  CHECK_THROWS_AS(a.compute({bad}, V3::Zero(), V3::Ones()), loft::InvalidInput);
  loft::ArrangementParams<double> prm;
  prm.scale = 0.5;
  CHECK_THROWS_AS(a.compute({}, V3::Zero(), V3::Ones(), prm), loft::InvalidInput);
}

TEST_CASE("PlaneArrangement: shipped inputs", "[sections][arrangement][data]") {
  // Multitopo's cell counts for the same files: mug 16, liver 15; ringc has 13 with this box
  for (const auto& nc : std::vector<std::pair<std::string, std::size_t>>{
           {"mug", 16}, {"liver", 15}, {"ringc", 13}}) {
    const std::string file = sections_test::multitopo_contour(nc.first);
    if (file.empty()) {
      WARN("shared data absent (LOFT_SHARED_DIR): skipping " << nc.first);
      return;
    }
    INFO(nc.first);
    const auto in = loft::validate_sections_input(loft::read_contour<double>(file));
    Arr a;
    a.compute(in);
    CHECK(a.cells().size() == nc.second);
    check_invariants(a);
    // brute force: the sign vectors met on a 48^3 grid of points are exactly the cells'
    std::set<std::vector<signed char>> seen, cells;
    for (const auto& c : a.cells()) cells.insert(c.signs);
    const int n = 48;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const V3 t((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n);
          const V3 x = a.box_lo() + t.cwiseProduct(a.box_hi() - a.box_lo());
          std::vector<signed char> sg;
          for (const auto& p : in.network.planes)
            sg.push_back(p.normal.dot(x) >= p.offset ? 1 : -1);
          seen.insert(sg);
        }
    CHECK(seen == cells);
    check_arcs(a, in.network.planes);
  }
}

// docs/concepts.md, section 1: every result accessor and query throws LogicError until compute
// returned, and again after a compute that threw; a wall or plane that does not exist is an
// InvalidInput, not a standard-library exception.
TEST_CASE("PlaneArrangement: accessors need a compute", "[sections][arrangement]") {
  Arr a;
  CHECK_THROWS_AS(a.cells(), loft::LogicError);
  CHECK_THROWS_AS(a.faces(), loft::LogicError);
  CHECK_THROWS_AS(a.edges(), loft::LogicError);
  CHECK_THROWS_AS(a.vertices(), loft::LogicError);
  CHECK_THROWS_AS(a.arcs(), loft::LogicError);
  CHECK_THROWS_AS(a.box_lo(), loft::LogicError);
  CHECK_THROWS_AS(a.box_hi(), loft::LogicError);
  CHECK_THROWS_AS(a.tolerance(), loft::LogicError);
  CHECK_THROWS_AS(a.num_planes(), loft::LogicError);
  CHECK_THROWS_AS(a.crosses_box(0), loft::LogicError);
  CHECK_THROWS_AS(a.cell_of(V3::Constant(0.5)), loft::LogicError);
  CHECK_THROWS_AS(a.find_cell({}), loft::LogicError);
  CHECK_THROWS_AS(a.wall_normal(-1), loft::LogicError);
  CHECK_THROWS_AS(a.wall_offset(-1), loft::LogicError);
  a.compute({sections_test::bare_plane(V3::UnitZ(), 0.5)}, V3::Zero(), V3::Ones());
  REQUIRE(a.info() == loft::Info::Success);
  CHECK(a.num_planes() == 1u);
  CHECK(a.cells().size() == 2u);  // one plane through the box: two cells
  CHECK(a.crosses_box(0));
  CHECK(a.cell_of(V3(0.5, 0.5, 0.25)) != a.cell_of(V3(0.5, 0.5, 0.75)));
  CHECK(a.wall_normal(0) == V3::UnitZ());
  CHECK(a.wall_offset(0) == 0.5);
  CHECK(a.wall_normal(-6) == V3::UnitZ());  // z = max, outwards
  CHECK(a.wall_offset(-6) == 1.0);
  CHECK_THROWS_AS(a.crosses_box(1), loft::InvalidInput);
  CHECK_THROWS_AS(a.crosses_box(-1), loft::InvalidInput);
  CHECK_THROWS_AS(a.wall_normal(1), loft::InvalidInput);
  CHECK_THROWS_AS(a.wall_offset(-7), loft::InvalidInput);
  CHECK_THROWS_AS(a.compute({}, V3::Ones(), V3::Zero()), loft::InvalidInput);  // empty box
  CHECK(a.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(a.cells(), loft::LogicError);
  CHECK_THROWS_AS(a.wall_normal(0), loft::LogicError);
}
