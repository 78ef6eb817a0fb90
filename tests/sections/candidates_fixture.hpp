// Synthetic cross-section inputs with known per-cell answers for the part-2 tests (frontier,
// fields, loops, candidates): disks and annuli on planes z = const, built by code; and the steps
// of part 2 before the candidates, run on a network.
#ifndef LOFT_TESTS_SECTIONS_CANDIDATES_FIXTURE_HPP
#define LOFT_TESTS_SECTIONS_CANDIDATES_FIXTURE_HPP

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "loft/curves/curve_network.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/frontier.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "sections_fixture.hpp"

namespace candidates_test {

// A regular n-gon of radius r about (cx, cy) on the plane z = z0, counter-clockwise from +z.
inline std::vector<Eigen::Vector3d> circle_z(double cx, double cy, double r, double z0,
                                             int n = 12) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + 0.5) / n;
    pts.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a), z0);
  }
  return pts;
}

// A disk of label `inside` (outside 0) on the plane z = z0.
inline loft::CurvePlane<double> disk_z(double cx, double cy, double r, double z0, int inside = 1,
                                       int n = 12) {
  return sections_test::polygon_plane(Eigen::Vector3d::UnitZ(), z0, circle_z(cx, cy, r, z0, n),
                                      inside, 0);
}

// Appends a circle to the plane z = z0 with `inside` on its inner and `outside` on its outer
// side.
inline void add_circle_z(loft::CurvePlane<double>& p, double cx, double cy, double r, int inside,
                         int outside, int n = 12) {
  sections_test::append_polygon(
      p, sections_test::polygon_plane(Eigen::Vector3d::UnitZ(), p.offset,
                                      circle_z(cx, cy, r, p.offset, n), inside, outside));
}

// Two parallel planes z = 0.3 and z = 0.7 with a disk of label 1 each (centred, radius 0.25):
// the cell between them has a tube and a two-caps candidate.
inline loft::CurveNetwork<double> two_disks() {
  loft::CurveNetwork<double> net;
  net.planes.push_back(disk_z(0.5, 0.5, 0.25, 0.3));
  net.planes.push_back(disk_z(0.5, 0.5, 0.25, 0.7));
  return net;
}

// Two disks on z = 0.3, one disk under both on z = 0.7 (label 1): the middle cell's candidates
// join both lower disks to the upper one, or one of them, or none.
inline loft::CurveNetwork<double> two_and_one() {
  loft::CurveNetwork<double> net;
  auto lower = disk_z(0.3, 0.5, 0.15, 0.3);
  add_circle_z(lower, 0.7, 0.5, 0.15, 1, 0);
  net.planes.push_back(lower);
  net.planes.push_back(disk_z(0.5, 0.5, 0.3, 0.7));
  return net;
}

// Figure 2.2 of the dissertation: two parallel planes, each with a disk of label 2 (blue)
// holding a disk of label 1 (red) at its centre.
inline loft::CurveNetwork<double> nested_disks() {
  loft::CurveNetwork<double> net;
  for (double z : {0.3, 0.7}) {
    auto p = disk_z(0.5, 0.5, 0.3, z, 2);
    add_circle_z(p, 0.5, 0.5, 0.12, 1, 2);
    net.planes.push_back(p);
  }
  return net;
}

// A torus about the vertical axis through (0.5, 0.5) (major radius R, minor r, centre height
// 0.5) cut by the planes z = heights (|z - 0.5| < r): each section an annulus of label 1.
inline loft::CurveNetwork<double> torus_sections(const std::vector<double>& heights, double R = 0.3,
                                                 double r = 0.12, int n = 16) {
  loft::CurveNetwork<double> net;
  for (double z : heights) {
    const double h = std::sqrt(r * r - (z - 0.5) * (z - 0.5));
    auto p = disk_z(0.5, 0.5, R + h, z, 1, n);
    add_circle_z(p, 0.5, 0.5, R - h, 0, 1, n);
    net.planes.push_back(p);
  }
  return net;
}

// A network checked, its arrangement (`unit_box`: in [0, 1]^3 instead of the padded box) and its
// native meshing at `resolution` (mesh_and_check, 2 threads).
struct Meshed {
  loft::SectionInput<double> in;
  loft::PlaneArrangement<double> arr;
  loft::SectionMeshing<double> meshing;
};

inline Meshed meshed(const loft::CurveNetwork<double>& net, int resolution, bool unit_box = false) {
  Meshed c;
  c.in = loft::validate_sections_input(net);
  if (unit_box)
    c.arr.compute(c.in.network.planes, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  else
    c.arr.compute(c.in);
  loft::NativeMesherParams<double> p;
  p.resolution = resolution;
  c.meshing = loft::mesh_and_check(c.arr, c.in, loft::NativeMesher<double>(p), 2);
  return c;
}

// `meshed` and then the frontier network and the cell fields (`threads`) of the mesh; the
// meshing must pass its check unless `unit_box` (curves beyond the unit box differ from its
// section).
struct CellCase : Meshed {
  loft::FrontierNetwork net;
  std::vector<loft::CellField> fields;
};

inline CellCase cell_case(const loft::CurveNetwork<double>& net, int resolution, int threads = 0,
                          bool unit_box = false) {
  CellCase c;
  static_cast<Meshed&>(c) = meshed(net, resolution, unit_box);
  if (!unit_box) REQUIRE(c.meshing.ok());
  c.net = loft::frontier_network(c.arr, c.meshing.mesh);
  c.fields = loft::cell_fields(c.arr, c.meshing.mesh, c.net, {}, threads);
  return c;
}

}  // namespace candidates_test

#endif  // LOFT_TESTS_SECTIONS_CANDIDATES_FIXTURE_HPP
