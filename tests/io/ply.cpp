#include "loft/io/ply.hpp"

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "io_test_util.hpp"

namespace {
Eigen::MatrixXd tet_vertices() {
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1.0 / 3.0;
  return V;
}
Eigen::MatrixXi tet_faces() {
  Eigen::MatrixXi F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return F;
}
void read_ply_file(const std::string& path) {
  loft::read_ply(path);
}
std::string ply_error_of(const std::string& path) {
  return io_error_of([&] { read_ply_file(path); });
}
}  // namespace

TEST_CASE("ply: binary and ascii mesh round trips are exact", "[io]") {
  const Eigen::MatrixXd V = tet_vertices();
  const Eigen::MatrixXi F = tet_faces();
  for (auto fmt : {loft::PlyFormat::BinaryLittleEndian, loft::PlyFormat::Ascii}) {
    const auto p = tmp_path("mesh.ply");
    loft::write_ply(p, V, F, fmt);
    const loft::PlyData d = loft::read_ply(p);
    CHECK(d.format == fmt);
    CHECK(d.vertices == V);
    CHECK(d.faces == F);
    CHECK(d.normals.size() == 0);
  }
}

TEST_CASE("ply: oriented points round trip (the *_normal.ply of VIPSS)", "[io]") {
  Eigen::MatrixXd P = Eigen::MatrixXd::Random(10, 3), N = Eigen::MatrixXd::Random(10, 3);
  for (auto fmt : {loft::PlyFormat::BinaryLittleEndian, loft::PlyFormat::Ascii}) {
    const auto p = tmp_path("pts.ply");
    loft::write_ply_points(p, P, N, fmt);
    const loft::PointSet ps = loft::read_ply_points(p);
    CHECK(ps.points == P);
    CHECK(ps.normals == N);
    CHECK(ps.notes.size() == 1);
  }
}

TEST_CASE("ply: reads float, uchar, quads, extra properties and big-endian", "[io]") {
  const auto p = write_text("other.ply",
                            "ply\nformat ascii 1.0\ncomment hi\nelement vertex 4\n"
                            "property float x\nproperty float y\nproperty float z\n"
                            "property uchar red\nelement face 1\n"
                            "property list uchar uint vertex_index\nproperty int flags\n"
                            "element edge 1\nproperty int a\nproperty int b\nend_header\n"
                            "0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0.5 0\n4 0 1 2 3 7\n0 1\n");
  const auto d = loft::read_ply(p);
  REQUIRE(d.vertices.rows() == 4);
  CHECK(d.vertices(3, 2) == 0.5);
  REQUIRE(d.faces.rows() == 2);  // the quad becomes a fan of two triangles
  CHECK(d.faces(1, 0) == 0);
  CHECK(d.faces(1, 1) == 2);
  CHECK(d.faces(1, 2) == 3);

  // Big-endian float32 body written by hand.
  const auto be = tmp_path("be.ply");
  {
    std::ofstream out(be, std::ios::binary);
    out << "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\n"
           "property float y\nproperty float z\nend_header\n";
    for (float v : {1.5f, -2.0f, 0.25f}) {
      unsigned char b[4];
      std::memcpy(b, &v, 4);
      out.put(static_cast<char>(b[3])).put(static_cast<char>(b[2]));
      out.put(static_cast<char>(b[1])).put(static_cast<char>(b[0]));
    }
  }
  const auto dbe = loft::read_ply(be);
  REQUIRE(dbe.vertices.rows() == 1);
  CHECK(dbe.vertices(0, 0) == 1.5);
  CHECK(dbe.vertices(0, 1) == -2.0);
  CHECK(dbe.vertices(0, 2) == 0.25);
}

TEST_CASE("ply: truncated binary files name the element", "[io]") {
  const auto p = tmp_path("full.ply");
  loft::write_ply(p, tet_vertices(), tet_faces());
  std::string bytes;
  {
    std::ifstream in(p, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // Cut inside the vertex block (vertex 2) and inside the face block (face 3).
  const auto header_end = bytes.find("end_header\n") + 11;
  const auto cut_v = write_text("cut_v.ply", bytes.substr(0, header_end + 2 * 24 + 5));
  CHECK(ply_error_of(cut_v).find("cut_v.ply: vertex 2") != std::string::npos);
  CHECK(ply_error_of(cut_v).find("truncated") != std::string::npos);
  const auto cut_f = write_text("cut_f.ply", bytes.substr(0, bytes.size() - 3));
  CHECK(ply_error_of(cut_f).find("cut_f.ply: face 3") != std::string::npos);
}

TEST_CASE("ply: malformed headers and bodies", "[io]") {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property double z\n";
  expect_read_error(read_ply_file, "magic.ply", "plx\n", "magic.ply:1");
  expect_read_error(read_ply_file, "noend.ply", head, "end_header");
  expect_read_error(read_ply_file, "fmt.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n",
                    "fmt.ply:2");
  expect_read_error(read_ply_file, "type.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\n"
                    "property quad x\nend_header\n",
                    "type.ply:4");
  expect_read_error(read_ply_file, "noxyz.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\n"
                    "property float x\nend_header\n1\n",
                    "x, y or z");
  const std::string e_num =
      ply_error_of(write_text("num.ply", head + "end_header\n0 0 0\n1 zz 0\n"));
  CHECK(e_num.find("num.ply:9") != std::string::npos);
  const std::string e_nan =
      ply_error_of(write_text("nan.ply", head + "end_header\n0 0 0\n1 nan 0\n"));
  CHECK(e_nan.find("nan.ply:9") != std::string::npos);
  CHECK(e_nan.find("finite") != std::string::npos);
  expect_read_error(read_ply_file, "short.ply", head + "end_header\n0 0 0\n1 0\n", "short.ply:9");
  expect_read_error(read_ply_file, "eof.ply", head + "end_header\n0 0 0\n", "ends inside");
  const std::string face_head = head + "element face 1\nproperty list uchar int vertex_indices\n";
  expect_read_error(read_ply_file, "idx.ply", face_head + "end_header\n0 0 0\n1 0 0\n3 0 1 2\n",
                    "out of range");
  expect_read_error(read_ply_file, "deg.ply", face_head + "end_header\n0 0 0\n1 0 0\n2 0 1\n",
                    "fewer than 3");
  // NaN in a binary body names the element.
  const auto p = tmp_path("bnan.ply");
  Eigen::MatrixXd V = tet_vertices();
  V(1, 1) = std::numeric_limits<double>::quiet_NaN();
  loft::write_ply(p, V, tet_faces());
  CHECK(ply_error_of(p).find("bnan.ply: vertex 1") != std::string::npos);
}

TEST_CASE("ply: writers reject bad input", "[io]") {
  Eigen::MatrixXi F = tet_faces();
  F(0, 0) = 9;
  CHECK_THROWS_AS(loft::write_ply(tmp_path("x.ply"), tet_vertices(), F), loft::InvalidInput);
  CHECK_THROWS_AS(loft::write_ply_points(tmp_path("x.ply"), tet_vertices(), Eigen::MatrixXd(3, 3)),
                  loft::InvalidInput);
  CHECK_THROWS_AS(loft::write_ply("/nonexistent_dir/x.ply", tet_vertices(), tet_faces()),
                  loft::IoError);
}

// docs/formats.md, "What each reader accepts and rejects": one check per row of the .ply table.
TEST_CASE("ply: the docs/formats.md table, row by row", "[io][formats]") {
  const std::string xyz = "property float x\r\nproperty float y\r\nproperty float z\r\n";
  // CRLF header and body, blank header lines, comment and obj_info, version not checked; ASCII
  // body with blanks, tabs, commas, blank lines and scientific notation; an element without
  // properties, an unknown element with a list, data after the last element
  const auto a = loft::read_ply(
      write_text("t_a.ply",
                 "ply\r\nformat ascii 9.9\r\n\r\ncomment c\r\nobj_info o\r\nelement empty 0\r\n"
                 "element vertex 3\r\n" +
                     xyz +
                     "property uchar red\r\nelement extra 1\r\nproperty list uint8 int32 ids\r\n"
                     "element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
                     "0 0 0 1\r\n\r\n1e0,\t0 0 2\r\n0 2.5E-1 -0 3\r\n2 7 8\r\n3 0 1 2\r\n"
                     "trailing data\r\n"));
  REQUIRE(a.vertices.rows() == 3);
  CHECK(a.vertices(1, 0) == 1.0);
  CHECK(a.vertices(2, 1) == 0.25);
  REQUIRE(a.faces.rows() == 1);
  CHECK(a.format == loft::PlyFormat::Ascii);
  // the other scalar spellings; vertex_index; elements in any order (faces first)
  const auto b = loft::read_ply(
      write_text("t_b.ply",
                 "ply\nformat ascii 1.0\nelement face 1\nproperty list uint16 uint32 vertex_index\n"
                 "element vertex 3\nproperty int8 a\nproperty float64 x\nproperty int16 b\n"
                 "property float32 y\nproperty uint16 c\nproperty int32 d\nproperty uint32 e\n"
                 "property double z\nproperty char f\nproperty ushort g\nproperty short h\n"
                 "property uint i\nend_header\n3 2 1 0\n" +
                     std::string("0 1 0 2 0 0 0 3 0 0 0 0\n0 4 0 5 0 0 0 6 0 0 0 0\n") +
                     "0 7 0 8 0 0 0 9 0 0 0 0\n"));
  REQUIRE(b.vertices.rows() == 3);
  CHECK(b.vertices(0, 0) == 1.0);
  CHECK(b.vertices(0, 1) == 2.0);
  CHECK(b.vertices(0, 2) == 3.0);
  REQUIRE(b.faces.rows() == 1);
  CHECK(b.faces(0, 0) == 2);
  // a polygon split into a fan
  const std::string head3 = "ply\nformat ascii 1.0\nelement vertex 4\n" + xyz;
  const auto q = loft::read_ply(write_text(
      "t_q.ply", head3 + "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"));
  CHECK(q.faces.rows() == 2);

  // rejected, with the message of the table
  const std::string vhead = "ply\nformat ascii 1.0\nelement vertex 2\n" + xyz;
  expect_read_error(read_ply_file, "t_m.ply", "plx\n", "t_m.ply:1: not a PLY file (missing 'ply')");
  expect_read_error(read_ply_file, "t_m2.ply", "ply \nformat ascii 1.0\n", "missing 'ply'");
  expect_read_error(read_ply_file, "t_f.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n",
                    "t_f.ply:2: unknown PLY format 'binary_middle_endian'");
  expect_read_error(read_ply_file, "t_nf.ply", "ply\nelement vertex 0\n" + xyz + "end_header\n",
                    "header has no 'format' line");
  expect_read_error(read_ply_file, "t_ne.ply", vhead, "header has no 'end_header'");
  expect_read_error(read_ply_file, "t_ty.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
                    "t_ty.ply:4: unknown property type");
  expect_read_error(read_ply_file, "t_lc.ply",
                    vhead + "element face 1\nproperty list float int vertex_indices\n",
                    "invalid list count type 'float'");
  expect_read_error(read_ply_file, "t_mp.ply", vhead + "property list uchar int\nend_header\n",
                    "malformed property line");
  expect_read_error(read_ply_file, "t_pb.ply", "ply\nformat ascii 1.0\nproperty float x\n",
                    "t_pb.ply:3: property before any element");
  expect_read_error(read_ply_file, "t_uh.ply", vhead + "elephant 3\nend_header\n",
                    "unexpected header line 'elephant 3'");
  expect_read_error(read_ply_file, "t_nv.ply",
                    "ply\nformat ascii 1.0\nelement point 1\n" + xyz + "end_header\n0 0 0\n",
                    "no 'vertex' element");
  expect_read_error(read_ply_file, "t_nz.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                    "property float y\nend_header\n0 0\n",
                    "the vertex element lacks x, y or z");
  expect_read_error(read_ply_file, "t_nn.ply", vhead + "end_header\n0 0 0\n0 inf 0\n",
                    "t_nn.ply:9: y 'inf' is not a finite number");
  expect_read_error(read_ply_file, "t_few.ply", vhead + "end_header\n0 0 0\n0 0\n",
                    "t_few.ply:9: too few values for vertex 1");
  expect_read_error(read_ply_file, "t_many.ply", vhead + "end_header\n0 0 0 0\n",
                    "t_many.ply:8: too many values for vertex 0");
  const std::string fhead = vhead + "element face 1\nproperty list uchar int vertex_indices\n";
  expect_read_error(read_ply_file, "t_bl.ply", fhead + "end_header\n0 0 0\n1 0 0\n2.5 0 1\n",
                    "bad list count for vertex_indices");
  expect_read_error(read_ply_file, "t_bl2.ply", fhead + "end_header\n0 0 0\n1 0 0\n2000000 0 1\n",
                    "bad list count for vertex_indices");
  expect_read_error(read_ply_file, "t_f2.ply", fhead + "end_header\n0 0 0\n1 0 0\n2 0 1\n",
                    "t_f2.ply:12: face with fewer than 3 vertices");
  expect_read_error(read_ply_file, "t_fi.ply", fhead + "end_header\n0 0 0\n1 0 0\n3 0 1 7\n",
                    "face vertex index 7 out of range [0, 2)");
  expect_read_error(read_ply_file, "t_fh.ply", fhead + "end_header\n0 0 0\n1 0 0\n3 0 1 0.5\n",
                    "face vertex index 0.5 out of range [0, 2)");
  expect_read_error(read_ply_file, "t_eof.ply", vhead + "end_header\n0 0 0\n",
                    "file ends inside element vertex 1 of 2");
  // hostile counts: 10^12 vertices; 2·10^9 binary vertices in a 4-byte body (before allocating)
  expect_read_error(
      read_ply_file, "t_big.ply",
      "ply\nformat ascii 1.0\nelement vertex 1000000000000\n" + xyz + "end_header\n0 0 0\n",
      "t_big.ply:3: element count too large");
  expect_read_error(read_ply_file, "t_body.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n" + xyz +
                        "end_header\nabcd",
                    "the header announces 2000000000 vertices (and the other elements) in at least "
                    "24000000000 bytes but only 4 bytes follow");
  expect_read_error(read_ply_file, "t_cut.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 2\n" + xyz +
                        "end_header\n" + std::string(12, '\0'),
                    "t_cut.ply: vertex 1: truncated binary PLY (element 1 of 2)");
}
