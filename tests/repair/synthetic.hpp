// Synthetic curve networks: planes cut through nested spheres (labels 0 outside, 1 shell,
// 2 core), each plane's circles perturbed independently.
#ifndef LOFT_TESTS_REPAIR_SYNTHETIC_HPP
#define LOFT_TESTS_REPAIR_SYNTHETIC_HPP

#include <cmath>
#include <random>
#include <vector>

#include "loft/repair/curve_network.hpp"

namespace loft_test {

struct SyntheticPlane {
  Eigen::Vector3d normal;
  double offset;
};

inline void add_loop(loft::CurvePlane<double>& p, const Eigen::Vector3d& c, double r, int nseg,
                     int inside, int outside, std::vector<Eigen::Vector3d>& verts,
                     std::vector<Eigen::Vector4i>& edges) {
  const Eigen::Vector3d ax =
      std::abs(p.normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = p.normal.cross(ax).normalized(), v = p.normal.cross(u);
  const int base = int(verts.size());
  for (int k = 0; k < nseg; ++k) {
    const double t = 2 * M_PI * k / nseg;
    verts.push_back(c + r * (std::cos(t) * u + std::sin(t) * v));
    edges.push_back(Eigen::Vector4i(base + k, base + (k + 1) % nseg, inside, outside));
  }
}

// Spheres: shell radius 1 at the origin, core radius 0.5 at (0.1, 0, 0). `noise` perturbs each
// plane's circle radii (relative) and centres (absolute) independently.
inline loft::CurveNetwork<double> nested_spheres(const std::vector<SyntheticPlane>& planes,
                                                 double noise, unsigned seed, int nseg = 32) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d c1(0, 0, 0), c2(0.1, 0, 0);
  const double r1 = 1, r2 = 0.5;
  loft::CurveNetwork<double> net;
  for (const auto& sp : planes) {
    loft::CurvePlane<double> p;
    p.normal = sp.normal.normalized();
    p.offset = sp.offset;
    std::vector<Eigen::Vector3d> verts;
    std::vector<Eigen::Vector4i> edges;
    const Eigen::Vector3d ax =
        std::abs(p.normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = p.normal.cross(ax).normalized(), e2 = p.normal.cross(e1);
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d c = s == 0 ? c1 : c2;
      const double R = s == 0 ? r1 : r2;
      const double dist = p.normal.dot(c) - p.offset;
      if (std::abs(dist) >= 0.9 * R) continue;
      const double r = std::sqrt(R * R - dist * dist) * (1 + noise * u(rng));
      const Eigen::Vector3d cc = c - dist * p.normal + noise * (u(rng) * e1 + u(rng) * e2);
      add_loop(p, cc, r, nseg, s == 0 ? 1 : 2, s == 0 ? 0 : 1, verts, edges);
    }
    p.vertices.resize(Eigen::Index(verts.size()), 3);
    for (std::size_t i = 0; i < verts.size(); ++i)
      p.vertices.row(Eigen::Index(i)) = verts[i].transpose();
    p.edges.resize(Eigen::Index(edges.size()), 2);
    p.labels.resize(Eigen::Index(edges.size()), 2);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      p.edges.row(Eigen::Index(e)) << edges[e](0), edges[e](1);
      p.labels.row(Eigen::Index(e)) << edges[e](2), edges[e](3);
    }
    net.planes.push_back(p);
  }
  return net;
}

}  // namespace loft_test

#endif
