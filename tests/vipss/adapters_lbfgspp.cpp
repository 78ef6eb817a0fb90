// loft::LbfgsppOptimizer (include/loft/adapters/lbfgspp_optimizer.hpp): the shared policy body,
// checks against the default optimiser and brute force on explicit objectives, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "loft/adapters/lbfgspp_optimizer.hpp"
#include "loft/vipss.hpp"
#include "policy_checks.hpp"

using Chol = loft::CholeskySolver<double>;
using Lanczos = loft::LanczosEigen<double>;
using loft::LbfgsppOptimizer;

TEST_CASE("adapters.lbfgspp: LbfgsppOptimizer passes the shared policy body", "[vipss][adapters]") {
  vipss_policy::run_all(Chol(), Lanczos(), LbfgsppOptimizer<>());
}

TEST_CASE("adapters.lbfgspp: 4D hypersphere runs and interpolates", "[vipss][adapters]") {
  // 40 points on the unit 3-sphere in R^4 (Dim = 4; the policy works in any dimension).
  Eigen::MatrixXd P = vipss_test::random_points(40, 4, 9u);
  P.rowwise().normalize();
  vipss_policy::VipssWith<4, Chol, Lanczos, LbfgsppOptimizer<>> v;
  v.compute(P);
  REQUIRE(v.info() == loft::Info::Success);
  const double e0 = loft::Vipss<4>(P).energy();
  CHECK(v.energy() == Approx(e0).epsilon(vipss_policy::kEnergyRel));
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    CHECK(std::abs(v.function().value(P.row(i).transpose())) < 1e-9);
    CHECK(v.normals().row(i).dot(P.row(i)) > 0.9);
  }
}

TEST_CASE("adapters.lbfgspp: stationary points that SphereLbfgs cannot improve",
          "[vipss][adapters]") {
  loft::VipssParams<double> params;
  for (int dim : {2, 3, 5}) {
    const auto obj = vipss_policy::random_objective(12, dim, 40u + unsigned(dim));
    const Eigen::VectorXd g0 = vipss_policy::random_unit_start(12, dim, 3u);
    Eigen::VectorXd g = g0, gref = g0;
    const auto r = LbfgsppOptimizer<>().minimize(obj, g, params);
    const auto rref = loft::SphereLbfgs<double>().minimize(obj, gref, params);
    INFO("dim " << dim);
    CHECK(r.info == loft::Info::Success);
    CHECK(r.iterations > 0);
    for (int i = 0; i < 12; ++i) CHECK(g.segment(i * dim, dim).norm() == Approx(1.0));
    CHECK(r.energy == Approx(g.dot(obj.H * g)).epsilon(1e-12));
    Eigen::VectorXd hg0(g0.size());
    CHECK(r.energy < obj.energy(g0, hg0));
    // LBFGS++ stops on the decrease over one iteration (past = 1), so the Lagrange residual is
    // looser than SphereLbfgs's; the energy is a local minimum to 1e-6 (below).
    CHECK(vipss_policy::tangent_residual(obj, g) < 2e-3);
    // A local minimum: SphereLbfgs started from the result finds nothing lower (the two may
    // end in different local minima from a random start, so compare from the result).
    Eigen::VectorXd again = g;
    const auto r2 = loft::SphereLbfgs<double>().minimize(obj, again, params);
    CHECK(r2.energy >= r.energy * (1 - 1e-6));
    CHECK(rref.energy > 0);
  }
}

TEST_CASE("adapters.lbfgspp: global minimum of two points in 2D (brute force)",
          "[vipss][adapters]") {
  const auto obj = vipss_policy::random_objective(2, 2, 77u);
  // Brute force over the torus of angles (g_1, g_2), then refine.
  double best = std::numeric_limits<double>::infinity();
  const int M = 720;
  Eigen::VectorXd g(4), hg(4);
  for (int a = 0; a < M; ++a)
    for (int b = 0; b < M; ++b) {
      const double t1 = 2 * M_PI * a / M, t2 = 2 * M_PI * b / M;
      g << std::cos(t1), std::sin(t1), std::cos(t2), std::sin(t2);
      best = std::min(best, obj.energy(g, hg));
    }
  double found = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 8; ++s) {
    Eigen::VectorXd x = vipss_policy::random_unit_start(2, 2, 100u + unsigned(s));
    found = std::min(found, LbfgsppOptimizer<>().minimize(obj, x, {}).energy);
  }
  CHECK(found <= best + 1e-12);                  // at least as good as the grid
  CHECK(found >= best - 1e-4 * std::abs(best));  // and the grid is within its resolution
}

TEST_CASE("adapters.lbfgspp: max_iterations = 0 keeps the start", "[vipss][adapters]") {
  const auto obj = vipss_policy::random_objective(5, 3, 2u);
  const Eigen::VectorXd g0 = vipss_policy::random_unit_start(5, 3, 4u);
  Eigen::VectorXd g = g0, hg(g0.size());
  loft::VipssParams<double> params;
  params.max_iterations = 0;
  const auto r = LbfgsppOptimizer<>().minimize(obj, g, params);
  CHECK(r.iterations == 0);
  CHECK((g - g0).norm() < 1e-15);
  CHECK(r.energy == Approx(obj.energy(g0, hg)));
  params.max_iterations = 2;
  const auto r2 = LbfgsppOptimizer<>().minimize(obj, g, params);
  CHECK(r2.iterations <= 2);
  CHECK(r2.info == loft::Info::NoConvergence);
  CHECK(r2.energy < r.energy);
}

TEST_CASE("adapters.lbfgspp: bad input is a loft error", "[vipss][adapters]") {
  CHECK_THROWS_AS(LbfgsppOptimizer<>(0), loft::InvalidInput);
  CHECK_THROWS_AS(LbfgsppOptimizer<>(5, 0), loft::InvalidInput);
  const auto obj = vipss_policy::random_objective(4, 3, 5u);
  loft::VipssParams<double> params;
  Eigen::VectorXd short_g = Eigen::VectorXd::Ones(11);
  CHECK_THROWS_AS(LbfgsppOptimizer<>().minimize(obj, short_g, params), loft::InvalidInput);
  Eigen::VectorXd g = vipss_policy::random_unit_start(4, 3, 1u);
  g.segment(6, 3).setZero();
  CHECK_THROWS_WITH(LbfgsppOptimizer<>().minimize(obj, g, params),
                    Catch::Contains("g_2") && Catch::Contains("LbfgsppOptimizer"));
  g = vipss_policy::random_unit_start(4, 3, 1u);
  g(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(LbfgsppOptimizer<>().minimize(obj, g, params), loft::InvalidInput);
}
