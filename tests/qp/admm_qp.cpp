#include <catch2/catch.hpp>

#include <limits>
#include <type_traits>

#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/admm_qp.hpp"
#include "qp_test_util.hpp"

using qptest::Mat;
using qptest::Vec;

TEST_CASE("AdmmQp: analytic projection onto a half-plane", "[qp]") {
  const auto qp = qptest::half_plane_qp();
  loft::AdmmQp<double> s;
  Vec x = Vec::Zero(2);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  CHECK(s.polished());
  CHECK(x(0) == Approx(1.0).margin(1e-12));
  CHECK(x(1) == Approx(1.0).margin(1e-12));
  CHECK(s.multipliers()(0) == Approx(1.0).margin(1e-10));
}

TEST_CASE("AdmmQp and ActiveSetQp agree on random strictly convex QPs", "[qp]") {
  for (int n : {5, 40, 120, 200}) {
    for (unsigned seed = 1; seed <= (n > 100 ? 1u : 3u); ++seed) {
      const auto qp = qptest::random_qp(n, 2 * n, 500 + 31 * seed + n);
      loft::ActiveSetQp<double> as;
      loft::AdmmQp<double> ad;
      Vec xa = Vec::Zero(n), xd = Vec::Zero(n);
      REQUIRE(as.solve(qp, xa) == loft::Info::Success);
      REQUIRE(ad.solve(qp, xd) == loft::Info::Success);
      INFO("n = " << n << " seed " << seed << " admm iterations " << ad.iterations());
      CHECK(ad.polished());
      const double sc = 1.0 + xa.cwiseAbs().maxCoeff();
      CHECK((xa - xd).cwiseAbs().maxCoeff() < 1e-7 * sc);
      CHECK(qp.objective(xd) == Approx(qp.objective(xa)).epsilon(1e-9));
      const auto k = qptest::kkt(qp, xd, ad.multipliers());
      CHECK(k.stationarity < 1e-7 * (1.0 + qp.g.cwiseAbs().maxCoeff()));
      CHECK(k.primal < 1e-8);
      CHECK(k.complementarity < 1e-7);
    }
  }
}

TEST_CASE("AdmmQp: unpolished ADMM alone meets its tolerance", "[qp]") {
  const int n = 30;
  const auto qp = qptest::random_qp(n, 2 * n, 4242);
  loft::AdmmQp<double>::Params p;
  p.polish = false;
  p.eps_abs = 1e-8;
  p.eps_rel = 1e-8;
  loft::AdmmQp<double> ad(p);
  loft::ActiveSetQp<double> as;
  Vec xa = Vec::Zero(n), xd = Vec::Zero(n);
  REQUIRE(as.solve(qp, xa) == loft::Info::Success);
  REQUIRE(ad.solve(qp, xd) == loft::Info::Success);
  CHECK_FALSE(ad.polished());
  CHECK((xa - xd).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("AdmmQp: sparse and dense linear algebra give the same answer", "[qp]") {
  // A banded (chain) problem, like the 1D line QPs of eq. 3.12-3.13.
  const int n = 60;
  loft::QpProblem<double> qp;
  qp.H = Mat::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    qp.H(i, i) = 2.5;
    if (i + 1 < n) qp.H(i, i + 1) = qp.H(i + 1, i) = -1.0;
  }
  qp.g = Vec::LinSpaced(n, -1.0, 1.0);
  qp.A = Mat::Zero(n / 2, n);
  qp.b = Vec::Zero(n / 2);
  for (int k = 0; k < n / 2; ++k) {
    qp.A(k, 2 * k) = 1.0;
    qp.A(k, 2 * k + 1) = -1.0;
    qp.b(k) = 0.1;
  }
  loft::AdmmQp<double>::Params p;
  p.linear_system = loft::AdmmLinearSystem::Sparse;
  loft::AdmmQp<double> sp(p);
  p.linear_system = loft::AdmmLinearSystem::Dense;
  loft::AdmmQp<double> de(p);
  loft::AdmmQp<double> au;
  Vec xs = Vec::Zero(n), xd = Vec::Zero(n), xu = Vec::Zero(n);
  REQUIRE(sp.solve(qp, xs) == loft::Info::Success);
  REQUIRE(de.solve(qp, xd) == loft::Info::Success);
  REQUIRE(au.solve(qp, xu) == loft::Info::Success);
  CHECK(sp.used_sparse());
  CHECK_FALSE(de.used_sparse());
  CHECK(au.used_sparse());  // 4 % dense
  CHECK((xs - xd).cwiseAbs().maxCoeff() < 1e-9);
  loft::ActiveSetQp<double> as;
  Vec xa = Vec::Zero(n);
  REQUIRE(as.solve(qp, xa) == loft::Info::Success);
  CHECK((xs - xa).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("AdmmQp: infeasible constraints are reported", "[qp]") {
  auto qp = qptest::three_rows_infeasible_qp();
  loft::AdmmQp<double> s;
  Vec x = Vec::Zero(2);
  CHECK(s.solve(qp, x) == loft::Info::InvalidInput);
  qp.A = Mat::Zero(1, 2);
  qp.b = Vec::Ones(1);
  CHECK(s.solve(qp, x) == loft::Info::InvalidInput);
}

TEST_CASE("AdmmQp: non positive-definite H and bad parameters", "[qp]") {
  auto qp = qptest::half_plane_qp();
  qp.H(1, 1) = -2.0;
  qp.b = Vec::Ones(1);
  loft::AdmmQp<double> s;
  Vec x = Vec::Zero(2);
  CHECK(s.solve(qp, x) == loft::Info::NumericalIssue);
  Vec x1 = Vec::Zero(1);
  CHECK_THROWS_AS(s.solve(qp, x1), loft::InvalidInput);
  loft::AdmmQp<double>::Params p;
  p.alpha = 2.0;
  CHECK_THROWS_WITH(loft::AdmmQp<double>(p), Catch::Contains("alpha"));
  p = {};
  p.rho = -1;
  CHECK_THROWS_WITH(s.set_params(p), Catch::Contains("rho"));
}

TEST_CASE("AdmmQp: warm start from the solution converges at once", "[qp]") {
  const int n = 40;
  const auto qp = qptest::random_qp(n, 2 * n, 99);
  loft::AdmmQp<double> s;
  Vec x = Vec::Zero(n);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  const int cold = s.iterations();
  Vec xw = x;
  REQUIRE(s.solve(qp, xw) == loft::Info::Success);  // hint x and the stored dual
  CHECK(s.iterations() < cold);
  CHECK((xw - x).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("AdmmQp: unconstrained problem and copies", "[qp]") {
  STATIC_REQUIRE(std::is_copy_constructible_v<loft::AdmmQp<double>>);
  STATIC_REQUIRE(std::is_copy_constructible_v<loft::ActiveSetQp<double>>);
  auto qp = qptest::random_qp(8, 0, 5);
  loft::AdmmQp<double> s;
  Vec x = Vec::Zero(8);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  CHECK((x + qp.H.llt().solve(qp.g)).cwiseAbs().maxCoeff() < 1e-9);
  loft::AdmmQp<double> t = s;
  Vec y = Vec::Zero(8);
  REQUIRE(t.solve(qp, y) == loft::Info::Success);
  CHECK((x - y).cwiseAbs().maxCoeff() < 1e-12);
}

// docs/concepts.md, section 1: result accessors throw LogicError until a solve returned, and
// again after a solve that threw.
TEST_CASE("AdmmQp: accessors need a solve", "[qp]") {
  loft::AdmmQp<double> s;
  CHECK(s.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(s.iterations(), loft::LogicError);
  CHECK_THROWS_AS(s.polished(), loft::LogicError);
  CHECK_THROWS_AS(s.rho(), loft::LogicError);
  CHECK_THROWS_AS(s.used_sparse(), loft::LogicError);
  CHECK_THROWS_AS(s.active_set(), loft::LogicError);
  CHECK_THROWS_AS(s.multipliers(), loft::LogicError);
  CHECK_THROWS_AS(s.objective(), loft::LogicError);
  CHECK_NOTHROW(s.params());  // configuration, not a result
  auto qp = qptest::random_qp(4, 4, 9);
  Vec x = Vec::Zero(4);
  REQUIRE(s.solve(qp, x) == loft::Info::Success);
  CHECK(s.multipliers().size() == 4);
  CHECK(s.objective() == Approx(qp.objective(x)).epsilon(1e-12));
  Vec x3 = Vec::Zero(3);
  CHECK_THROWS_AS(s.solve(qp, x3), loft::InvalidInput);
  CHECK(s.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(s.objective(), loft::LogicError);
}
