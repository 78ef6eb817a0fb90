#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "grid_fixture.hpp"
#include "loft/core/simplex_mesh.hpp"
#include "loft/curves/flood_labels.hpp"
#include "loft/repair/deformation_energy.hpp"
#include "loft/repair/schur_reduction.hpp"
#include "loft/repair/signed_distances.hpp"

using Mesh2 = loft::SimplexMesh<double, 2, 2>;

TEST_CASE("flood labels and signed distances on a grid", "[repair][distance]") {
  const auto g = loft_test::make_grid(8, 2, 6);
  Mesh2 mesh(g.V, g.F);
  const auto reg = loft::flood_labels(mesh, g.E, g.L);
  CHECK(reg.vertex_labels(g.id(4, 4)) == 1);
  CHECK(reg.vertex_labels(g.id(0, 0)) == 0);
  CHECK(reg.vertex_labels(g.id(2, 3)) == 0);  // curve vertex: lowest label
  CHECK(reg.on_curve[std::size_t(g.id(2, 3))]);
  const double eps = 1e-3;
  const auto F = loft::signed_distances(mesh, g.E, g.L, reg, 3, eps);
  REQUIRE(F.rows() == g.V.rows());
  CHECK(F(g.id(4, 4), 1) == Approx(2.0));
  CHECK(F(g.id(4, 4), 0) == Approx(-2.0));
  CHECK(F(g.id(3, 4), 1) == Approx(1.0));
  CHECK(F(g.id(0, 0), 0) == Approx(std::sqrt(8.0)));
  CHECK(F(g.id(0, 0), 1) == Approx(-std::sqrt(8.0)));
  CHECK(F(g.id(8, 4), 0) == Approx(2.0));
  CHECK(F(g.id(2, 3), 0) == Approx(eps));
  CHECK(F(g.id(2, 3), 1) == Approx(-eps));
  for (Eigen::Index v = 0; v < F.rows(); ++v)
    CHECK(F(v, 2) == -std::numeric_limits<double>::infinity());
  // the argmax reproduces the region labels
  for (Eigen::Index v = 0; v < F.rows(); ++v) {
    Eigen::Index arg;
    F.row(v).maxCoeff(&arg);
    CHECK(arg == reg.vertex_labels(v));
  }
  // a region whose two sides disagree
  auto bad = g.L;
  bad.row(0) << 0, 1;
  CHECK_THROWS_AS(loft::flood_labels(mesh, g.E, bad), loft::InvalidInput);
  CHECK_THROWS_AS(loft::signed_distances(mesh, g.E, g.L, reg, 3, 0.0), loft::InvalidInput);
}

TEST_CASE("deformation energy equals direct quadrature", "[repair][energy]") {
  const auto g = loft_test::make_grid(5, 1, 3, 0.3, 7);
  Mesh2 mesh(g.V, g.F);
  Eigen::SparseMatrix<double> W, L;
  loft::plane_energy_matrices(mesh, W, L);
  const int m = 3;
  const double lambda = 0.37;
  const auto M = loft::deformation_energy_matrix(W, L, m, lambda);
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  Eigen::MatrixXd G(g.V.rows(), m);
  for (Eigen::Index i = 0; i < G.size(); ++i) G.data()[i] = nd(rng);
  Eigen::VectorXd flat(G.size());
  for (Eigen::Index v = 0; v < G.rows(); ++v)
    for (int i = 0; i < m; ++i) flat(v * m + i) = G(v, i);
  const double e_matrix = flat.dot(M * flat);
  // quadrature: edge-midpoint rule (exact for quadratics) and constant gradients per triangle
  double e_quad = 0;
  for (Eigen::Index t = 0; t < g.F.rows(); ++t) {
    const Eigen::Vector2d x0 = g.V.row(g.F(t, 0)), x1 = g.V.row(g.F(t, 1)), x2 = g.V.row(g.F(t, 2));
    Eigen::Matrix2d D;
    D.col(0) = x1 - x0;
    D.col(1) = x2 - x0;
    const double area = std::abs(D.determinant()) / 2;
    const Eigen::Matrix2d Dinv_t = D.inverse().transpose();
    for (int i = 0; i < m; ++i) {
      const double a = G(g.F(t, 0), i), b = G(g.F(t, 1), i), c = G(g.F(t, 2), i);
      const double mid = ((a + b) / 2) * ((a + b) / 2) + ((b + c) / 2) * ((b + c) / 2) +
                         ((a + c) / 2) * ((a + c) / 2);
      e_quad += 6 * lambda * area / 3 * mid;
      for (int j = i + 1; j < m; ++j) {
        const Eigen::Vector2d dv((G(g.F(t, 1), i) - G(g.F(t, 1), j)) - (a - G(g.F(t, 0), j)),
                                 (G(g.F(t, 2), i) - G(g.F(t, 2), j)) - (a - G(g.F(t, 0), j)));
        const Eigen::Vector2d grad = Dinv_t * dv;
        e_quad += area * grad.squaredNorm();
      }
    }
  }
  CHECK(e_matrix == Approx(e_quad).epsilon(1e-10));
  // M is symmetric, its null space is trivial for lambda > 0
  CHECK((Eigen::MatrixXd(M) - Eigen::MatrixXd(M).transpose()).norm() < 1e-12);
  // a constant shift of all labels only costs the lambda term
  Eigen::VectorXd one = Eigen::VectorXd::Ones(flat.size());
  CHECK(one.dot(M * one) ==
        Approx(lambda * m *
               Eigen::VectorXd::Ones(W.rows()).dot(W * Eigen::VectorXd::Ones(W.rows()))));
}

TEST_CASE("Schur reduction matches the dense complement", "[repair][schur]") {
  const auto g = loft_test::make_grid(4, 1, 3, 0.2, 11);
  Mesh2 mesh(g.V, g.F);
  Eigen::SparseMatrix<double> W, L;
  loft::plane_energy_matrices(mesh, W, L);
  const int m = 3;
  const double lambda = 0.05;
  const auto M = Eigen::MatrixXd(loft::deformation_energy_matrix(W, L, m, lambda));
  const std::vector<int> kept{3, 7, 12, 0, 20};
  loft::SchurReduction<double> red;
  red.compute(W, L, m, lambda, kept);
  REQUIRE(red.info() == loft::Info::Success);
  const Eigen::MatrixXd N = red.reduced();
  // dense reference
  std::vector<int> isk(std::size_t(W.rows()), -1);
  for (std::size_t k = 0; k < kept.size(); ++k) isk[std::size_t(kept[k])] = int(k);
  std::vector<int> ki, ui;
  for (int k : kept)
    for (int i = 0; i < m; ++i) ki.push_back(k * m + i);
  for (int v = 0; v < W.rows(); ++v)
    if (isk[std::size_t(v)] < 0)
      for (int i = 0; i < m; ++i) ui.push_back(v * m + i);
  auto sub = [&](const std::vector<int>& r, const std::vector<int>& c) {
    Eigen::MatrixXd S(r.size(), c.size());
    for (std::size_t a = 0; a < r.size(); ++a)
      for (std::size_t b = 0; b < c.size(); ++b)
        S(Eigen::Index(a), Eigen::Index(b)) = M(r[a], c[b]);
    return S;
  };
  const Eigen::MatrixXd A = sub(ui, ui), B = sub(ui, ki), C = sub(ki, ki);
  const Eigen::MatrixXd Nref = C - B.transpose() * A.ldlt().solve(B);
  CHECK((N - Nref).norm() <= 1e-9 * Nref.norm());
  // extension: the energy at the extension equals gK^T N gK and its gradient on U vanishes
  Eigen::MatrixXd gK = Eigen::MatrixXd::Random(Eigen::Index(kept.size()), m);
  const Eigen::MatrixXd full = red.extend(gK);
  Eigen::VectorXd flat(full.size()), flatK(gK.size());
  for (Eigen::Index v = 0; v < full.rows(); ++v)
    for (int i = 0; i < m; ++i) flat(v * m + i) = full(v, i);
  for (Eigen::Index k = 0; k < gK.rows(); ++k)
    for (int i = 0; i < m; ++i) flatK(k * m + i) = gK(k, i);
  CHECK(flat.dot(M * flat) == Approx(flatK.dot(N * flatK)).epsilon(1e-10));
  const Eigen::VectorXd grad = M * flat;
  for (int u : ui) CHECK(std::abs(grad(u)) < 1e-9);
  CHECK_THROWS_AS(red.compute(W, L, m, 0.0, kept), loft::InvalidInput);
  CHECK_THROWS_AS(red.compute(W, L, m, lambda, {1, 1}), loft::InvalidInput);
}
