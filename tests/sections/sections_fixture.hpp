// Small curve networks for the sections tests, and the shipped Multitopo inputs.
#ifndef LOFT_TESTS_SECTIONS_FIXTURE_HPP
#define LOFT_TESTS_SECTIONS_FIXTURE_HPP

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/curves/curve_network.hpp"

namespace sections_test {

// A plane {normal . x = offset} with one closed polygon (given counter-clockwise around `inside`
// seen from +normal), `inside` on its left and `outside` on its right.
inline loft::CurvePlane<double> polygon_plane(const Eigen::Vector3d& normal, double offset,
                                              const std::vector<Eigen::Vector3d>& pts,
                                              int inside = 1, int outside = 0) {
  loft::CurvePlane<double> p;
  p.normal = normal;
  p.offset = offset;
  const int n = int(pts.size());
  p.vertices.resize(n, 3);
  p.edges.resize(n, 2);
  p.labels.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    p.vertices.row(i) = pts[std::size_t(i)].transpose();
    p.edges.row(i) << i, (i + 1) % n;
    p.labels.row(i) << inside, outside;
  }
  return p;
}

// Appends the polygon of `q` (its vertices, edges and labels) to `p` (same plane).
inline void append_polygon(loft::CurvePlane<double>& p, const loft::CurvePlane<double>& q) {
  const Eigen::Index nv = p.vertices.rows(), ne = p.edges.rows();
  p.vertices.conservativeResize(nv + q.vertices.rows(), 3);
  p.vertices.bottomRows(q.vertices.rows()) = q.vertices;
  p.edges.conservativeResize(ne + q.edges.rows(), 2);
  p.edges.bottomRows(q.edges.rows()) = q.edges.array() + int(nv);
  p.labels.conservativeResize(ne + q.labels.rows(), 2);
  p.labels.bottomRows(q.labels.rows()) = q.labels;
}

// The square [x0, x1] x [y0, y1] on the plane z = z0 (counter-clockwise seen from +z).
inline loft::CurvePlane<double> square_z(double x0, double x1, double y0, double y1, double z0,
                                         int inside = 1) {
  return polygon_plane(Eigen::Vector3d::UnitZ(), z0,
                       {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}}, inside);
}

// The square [y0, y1] x [z0, z1] on the plane x = x0 (counter-clockwise seen from +x).
inline loft::CurvePlane<double> square_x(double x0, double y0, double y1, double z0, double z1,
                                         int inside = 1) {
  return polygon_plane(Eigen::Vector3d::UnitX(), x0,
                       {{x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}}, inside);
}

// The square [z0, z1] x [x0, x1] on the plane y = y0 (counter-clockwise seen from +y).
inline loft::CurvePlane<double> square_y(double y0, double z0, double z1, double x0, double x1,
                                         int inside = 1) {
  return polygon_plane(Eigen::Vector3d::UnitY(), y0,
                       {{x0, y0, z0}, {x0, y0, z1}, {x1, y0, z1}, {x1, y0, z0}}, inside);
}

// The formats note's example: the unit square on z = 0 and the square y in [y0, y0 + 1],
// z in [-0.5, 0.5] on x = 0.5; they meet on the line x = 0.5, z = 0.
inline loft::CurveNetwork<double> two_squares(double y0 = 0) {
  loft::CurveNetwork<double> net;
  net.planes.push_back(square_z(0, 1, 0, 1, 0));
  net.planes.push_back(square_x(0.5, y0, y0 + 1, -0.5, 0.5));
  return net;
}

// The plane z = 0 with the rectangle [0, 2] x [0, 1] split at x = 1 into labels 1 | 2 (two
// junctions where the split meets the rectangle) and a label-1 square [3, 4] x [0, 1] far away
// (a closed loop).
inline loft::CurvePlane<double> split_rectangle_and_square() {
  loft::CurvePlane<double> p;
  p.normal = Eigen::Vector3d::UnitZ();
  p.vertices.resize(6, 3);
  p.vertices << 0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 0, 1, 0;
  p.edges.resize(7, 2);
  p.edges << 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0, 1, 4;
  p.labels.resize(7, 2);
  p.labels << 1, 0, 2, 0, 2, 0, 2, 0, 1, 0, 1, 0, 1, 2;
  append_polygon(p, square_z(3, 4, 0, 1, 0, 1));
  return p;
}

// A plane {n . x = offset} without curves, normalised.
inline loft::CurvePlane<double> bare_plane(const Eigen::Vector3d& n, double offset) {
  loft::CurvePlane<double> p;
  const double len = n.norm();
  p.normal = n / len;
  p.offset = offset / len;
  return p;
}

// A shipped Multitopo input ("mug", "liver", "ringc"), or "" when ../shared is absent.
inline std::string multitopo_contour(const std::string& name) {
  const std::string file =
      std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/Multitopo/data/" + name + ".contour";
  std::ifstream probe(file);
  return probe ? file : std::string();
}

// A shipped EG2018 input ("Bermano", "newliver"), or "".
inline std::string eg2018_contour(const std::string& name) {
  const std::string file = std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/EG2018/data/" + name +
                           "/" + name + ".contour";
  std::ifstream probe(file);
  return probe ? file : std::string();
}

// Multitopo's candidate counts per cell for liver (its first number is the cell count), or empty
// when the file is absent (Viewer/TestData/liver/suf/Cell2NTopo_vec.txt).
inline std::vector<int> published_liver_counts() {
  std::ifstream f(std::string(LOFT_SHARED_DIR) +
                  "/data/anchor-xsec/Viewer/TestData/liver/suf/Cell2NTopo_vec.txt");
  std::vector<int> v;
  int n = 0, x = 0;
  if (!(f >> n)) return v;
  while (f >> x) v.push_back(x);
  if (int(v.size()) != n) v.clear();
  return v;
}

}  // namespace sections_test

#endif  // LOFT_TESTS_SECTIONS_FIXTURE_HPP
