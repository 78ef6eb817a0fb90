#include "loft/io/xyz.hpp"

#include <catch2/catch.hpp>

#include "io_test_util.hpp"

TEST_CASE("xyz: whitespace, commas, comments and blank lines", "[io]") {
  const auto p = write_text("a.xyz", "# header\n1 2 3\n\n 4,5 ,6 # trailing\n7\t8\t9\r\n");
  const loft::PointSet ps = loft::read_xyz(p);
  REQUIRE(ps.points.rows() == 3);
  REQUIRE(ps.dimension() == 3);
  CHECK(ps.points(1, 1) == 5.0);
  CHECK(ps.points(2, 2) == 9.0);
  CHECK(ps.normals.size() == 0);
  CHECK(ps.notes.empty());
}

TEST_CASE("xyz: dimension from the column count, normals ignored with a note", "[io]") {
  const auto p2 = write_text("b.xyz", "0 1\n2 3\n");
  CHECK(loft::read_xyz(p2).dimension() == 2);
  const auto p6 = write_text("c.xyz", "0 0 1  0 0 1\n1 0 0 1 0 0\n");
  const auto ps = loft::read_xyz(p6);
  CHECK(ps.dimension() == 3);
  REQUIRE(ps.normals.rows() == 2);
  CHECK(ps.normals(1, 0) == 1.0);
  REQUIRE(ps.notes.size() == 1);
  CHECK(ps.notes[0].find("normals") != std::string::npos);
  loft::XyzReadParams o;
  o.dimension = 6;
  CHECK(loft::read_xyz(p6, o).dimension() == 6);
  o.dimension = 4;
  CHECK_THROWS_AS(loft::read_xyz(p6, o), loft::IoError);
  o.dimension = -1;  // the field is named in where() (docs/concepts.md, section 2)
  try {
    loft::read_xyz(p6, o);
    FAIL("no exception");
  } catch (const loft::InvalidInput& e) {
    CHECK(e.where() == "loft::XyzReadParams::dimension");
  }
}

TEST_CASE("xyz: round trip keeps every bit", "[io]") {
  Eigen::MatrixXd P = Eigen::MatrixXd::Random(20, 3);
  P(0, 0) = 1.0 / 3.0;
  P(1, 1) = -1e-300;
  const auto p = tmp_path("rt.xyz");
  loft::write_xyz(p, P);
  const auto back = loft::read_xyz(p);
  CHECK(back.points == P);
  Eigen::MatrixXd N = Eigen::MatrixXd::Random(20, 3);
  loft::write_xyz(p, P, N);
  const auto back2 = loft::read_xyz(p);
  CHECK(back2.points == P);
  CHECK(back2.normals == N);
}

static std::string xyz_error_of(const std::string& path) {
  try {
    loft::read_xyz(path);
  } catch (const loft::IoError& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("xyz: malformed files name the file and line", "[io]") {
  const auto bad = write_text("bad.xyz", "1 2 3\n4 five 6\n");
  CHECK(xyz_error_of(bad).find("bad.xyz:2") != std::string::npos);
  CHECK(xyz_error_of(bad).find("five") != std::string::npos);
  const auto cols = write_text("cols.xyz", "1 2 3\n4 5 6\n7 8\n");
  CHECK(xyz_error_of(cols).find("cols.xyz:3") != std::string::npos);
  const auto nan = write_text("nan.xyz", "1 2 3\n4 nan 6\n");
  CHECK(xyz_error_of(nan).find("nan.xyz:2") != std::string::npos);
  CHECK(xyz_error_of(nan).find("finite") != std::string::npos);
  const auto inf = write_text("inf.xyz", "1 2 3\n4 5 1e999\n");
  CHECK(xyz_error_of(inf).find("inf.xyz:2") != std::string::npos);
  const auto empty = write_text("empty.xyz", "# nothing\n\n");
  CHECK(xyz_error_of(empty).find("no points") != std::string::npos);
  CHECK(xyz_error_of(tmp_path("missing.xyz")).find("cannot open") != std::string::npos);
  const auto glued = write_text("glued.xyz", "1 2 3x\n");
  CHECK(xyz_error_of(glued).find("glued.xyz:1") != std::string::npos);
}
