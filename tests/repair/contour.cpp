#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "loft/io/contour.hpp"

namespace {
const char* kMinimal = R"(2
0 0 1 0
4 4
0 0 0
1 0 0
1 1 0
0 1 0
0 1 1 0
1 2 1 0
2 3 1 0
3 0 1 0
1 0 0 -0.5
4 4
0.5 0 -0.5
0.5 1 -0.5
0.5 1 0.5
0.5 0 0.5
0 1 1 0
1 2 1 0
2 3 1 0
3 0 1 0
)";

loft::CurveNetwork<double> parse(const std::string& s, std::vector<bool>* flipped = nullptr) {
  std::istringstream in(s);
  return loft::read_contour<double>(in, "test.contour", flipped);
}

std::string error_of(const std::string& s) {
  try {
    parse(s);
  } catch (const loft::Error& e) {
    return e.what();
  }
  return "";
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
