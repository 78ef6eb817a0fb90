// validate_sections_input, plane_label_at and section_consistency: analytic cases and the
// shipped inputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "../support/contour_texts.hpp"
#include "loft/io/contour.hpp"
#include "loft/sections/consistency.hpp"
#include "loft/sections/section_input.hpp"
#include "sections_fixture.hpp"

using sections_test::append_polygon;
using sections_test::square_x;
using sections_test::square_z;
using sections_test::two_squares;

TEST_CASE("plane_label_at: nested squares give the analytic labels", "[sections][input]") {
  // label 1 ring between |x|,|y| = 1 and 2, label 2 core inside |x|,|y| < 1, label 0 outside
  auto p = square_z(-2, 2, -2, 2, 0, 1);
  auto core = square_z(-1, 1, -1, 1, 0, 2);
  core.labels.col(1).setConstant(1);
  append_polygon(p, core);
  for (int i = -25; i <= 25; ++i)
    for (int j = -25; j <= 25; ++j) {
      const double x = 0.1 * i + 0.013, y = 0.1 * j + 0.007;  // never on a curve
      const double r = std::max(std::abs(x), std::abs(y));
      const int expect = r < 1 ? 2 : r < 2 ? 1 : 0;
      CHECK(loft::plane_label_at(p, Eigen::Vector3d(x, y, 0.3)) == expect);
    }
}

TEST_CASE("validate_sections_input: normalises and accepts empty planes", "[sections][input]") {
  auto net = two_squares(0);
  loft::CurvePlane<double> empty;
  empty.normal = Eigen::Vector3d(0, 0, 2);
  empty.offset = 1;  // z = 0.5
  net.planes.push_back(empty);
  const auto in = loft::validate_sections_input(net);
  REQUIRE(in.num_planes() == 3);
  CHECK(in.num_labels == 2);
  CHECK(!in.empty[0]);
  CHECK(!in.empty[1]);
  CHECK(in.empty[2]);
  CHECK(in.network.planes[2].normal.isApprox(Eigen::Vector3d::UnitZ()));
  CHECK(in.network.planes[2].offset == Approx(0.5));
  CHECK(in.lo.isApprox(Eigen::Vector3d(0, 0, -0.5)));
  CHECK(in.hi.isApprox(Eigen::Vector3d(1, 1, 0.5)));
  // an empty plane equal to a plane with curves is a duplicate
  auto dup = net;
  dup.planes[2].offset = 0;
  CHECK_THROWS_AS(loft::validate_sections_input(dup), loft::InvalidInput);
}

TEST_CASE("validate_sections_input: rejects bad labels and bad curves", "[sections][input]") {
  SECTION("a gap in the labels") {
    auto net = two_squares(0);
    net.planes[0].labels.col(0).setConstant(2);
    net.planes[1].labels.col(0).setConstant(2);
    try {
      loft::validate_sections_input(net);
      FAIL("no error");
    } catch (const loft::InvalidInput& e) {
      CHECK(std::string(e.what()).find("label 1 occurs on no curve") != std::string::npos);
    }
  }
  SECTION("a label other than 0 outside the curves") {
    // plane 0: label 1 outside a label-2 square and a label-0 square; label 1 then has loops of
    // both orientations or lies outside: either way an error naming plane 0
    auto p = square_z(0, 1, 0, 1, 0, 2);
    p.labels.col(1).setConstant(1);
    auto hole = square_z(2, 3, 0, 1, 0, 0);
    hole.labels.col(1).setConstant(1);
    append_polygon(p, hole);
    loft::CurveNetwork<double> net;
    net.planes.push_back(p);
    try {
      loft::validate_sections_input(net);
      FAIL("no error");
    } catch (const loft::InvalidInput& e) {
      CHECK(std::string(e.where()).find("plane 0") != std::string::npos);
    }
  }
  SECTION("an open curve names the input plane, counting empty planes") {
    loft::CurveNetwork<double> net;
    loft::CurvePlane<double> empty;
    net.planes.push_back(empty);
    auto p = square_z(0, 1, 0, 1, 1);
    p.edges.conservativeResize(3, 2);
    p.labels.conservativeResize(3, 2);
    net.planes.push_back(p);
    try {
      loft::validate_sections_input(net);
      FAIL("no error");
    } catch (const loft::InvalidInput& e) {
      CHECK(e.where().find("plane 1") != std::string::npos);
      CHECK(e.message().find("open curve") != std::string::npos);
    }
  }
  SECTION("only empty planes") {
    loft::CurveNetwork<double> net;
    net.planes.resize(2);
    net.planes[1].normal = Eigen::Vector3d::UnitX();
    CHECK_THROWS_AS(loft::validate_sections_input(net), loft::InvalidInput);
  }
  SECTION("a bad parameter") {
    loft::SectionInputParams<double> prm;
    prm.plane_tolerance = 0;
    CHECK_THROWS_AS(loft::validate_sections_input(two_squares(0), prm), loft::InvalidInput);
  }
}

TEST_CASE("section_consistency: agreeing and shifted squares", "[sections][consistency]") {
  SECTION("agreeing") {
    const auto rep = loft::section_consistency(loft::validate_sections_input(two_squares(0)));
    REQUIRE(rep.lines.size() == 1);
    CHECK(rep.lines[0].crossings_a == 2);
    CHECK(rep.lines[0].crossings_b == 2);
    CHECK(rep.consistent());
    CHECK(rep.max_length() == Approx(0).margin(1e-12));
    CHECK_NOTHROW(loft::require_consistent(rep));
  }
  SECTION("shifted by 0.2: two stretches of length 0.2") {
    const auto rep = loft::section_consistency(loft::validate_sections_input(two_squares(0.2)));
    REQUIRE(rep.lines.size() == 1);
    const auto& d = rep.lines[0].disagreements;
    REQUIRE(d.size() == 2);
    // along the line direction z x x = +y: first y in [0, 0.2] (plane 0 label 1, plane 1 label
    // 0), then y in [1, 1.2] (0 and 1)
    CHECK(d[0].from.isApprox(Eigen::Vector3d(0.5, 0, 0)));
    CHECK(d[0].to.isApprox(Eigen::Vector3d(0.5, 0.2, 0)));
    CHECK(d[0].label_a == 1);
    CHECK(d[0].label_b == 0);
    CHECK(d[1].from.isApprox(Eigen::Vector3d(0.5, 1, 0)));
    CHECK(d[1].to.isApprox(Eigen::Vector3d(0.5, 1.2, 0)));
    CHECK(d[1].label_a == 0);
    CHECK(d[1].label_b == 1);
    CHECK(rep.max_length() == Approx(0.2));
    try {
      loft::require_consistent(rep, "in.contour");
      FAIL("no error");
    } catch (const loft::InvalidInput& e) {
      const std::string w = e.what();
      CHECK(w.find("in.contour: ") == 0);
      CHECK(w.find("2 place(s)") != std::string::npos);
      CHECK(w.find("planes 0/1") != std::string::npos);
      CHECK(w.find("loft-repair") != std::string::npos);
    }
  }
  SECTION("shifted within the tolerance") {
    const auto in = loft::validate_sections_input(two_squares(1e-4));
    const auto rep = loft::section_consistency(in);
    CHECK(rep.consistent());
    CHECK(rep.max_length() == Approx(1e-4).epsilon(1e-6));
    loft::ConsistencyParams<double> strict;
    strict.tolerance = 1e-5;  // relative to the diagonal sqrt(3)
    CHECK(!loft::section_consistency(in, strict).consistent());
  }
  SECTION("parallel planes have no line") {
    loft::CurveNetwork<double> net;
    net.planes.push_back(square_z(0, 1, 0, 1, 0));
    net.planes.push_back(square_z(0, 2, 0, 1, 1));
    CHECK(loft::section_consistency(loft::validate_sections_input(net)).lines.empty());
  }
}

TEST_CASE("section_consistency: shipped inputs", "[sections][consistency][data]") {
  for (const std::string name : {"mug", "liver", "ringc"}) {
    const std::string file = sections_test::multitopo_contour(name);
    if (file.empty()) {
      WARN("shared data absent (LOFT_SHARED_DIR): skipping " << name);
      return;
    }
    const auto in = loft::validate_sections_input(loft::read_contour<double>(file));
    const auto rep = loft::section_consistency(in);
    INFO(name << " max disagreement " << rep.max_length() << ", tolerance " << rep.tolerance);
    CHECK(rep.consistent());
    CHECK(in.num_labels == (name == "mug" ? 2 : name == "liver" ? 6 : 3));
  }
  // the repair's inputs are inconsistent
  for (const std::string name : {"Bermano", "newliver"}) {
    const std::string file = sections_test::eg2018_contour(name);
    if (file.empty()) {
      WARN("shared data absent (LOFT_SHARED_DIR): skipping " << name);
      return;
    }
    const auto rep =
        loft::section_consistency(loft::validate_sections_input(loft::read_contour<double>(file)));
    CHECK(!rep.consistent());
    CHECK_THROWS_AS(loft::require_consistent(rep), loft::InvalidInput);
  }
}

namespace {
// the formats note's two squares between two empty planes (one without vertices)
const std::string kSquaresAndEmptyPlanes = contour_text::two_squares_and_empty_planes();

loft::CurveNetwork<double> parse_contour_text(const std::string& s,
                                              std::vector<bool>* f = nullptr) {
  return contour_text::read(s, "t.contour", f);
}

std::string contour_error(const std::string& s) {
  return contour_text::error_of(s, "t.contour");
}

std::string replace_once(std::string s, const std::string& a, const std::string& b) {
  const std::size_t at = s.find(a);
  REQUIRE(at != std::string::npos);
  return s.replace(at, a.size(), b);
}
}  // namespace

TEST_CASE("read_contour: empty planes are read and are valid sections input",
          "[sections][input][contour]") {
  std::vector<bool> flipped;
  const auto net = parse_contour_text(kSquaresAndEmptyPlanes, &flipped);
  REQUIRE(net.planes.size() == 4);
  // plane 0: no vertices, offset from d in the file's convention (n.x + d = 0): z = 0.25
  CHECK(net.planes[0].normal.isApprox(Eigen::Vector3d::UnitZ()));
  CHECK(net.planes[0].offset == Approx(0.25));
  CHECK(net.planes[0].edges.rows() == 0);
  CHECK(net.planes[0].vertices.rows() == 0);
  // plane 3: offset from its vertices (d = -9 is ignored), vertices dropped
  CHECK(net.planes[3].normal.isApprox(Eigen::Vector3d::UnitX()));
  CHECK(net.planes[3].offset == Approx(0.8));
  CHECK(net.planes[3].vertices.rows() == 0);
  // the planes with curves as before, flags per plane of the file
  CHECK(net.planes[1].edges.rows() == 4);
  CHECK(net.planes[2].offset == Approx(0.5));
  CHECK(flipped == std::vector<bool>{false, false, false, false});
  const auto in = loft::validate_sections_input(net);
  CHECK(in.empty == std::vector<bool>{true, false, false, true});
  CHECK(in.num_labels == 2);
  // the n.x = d convention (the second square written as x = 0.5 with d = 0.5): the empty
  // plane's d is read the other way round, z = 0.25 again
  std::string eq = replace_once(kSquaresAndEmptyPlanes, "1 0 0 -0.5\n", "1 0 0 0.5\n");
  eq = replace_once(eq, "0 0 2 -0.5\n", "0 0 2 0.5\n");
  CHECK(parse_contour_text(eq).planes[0].offset == Approx(0.25));
  // write and read back
  std::ostringstream out;
  loft::write_contour(out, net);
  const auto back = parse_contour_text(out.str());
  REQUIRE(back.planes.size() == 4);
  CHECK(back.planes[0].offset == Approx(0.25));
  CHECK(back.planes[0].normal.isApprox(Eigen::Vector3d::UnitZ()));
  CHECK(back.planes[3].offset == Approx(0.8));
  CHECK(back.planes[1].vertices == net.planes[1].vertices);
}

TEST_CASE("read_contour: errors with empty planes name the plane of the file",
          "[sections][input][contour]") {
  using Catch::Matchers::Contains;
  // no curves at all
  CHECK_THAT(contour_error("2\n0 0 1 0\n0 0\n1 0 0 0\n0 0\n"), Contains("no curves on any plane"));
  // an open curve on plane 2 (after an empty plane): named as plane 2 of the file
  const std::string open =
      replace_once(kSquaresAndEmptyPlanes, "0.5 0 0.5\n0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n",
                   "0.5 0 0.5\n0 1 1 0\n1 2 1 0\n2 3 1 0\n2 0 1 0\n");
  CHECK_THAT(contour_error(open), Contains("plane 2"));
  // vertices of an empty plane off one plane
  CHECK_THAT(contour_error(replace_once(kSquaresAndEmptyPlanes, "0.8 1 0\n", "0.9 1 0\n")),
             Contains("plane 3"));
  CHECK_THAT(contour_error(replace_once(kSquaresAndEmptyPlanes, "0.8 1 0\n", "0.9 1 0\n")),
             Contains("away from the plane"));
}
