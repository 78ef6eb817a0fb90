#include <catch2/catch.hpp>

#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/qp_backend.hpp"
#include "qp_test_util.hpp"

namespace {
struct NoScalar {
  loft::Info solve(const loft::QpProblem<double>&, Eigen::Ref<Eigen::VectorXd>) {
    return loft::Info::Success;
  }
};
struct WrongReturn {
  using Scalar = double;
  bool solve(const loft::QpProblem<double>&, Eigen::Ref<Eigen::VectorXd>) { return true; }
};
struct NoSolve {
  using Scalar = double;
};
}  // namespace

LOFT_ASSERT_QP_BACKEND(qptest::BruteForceQp);
LOFT_ASSERT_QP_BACKEND(loft::ActiveSetQp<double>);
LOFT_ASSERT_QP_BACKEND(loft::ActiveSetQp<float>);

TEST_CASE("QpBackend concept: models and non-models", "[qp]") {
  STATIC_REQUIRE(loft::is_qp_backend_v<qptest::BruteForceQp>);
  STATIC_REQUIRE(loft::is_qp_backend_v<loft::ActiveSetQp<double>>);
  STATIC_REQUIRE_FALSE(loft::is_qp_backend_v<NoScalar>);
  STATIC_REQUIRE_FALSE(loft::is_qp_backend_v<WrongReturn>);
  STATIC_REQUIRE_FALSE(loft::is_qp_backend_v<NoSolve>);
  STATIC_REQUIRE_FALSE(loft::is_qp_backend_v<int>);
  STATIC_REQUIRE(loft::has_iterations_v<loft::ActiveSetQp<double>>);
  STATIC_REQUIRE(loft::has_active_set_v<loft::ActiveSetQp<double>>);
  STATIC_REQUIRE(loft::has_multipliers_v<loft::ActiveSetQp<double>>);
  STATIC_REQUIRE_FALSE(loft::has_iterations_v<qptest::BruteForceQp>);
  STATIC_REQUIRE_FALSE(loft::has_multipliers_v<qptest::BruteForceQp>);
#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
  STATIC_REQUIRE(loft::QpBackend<qptest::BruteForceQp>);
#endif
}

TEST_CASE("QpBackend: qp_iterations reads the optional member", "[qp]") {
  qptest::BruteForceQp bf;
  CHECK(loft::qp_iterations(bf) == -1);
  loft::ActiveSetQp<double> s;
  const auto qp = qptest::random_qp(4, 8, 3);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  CHECK(loft::qp_iterations(s) == s.iterations());
}

TEST_CASE("ActiveSetQp<float> solves a small QP", "[qp]") {
  const auto qp = qptest::half_plane_qp<float>();
  loft::ActiveSetQp<float> s;
  Eigen::VectorXf x = Eigen::VectorXf::Zero(2);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  CHECK(x(0) == Approx(1.0f));
}
