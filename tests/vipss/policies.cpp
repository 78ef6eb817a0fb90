// The same reconstructions (circle, sphere, torus; tests/vipss/policy_checks.hpp) with the
// default, reference and user-written mock policies. The adapters run the same body in
// tests/vipss/adapters_*.cpp.
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Cholesky>

#include "loft/vipss.hpp"
#include "policy_checks.hpp"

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

}  // namespace

using vipss_policy::run_all;
using Chol = loft::CholeskySolver<double>;
using Lanczos = loft::LanczosEigen<double>;
using Lbfgs = loft::SphereLbfgs<double>;

TEST_CASE("policies: default policies pass the shared body", "[vipss][policies]") {
  run_all(Chol(), Lanczos(), Lbfgs());
}

TEST_CASE("policies: reference DenseEigen passes the shared body", "[vipss][policies]") {
  run_all(Chol(), loft::DenseEigen<double>(), Lbfgs());
}

TEST_CASE("policies: user-written mock policies pass the shared body", "[vipss][policies]") {
  SECTION("mock eigen policy (power iteration)") {
    run_all(Chol(), PowerEigen(), Lbfgs());
    vipss_policy::VipssWith<3, Chol, PowerEigen, Lbfgs> v;
    Eigen::MatrixXd P, N;
    vipss_policy::torus(P, N);
    v.compute(P);
    CHECK(v.eigen_policy().calls == 1);  // the policy object is the one Vipss uses
  }
  SECTION("mock optimiser (projected gradient)") {
    run_all(Chol(), Lanczos(), ProjectedGradient());
  }
  SECTION("mock linear solver (Eigen::LLT)") {
    run_all(LltSolver(), Lanczos(), Lbfgs());
  }
}

TEST_CASE("policies: LanczosEigen matches a full decomposition on explicit matrices",
          "[vipss][policies]") {
  const vipss_policy::ExplicitFamily fam(vipss_policy::random_spd(40, 3, 5u));
  Eigen::MatrixXd V(40, 3);
  loft::VipssParams<double> params;
  params.eigen_tolerance = 1e-12;
  loft::LanczosEigen<double> lanczos;
  CHECK(lanczos.compute(fam, V, params) == loft::Info::Success);
  vipss_policy::check_smallest_eigenvectors(fam, V, 1e-8);
  loft::DenseEigen<double> dense;
  Eigen::MatrixXd Vd(40, 3);
  CHECK(dense.compute(fam, Vd, params) == loft::Info::Success);
  vipss_policy::check_smallest_eigenvectors(fam, Vd, 1e-10);
}
