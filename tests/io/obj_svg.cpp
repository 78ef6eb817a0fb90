#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "io_test_util.hpp"
#include "loft/io/obj.hpp"
#include "loft/io/svg.hpp"

namespace {
void read_obj_file(const std::string& path) {
  loft::read_obj(path);
}
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("obj: mesh round trip is exact", "[io]") {
  Eigen::MatrixXd V = Eigen::MatrixXd::Random(5, 3);
  Eigen::MatrixXi F(3, 3);
  F << 0, 1, 2, 2, 3, 4, 4, 1, 0;
  const auto p = tmp_path("m.obj");
  loft::write_obj(p, V, F);
  const auto d = loft::read_obj(p);
  CHECK(d.vertices == V);
  CHECK(d.faces == F);
}

TEST_CASE("obj: polylines round trip as l records, 2D written with z = 0", "[io]") {
  Eigen::MatrixXd V(4, 2);
  V << 0, 0, 1, 0, 1, 1, 0, 1;
  const std::vector<std::vector<int>> lines = {{0, 1, 2, 3, 0}, {1, 3}};
  const auto p = tmp_path("l.obj");
  loft::write_obj_lines(p, V, lines);
  const auto d = loft::read_obj(p);
  CHECK(d.lines == lines);
  CHECK(d.vertices.leftCols(2) == V);
  CHECK(d.vertices.col(2).isZero());
  CHECK_THROWS_AS(loft::write_obj_lines(p, V, {{0}}), loft::InvalidInput);
}

TEST_CASE("obj: slashes, negative references and malformed records", "[io]") {
  const auto ok = write_text("ok.obj", "v 0 0 0\nv 1 0 0\nvt 0 0\nv 0 1 0 1\nf 1/1 2//1 -1\n");
  const auto d = loft::read_obj(ok);
  REQUIRE(d.faces.rows() == 1);
  CHECK(d.faces(0, 2) == 2);
  expect_read_error(read_obj_file, "num.obj", "v 0 0 0\nv 1 x 0\n", "num.obj:2");
  expect_read_error(read_obj_file, "nan.obj", "v 0 nan 0\n", "finite");
  expect_read_error(read_obj_file, "cols.obj", "v 0 0\n", "cols.obj:1");
  expect_read_error(read_obj_file, "ref.obj", "v 0 0 0\nf 1 2 3\n", "ref.obj:2");
  expect_read_error(read_obj_file, "short.obj", "v 0 0 0\nf 1 1\n", "fewer than 3");
}

TEST_CASE("svg: closed and open polylines, y flipped", "[io]") {
  Eigen::MatrixXd V(3, 2);
  V << 0, 0, 1, 0, 0, 1;
  const auto p = tmp_path("a.svg");
  loft::write_svg(p, V, {{0, 1, 2, 0}, {0, 1}});
  const std::string s = slurp(p);
  CHECK(s.find("<polygon") != std::string::npos);
  CHECK(s.find("<polyline") != std::string::npos);
  // Width 512, margin 16: vertex (0,1) is at the top, x = 16, y = 16; (0,0) at y = 496.
  CHECK(s.find("16,16") != std::string::npos);
  CHECK(s.find("16,496") != std::string::npos);
  loft::SvgParams bad;
  bad.width = -1;
  CHECK_THROWS_AS(loft::write_svg(p, V, {{0, 1}}, bad), loft::InvalidInput);
  try {
    loft::write_svg(p, V, {{0, 1}}, bad);
  } catch (const loft::InvalidInput& e) {
    CHECK(e.where() == "loft::SvgParams::width");
  }
  CHECK_THROWS_AS(loft::write_svg(p, V, {{0, 7}}), loft::InvalidInput);
}

// docs/formats.md, "What each reader accepts and rejects": one check per row of the .obj table.
TEST_CASE("obj: the docs/formats.md table, row by row", "[io][formats]") {
  // comments, blank lines, CRLF, blanks/tabs/commas; skipped records; w ignored
  const auto a = loft::read_obj(
      write_text("t_a.obj",
                 "# c\r\n\r\nv 0 0 0 # tail\r\nv\t1,0 0\r\nvt 0 0\r\nvn 0 0 1\r\no x\r\ng y\r\n"
                 "usemtl m\r\nv 0 1 0 1\r\nv 1 1 0\r\nf 1/1/1 2//1 3/1\r\nf -4 -2 -1\r\n"));
  REQUIRE(a.vertices.rows() == 4);
  CHECK(a.vertices(1, 0) == 1.0);
  REQUIRE(a.faces.rows() == 2);
  CHECK(a.faces(0, 0) == 0);
  CHECK(a.faces(0, 1) == 1);
  CHECK(a.faces(0, 2) == 2);
  CHECK(a.faces(1, 0) == 0);  // -4 of 4 vertices
  CHECK(a.faces(1, 1) == 2);
  CHECK(a.faces(1, 2) == 3);
  // polygons split into fans; l records
  const auto q = loft::read_obj(
      write_text("t_q.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nl 1 2 3 1\n"));
  REQUIRE(q.faces.rows() == 2);
  CHECK(q.faces(1, 0) == 0);
  CHECK(q.faces(1, 1) == 2);
  CHECK(q.faces(1, 2) == 3);
  REQUIRE(q.lines.size() == 1);
  CHECK(q.lines[0] == std::vector<int>{0, 1, 2, 0});
  // rejected, with the message of the table
  expect_read_error(read_obj_file, "t_v2.obj", "v 0 0\n",
                    "t_v2.obj:1: expected 'v x y z', found 2 numbers");
  expect_read_error(read_obj_file, "t_v5.obj", "v 0 0 0 1 2\n", "found 5 numbers");
  expect_read_error(read_obj_file, "t_x.obj", "v 0 x 0\n",
                    "t_x.obj:1: coordinate 2 'x' is not a number");
  expect_read_error(read_obj_file, "t_inf.obj", "v 0 0 inf\n",
                    "coordinate 3 'inf' is not a finite number");
  expect_read_error(read_obj_file, "t_f2.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n",
                    "t_f2.obj:3: face with fewer than 3 vertices");
  expect_read_error(read_obj_file, "t_l1.obj", "v 0 0 0\nl 1\n",
                    "t_l1.obj:2: line with fewer than 2 vertices");
  expect_read_error(read_obj_file, "t_ref.obj", "v 0 0 0\nf 1 a 1\n", "bad vertex reference 'a'");
  const std::string range = "vertex reference ";
  expect_read_error(read_obj_file, "t_r0.obj", "v 0 0 0\nf 1 1 0\n",
                    range + "0 out of range (1 vertices so far)");
  expect_read_error(read_obj_file, "t_rf.obj", "v 0 0 0\nf 1 1 2\nv 1 0 0\n",
                    range + "2 out of range (1 vertices so far)");  // a forward reference
  expect_read_error(read_obj_file, "t_rn.obj", "v 0 0 0\nl 1 -2\n", range + "-2 out of range");
}
