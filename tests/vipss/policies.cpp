// The same reconstruction with every policy (default, reference, user-written mocks, adapters).
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Cholesky>

#include "loft/vipss.hpp"
#include "test_util.hpp"

namespace {
// A user-written eigen policy: block power iteration on H^{-1} (largest eigenvalue of S).
struct PowerEigen {
  using Matrix = Eigen::MatrixXd;
  int calls = 0;
  template <class Family>
  loft::Info compute(const Family& fam, Eigen::Ref<Matrix> V, const loft::VipssParams<double>&) {
    ++calls;
    Matrix X = Matrix::Ones(fam.rows(), fam.count()), Y(fam.rows(), fam.count());
    for (Eigen::Index i = 0; i < X.rows(); ++i) X.row(i) *= std::sin(1.0 + i);
    for (int it = 0; it < 3000; ++it) {
      fam.apply_inverse(X, Y);
      X = Y.colwise().normalized();
    }
    V = X;
    return loft::Info::Success;
  }
};
// A user-written optimiser: projected gradient descent with backtracking on the spheres.
struct ProjectedGradient {
  template <class Obj>
  loft::OptimizerResult<double> minimize(const Obj& obj, Eigen::Ref<Eigen::VectorXd> g,
                                         const loft::VipssParams<double>&) const {
    const int d = obj.dim();
    Eigen::VectorXd hg(g.size()), hn(g.size());
    double e = obj.energy(g, hg), step = 0.1;
    loft::OptimizerResult<double> r;
    for (r.iterations = 0; r.iterations < 20000; ++r.iterations) {
      Eigen::VectorXd gn = g - step * 2 * hg;
      for (Eigen::Index i = 0; i < g.size() / d; ++i) gn.segment(i * d, d).normalize();
      const double en = obj.energy(gn, hn);
      if (en < e) {
        const bool done = e - en < 1e-13 * e;
        g = gn;
        hg = hn;
        e = en;
        step *= 1.2;
        if (done) break;
      } else {
        step *= 0.5;
        if (step < 1e-14) break;
      }
    }
    r.energy = e;
    r.info = loft::Info::Success;
    return r;
  }
};
// A user-written linear solver wrapping Eigen::LLT.
struct LltSolver {
  using Scalar = double;
  using Matrix = Eigen::MatrixXd;
  Eigen::LLT<Matrix> llt;
  loft::Info compute(Matrix&& A) {
    llt.compute(A);
    return llt.info() == Eigen::Success ? loft::Info::Success : loft::Info::NumericalIssue;
  }
  Eigen::Index rows() const { return llt.rows(); }
  void solve_in_place(Eigen::Ref<Matrix> B) const { llt.solveInPlace(B); }
  void solve_lower_in_place(Eigen::Ref<Matrix> B) const { llt.matrixL().solveInPlace(B); }
};

template <class V>
void check_torus(V& v, double reference_energy) {
  Eigen::MatrixXd P, N;
  vipss_test::torus_points(12, 6, 1.0, 0.45, P, N);
  v.compute(P);
  REQUIRE(v.info() == loft::Info::Success);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    CHECK(v.normals().row(i).dot(N.row(i)) > 0.95);
    CHECK(std::abs(v.function().value(P.row(i).transpose())) < 1e-9);
  }
  if (reference_energy > 0) CHECK(v.energy() == Approx(reference_energy).epsilon(1e-5));
}
double default_energy() {
  Eigen::MatrixXd P, N;
  vipss_test::torus_points(12, 6, 1.0, 0.45, P, N);
  return loft::Vipss<3>(P).energy();
}
}  // namespace

TEST_CASE("policies: default, reference and user-written policies agree", "[vipss][policies]") {
  const double e0 = default_energy();
  SECTION("default") {
    loft::Vipss<3> v;
    check_torus(v, e0);
  }
  SECTION("reference DenseEigen") {
    loft::Vipss<3, double, loft::TriharmonicKernel, loft::CholeskySolver<double>,
                loft::DenseEigen<double>>
        v;
    check_torus(v, e0);
  }
  SECTION("mock eigen policy") {
    loft::Vipss<3, double, loft::TriharmonicKernel, loft::CholeskySolver<double>, PowerEigen> v;
    check_torus(v, e0);
    CHECK(v.eigen_policy().calls == 1);
  }
  SECTION("mock optimiser") {
    loft::Vipss<3, double, loft::TriharmonicKernel, loft::CholeskySolver<double>,
                loft::LanczosEigen<double>, ProjectedGradient>
        v;
    check_torus(v, e0);
  }
  SECTION("mock linear solver") {
    loft::Vipss<3, double, loft::TriharmonicKernel, LltSolver> v;
    check_torus(v, e0);
  }
}
