// Invariants every section mesh must satisfy, whichever mesher built it (tests/sections: the
// native mesher in mesh.cpp, the TetGen adapter in tetgen.cpp).
#ifndef LOFT_TESTS_SECTIONS_MESH_CHECKS_HPP
#define LOFT_TESTS_SECTIONS_MESH_CHECKS_HPP

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "loft/io/contour.hpp"
#include "loft/sections/arrangement.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "loft/sections/section_input.hpp"
#include "loft/sections/section_mesh.hpp"

namespace sections_test {
using V3 = Eigen::Vector3d;

inline double tet_volume(const loft::SectionMesh<double>& m, int t) {
  const V3 a = m.V.row(m.T(t, 0)).transpose();
  return (m.V.row(m.T(t, 1)).transpose() - a)
             .cross(m.V.row(m.T(t, 2)).transpose() - a)
             .dot(m.V.row(m.T(t, 3)).transpose() - a) /
         6;
}

inline double polygon_area(const loft::PlaneArrangement<double>& a,
                           const loft::ArrangementFace& f) {
  V3 area = V3::Zero();
  const V3 p0 = a.vertices()[std::size_t(f.vertices[0])].position;
  for (std::size_t i = 1; i + 1 < f.vertices.size(); ++i)
    area += (a.vertices()[std::size_t(f.vertices[i])].position - p0)
                .cross(a.vertices()[std::size_t(f.vertices[i + 1])].position - p0);
  return area.norm() / 2;
}

// Everything a conforming section mesh must satisfy.
inline void check_mesh(const loft::PlaneArrangement<double>& a,
                       const loft::SectionMesh<double>& m) {
  const double diag = (a.box_hi() - a.box_lo()).norm();
  const double eps = 1e-8 * diag;
  const std::size_t np = a.cells()[0].signs.size();
  // volumes: positive, adding up to the box and to each cell
  std::vector<double> cell_volume(a.cells().size(), 0);
  double total = 0;
  int nonpositive = 0;
  for (int t = 0; t < m.num_tets(); ++t) {
    const double v = tet_volume(m, t);
    nonpositive += v <= 0;
    total += v;
    REQUIRE(m.tet_cell(t) >= 0);
    cell_volume[std::size_t(m.tet_cell(t))] += v;
  }
  CHECK(nonpositive == 0);
  CHECK(m.zero_volume_tets == 0);
  CHECK(total == Approx((a.box_hi() - a.box_lo()).prod()).epsilon(1e-9));
  for (std::size_t c = 0; c < a.cells().size(); ++c)
    CHECK(cell_volume[c] == Approx(a.cells()[c].volume).epsilon(1e-8));
  // no tet crosses a plane, and each tet's vertices are on its cell's side of every plane
  int crossing = 0, wrong_side = 0;
  for (int t = 0; t < m.num_tets(); ++t)
    for (std::size_t k = 0; k < np; ++k) {
      if (!a.crosses_box(int(k))) continue;
      double lo = 0, hi = 0;
      for (int i = 0; i < 4; ++i) {
        const double s =
            a.wall_normal(int(k)).dot(m.V.row(m.T(t, i)).transpose()) - a.wall_offset(int(k));
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
      crossing += lo < -eps && hi > eps;
      const int sg = a.cells()[std::size_t(m.tet_cell(t))].signs[k];
      wrong_side += sg > 0 ? lo < -eps : hi > eps;
    }
  CHECK(crossing == 0);
  CHECK(wrong_side == 0);
  // faces: shared by two tets, or on the box; plane triangles between cells on both sides
  std::map<std::array<int, 3>, std::vector<int>> faces;
  for (int t = 0; t < m.num_tets(); ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> k;
      int j = 0;
      for (int q = 0; q < 4; ++q)
        if (q != f) k[std::size_t(j++)] = m.T(t, q);
      std::sort(k.begin(), k.end());
      faces[k].push_back(t);
    }
  int over = 0, open_inside = 0;
  for (const auto& kv : faces) {
    over += kv.second.size() > 2;
    if (kv.second.size() == 1) {
      bool on_wall = false;  // all three on one box wall
      for (int d = 0; d < 3; ++d)
        for (double w : {a.box_lo()(d), a.box_hi()(d)}) {
          bool all = true;
          for (int v : kv.first) all &= std::abs(m.V(v, d) - w) <= eps;
          on_wall |= all;
        }
      open_inside += !on_wall;
    }
  }
  CHECK(over == 0);
  CHECK(open_inside == 0);
  // planes: covered by their triangles (area of the arrangement faces on the plane), each
  // triangle on the plane and between two tets of cells on opposite sides
  std::vector<double> tri_area(np, 0), face_area(np, 0);
  for (const auto& f : a.faces())
    if (f.wall >= 0) face_area[std::size_t(f.wall)] += polygon_area(a, f);
  int bad_sides = 0, off_plane = 0, cw = 0;
  for (Eigen::Index i = 0; i < m.plane_triangles.rows(); ++i) {
    const int k = m.triangle_plane(i);
    const V3 x0 = m.V.row(m.plane_triangles(i, 0)).transpose();
    const V3 x1 = m.V.row(m.plane_triangles(i, 1)).transpose();
    const V3 x2 = m.V.row(m.plane_triangles(i, 2)).transpose();
    const V3 cr = (x1 - x0).cross(x2 - x0);
    tri_area[std::size_t(k)] += cr.norm() / 2;
    cw += cr.dot(a.wall_normal(k)) < 0;
    for (const V3* x : {&x0, &x1, &x2})
      off_plane += std::abs(a.wall_normal(k).dot(*x) - a.wall_offset(k)) > eps;
    std::array<int, 3> key{m.plane_triangles(i, 0), m.plane_triangles(i, 1),
                           m.plane_triangles(i, 2)};
    std::sort(key.begin(), key.end());
    const auto& ts = faces[key];
    if (ts.size() != 2) {
      ++bad_sides;
      continue;
    }
    const int c0 = m.tet_cell(ts[0]), c1 = m.tet_cell(ts[1]);
    bad_sides += a.cells()[std::size_t(c0)].signs[std::size_t(k)] ==
                 a.cells()[std::size_t(c1)].signs[std::size_t(k)];
  }
  CHECK(bad_sides == 0);
  CHECK(off_plane == 0);
  CHECK(cw == 0);
  for (std::size_t k = 0; k < np; ++k) CHECK(tri_area[k] == Approx(face_area[k]).epsilon(1e-9));
  // vertex planes: every listed plane passes through the vertex
  int bad_planes = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int k : m.vertex_planes[std::size_t(v)])
      bad_planes += std::abs(a.wall_normal(k).dot(m.V.row(v).transpose()) - a.wall_offset(k)) > eps;
  CHECK(bad_planes == 0);
}

/// A shipped input meshed by `mesher` (`mesh_and_check` at its defaults): the checked input,
/// its arrangement and the meshing. Empty (`in == nullptr`) with a visible WARN when the
/// shared data is absent (LOFT_SHARED_DIR).
struct ShippedMeshing {
  std::unique_ptr<loft::SectionInput<double>> in;
  loft::PlaneArrangement<double> arr;
  loft::SectionMeshing<double> r;
};

/// Reads `file` (a path, "" = absent, e.g. `multitopo_contour(name)`), builds the arrangement
/// and runs `mesh_and_check` with `mesher`; every plane's mesh topology equals its input's when
/// `r.ok()` (checked here, so callers assert only what is particular to them).
template <class Mesher>
ShippedMeshing shipped_meshing(const std::string& file, const std::string& name,
                               const Mesher& mesher) {
  ShippedMeshing s;
  if (file.empty()) {
    WARN("shared data absent (LOFT_SHARED_DIR): skipping " << name);
    return s;
  }
  s.in = std::make_unique<loft::SectionInput<double>>(
      loft::validate_sections_input(loft::read_contour<double>(file)));
  s.arr.compute(*s.in);
  s.r = loft::mesh_and_check(s.arr, *s.in, mesher);
  CHECK(s.r.ok());
  for (const auto& c : s.r.checks) {
    INFO(name << " plane " << c.plane << ": input " << c.input.to_string(2) << ", mesh "
              << c.mesh.to_string(2));
    CHECK(c.mesh == c.input);
  }
  return s;
}

}  // namespace sections_test

#endif  // LOFT_TESTS_SECTIONS_MESH_CHECKS_HPP
