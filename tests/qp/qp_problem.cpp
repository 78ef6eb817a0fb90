#include <catch2/catch.hpp>

#include <limits>

#include "loft/repair/qp/qp_problem.hpp"
#include "qp_test_util.hpp"

using qptest::Mat;
using qptest::Vec;

TEST_CASE("QpProblem::check accepts valid problems", "[qp]") {
  const auto qp = qptest::random_qp(5, 10, 1);
  CHECK_NOTHROW(qp.check());
  loft::QpProblem<double> unc;
  unc.H = Mat::Identity(3, 3);
  unc.g = Vec::Zero(3);
  CHECK_NOTHROW(unc.check());  // m = 0, A empty
  CHECK(unc.num_variables() == 3);
  CHECK(unc.num_constraints() == 0);
}

TEST_CASE("QpProblem::check names the bad field", "[qp]") {
  const auto good = qptest::random_qp(4, 6, 2);
  auto qp = good;
  qp.H.conservativeResize(4, 3);
  CHECK_THROWS_WITH(qp.check(), Catch::Contains("H is 4 x 3"));
  qp = good;
  qp.A.conservativeResize(6, 5);
  CHECK_THROWS_WITH(qp.check(), Catch::Contains("A has 5 columns"));
  qp = good;
  qp.b.conservativeResize(5);
  CHECK_THROWS_WITH(qp.check(), Catch::Contains("A has 6 rows but b has 5"));
  qp = good;
  qp.A(2, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(qp.check(), Catch::Contains("A(2, 3) is not finite"));
  qp = good;
  qp.b(4) = -std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(qp.check(), Catch::Contains("b(4, 0) is not finite"));
  qp = good;
  qp.H(0, 3) += 1.0;
  CHECK_THROWS_WITH(qp.check(), Catch::Contains("H is not symmetric"));
  CHECK_THROWS_AS(qp.check(), loft::InvalidInput);
}

TEST_CASE("QpProblem objective and violation", "[qp]") {
  loft::QpProblem<double> qp;
  qp.H = 2.0 * Mat::Identity(2, 2);
  qp.g = Vec::Ones(2);
  qp.A = Mat::Identity(2, 2);
  qp.b = Vec::Constant(2, 1.0);
  Vec x(2);
  x << 0.5, 2.0;
  CHECK(qp.objective(x) == Approx(0.25 + 4.0 + 2.5));
  CHECK(qp.max_violation(x) == Approx(0.5));
  x << 1.0, 1.0;
  CHECK(qp.max_violation(x) == 0.0);
}
