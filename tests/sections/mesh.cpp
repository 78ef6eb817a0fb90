// NativeMesher, label_section_mesh and section_plane_check: conformity invariants (volumes,
// shared faces, no tet across a plane, planes covered by triangles, cells), analytic labels,
// and the per-plane check passing and failing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "loft/io/contour.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "mesh_checks.hpp"
#include "sections_fixture.hpp"

using V3 = Eigen::Vector3d;
using Mesh = loft::SectionMesh<double>;
using Arr = loft::PlaneArrangement<double>;

using sections_test::check_mesh;
using sections_test::tet_volume;

namespace {
// The native mesher at `resolution` (its other parameters the defaults).
loft::NativeMesher<double> native_mesher(int resolution) {
  loft::NativeMesherParams<double> p;
  p.resolution = resolution;
  return loft::NativeMesher<double>(p);
}
}  // namespace

TEST_CASE("NativeMesher: planes on lattice planes need no cut", "[sections][mesh]") {
  Arr a;
  a.compute(
      {sections_test::bare_plane(V3::UnitX(), 0.5), sections_test::bare_plane(V3::UnitY(), 0.5),
       sections_test::bare_plane(V3::UnitZ(), 0.5)},
      V3::Zero(), V3::Ones());
  const auto m = native_mesher(4)(a);
  CHECK(m.num_vertices() == 125);
  CHECK(m.num_tets() == 6 * 64);
  CHECK(m.plane_triangles.rows() == 3 * 32);
  check_mesh(a, m);
  for (int t = 0; t < m.num_tets(); ++t) CHECK(tet_volume(m, t) == Approx(1.0 / 384));
}

TEST_CASE("NativeMesher: oblique planes are cut conformingly", "[sections][mesh]") {
  for (int res : {1, 3, 7}) {
    INFO("resolution " << res);
    Arr a;
    a.compute({sections_test::bare_plane(V3(1, 0.2, 0.1), 0.65),
               sections_test::bare_plane(V3(-0.3, 1, 0.2), 0.45),
               sections_test::bare_plane(V3(0.1, 0.3, 1), 0.7),
               sections_test::bare_plane(V3(1, 1, 1), 1.5),
               sections_test::bare_plane(V3(1, -1, 0), 0)},  // through the lattice diagonal x = y
              V3::Zero(), V3(1, 0.8, 1.2));
    const auto m = native_mesher(res)(a);
    check_mesh(a, m);
    // deterministic
    const auto again = native_mesher(res)(a);
    CHECK(again.T == m.T);
    CHECK(again.V == m.V);
  }
}

TEST_CASE("label_section_mesh and section_plane_check: two squares", "[sections][mesh]") {
  const auto in = loft::validate_sections_input(sections_test::two_squares());
  Arr a;
  a.compute(in);
  auto m = native_mesher(10)(a);
  check_mesh(a, m);
  loft::label_section_mesh(m, in);
  CHECK(m.label_conflicts == 0);
  int free_inside = 0, plane0 = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const auto& vp = m.vertex_planes[std::size_t(v)];
    const V3 x = m.V.row(v).transpose();
    if (vp.empty()) {
      CHECK(m.vertex_label(v) == (m.on_box[std::size_t(v)] ? 0 : -1));
      free_inside += !m.on_box[std::size_t(v)];
      continue;
    }
    // analytic: label 1 strictly inside the square of the plane, 0 outside
    const bool in0 = std::abs(x(2)) < 1e-12;
    if (in0 && vp.size() == 1) {
      ++plane0;
      const double d = std::min({x(0), 1 - x(0), x(1), 1 - x(1)});
      if (std::abs(d) > 1e-9) CHECK(m.vertex_label(v) == (d > 0 ? 1 : 0));
    }
  }
  CHECK(free_inside > 0);
  CHECK(plane0 > 0);
  const auto chk = loft::section_plane_check(m, in);
  REQUIRE(chk.size() == 2);
  for (const auto& c : chk) {
    CHECK(c.ok);
    CHECK(c.mesh == c.input);
    CHECK(c.place.empty());
  }
}

TEST_CASE("section_plane_check: a region thinner than the lattice fails, named",
          "[sections][mesh]") {
  loft::CurveNetwork<double> net;
  net.planes.push_back(sections_test::square_z(0, 1, 0.53, 0.5301, 0.3));  // 1 x 1e-4 strip
  net.planes.push_back(sections_test::square_z(0, 1, 0, 1, 0.6));
  const auto in = loft::validate_sections_input(net);
  Arr a;
  a.compute(in);
  auto m = native_mesher(8)(a);
  loft::label_section_mesh(m, in);
  const auto chk = loft::section_plane_check(m, in);
  REQUIRE(chk.size() == 2);
  CHECK(!chk[0].ok);
  CHECK(chk[0].differing == std::vector<int>{0, 1});  // label 0 loses its hole too
  CHECK(chk[0].mesh.num_components(1) == 0);
  CHECK(chk[0].input.num_components(1) == 1);
  CHECK(chk[0].place.find("label 0 near (") == 0);
  CHECK(chk[1].ok);
}

TEST_CASE("NativeMesher: refinement near the curves stays conforming and is local",
          "[sections][mesh]") {
  const auto in = loft::validate_sections_input(sections_test::two_squares());
  Arr a;
  a.compute(in);
  const auto mesher = native_mesher(4);
  const auto coarse = mesher(a);
  const auto fine = mesher.mesh(a, {0, 1}, 16);
  const auto only0 = mesher.mesh(a, {0}, 16);
  check_mesh(a, fine);
  check_mesh(a, only0);
  CHECK(fine.num_tets() > 4 * coarse.num_tets());
  CHECK(only0.num_tets() < fine.num_tets());
  CHECK(only0.num_tets() > coarse.num_tets());
  // near plane 0's square the edges are at most the curve size (longest box side / 16): a
  // tet is bisected while its refinement edge (its longest) exceeds that and its centroid is
  // within 3 lengths of a curve, so a piece whose centroid is within 0.05 comes from a fine one;
  // the coarse mesh has far longer edges there
  auto dist_square0 = [](const V3& x) {  // to the boundary of [0,1]^2 x {0}
    const double dx = std::max({-x(0), x(0) - 1, 0.0}), dy = std::max({-x(1), x(1) - 1, 0.0});
    const double in_x = std::min(std::abs(x(0)), std::abs(1 - x(0)));
    const double in_y = std::min(std::abs(x(1)), std::abs(1 - x(1)));
    const double planar = (dx > 0 || dy > 0) ? std::hypot(dx, dy) : std::min(in_x, in_y);
    return std::hypot(planar, x(2));
  };
  auto longest = [&](const Mesh& m, double lo, double hi) {
    double best = 0;
    for (int t = 0; t < m.num_tets(); ++t) {
      V3 c = V3::Zero();
      for (int i = 0; i < 4; ++i) c += m.V.row(m.T(t, i)).transpose() / 4;
      const double d = dist_square0(c);
      if (d < lo || d > hi) continue;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          best = std::max(best, (m.V.row(m.T(t, i)) - m.V.row(m.T(t, j))).norm());
    }
    return best;
  };
  const double hc = (a.box_hi() - a.box_lo()).maxCoeff() / 16;
  CHECK(longest(only0, 0, 0.05) > 0);
  CHECK(longest(only0, 0, 0.05) <= hc * (1 + 1e-9));
  CHECK(longest(coarse, 0, 0.3) > 3 * hc);
  CHECK_THROWS_AS(mesher.mesh(a, {0}, 2), loft::InvalidInput);  // below the resolution
}

TEST_CASE("mesh_and_check: local refinement where the per-plane check fails", "[sections][mesh]") {
  loft::CurveNetwork<double> net;
  net.planes.push_back(sections_test::square_z(0, 1, 0.53, 0.55, 0.3));  // a 1 x 0.02 strip
  net.planes.push_back(sections_test::square_z(0, 1, 0, 1, 0.6));
  const auto in = loft::validate_sections_input(net);
  Arr a;
  a.compute(in);
  const auto mesher = native_mesher(8);
  const auto none = loft::mesh_and_check(a, in, mesher, 0);
  CHECK(!none.ok());
  CHECK(none.rounds == 0);
  CHECK(!none.checks[0].ok);
  CHECK(none.checks[1].ok);
  try {
    loft::require_plane_check(none, "strip");
    FAIL("no error");
  } catch (const loft::NumericalError& e) {
    CHECK(e.where() == "strip: plane 0");
    CHECK(e.message().find("near (") != std::string::npos);
  }
  const auto r = loft::mesh_and_check(a, in, mesher, 3);
  CHECK(r.ok());
  CHECK(r.rounds == 2);
  CHECK(r.curve_resolution == 32);
  CHECK(r.refined_planes == std::vector<int>{0});
  CHECK_NOTHROW(loft::require_plane_check(r));
  check_mesh(a, r.mesh);
  CHECK_THROWS_AS(loft::mesh_and_check(a, in, mesher, -1), loft::InvalidInput);
}

TEST_CASE("NativeMesher: bad parameters and an uncomputed arrangement", "[sections][mesh]") {
  Arr a;
  CHECK_THROWS_AS(loft::NativeMesher<double>()(a), loft::LogicError);
  a.compute({}, V3::Zero(), V3::Ones());
  loft::NativeMesherParams<double> p;
  p.resolution = 0;
  CHECK_THROWS_AS(loft::NativeMesher<double>(p)(a), loft::InvalidInput);
  Mesh m;
  m.V = Eigen::MatrixX3d::Zero(3, 3);  // not labelled
  CHECK_THROWS_AS(loft::section_plane_check(m, loft::SectionInput<double>()), loft::LogicError);
}

TEST_CASE("NativeMesher: shipped mug conforms", "[sections][mesh][data]") {
  const std::string file = sections_test::multitopo_contour("mug");
  if (file.empty()) {
    WARN("shared data absent (LOFT_SHARED_DIR): skipping mug");
    return;
  }
  const auto in = loft::validate_sections_input(loft::read_contour<double>(file));
  Arr a;
  a.compute(in);
  auto m = native_mesher(12)(a);
  check_mesh(a, m);
  loft::label_section_mesh(m, in);
  // the same labels on several threads
  auto m3 = m;
  loft::label_section_mesh(m3, in, 3);
  REQUIRE(m.num_vertices() > 3 * 1024);  // one chunk per thread (grain 1024)
  CHECK(m3.vertex_label == m.vertex_label);
  CHECK(m3.label_conflicts == m.label_conflicts);
  // each labelled plane vertex has the input label at its point
  for (int v = 0; v < m.num_vertices(); v += 7) {
    const auto& vp = m.vertex_planes[std::size_t(v)];
    if (vp.size() != 1) continue;
    CHECK(m.vertex_label(v) ==
          loft::plane_label_at(in.network.planes[std::size_t(vp[0])], V3(m.V.row(v).transpose())));
  }
}

TEST_CASE("mesh_and_check: the shipped liver passes at the defaults", "[sections][mesh][data]") {
  const auto s = sections_test::shipped_meshing(sections_test::multitopo_contour("liver"), "liver",
                                                loft::NativeMesher<double>());
  if (!s.in) return;
  const auto& in = *s.in;
  const auto& r = s.r;
  // on the uniform lattice of resolution 16 planes 0, 1 and 3 fail; one round of refinement
  // near their curves passes
  CHECK(r.rounds == 1);
  CHECK(r.refined_planes == std::vector<int>{0, 1, 3});
  // every plane vertex carries the input label at its point: on one plane by point location,
  // on a line the label of its lowest plane, which the other plane agrees with except at the
  // label conflicts that the consistency tolerance allows
  int disagree = 0;
  for (int v = 0; v < r.mesh.num_vertices(); ++v) {
    const auto& vp = r.mesh.vertex_planes[std::size_t(v)];
    const V3 x = r.mesh.V.row(v).transpose();
    if (vp.empty()) continue;
    CHECK(r.mesh.vertex_label(v) == loft::plane_label_at(in.network.planes[std::size_t(vp[0])], x));
    bool differs = false;
    for (std::size_t i = 1; i < vp.size(); ++i)
      differs |=
          loft::plane_label_at(in.network.planes[std::size_t(vp[i])], x) != r.mesh.vertex_label(v);
    disagree += differs;
  }
  CHECK(disagree == r.mesh.label_conflicts);
  CHECK(disagree <= 2);
}

namespace {
// mesh_and_check at the defaults on a shipped input: every plane passes after `rounds` rounds
// (conformity on mug: "shipped mug conforms" above)
void native_defaults_pass(const char* name, int rounds) {
  const auto s = sections_test::shipped_meshing(sections_test::multitopo_contour(name), name,
                                                loft::NativeMesher<double>());
  if (s.in) CHECK(s.r.rounds == rounds);
}
}  // namespace

TEST_CASE("mesh_and_check: the shipped mug passes at the defaults", "[sections][mesh][data]") {
  native_defaults_pass("mug", 1);
}

TEST_CASE("mesh_and_check: the shipped ringc passes at the defaults", "[sections][mesh][data]") {
  native_defaults_pass("ringc", 2);
}
