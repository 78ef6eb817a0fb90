#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <sstream>

#include "loft/core/simplex_mesh.hpp"
#include "loft/curves/flood_labels.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair/discretize_planes.hpp"
#include "loft/repair/native_triangulation.hpp"

#include "../support/contour_texts.hpp"
#include "grid_fixture.hpp"

namespace {
// two unit squares on crossing planes (contour_text::two_squares_shifted)
loft::CurveNetwork<double> two_squares() {
  std::istringstream in(contour_text::two_squares_shifted());
  return loft::read_contour<double>(in, "two.contour");
}
// the sizes the two-squares cases use
loft::DiscretizationParams<double> two_squares_params() {
  loft::DiscretizationParams<double> p;
  p.step = 0.05;
  p.max_area = 0.01;
  return p;
}
}  // namespace

TEST_CASE("discretize: two planes share their intersection line", "[repair][discretize]") {
  const auto net = two_squares();
  const auto p = two_squares_params();
  const auto d = loft::discretize_planes(net, p, loft::NativeTriangulator{});
  REQUIRE(d.planes.size() == 2);
  REQUIRE(d.lines.size() == 1);
  CHECK(d.unshared_line_points == 0);
  // the line x = 0.5, z = 0 spans the enlarged box in y; samples at most `step` apart
  const auto& line = d.lines[0];
  REQUIRE(line.points.size() > 10);
  for (std::size_t k = 0; k + 1 < line.points.size(); ++k) {
    const double gap = (d.points.row(line.points[k + 1]) - d.points.row(line.points[k])).norm();
    CHECK(gap <= p.step * 1.0001);
    CHECK(gap > 0);
  }
  for (Eigen::Index i = 0; i < d.points.rows(); ++i) {
    CHECK(d.points(i, 0) == Approx(0.5));
    CHECK(d.points(i, 2) == Approx(0).margin(1e-12));
    CHECK(d.holders[std::size_t(i)].size() == 2);
  }
  // both curves cross the line: y = 0, 1 on plane 0 and y = 0.2, 1.2 on plane 1
  for (double y : {0.0, 1.0, 0.2, 1.2}) {
    bool found = false;
    for (Eigen::Index i = 0; i < d.points.rows(); ++i)
      found = found || std::abs(d.points(i, 1) - y) < 1e-12;
    CHECK(found);
  }
  for (std::size_t a = 0; a < 2; ++a) {
    const auto& m = d.planes[a];
    // every shared vertex of a plane lies at its 3D point
    const auto P = m.positions();
    for (std::size_t v = 0; v < m.shared.size(); ++v)
      if (m.shared[v] >= 0)
        CHECK((P.row(Eigen::Index(v)) - d.points.row(m.shared[v])).norm() < 1e-9);
    // triangles respect the max area and are counter-clockwise
    double total = 0;
    for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
      const Eigen::Vector2d a0 = m.vertices.row(m.triangles(t, 0)),
                            a1 = m.vertices.row(m.triangles(t, 1)),
                            a2 = m.vertices.row(m.triangles(t, 2));
      const double area = ((a1 - a0).x() * (a2 - a0).y() - (a1 - a0).y() * (a2 - a0).x()) / 2;
      CHECK(area > 0);
      CHECK(area <= p.max_area * 1.0001);
      total += area;
    }
    // flooding: the labelled area equals the square area 1
    loft::SimplexMesh<double, 2, 2> sm(m.vertices, m.triangles);
    const auto reg = loft::flood_labels(sm, m.curve_edges, m.curve_labels);
    double inside = 0;
    for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
      const Eigen::Vector2d a0 = m.vertices.row(m.triangles(t, 0)),
                            a1 = m.vertices.row(m.triangles(t, 1)),
                            a2 = m.vertices.row(m.triangles(t, 2));
      if (reg.triangle_labels(t) == 1)
        inside += ((a1 - a0).x() * (a2 - a0).y() - (a1 - a0).y() * (a2 - a0).x()) / 2;
    }
    CHECK(inside == Approx(1.0).epsilon(1e-9));
    CHECK(total > 1.0);
  }
}

TEST_CASE("discretize: max_vertices limits the plane meshes", "[repair][discretize]") {
  const auto net = two_squares();
  auto p = two_squares_params();
  const auto d = loft::discretize_planes(net, p, loft::NativeTriangulator{});
  long long total = 0;
  for (const auto& m : d.planes) total += m.vertices.rows();
  REQUIRE(total > 100);
  // exactly the count passes and gives the same meshes; one less fails, naming the count
  p.max_vertices = int(total);
  const auto same = loft::discretize_planes(net, p, loft::NativeTriangulator{});
  for (std::size_t a = 0; a < d.planes.size(); ++a)
    CHECK(same.planes[a].vertices == d.planes[a].vertices);
  p.max_vertices = int(total) - 1;
  try {
    (void)loft::discretize_planes(net, p, loft::NativeTriangulator{});
    FAIL("no exception");
  } catch (const loft::InvalidInput& e) {
    CHECK(std::string(e.where()) == "loft::discretize_planes");
    CHECK_THAT(e.what(), Catch::Contains("more than max_vertices = " + std::to_string(total - 1)));
  }
  // a limit below the first plane's mesh stops before the second plane is triangulated
  p.max_vertices = 10;
  CHECK_THROWS_AS(loft::discretize_planes(net, p, loft::NativeTriangulator{}), loft::InvalidInput);
  p.max_vertices = -1;
  CHECK_THROWS_AS(p.check(), loft::InvalidInput);
}

TEST_CASE("discretize: shipped data", "[repair][discretize][data]") {
  const std::string file = loft_test::shipped_contour("Bermano");
  if (file.empty()) {
    WARN("shipped data absent (../shared/data/anchor-xsec/EG2018), skipped");
    return;
  }
  const auto net = loft::read_contour<double>(file);
  const auto rp = loft_test::published_params("Bermano");
  loft::DiscretizationParams<double> p;
  p.step = rp.step;
  p.max_area = rp.max_area;
  const auto d = loft::discretize_planes(net, p, loft::NativeTriangulator{0.0});
  std::size_t nv = 0;
  for (std::size_t a = 0; a < d.planes.size(); ++a) {
    const auto& m = d.planes[a];
    nv += std::size_t(m.vertices.rows());
    loft::SimplexMesh<double, 2, 2> sm(m.vertices, m.triangles);
    CHECK_NOTHROW(
        loft::flood_labels(sm, m.curve_edges, m.curve_labels, "plane " + std::to_string(a)));
    // the area bound holds on every plane (before 9083212 the native triangulator missed it by
    // up to 375x where an intersection line runs along the domain boundary)
    double largest = 0;
    for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
      const Eigen::Vector2d a0 = m.vertices.row(m.triangles(t, 0)),
                            a1 = m.vertices.row(m.triangles(t, 1)),
                            a2 = m.vertices.row(m.triangles(t, 2));
      largest =
          std::max(largest, ((a1 - a0).x() * (a2 - a0).y() - (a1 - a0).y() * (a2 - a0).x()) / 2);
    }
    INFO("plane " << a);
    CHECK(largest <= p.max_area * 1.0001);
  }
  WARN("Bermano: " << nv << " vertices, " << d.points.rows() << " shared, " << d.lines.size()
                   << " lines, " << d.unshared_line_points << " unshared");
  CHECK(d.points.rows() > 0);
}
