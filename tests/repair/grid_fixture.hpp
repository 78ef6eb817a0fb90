// Fixtures shared by the repair tests: a small triangulated grid with a labelled square curve,
// and the synthetic nested-sphere networks (loft::synthetic_sphere_network) cut by three planes.
#ifndef LOFT_TESTS_REPAIR_GRID_FIXTURE_HPP
#define LOFT_TESTS_REPAIR_GRID_FIXTURE_HPP

#include <Eigen/Core>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "loft/repair/curve_network_repair.hpp"
#include "loft/repair/synthetic_network.hpp"

namespace loft_test {
// (n+1)^2 vertices on [0,n]^2, jittered interior when jitter > 0; two CCW triangles per cell
struct Grid {
  Eigen::Matrix<double, Eigen::Dynamic, 2> V;
  Eigen::Matrix<int, Eigen::Dynamic, 3> F;
  Eigen::Matrix<int, Eigen::Dynamic, 2> E;  // curve edges: square [lo,hi]^2, CCW, label 1 inside
  Eigen::Matrix<int, Eigen::Dynamic, 2> L;
  int n = 0;
  int id(int i, int j) const { return j * (n + 1) + i; }
};

inline Grid make_grid(int n, int lo, int hi, double jitter = 0, unsigned seed = 1) {
  Grid g;
  g.n = n;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  g.V.resize((n + 1) * (n + 1), 2);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool interior = i > 0 && j > 0 && i < n && j < n &&
                            !(i >= lo && i <= hi && (j == lo || j == hi)) &&
                            !(j >= lo && j <= hi && (i == lo || i == hi));
      g.V(g.id(i, j), 0) = i + (interior ? u(rng) : 0.0);
      g.V(g.id(i, j), 1) = j + (interior ? u(rng) : 0.0);
    }
  g.F.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      g.F.row(f++) << g.id(i, j), g.id(i + 1, j), g.id(i + 1, j + 1);
      g.F.row(f++) << g.id(i, j), g.id(i + 1, j + 1), g.id(i, j + 1);
    }
  const int k = hi - lo;
  g.E.resize(4 * k, 2);
  g.L.resize(4 * k, 2);
  int e = 0;
  for (int s = 0; s < k; ++s) g.E.row(e++) << g.id(lo + s, lo), g.id(lo + s + 1, lo);
  for (int s = 0; s < k; ++s) g.E.row(e++) << g.id(hi, lo + s), g.id(hi, lo + s + 1);
  for (int s = 0; s < k; ++s) g.E.row(e++) << g.id(hi - s, hi), g.id(hi - s - 1, hi);
  for (int s = 0; s < k; ++s) g.E.row(e++) << g.id(lo, hi - s), g.id(lo, hi - s - 1);
  for (int r = 0; r < 4 * k; ++r) g.L.row(r) << 1, 0;
  return g;
}

// Nested spheres: a shell (label 1, radius 1, at the origin) around an off-centre core (label 2,
// radius 0.5, at (0.1, 0, 0)); label 0 outside.
inline std::vector<loft::SyntheticSphere> nested_shape() {
  return {{Eigen::Vector3d(0, 0, 0), 1.0, 1, 0}, {Eigen::Vector3d(0.1, 0, 0), 0.5, 2, 1}};
}

// Three non-parallel planes through the nested spheres.
inline std::vector<loft::SyntheticPlane> three_planes() {
  return {{Eigen::Vector3d(0, 0, 1), 0.1},
          {Eigen::Vector3d(1, 0, 0.1), -0.05},
          {Eigen::Vector3d(0, 1, 1), 0.05}};
}

// The nested spheres cut by the three planes, perturbed by `noise`, normalised.
inline loft::CurveNetwork<double> nested_network(double noise, unsigned seed, int segments = 32) {
  auto net = loft::synthetic_sphere_network(nested_shape(), three_planes(), noise, seed, segments);
  loft::normalize_curve_network(net, "synthetic");
  return net;
}

// Repair parameters for the small synthetic networks (coarse lines and triangles, one thread).
inline loft::RepairParams<double> small_params() {
  loft::RepairParams<double> p;
  p.step = 0.15;
  p.max_area = 0.02;
  p.lambda = 0.005;
  p.threads = 1;
  return p;
}
// The shipped EG2018 input `name` ("Bermano" or "newliver") in ../shared, or "" if it is absent
// (the caller then WARNs and skips: the data are not part of loft).
inline std::string shipped_contour(const std::string& name) {
  const std::string file = std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/EG2018/data/" + name +
                           "/" + name + ".contour";
  std::ifstream probe(file);
  return probe ? file : std::string();
}

// The parameters of the formats note for a shipped input (Bermano: step 0.5, area 1, and a
// triangulator without quality bound; newliver: step 0.03, area 0.001); lambda 0.005, eta 0.1,
// 30 flips for both.
inline loft::RepairParams<double> published_params(const std::string& name) {
  loft::RepairParams<double> p;
  p.step = name == "Bermano" ? 0.5 : 0.03;
  p.max_area = name == "Bermano" ? 1 : 0.001;
  p.lambda = 0.005;
  p.eta = 0.1;
  p.max_iterations = 30;
  return p;
}
}  // namespace loft_test

#endif
