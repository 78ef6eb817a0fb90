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
std::string ply_error_of(const std::string& path) {
  try {
    loft::read_ply(path);
  } catch (const loft::IoError& e) {
    return e.what();
  }
  return "";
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
  CHECK(ply_error_of(write_text("magic.ply", "plx\n")).find("magic.ply:1") != std::string::npos);
  CHECK(ply_error_of(write_text("noend.ply", head)).find("end_header") != std::string::npos);
  CHECK(ply_error_of(write_text("fmt.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"))
            .find("fmt.ply:2") != std::string::npos);
  CHECK(ply_error_of(write_text("type.ply",
                                "ply\nformat ascii 1.0\nelement vertex 1\n"
                                "property quad x\nend_header\n"))
            .find("type.ply:4") != std::string::npos);
  CHECK(ply_error_of(write_text("noxyz.ply",
                                "ply\nformat ascii 1.0\nelement vertex 1\n"
                                "property float x\nend_header\n1\n"))
            .find("x, y or z") != std::string::npos);
  const std::string e_num =
      ply_error_of(write_text("num.ply", head + "end_header\n0 0 0\n1 zz 0\n"));
  CHECK(e_num.find("num.ply:9") != std::string::npos);
  const std::string e_nan =
      ply_error_of(write_text("nan.ply", head + "end_header\n0 0 0\n1 nan 0\n"));
  CHECK(e_nan.find("nan.ply:9") != std::string::npos);
  CHECK(e_nan.find("finite") != std::string::npos);
  CHECK(ply_error_of(write_text("short.ply", head + "end_header\n0 0 0\n1 0\n"))
            .find("short.ply:9") != std::string::npos);
  CHECK(ply_error_of(write_text("eof.ply", head + "end_header\n0 0 0\n")).find("ends inside") !=
        std::string::npos);
  const std::string face_head = head + "element face 1\nproperty list uchar int vertex_indices\n";
  CHECK(ply_error_of(write_text("idx.ply", face_head + "end_header\n0 0 0\n1 0 0\n3 0 1 2\n"))
            .find("out of range") != std::string::npos);
  CHECK(ply_error_of(write_text("deg.ply", face_head + "end_header\n0 0 0\n1 0 0\n2 0 1\n"))
            .find("fewer than 3") != std::string::npos);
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
