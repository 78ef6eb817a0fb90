// loft::NloptOptimizer (include/loft/adapters/nlopt_optimizer.hpp): the shared policy body (3D),
// checks against the default optimiser on explicit objectives, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "loft/adapters/nlopt_optimizer.hpp"
#include "loft/vipss.hpp"
#include "policy_checks.hpp"

using Chol = loft::CholeskySolver<double>;
using Lanczos = loft::LanczosEigen<double>;
using Nlopt = loft::NloptOptimizer<3>;

TEST_CASE("adapters.nlopt: NloptOptimizer passes the shared policy body (3D)",
          "[vipss][adapters]") {
  vipss_policy::run_3d(Chol(), Lanczos(), Nlopt());
}

TEST_CASE("adapters.nlopt: Dim = Dynamic with 3 columns works", "[vipss][adapters]") {
  loft::Vipss<loft::Dynamic, double, loft::TriharmonicKernel, Chol, Lanczos,
              loft::NloptOptimizer<loft::Dynamic>>
      v;
  Eigen::MatrixXd P, N;
  vipss_policy::torus(P, N);
  v.compute(P);
  CHECK(v.energy() == Approx(vipss_policy::default_energies().torus).epsilon(1e-5));
}

TEST_CASE("adapters.nlopt: angles and stationary points", "[vipss][adapters]") {
  SECTION("from_angles is the unit vector of (theta, phi)") {
    CHECK((Nlopt::from_angles(0, 1.3) - Eigen::Vector3d(0, 0, 1)).norm() < 1e-15);
    CHECK((Nlopt::from_angles(M_PI / 2, 0) - Eigen::Vector3d(1, 0, 0)).norm() < 1e-15);
    CHECK((Nlopt::from_angles(M_PI / 2, M_PI / 2) - Eigen::Vector3d(0, 1, 0)).norm() < 1e-15);
    CHECK(Nlopt::from_angles(0.7, -2.1).norm() == Approx(1.0));
  }
  SECTION("stationary local minima that SphereLbfgs cannot improve, unit vectors") {
    loft::VipssParams<double> params;
    for (unsigned seed : {1u, 2u, 3u}) {
      const auto obj = vipss_policy::random_objective(15, 3, 60u + seed);
      const Eigen::VectorXd g0 = vipss_policy::random_unit_start(15, 3, seed);
      Eigen::VectorXd g = g0, gref = g0, hg(g0.size());
      const auto r = Nlopt().minimize(obj, g, params);
      const auto rref = loft::SphereLbfgs<double>().minimize(obj, gref, params);
      INFO("seed " << seed);
      CHECK(r.info == loft::Info::Success);
      CHECK(r.iterations > 0);
      for (int i = 0; i < 15; ++i) CHECK(g.segment<3>(i * 3).norm() == Approx(1.0));
      CHECK(r.energy == Approx(g.dot(obj.H * g)).epsilon(1e-12));
      CHECK(r.energy < obj.energy(g0, hg));
      CHECK(vipss_policy::tangent_residual(obj, g) < 1e-4);
      // A local minimum: SphereLbfgs started from the result finds nothing lower (the two may
      // end in different local minima from a random start, so compare from the result).
      Eigen::VectorXd again = g;
      const auto r2 = loft::SphereLbfgs<double>().minimize(obj, again, params);
      CHECK(r2.energy >= r.energy * (1 - 1e-6));
      CHECK(rref.energy > 0);
    }
  }
  SECTION("an evaluation cap gives NoConvergence with a lower energy") {
    const auto obj = vipss_policy::random_objective(10, 3, 8u);
    const Eigen::VectorXd g0 = vipss_policy::random_unit_start(10, 3, 9u);
    Eigen::VectorXd g = g0, hg(g0.size());
    loft::VipssParams<double> params;
    params.max_iterations = 5;
    const auto r = Nlopt().minimize(obj, g, params);
    CHECK(r.info == loft::Info::NoConvergence);
    CHECK(r.iterations <= 5);
    CHECK(r.energy < obj.energy(g0, hg));
    params.max_iterations = 0;
    g = g0;
    const auto r0 = Nlopt().minimize(obj, g, params);
    CHECK(r0.iterations == 0);
    CHECK((g - g0).norm() < 1e-15);
  }
}

TEST_CASE("adapters.nlopt: bad input is a loft error", "[vipss][adapters]") {
  CHECK_THROWS_AS(Nlopt(-1), loft::InvalidInput);
  loft::VipssParams<double> params;
  const auto obj2 = vipss_policy::random_objective(4, 2, 5u);
  Eigen::VectorXd g2 = vipss_policy::random_unit_start(4, 2, 1u);
  CHECK_THROWS_WITH(Nlopt().minimize(obj2, g2, params), Catch::Contains("dim() = 2"));
  const auto obj = vipss_policy::random_objective(4, 3, 5u);
  Eigen::VectorXd short_g = Eigen::VectorXd::Ones(9);
  CHECK_THROWS_AS(Nlopt().minimize(obj, short_g, params), loft::InvalidInput);
  Eigen::VectorXd g = vipss_policy::random_unit_start(4, 3, 1u);
  g.segment<3>(3).setZero();
  CHECK_THROWS_WITH(Nlopt().minimize(obj, g, params), Catch::Contains("g_1"));
  g = vipss_policy::random_unit_start(4, 3, 1u);
  g(5) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(Nlopt().minimize(obj, g, params), loft::InvalidInput);
  // A 2D Vipss with the Dynamic-dimension model is rejected at run time.
  loft::Vipss<loft::Dynamic, double, loft::TriharmonicKernel, Chol, Lanczos,
              loft::NloptOptimizer<loft::Dynamic>>
      v;
  CHECK_THROWS_AS(v.compute(vipss_policy::circle()), loft::InvalidInput);
}
