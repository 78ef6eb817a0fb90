// Labelled shapes of known topology on Kuhn-tetrahedralised boxes, shared by the topology tests.
#ifndef LOFT_TESTS_TOPOLOGY_SHAPES_HPP
#define LOFT_TESTS_TOPOLOGY_SHAPES_HPP

#include <cmath>
#include <functional>

#include "loft/interface/grid_mesh.hpp"

namespace shapes {
inline loft::GridMesh<double, 3> cube(int n) {
  return loft::grid_tetrahedralization<double>(n, n, n, Eigen::Vector3d(-1, -1, -1),
                                               Eigen::Vector3d(1, 1, 1));
}
inline Eigen::VectorXi label_by(const Eigen::Matrix<double, Eigen::Dynamic, 3>& V,
                                const std::function<bool(const Eigen::Vector3d&)>& inside) {
  Eigen::VectorXi L(V.rows());
  for (int v = 0; v < V.rows(); ++v) L(v) = inside(V.row(v).transpose()) ? 1 : 0;
  return L;
}
inline bool ball(const Eigen::Vector3d& p) {
  return p.norm() < 0.6;
}
inline bool torus(const Eigen::Vector3d& p) {
  const double q = std::hypot(p.x(), p.y()) - 0.5;
  return q * q + p.z() * p.z() < 0.27 * 0.27;
}
inline bool genus2(const Eigen::Vector3d& p) {
  const bool slab = std::abs(p.x()) < 0.85 && std::abs(p.y()) < 0.5 && std::abs(p.z()) < 0.3;
  const bool hole1 = std::hypot(p.x() - 0.42, p.y()) < 0.22;
  const bool hole2 = std::hypot(p.x() + 0.42, p.y()) < 0.22;
  return slab && !hole1 && !hole2;
}
inline bool cavity(const Eigen::Vector3d& p) {
  return p.norm() < 0.8 && p.norm() > 0.35;
}
inline bool two_balls(const Eigen::Vector3d& p) {
  return (p - Eigen::Vector3d(0.45, 0, 0)).norm() < 0.32 ||
         (p + Eigen::Vector3d(0.45, 0, 0)).norm() < 0.32;
}
}  // namespace shapes

#endif
