#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "../support/contour_texts.hpp"
#include "loft/io/contour.hpp"

namespace {
const std::string kMinimal = contour_text::two_squares();

loft::CurveNetwork<double> parse(const std::string& s, std::vector<bool>* flipped = nullptr) {
  return contour_text::read(s, "test.contour", flipped);
}

std::string error_of(const std::string& s) {
  return contour_text::error_of(s, "test.contour");
}
}  // namespace

TEST_CASE("contour: minimal example is read and oriented", "[repair][contour]") {
  std::vector<bool> flipped;
  const auto net = parse(kMinimal, &flipped);
  REQUIRE(net.planes.size() == 2);
  CHECK(net.num_labels() == 2);
  CHECK(net.planes[0].vertices.rows() == 4);
  CHECK(net.planes[1].edges.rows() == 4);
  CHECK(net.planes[1].normal.isApprox(Eigen::Vector3d(1, 0, 0)));
  CHECK(net.planes[1].offset == Approx(0.5));
  // plane 0: square CCW around +z with label 1 on the left: not flipped
  CHECK_FALSE(flipped[0]);
  // plane 1: normal +x, square 0->1 is +y, 1->2 +z: x × ... left of +y seen from +x is +z: the
  // loop (y,z) = (0,-.5),(1,-.5),(1,.5),(0,.5) is CCW in the (y,z) frame, label 1 inside
  CHECK_FALSE(flipped[1]);
  CHECK(net.planes[1].labels(0, 0) == 1);
}

TEST_CASE("contour: clockwise files and the n.x = d convention are normalised",
          "[repair][contour]") {
  // plane 0 with normal -z and the 'n.x = d' convention: loops are now clockwise seen from +n
  std::string s = kMinimal;
  s.replace(s.find("0 0 1 0\n"), 8, "0 0 -2 0\n");
  std::vector<bool> flipped;
  const auto net = parse(s, &flipped);
  CHECK(flipped[0]);
  CHECK_FALSE(flipped[1]);
  CHECK(net.planes[0].normal.isApprox(Eigen::Vector3d(0, 0, -1)));
  CHECK(net.planes[0].labels(0, 0) == 0);
  CHECK(net.planes[0].labels(0, 1) == 1);
}

TEST_CASE("contour: write then read round trip", "[repair][contour]") {
  const auto net = parse(kMinimal);
  std::ostringstream out;
  loft::write_contour(out, net);
  std::vector<bool> flipped;
  const auto back = parse(out.str(), &flipped);
  REQUIRE(back.planes.size() == net.planes.size());
  for (std::size_t k = 0; k < net.planes.size(); ++k) {
    CHECK_FALSE(flipped[k]);
    CHECK(back.planes[k].vertices == net.planes[k].vertices);
    CHECK(back.planes[k].edges == net.planes[k].edges);
    CHECK(back.planes[k].labels == net.planes[k].labels);
    CHECK(back.planes[k].offset == Approx(net.planes[k].offset));
  }
}

TEST_CASE("contour: bad files name the plane and record", "[repair][contour]") {
  using Catch::Matchers::Contains;
  std::string s = kMinimal;
  CHECK_THAT(error_of(""), Contains("end of file"));
  CHECK_THAT(error_of("2\n0 0 1 0\n4 4\n0 0 0\n"), Contains("plane 0 vertex 1"));
  {  // NaN coordinate
    std::string t = s;
    t.replace(t.find("1 1 0\n"), 6, "1 nan 0\n");
    CHECK_THAT(error_of(t), Contains("test.contour:6"));
  }
  {  // edge index out of range
    std::string t = s;
    t.replace(t.find("1 2 1 0\n"), 8, "1 7 1 0\n");
    CHECK_THAT(error_of(t), Contains("plane 0 edge 1 refers to vertex 7"));
  }
  {  // open curve: drop the last edge of plane 0
    std::string t = s;
    t.replace(t.find("4 4\n"), 4, "4 3\n");
    t.erase(t.find("3 0 1 0\n"), 8);
    CHECK_THAT(error_of(t), Contains("open curve"));
  }
  {  // vertex off its plane
    std::string t = s;
    t.replace(t.find("1 1 0\n"), 6, "1 1 0.3\n");
    CHECK_THAT(error_of(t), Contains("plane 0"));
    CHECK_THAT(error_of(t), Contains("away from the plane"));
  }
  {  // same label on both sides
    std::string t = s;
    t.replace(t.find("1 2 1 0\n"), 8, "1 2 1 1\n");
    CHECK_THAT(error_of(t), Contains("same label"));
  }
  {  // labels that disagree: one edge oriented the other way round
    std::string t = s;
    t.replace(t.find("1 2 1 0\n"), 8, "1 2 0 1\n");
    CHECK_THAT(error_of(t), Contains("both orientations"));
  }
  {  // plane with no curves
    CHECK_THAT(error_of("1\n0 0 1 0\n0 0\n"), Contains("no curves"));
  }
  {  // duplicate planes
    std::string t = s;
    t.replace(t.find("1 0 0 -0.5\n"), 11, "0 0 2 0\n");
    t.replace(t.find("0.5 0 -0.5\n"), 11, "0.5 0 0\n");
    t.replace(t.find("0.5 1 -0.5\n"), 11, "0.5 1 0\n");
    t.replace(t.find("0.5 1 0.5\n"), 10, "0.2 1 0\n");
    t.replace(t.find("0.5 0 0.5\n"), 10, "0.2 0 0\n");
    CHECK_THAT(error_of(t), Contains("same plane"));
  }
  CHECK_THAT(error_of(s + "7\n"), Contains("after the last plane"));
  CHECK_THROWS_AS(loft::read_contour<double>("/nonexistent/x.contour"), loft::IoError);
}

TEST_CASE("contour: shipped EG2018 files are read", "[repair][contour][data]") {
  const std::string dir = std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/EG2018/data/";
  for (const char* name : {"Bermano/Bermano.contour", "newliver/newliver.contour"}) {
    std::ifstream probe(dir + name);
    if (!probe) {
      WARN("shipped data absent, skipped: " << dir + name);
      continue;
    }
    std::vector<bool> flipped;
    const auto net = loft::read_contour<double>(dir + name, &flipped);
    CHECK(net.planes.size() >= 5);
    if (std::string(name).find("Bermano") != std::string::npos) {
      // the formats note: Bermano has every loop the other way round
      for (bool f : flipped) CHECK(f);
    } else {
      for (bool f : flipped) CHECK_FALSE(f);
    }
  }
}

// docs/formats.md, "What each reader accepts and rejects": one check per row of the .contour
// table.
TEST_CASE("contour: the docs/formats.md table, row by row", "[repair][contour][formats]") {
  using Catch::Matchers::Contains;
  const std::string s = kMinimal;
  const auto same = [](const loft::CurveNetwork<double>& a, const loft::CurveNetwork<double>& b) {
    REQUIRE(a.planes.size() == b.planes.size());
    for (std::size_t k = 0; k < a.planes.size(); ++k) {
      CHECK(a.planes[k].vertices.isApprox(b.planes[k].vertices));
      CHECK(a.planes[k].edges == b.planes[k].edges);
      CHECK(a.planes[k].labels == b.planes[k].labels);
      CHECK(a.planes[k].normal.isApprox(b.planes[k].normal));
      CHECK(a.planes[k].offset == Approx(b.planes[k].offset));
    }
  };
  const auto ref = parse(s);
  {  // free layout: CRLF, tabs, every token on one line
    std::string t;
    for (char c : s) t += c == '\n' ? std::string("\r\n") : std::string(1, c);
    same(parse(t), ref);
    std::string one = s;
    for (char& c : one)
      if (c == '\n') c = '\t';
    same(parse(one), ref);
  }
  {  // iostream numbers: scientific notation, an explicit sign
    std::string t = s;
    t.replace(t.find("0.5 1 -0.5\n"), 11, "5e-1 +1 -5E-1\n");
    same(parse(t), ref);
  }
  {  // both sign conventions (n.x + d = 0 and n.x = d) and a non-unit normal: d is recomputed
    std::string t = s;
    t.replace(t.find("1 0 0 -0.5\n"), 11, "3 0 0 1.5\n");
    same(parse(t), ref);
  }
  {  // clockwise curves: labels swapped, flipped reports it
    std::string t = s;
    t.replace(t.find("0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n"), 32,
              "0 1 0 1\n1 2 0 1\n2 3 0 1\n3 0 0 1\n");
    std::vector<bool> flipped;
    const auto net = parse(t, &flipped);
    CHECK(flipped[0]);
    CHECK(net.planes[0].labels(0, 0) == 1);  // normalised: label 1 on the left as in kMinimal
  }
  {  // a plane with no vertices and no edges
    const std::string t = "3\n0 1 0 0\n0 0\n" + s.substr(2);
    const auto net = parse(t);
    CHECK(net.planes.size() == 3);
  }
  // rejected, with the message of the table
  CHECK_THAT(error_of("# c\n" + s),
             Contains("test.contour:1: expected the number of planes, found '#'"));
  {
    std::string t = s;
    t.replace(t.find("4 4\n"), 4, "4.0 4\n");
    CHECK_THAT(error_of(t), Contains("test.contour:3: expected plane 0 vertex count, found '4.0'"));
  }
  {
    std::string t = s;
    t.replace(t.find("1 0 0\n"), 6, "1 nan 0\n");
    CHECK_THAT(error_of(t),
               Contains("test.contour:5: expected plane 0 vertex 1 coordinate, found 'nan'"));
    t = s;
    t.replace(t.find("1 0 0\n"), 6, "1 1e999 0\n");
    CHECK_THAT(error_of(t), Contains("expected plane 0 vertex 1 coordinate, found '1e999'"));
  }
  CHECK_THAT(error_of("0\n"), Contains("test.contour:1: the number of planes must be positive"));
  CHECK_THAT(error_of("-3\n"), Contains("the number of planes must be positive"));
  CHECK_THAT(error_of("100001\n"), Contains("test.contour:1: implausible number of planes"));
  CHECK_THAT(error_of("1000000000\n0 0 1 0\n"), Contains("implausible number of planes"));
  CHECK_THAT(error_of("1\n0 0 0 0\n0 0\n"), Contains("test.contour:2: plane 0 has a zero normal"));
  CHECK_THAT(error_of("2\n0 0 1 0\n4 4\n0 0 0\n"),
             Contains("unexpected end of file, expected plane 0 vertex 1 coordinate"));
  CHECK_THAT(error_of(s + "7\n"), Contains("unexpected data after the last plane"));
  CHECK_THAT(error_of("1\n0 0 1 0\n-1 0\n"),
             Contains("test.contour:3: plane 0 has an invalid vertex or edge count"));
  CHECK_THAT(error_of("1\n0 0 1 0\n100000001 0\n"),
             Contains("plane 0 has an invalid vertex or edge count"));
  {
    std::string t = s;
    t.replace(t.find("1 2 1 0\n"), 8, "1 7 1 0\n");
    CHECK_THAT(error_of(t), Contains("plane 0 edge 1 refers to vertex 7 outside [0, 4)"));
    t = s;
    t.replace(t.find("1 2 1 0\n"), 8, "1 2 1 -1\n");
    CHECK_THAT(error_of(t), Contains("plane 0 edge 1 has an invalid label"));
    t = s;
    t.replace(t.find("1 2 1 0\n"), 8, "1 2 1000001 0\n");
    CHECK_THAT(error_of(t), Contains("plane 0 edge 1 has an invalid label"));
  }
  // hostile counts fail before allocating (a string stream is seekable)
  CHECK_THAT(error_of("100000\n0 0 1 0\n"),
             Contains("the file announces 100000 planes but has only 8 bytes left (at least 12 "
                      "per plane)"));
  CHECK_THAT(error_of("1\n0 0 1 0\n100000000 100000000\n"),
             Contains("plane 0 announces 100000000 vertices and 100000000 edges but the file has "
                      "only 0 bytes left"));
  // InvalidInput for a network that reads but is not valid
  try {
    parse("1\n0 0 1 0\n0 0\n");
    FAIL("no exception");
  } catch (const loft::InvalidInput& e) {
    CHECK_THAT(std::string(e.what()), Contains("no curves on any plane"));
  }
}
