// loft::LapackeCholesky and loft::LapackeEigen (include/loft/adapters/lapacke_*.hpp): the shared
// policy body, checks against Eigen on explicit matrices, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "loft/adapters/lapacke_cholesky.hpp"
#include "loft/adapters/lapacke_eigen.hpp"
#include "loft/vipss.hpp"
#include "policy_checks.hpp"

using Chol = loft::CholeskySolver<double>;
using Lanczos = loft::LanczosEigen<double>;
using Lbfgs = loft::SphereLbfgs<double>;
using loft::LapackeCholesky;
using loft::LapackeEigen;

TEST_CASE("adapters.lapacke: LapackeEigen passes the shared policy body", "[vipss][adapters]") {
  vipss_policy::run_all(Chol(), LapackeEigen<>(), Lbfgs());
}

TEST_CASE("adapters.lapacke: LapackeCholesky passes the shared policy body", "[vipss][adapters]") {
  vipss_policy::run_all(LapackeCholesky<>(), Lanczos(), Lbfgs());
}

TEST_CASE("adapters.lapacke: both LAPACKE policies together pass the shared policy body",
          "[vipss][adapters]") {
  vipss_policy::run_3d(LapackeCholesky<>(), LapackeEigen<>(), Lbfgs());
}

TEST_CASE("adapters.lapacke: LapackeEigen matches a full decomposition", "[vipss][adapters]") {
  const vipss_policy::ExplicitFamily fam(vipss_policy::random_spd(50, 3, 7u));
  Eigen::MatrixXd V(50, 3);
  CHECK(LapackeEigen<>().compute(fam, V, loft::VipssParams<double>()) == loft::Info::Success);
  vipss_policy::check_smallest_eigenvectors(fam, V, 1e-10);
  CHECK(fam.products == 0);  // dense(j) only
}

TEST_CASE("adapters.lapacke: LapackeCholesky matches Eigen::LLT", "[vipss][adapters]") {
  const int N = 70;
  const Eigen::MatrixXd A = vipss_policy::random_spd(N, 1, 21u).front();
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  LapackeCholesky<> s;
  CHECK(s.info() == loft::Info::NotComputed);
  Eigen::MatrixXd Acopy = A;
  Acopy.triangularView<Eigen::StrictlyUpper>().setConstant(
      std::numeric_limits<double>::quiet_NaN());  // only the lower triangle is read
  REQUIRE(s.compute(std::move(Acopy)) == loft::Info::Success);
  CHECK(s.rows() == N);
  const Eigen::MatrixXd L = s.factor_matrix().triangularView<Eigen::Lower>();
  CHECK((L * L.transpose() - A).norm() < 1e-12 * A.norm());

  const Eigen::MatrixXd B = vipss_test::random_points(N, 5, 2u);
  SECTION("solve_in_place, several columns") {
    Eigen::MatrixXd X = B;
    s.solve_in_place(X);
    CHECK((A * X - B).norm() < 1e-10 * B.norm());
    CHECK((X - llt.solve(B)).norm() < 1e-10 * X.norm());
  }
  SECTION("solve_in_place on a block with outer stride > rows, and on one column") {
    Eigen::MatrixXd big = Eigen::MatrixXd::Zero(N + 9, 8);
    big.block(3, 2, N, 5) = B;
    Eigen::Ref<Eigen::MatrixXd> blk = big.block(3, 2, N, 5);
    s.solve_in_place(blk);
    CHECK((big.block(3, 2, N, 5) - llt.solve(B)).norm() < 1e-10 * B.norm());
    CHECK(big.topRows(3).norm() == 0);
    CHECK(big.bottomRows(6).norm() == 0);
    Eigen::VectorXd b = B.col(0);
    Eigen::Map<Eigen::MatrixXd> m(b.data(), N, 1);
    s.solve_in_place(m);
    CHECK((A * b - B.col(0)).norm() < 1e-10 * B.col(0).norm());
  }
  SECTION("solve_lower_in_place") {
    Eigen::MatrixXd X = B;
    s.solve_lower_in_place(X);
    const Eigen::MatrixXd Le = llt.matrixL();
    CHECK((Le * X - B).norm() < 1e-10 * B.norm());
  }
}

TEST_CASE("adapters.lapacke: bad input is a loft error", "[vipss][adapters]") {
  LapackeCholesky<> s;
  Eigen::MatrixXd B = Eigen::MatrixXd::Ones(4, 1);
  CHECK_THROWS_AS(s.solve_in_place(B), loft::LogicError);  // before compute
  CHECK_THROWS_AS(s.compute(Eigen::MatrixXd::Identity(3, 4)), loft::InvalidInput);
  Eigen::MatrixXd Anan = Eigen::MatrixXd::Identity(4, 4);
  Anan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(s.compute(std::move(Anan)), loft::InvalidInput);
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(4, 4);
  indefinite(2, 2) = -1;
  CHECK(s.compute(std::move(indefinite)) == loft::Info::NumericalIssue);
  CHECK_THROWS_AS(s.solve_lower_in_place(B), loft::LogicError);  // the factor failed
  REQUIRE(s.compute(Eigen::MatrixXd::Identity(4, 4)) == loft::Info::Success);
  Eigen::MatrixXd wrong = Eigen::MatrixXd::Ones(5, 2);
  CHECK_THROWS_WITH(s.solve_in_place(wrong),
                    Catch::Contains("solve_in_place") && Catch::Contains("5 rows"));

  const vipss_policy::ExplicitFamily fam(vipss_policy::random_spd(6, 2, 1u));
  Eigen::MatrixXd V(6, 1);
  CHECK_THROWS_AS(LapackeEigen<>().compute(fam, V, loft::VipssParams<double>()),
                  loft::InvalidInput);
  std::vector<Eigen::MatrixXd> hs = vipss_policy::random_spd(6, 1, 1u);
  hs[0](3, 3) = std::numeric_limits<double>::infinity();
  const vipss_policy::ExplicitFamily bad(hs);
  Eigen::MatrixXd V1(6, 1);
  CHECK_THROWS_WITH(LapackeEigen<>().compute(bad, V1, loft::VipssParams<double>()),
                    Catch::Contains("dense(0)"));
}
