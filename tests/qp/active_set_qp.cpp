#include <catch2/catch.hpp>

#include <limits>

#include "loft/repair/qp/active_set_qp.hpp"
#include "qp_test_util.hpp"

using qptest::Mat;
using qptest::Vec;

TEST_CASE("ActiveSetQp: analytic projection onto a half-plane", "[qp]") {
  // min 1/2 |x - c|^2 s.t. x0 + x1 >= 2, c = (0, 0): x = (1, 1), lambda = 1.
  const auto qp = qptest::half_plane_qp();
  loft::ActiveSetQp<double> s;
  Vec x = Vec::Zero(2);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  CHECK(x(0) == Approx(1.0).margin(1e-14));
  CHECK(x(1) == Approx(1.0).margin(1e-14));
  CHECK(s.multipliers()(0) == Approx(1.0));
  CHECK(s.objective() == Approx(1.0));
  REQUIRE(s.active_set().size() == 1);
  CHECK(s.active_set()[0] == 0);
}

TEST_CASE("ActiveSetQp: unconstrained and inactive rows give -H^-1 g", "[qp]") {
  auto qp = qptest::random_qp(6, 0, 3);
  loft::ActiveSetQp<double> s;
  Vec x = Vec::Zero(6);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  const Vec ref = -qp.H.llt().solve(qp.g);
  CHECK((x - ref).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(s.iterations() == 0);
  // A row that holds at the unconstrained minimiser changes nothing.
  qp.A = Mat::Zero(1, 6);
  qp.A(0, 0) = 1.0;
  qp.b = Vec::Constant(1, ref(0) - 1.0);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  CHECK((x - ref).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(s.multipliers()(0) == 0.0);
}

TEST_CASE("ActiveSetQp: KKT conditions on random QPs", "[qp]") {
  for (int n : {5, 20, 60}) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const auto qp = qptest::random_qp(n, 2 * n, seed * 17 + n);
      loft::ActiveSetQp<double> s;
      Vec x = Vec::Zero(n);
      REQUIRE(s.solve(qp, x) == loft::Info::Success);
      const auto k = qptest::kkt(qp, x, s.multipliers());
      const double sc = 1.0 + qp.g.cwiseAbs().maxCoeff();
      CHECK(k.stationarity < 1e-9 * sc);
      CHECK(k.primal < 1e-9 * sc);
      CHECK(k.dual == 0.0);
      CHECK(k.complementarity < 1e-8 * sc);
      CHECK(s.objective() == Approx(qp.objective(x)));
    }
  }
}

TEST_CASE("ActiveSetQp: agrees with brute-force enumeration of active sets", "[qp]") {
  qptest::BruteForceQp bf;
  loft::ActiveSetQp<double> s;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const int n = 2 + static_cast<int>(seed % 3), m = 3 + static_cast<int>(seed % 5);
    const auto qp = qptest::random_qp(n, m, 1000 + seed);
    Vec xb = Vec::Zero(n), xa = Vec::Zero(n);
    REQUIRE(bf.solve(qp, xb) == loft::Info::Success);
    REQUIRE(s.solve(qp, xa) == loft::Info::Success);
    CHECK((xa - xb).cwiseAbs().maxCoeff() < 1e-8);
    CHECK(qp.objective(xa) == Approx(qp.objective(xb)).epsilon(1e-10).margin(1e-10));
  }
}

TEST_CASE("ActiveSetQp: infeasible constraints are reported", "[qp]") {
  loft::QpProblem<double> qp;
  qp.H = Mat::Identity(2, 2);
  qp.g = Vec::Zero(2);
  qp.A.resize(2, 2);
  qp.A << 1, 0, -1, 0;  // x0 >= 1 and -x0 >= 0
  qp.b.resize(2);
  qp.b << 1, 0;
  loft::ActiveSetQp<double> s;
  Vec x = Vec::Zero(2);
  CHECK(s.solve(qp, x) == loft::Info::InvalidInput);
  CHECK(s.info() == loft::Info::InvalidInput);
  // A zero row that asks 0 >= 1.
  qp.A = Mat::Zero(1, 2);
  qp.b = Vec::Ones(1);
  CHECK(s.solve(qp, x) == loft::Info::InvalidInput);
  // Three rows whose sum gives 0 >= 1 (infeasible, each pair feasible).
  CHECK(s.solve(qptest::three_rows_infeasible_qp(), x) == loft::Info::InvalidInput);
}

TEST_CASE("ActiveSetQp: non positive-definite H is a NumericalIssue", "[qp]") {
  loft::QpProblem<double> qp;
  qp.H = Mat::Identity(3, 3);
  qp.H(2, 2) = -1.0;
  qp.g = Vec::Zero(3);
  qp.A = Mat::Ones(1, 3);
  qp.b = Vec::Ones(1);
  loft::ActiveSetQp<double> s;
  Vec x = Vec::Zero(3);
  CHECK(s.solve(qp, x) == loft::Info::NumericalIssue);
  qp.H(2, 2) = 0.0;
  CHECK(s.solve(qp, x) == loft::Info::NumericalIssue);
}

TEST_CASE("ActiveSetQp: warm start gives the same answer in fewer iterations", "[qp]") {
  for (int n : {30, 80}) {
    const auto qp = qptest::random_qp(n, 2 * n, 77 + n);
    loft::ActiveSetQp<double>::Params cold_p;
    cold_p.warm_start = loft::WarmStart::None;
    loft::ActiveSetQp<double> cold(cold_p), warm;
    Vec xc = Vec::Zero(n);
    REQUIRE(cold.solve(qp, xc) == loft::Info::Success);
    REQUIRE(cold.iterations() > 3);
    // From the solution as hint.
    Vec xw = xc;
    REQUIRE(warm.solve(qp, xw) == loft::Info::Success);
    CHECK((xw - xc).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(warm.iterations() < cold.iterations());
    CHECK(warm.iterations() <= 1);
    // From an explicit active set.
    Vec xa(n);
    REQUIRE(warm.solve(qp, xa, cold.active_set()) == loft::Info::Success);
    CHECK((xa - xc).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(warm.iterations() == 0);
    // From a perturbed problem's solution (the greedy / branch-and-bound situation).
    auto qp2 = qp;
    qp2.b.head(n / 4).array() += 0.05;
    Vec x2c = Vec::Zero(n), x2w = xc;
    REQUIRE(cold.solve(qp2, x2c) == loft::Info::Success);
    REQUIRE(warm.solve(qp2, x2w, cold.active_set()) == loft::Info::Success);
    CHECK((x2w - x2c).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("ActiveSetQp: a wrong warm-start guess still gives the optimum", "[qp]") {
  const int n = 25;
  const auto qp = qptest::random_qp(n, 2 * n, 5);
  loft::ActiveSetQp<double>::Params cold_p;
  cold_p.warm_start = loft::WarmStart::None;
  loft::ActiveSetQp<double> cold(cold_p), warm;
  Vec xc = Vec::Zero(n);
  REQUIRE(cold.solve(qp, xc) == loft::Info::Success);
  std::vector<int> all(2 * n);
  for (int i = 0; i < 2 * n; ++i) all[i] = i;  // more rows than n: dependent ones are skipped
  Vec xw(n);
  REQUIRE(warm.solve(qp, xw, all) == loft::Info::Success);
  CHECK((xw - xc).cwiseAbs().maxCoeff() < 1e-8);
  Vec hint = Vec::Constant(n, std::numeric_limits<double>::quiet_NaN());
  REQUIRE(warm.solve(qp, hint) == loft::Info::Success);  // a NaN hint means cold start
  CHECK((hint - xc).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("ActiveSetQp: bad input throws naming what is wrong", "[qp]") {
  auto qp = qptest::random_qp(4, 4, 9);
  loft::ActiveSetQp<double> s;
  Vec x3 = Vec::Zero(3);
  CHECK_THROWS_AS(s.solve(qp, x3), loft::InvalidInput);
  Vec x = Vec::Zero(4);
  CHECK_THROWS_WITH(s.solve(qp, x, {0, 7}), Catch::Contains("warm-start row 7"));
  qp.g(1) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(s.solve(qp, x), Catch::Contains("g(1, 0) is not finite"));
  loft::ActiveSetQp<double>::Params p;
  p.feasibility_tolerance = 0;
  CHECK_THROWS_WITH(loft::ActiveSetQp<double>(p), Catch::Contains("feasibility_tolerance"));
  p = {};
  p.max_iterations = -1;
  CHECK_THROWS_WITH(s.set_params(p), Catch::Contains("max_iterations"));
}

TEST_CASE("ActiveSetQp: iteration limit gives NoConvergence", "[qp]") {
  const auto qp = qptest::random_qp(20, 40, 11);
  loft::ActiveSetQp<double>::Params p;
  p.max_iterations = 2;
  p.warm_start = loft::WarmStart::None;
  loft::ActiveSetQp<double> s(p);
  Vec x = Vec::Zero(20);
  CHECK(s.solve(qp, x) == loft::Info::NoConvergence);
}

// docs/concepts.md, section 1: result accessors throw LogicError until a solve returned, and
// again after a solve that threw; section 2: where() names the offending field.
TEST_CASE("ActiveSetQp: accessors need a solve; bad params name their field", "[qp]") {
  loft::ActiveSetQp<double> s;
  CHECK(s.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(s.iterations(), loft::LogicError);
  CHECK_THROWS_AS(s.active_set(), loft::LogicError);
  CHECK_THROWS_AS(s.multipliers(), loft::LogicError);
  CHECK_THROWS_AS(s.objective(), loft::LogicError);
  auto qp = qptest::random_qp(4, 4, 9);
  Vec x = Vec::Zero(4);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  CHECK(s.multipliers().size() == 4);
  Vec x3 = Vec::Zero(3);
  CHECK_THROWS_AS(s.solve(qp, x3), loft::InvalidInput);
  CHECK(s.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(s.objective(), loft::LogicError);
  loft::ActiveSetQp<double>::Params p;
  p.hint_tolerance = 2;
  try {
    p.check();
    FAIL("no exception");
  } catch (const loft::InvalidInput& e) {
    CHECK(e.where() == "loft::ActiveSetQpParams::hint_tolerance");
  }
}
