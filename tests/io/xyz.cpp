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

static void read_xyz_file(const std::string& path) {
  loft::read_xyz(path);
}
static std::string xyz_error_of(const std::string& path) {
  return io_error_of([&] { read_xyz_file(path); });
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

// docs/formats.md, "What each reader accepts and rejects": one check per row of the .xyz table.
TEST_CASE("xyz: the docs/formats.md table, row by row", "[io][formats]") {
  // comments (whole line and after the data), blank lines
  const auto c = loft::read_xyz(write_text("t_com.xyz", "# a\n\n1 2 3 # b\n   \n4 5 6\n"));
  REQUIRE(c.points.rows() == 2);
  CHECK(c.points(1, 2) == 6.0);
  // separators: blanks, tabs, commas, CRLF, \v, \f; leading and trailing spaces
  const auto s = loft::read_xyz(write_text("t_sep.xyz", "  1\t2,3  \r\n4\v5\f6\r\n"));
  REQUIRE(s.points.rows() == 2);
  CHECK(s.points(0, 2) == 3.0);
  CHECK(s.points(1, 1) == 5.0);
  // strtod numbers: scientific notation, a sign, no leading digit, hex floats, underflow
  const auto n = loft::read_xyz(write_text("t_num.xyz", "1e-3 +2 .5\n0x1p3 1e-310 1e-400\n"));
  REQUIRE(n.points.rows() == 2);
  CHECK(n.points(0, 0) == 1e-3);
  CHECK(n.points(0, 1) == 2.0);
  CHECK(n.points(0, 2) == 0.5);
  CHECK(n.points(1, 0) == 8.0);
  CHECK(n.points(1, 1) > 0);
  CHECK(n.points(1, 2) == 0.0);
  // 1 ... n columns; 4 columns = 2D points + normals (noted)
  CHECK(loft::read_xyz(write_text("t_1.xyz", "1\n2\n")).dimension() == 1);
  CHECK(loft::read_xyz(write_text("t_5.xyz", "1 2 3 4 5\n")).dimension() == 5);
  const auto p4 = loft::read_xyz(write_text("t_4.xyz", "0 1 1 0\n"));
  CHECK(p4.dimension() == 2);
  CHECK(p4.normals.rows() == 1);
  CHECK(p4.notes.size() == 1);
  // rejected, with the message of the table
  expect_read_error(read_xyz_file, "t_five.xyz", "1 2 3\n4 five 6\n",
                    "t_five.xyz:2: column 2 'five' is not a number");
  expect_read_error(read_xyz_file, "t_glued.xyz", "1 2 3x\n", "column 3 '3x' is not a number");
  expect_read_error(read_xyz_file, "t_over.xyz", "1 2 1e999\n",
                    "t_over.xyz:1: column 3 '1e999' is not a finite number");
  expect_read_error(read_xyz_file, "t_nan.xyz", "nan 2 3\n",
                    "column 1 'nan' is not a finite number");
  expect_read_error(read_xyz_file, "t_inf.xyz", "1 -inf 3\n",
                    "column 2 '-inf' is not a finite number");
  expect_read_error(read_xyz_file, "t_cols.xyz", "1 2 3\n4 5\n",
                    "t_cols.xyz:2: expected 3 columns as on the first data line, found 2");
  loft::XyzReadParams d3;
  d3.dimension = 3;
  expect_read_error([&](const std::string& path) { loft::read_xyz(path, d3); }, "t_dim.xyz",
                    "1 2\n", "t_dim.xyz:1: expected 3 or 6 columns for dimension 3, found 2");
  expect_read_error(read_xyz_file, "t_none.xyz", "# only a comment\n\n", "no points found");
}
