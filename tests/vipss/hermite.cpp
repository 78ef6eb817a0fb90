// Tests of the Hermite system, H and s (include/loft/vipss/{hermite_system,energy_matrix,
// hermite_interpolant,sphere_lbfgs}.hpp) against the literal formulas of eqs. 4.4-4.15.
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Dense>

#include "loft/vipss.hpp"
#include "test_util.hpp"

namespace {
struct Literal {
  Eigen::MatrixXd J00, J01, J11, J;
};
// J blocks of eq. 4.8 from an explicit inverse of A.
Literal literal_j(const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd A = loft::hermite_system_matrix(X);
  const Eigen::MatrixXd Ainv = A.fullPivLu().inverse();
  const Eigen::Index n = X.rows(), d = X.cols();
  Literal L;
  L.J = Ainv.topLeftCorner((d + 1) * n, (d + 1) * n);
  L.J00 = L.J.topLeftCorner(n, n);
  L.J01 = L.J.topRightCorner(n, d * n);
  L.J11 = L.J.bottomRightCorner(d * n, d * n);
  return L;
}
Eigen::MatrixXd literal_h(const Literal& L, double lambda) {  // eq. 4.10
  const Eigen::Index n = L.J00.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  return L.J11 - lambda * L.J01.transpose() * (I + lambda * L.J00).inverse() * L.J01;
}
loft::HermiteInterpolant<loft::Dynamic> interpolant_from(const Eigen::MatrixXd& X,
                                                         const Eigen::VectorXd& s,
                                                         const Eigen::VectorXd& g) {
  const Eigen::Index n = X.rows(), d = X.cols();
  const Eigen::MatrixXd A = loft::hermite_system_matrix(X);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(A.rows());
  rhs.head(n) = s;
  rhs.segment(n, d * n) = g;
  const Eigen::VectorXd coef = A.fullPivLu().solve(rhs);
  Eigen::MatrixXd B(n, d);
  for (Eigen::Index i = 0; i < n; ++i) B.row(i) = coef.segment(n + i * d, d).transpose();
  return loft::HermiteInterpolant<loft::Dynamic>(X, coef.head(n), B, coef.segment((d + 1) * n, d),
                                                 coef((d + 1) * n + d), Eigen::VectorXd::Zero(d),
                                                 1.0);
}
}  // namespace

TEST_CASE("hermite: the interpolant of eq. 4.4 interpolates values and gradients", "[vipss]") {
  const Eigen::MatrixXd X = vipss_test::random_points(15, 3, 11);
  const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(15, -0.3, 0.4);
  const Eigen::VectorXd g = Eigen::VectorXd::LinSpaced(45, -1, 1).array().sin();
  const auto f = interpolant_from(X, s, g);
  for (int i = 0; i < 15; ++i) {
    CHECK(f.value(X.row(i).transpose()) == Approx(s(i)).margin(1e-9));
    CHECK((f.gradient(X.row(i).transpose()) - g.segment(3 * i, 3)).norm() < 1e-8);
  }
  // Gradient against central differences away from the centers; batch path against point path.
  const Eigen::MatrixXd Q = vipss_test::random_points(25, 3, 12) * 1.3;
  Eigen::VectorXd vals(25);
  Eigen::MatrixXd grads(25, 3);
  f.evaluate(Q, vals, grads, 2);
  Eigen::VectorXd vals2(25);
  f.evaluate(Q, vals2);
  for (int q = 0; q < 25; ++q) {
    const Eigen::VectorXd x = Q.row(q).transpose();
    CHECK(vals(q) == Approx(f.value(x)).margin(1e-10));
    CHECK(vals2(q) == Approx(f.value(x)).margin(1e-10));
    CHECK((grads.row(q).transpose() - f.gradient(x)).norm() < 1e-9);
    Eigen::VectorXd fd(3);
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(3);
      e(k) = 1e-6;
      fd(k) = (f.value(x + e) - f.value(x - e)) / 2e-6;
    }
    CHECK((fd - f.gradient(x)).norm() < 1e-5 * (1 + fd.norm()));
  }
  Eigen::VectorXd wrong(3);
  CHECK_THROWS_AS(f.evaluate(Q, wrong), loft::InvalidInput);
  CHECK_THROWS_AS(f.value(Eigen::VectorXd::Zero(2)), loft::InvalidInput);
}

TEST_CASE("hermite: Dim = 1 is piecewise cubic Hermite interpolation", "[vipss]") {
  Eigen::MatrixXd X(5, 1);
  X << -1.0, -0.4, 0.1, 0.5, 1.2;
  Eigen::VectorXd s(5), g(5);
  s << 0.2, -0.5, 0.3, 0.0, 1.0;
  g << 1.0, -2.0, 0.5, 3.0, -1.0;
  const auto f = interpolant_from(X, s, g);
  for (int seg = 0; seg < 4; ++seg) {
    const double x0 = X(seg, 0), x1 = X(seg + 1, 0), h = x1 - x0;
    for (int k = 1; k < 10; ++k) {
      const double t = k / 10.0, x = x0 + t * h;
      const double h00 = 2 * t * t * t - 3 * t * t + 1, h10 = t * t * t - 2 * t * t + t,
                   h01 = -2 * t * t * t + 3 * t * t, h11 = t * t * t - t * t;
      const double hermite =
          h00 * s(seg) + h10 * h * g(seg) + h01 * s(seg + 1) + h11 * h * g(seg + 1);
      Eigen::VectorXd xv(1);
      xv << x;
      CHECK(f.value(xv) == Approx(hermite).margin(1e-9));
    }
  }
  // Outside the data the minimal-energy interpolant is linear (zero second derivative).
  Eigen::VectorXd xa(1), xb(1);
  xa << 2.0;
  xb << 3.0;
  CHECK(f.gradient(xa)(0) == Approx(g(4)).margin(1e-9));
  CHECK(f.value(xb) - f.value(xa) == Approx(g(4)).margin(1e-9));
  // VIPSS in 1D runs and interpolates.
  loft::Vipss<1> v(X);
  for (int i = 0; i < 5; ++i) {
    CHECK(std::abs(v.function().value(X.row(i).transpose())) < 1e-10);
    CHECK(std::abs(v.normals()(i, 0)) == Approx(1.0));
  }
}

TEST_CASE("hermite: H by null-space elimination equals the literal eq. 4.10", "[vipss]") {
  const Eigen::MatrixXd X = vipss_test::random_points(14, 3, 21);
  const Literal L = literal_j(X);
  for (double lambda : {0.0, 0.01, 0.3}) {
    const Eigen::MatrixXd H = loft::energy_matrix(X, lambda);
    const Eigen::MatrixXd Hl = literal_h(L, lambda);
    CHECK((H - Hl).cwiseAbs().maxCoeff() < 1e-7 * Hl.cwiseAbs().maxCoeff());
    CHECK((H - H.transpose()).cwiseAbs().maxCoeff() < 1e-9 * H.cwiseAbs().maxCoeff());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
    CHECK(es.eigenvalues().minCoeff() > -1e-10 * es.eigenvalues().maxCoeff());  // PSD
    // s of eq. 4.11.
    const Eigen::VectorXd g = Eigen::VectorXd::LinSpaced(42, 0, 5).array().cos();
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(14, 14);
    const Eigen::VectorXd sl = -lambda * (I + lambda * L.J00).inverse() * L.J01 * g;
    const Eigen::VectorXd s = loft::hermite_values(X, g, lambda);
    CHECK((s - sl).norm() < 1e-7 * (1 + sl.norm()));
    // J M J = J (proof of Prop. 1) on the literal blocks, for the energy identity 4.14.
    if (lambda > 0) {
      // s minimises (4.15): s^T s + lambda [s; g]^T J [s; g]; perturbations raise it.
      auto q = [&](const Eigen::VectorXd& sv) {
        Eigen::VectorXd sg(14 + 42);
        sg << sv, g;
        return sv.squaredNorm() + lambda * sg.dot(L.J * sg);
      };
      const double q0 = q(s);
      CHECK(q0 == Approx(lambda * g.dot(Hl * g)).epsilon(1e-7));  // min = lambda g^T H g
      for (int k = 0; k < 5; ++k) {
        const Eigen::VectorXd ds = 1e-3 * vipss_test::random_points(14, 1, 100 + k);
        CHECK(q(s + ds) > q0);
      }
    }
  }
  // Energy (4.7) of the interpolant equals g^T J11 g at s = 0 (eq. 4.14).
  const Eigen::VectorXd g = Eigen::VectorXd::LinSpaced(42, -2, 2).array().sin();
  const Eigen::MatrixXd A = loft::hermite_system_matrix(X);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(A.rows());
  rhs.segment(14, 42) = g;
  const Eigen::VectorXd coef = A.fullPivLu().solve(rhs);
  const Eigen::VectorXd ab = coef.head(56);
  CHECK(ab.dot(A.topLeftCorner(56, 56) * ab) == Approx(g.dot(L.J11 * g)).epsilon(1e-7));
}

TEST_CASE("hermite: the sphere-parametrised objective gradient matches finite differences",
          "[vipss]") {
  const Eigen::MatrixXd X = vipss_test::random_points(12, 3, 31);
  const Eigen::MatrixXd H = loft::energy_matrix(X, 0.0);
  struct Obj {
    const Eigen::MatrixXd& H;
    Eigen::Index rows() const { return H.rows(); }
    int dim() const { return 3; }
    double energy(const Eigen::Ref<const Eigen::VectorXd>& g,
                  Eigen::Ref<Eigen::VectorXd> hg) const {
      hg = H * g;
      return g.dot(hg);
    }
  } obj{H};
  const Eigen::VectorXd u = 1.5 * Eigen::VectorXd::LinSpaced(36, -1, 2).array().sin() + 0.1;
  Eigen::VectorXd gh, hg, grad;
  double f = 0;
  REQUIRE(loft::SphereLbfgs<double>::objective(obj, u, gh, hg, grad, f));
  for (int k = 0; k < 36; ++k) {
    Eigen::VectorXd up = u, um = u, a, b, c;
    up(k) += 1e-6;
    um(k) -= 1e-6;
    double fp = 0, fm = 0;
    loft::SphereLbfgs<double>::objective(obj, up, a, b, c, fp);
    loft::SphereLbfgs<double>::objective(obj, um, a, b, c, fm);
    CHECK((fp - fm) / 2e-6 == Approx(grad(k)).margin(1e-6 * (1 + std::abs(grad(k)))));
  }
  CHECK(f == Approx(gh.dot(H * gh)));
}
