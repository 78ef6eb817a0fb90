// Shared helpers of the VIPSS tests: point samplers and the .xyz reader (tests only).
#ifndef LOFT_TESTS_VIPSS_TEST_UTIL_HPP
#define LOFT_TESTS_VIPSS_TEST_UTIL_HPP

#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/io/xyz.hpp"

namespace vipss_test {

/// The points of a `.xyz` file (loft::read_xyz; normal columns, if any, are dropped).
inline Eigen::MatrixXd read_xyz(const std::string& path) {
  return loft::read_xyz(path).points;
}

/// Fibonacci points on the unit sphere.
inline Eigen::MatrixXd sphere_points(int n, double radius = 1.0) {
  Eigen::MatrixXd P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), ph = i * 2.399963229728653;
    P.row(i) << radius * r * std::cos(ph), radius * r * std::sin(ph), radius * z;
  }
  return P;
}

/// Points on the circle of radius `radius`, with a deterministic angular jitter.
inline Eigen::MatrixXd circle_points(int n, double radius = 1.0) {
  Eigen::MatrixXd P(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * (i + 0.3 * std::sin(3.0 * i)) / n;
    P.row(i) << radius * std::cos(t), radius * std::sin(t);
  }
  return P;
}

/// Torus around the z axis with radii R, r: points and outward unit normals.
inline void torus_points(int nu, int nv, double R, double r, Eigen::MatrixXd& P,
                         Eigen::MatrixXd& N) {
  P.resize(nu * nv, 3);
  N.resize(nu * nv, 3);
  int k = 0;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j, ++k) {
      const double u = 2 * M_PI * (i + 0.5 * (j % 2)) / nu, v = 2 * M_PI * j / nv;
      N.row(k) << std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v);
      P.row(k) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
          r * std::sin(v);
    }
}

/// Random points in [-1, 1]^d.
inline Eigen::MatrixXd random_points(int n, int d, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd P(n, d);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) P(i, k) = u(rng);
  return P;
}

}  // namespace vipss_test

#endif
