#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/interface/taubin_fair.hpp"

namespace {
// Distance of interface vertex q from its recorded primal simplex (0 when on it), by plain
// arithmetic: closest point on the segment, or barycentric coordinates by Cramer's rule.
template <class V, class I>
double distance_to_primal(const V& P, const I& iface, int q) {
  const auto& p = iface.primal[q];
  const int dim = static_cast<int>(P.cols());
  double x[3] = {0, 0, 0}, v[4][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int d = 0; d < dim; ++d) x[d] = iface.vertices(q, d);
  for (int k = 0; k <= p.dimension; ++k)
    for (int d = 0; d < dim; ++d) v[k][d] = P(p.vertices[k], d);
  double e[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, r[3];
  for (int d = 0; d < 3; ++d) {
    r[d] = x[d] - v[0][d];
    for (int k = 0; k < 3; ++k) e[k][d] = v[k + 1][d] - v[0][d];
  }
  auto dot = [](const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  double lam[3] = {0, 0, 0};
  const int m = p.dimension;
  if (m == 1) {
    lam[0] = dot(e[0], r) / dot(e[0], e[0]);
  } else if (m == 2) {
    const double a = dot(e[0], e[0]), b = dot(e[0], e[1]), c = dot(e[1], e[1]);
    const double r0 = dot(e[0], r), r1 = dot(e[1], r), det = a * c - b * b;
    lam[0] = (c * r0 - b * r1) / det;
    lam[1] = (a * r1 - b * r0) / det;
  } else {
    auto det3 = [](const double* a, const double* b, const double* c) {
      return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
             a[2] * (b[0] * c[1] - b[1] * c[0]);
    };
    const double D = det3(e[0], e[1], e[2]);
    lam[0] = det3(r, e[1], e[2]) / D;
    lam[1] = det3(e[0], r, e[2]) / D;
    lam[2] = det3(e[0], e[1], r) / D;
  }
  double bad = std::max(0.0, lam[0] + lam[1] + lam[2] - 1.0);
  double res2 = 0;
  for (int d = 0; d < 3; ++d) {
    double y = v[0][d];
    for (int k = 0; k < m; ++k) y += lam[k] * e[k][d];
    res2 += (y - x[d]) * (y - x[d]);
  }
  for (int k = 0; k < m; ++k) bad = std::max(bad, -lam[k]);
  return std::max(bad, std::sqrt(res2));
}
}  // namespace

TEST_CASE("taubin_fair keeps points on their primal simplices and does not shrink", "[interface]") {
  auto g = loft::grid_triangulation<double>(30, 30, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
  // A square-ish (L-infinity-like) blob: fairing should round it and keep its area.
  Eigen::MatrixXd F(g.V.rows(), 3);
  for (int v = 0; v < g.V.rows(); ++v) {
    const double x = g.V(v, 0), y = g.V(v, 1);
    F(v, 0) = 0.5 - std::max(std::abs(x), std::abs(y));
    F(v, 1) = x > 0.05 ? 0.2 : -1;
    F(v, 2) = 0;
  }
  auto I = loft::pl_interface(mesh, F, Eigen::Vector3d(0, 0, 0.1));
  REQUIRE(I.cells.rows() > 10);
  auto J = I;
  loft::FairingParams opts;
  opts.iterations = 20;
  loft::taubin_fair(mesh, J, opts);
  CHECK(J.cells == I.cells);
  double moved = 0;
  for (int q = 0; q < J.vertices.rows(); ++q) {
    CHECK(distance_to_primal(g.V, J, q) < 1e-9);
    moved = std::max(moved, (J.vertices.row(q) - I.vertices.row(q)).norm());
  }
  CHECK(moved > 1e-3);  // it did something
  // Segment length decreases (smoother) while the region of label 2 keeps its area within 10%.
  auto length = [](const auto& X) {
    double s = 0;
    for (int c = 0; c < X.cells.rows(); ++c)
      s += (X.vertices.row(X.cells(c, 0)) - X.vertices.row(X.cells(c, 1))).norm();
    return s;
  };
  CHECK(length(J) < length(I));
  auto area_of_label = [](const auto& X, int lab) {
    double a2 = 0;
    for (int c = 0; c < X.cells.rows(); ++c) {
      if (X.cell_labels(c, 0) != lab && X.cell_labels(c, 1) != lab) continue;
      Eigen::Vector2d p = X.vertices.row(X.cells(c, 0)), q = X.vertices.row(X.cells(c, 1));
      if (X.cell_labels(c, 1) == lab) std::swap(p, q);
      a2 += p.x() * q.y() - p.y() * q.x();
    }
    return 0.5 * a2;
  };
  const double a0 = area_of_label(I, 0), a1 = area_of_label(J, 0);
  CHECK(a0 > 0.5);
  CHECK(std::abs(a1 - a0) < 0.1 * a0);

  SECTION("fix_boundary keeps curve ends, and bad options throw") {
    auto K2 = I;
    loft::FairingParams o;
    o.fix_boundary = true;
    loft::taubin_fair(mesh, K2, o);
    std::vector<int> val(I.vertices.rows(), 0);
    for (int c = 0; c < I.cells.rows(); ++c) ++val[I.cells(c, 0)], ++val[I.cells(c, 1)];
    for (int q = 0; q < I.vertices.rows(); ++q)
      if (val[q] == 1) CHECK((K2.vertices.row(q) - I.vertices.row(q)).norm() == 0.0);
    o.mu = -0.1;
    CHECK_THROWS_AS(loft::taubin_fair(mesh, K2, o), loft::InvalidInput);
    // where() names the offending field.
    auto where_of = [](const loft::FairingParams& p) {
      try {
        p.check();
      } catch (const loft::InvalidInput& e) {
        return e.where();
      }
      return std::string("no error");
    };
    loft::FairingParams bad_mu, bad_lambda, bad_iterations;
    bad_mu.mu = -0.1;
    bad_lambda.lambda = 0;
    bad_iterations.iterations = -1;
    CHECK(where_of(bad_mu) == "loft::FairingParams::mu");
    CHECK(where_of(bad_lambda) == "loft::FairingParams::lambda");
    CHECK(where_of(bad_iterations) == "loft::FairingParams::iterations");
    CHECK(where_of(loft::FairingParams{}) == "no error");
  }
}

TEST_CASE("taubin_fair on a tetrahedral interface keeps points on edges, faces and cells",
          "[interface]") {
  auto g = loft::grid_tetrahedralization<double>(5, 5, 5, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  Eigen::Matrix<double, Eigen::Dynamic, 3> F(g.V.rows(), 3);
  for (int v = 0; v < g.V.rows(); ++v) {
    const Eigen::Vector3d p = g.V.row(v);
    F(v, 0) = 0.7 - p.norm();
    F(v, 1) = 0.3 * p.x();
    F(v, 2) = -0.3 * p.x() + 0.01;
  }
  auto I = loft::pl_interface(mesh, F, Eigen::Vector3d::Zero());
  int dims[4] = {0, 0, 0, 0};
  for (auto& p : I.primal) ++dims[p.dimension];
  CHECK(dims[1] > 0);
  CHECK(dims[2] > 0);
  CHECK(dims[3] > 0);
  loft::taubin_fair(mesh, I);
  for (int q = 0; q < I.vertices.rows(); ++q) CHECK(distance_to_primal(g.V, I, q) < 1e-9);
}
