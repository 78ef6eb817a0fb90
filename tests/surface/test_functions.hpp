// Analytic implicit functions for the surface tests (f < 0 inside).
#ifndef LOFT_TESTS_SURFACE_TEST_FUNCTIONS_HPP
#define LOFT_TESTS_SURFACE_TEST_FUNCTIONS_HPP

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "loft/surface/pointwise_function.hpp"

inline double sphere_sdf(const Eigen::Vector3d& x, const Eigen::Vector3d& c, double r) {
  return (x - c).norm() - r;
}
inline double torus_sdf(const Eigen::Vector3d& x, const Eigen::Vector3d& c, double R, double r) {
  const Eigen::Vector3d y = x - c;
  const double q = std::hypot(y.x(), y.y()) - R;
  return std::hypot(q, y.z()) - r;
}

/// Points on a torus (seeds).
inline Eigen::MatrixXd torus_points(int n, const Eigen::Vector3d& c, double R, double r) {
  Eigen::MatrixXd P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double u = 2 * M_PI * i / n, v = 2 * M_PI * ((i * 7) % n) / n;
    P.row(i) = (c + Eigen::Vector3d((R + r * std::cos(v)) * std::cos(u),
                                    (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)))
                   .transpose();
  }
  return P;
}

/// Points on a sphere (Fibonacci).
inline Eigen::MatrixXd sphere_points(int n, const Eigen::Vector3d& c, double r) {
  Eigen::MatrixXd P(n, 3);
  const double ga = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, s = std::sqrt(1 - z * z);
    P.row(i) = (c + r * Eigen::Vector3d(s * std::cos(ga * i), s * std::sin(ga * i), z)).transpose();
  }
  return P;
}

#endif
