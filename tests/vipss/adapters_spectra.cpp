// loft::SpectraEigen (include/loft/adapters/spectra_eigen.hpp): the shared policy body, a check
// against a full decomposition on explicit matrices, and bad input.
#include <catch2/catch.hpp>

#include "loft/adapters/spectra_eigen.hpp"
#include "loft/vipss.hpp"
#include "policy_checks.hpp"

using Chol = loft::CholeskySolver<double>;
using Lbfgs = loft::SphereLbfgs<double>;

TEST_CASE("adapters.spectra: SpectraEigen passes the shared policy body", "[vipss][adapters]") {
  loft::SpectraEigen<double> eig;
  vipss_policy::run_all(Chol(), eig, Lbfgs());
}

TEST_CASE("adapters.spectra: SpectraEigen matches a full decomposition", "[vipss][adapters]") {
  const vipss_policy::ExplicitFamily fam(vipss_policy::random_spd(60, 4, 11u));
  loft::VipssParams<double> params;
  params.eigen_tolerance = 1e-12;
  Eigen::MatrixXd V(60, 4);
  loft::SpectraEigen<double> eig(12);
  CHECK(eig.compute(fam, V, params) == loft::Info::Success);
  vipss_policy::check_smallest_eigenvectors(fam, V, 1e-8);
  CHECK(eig.iterations() == fam.products);  // every product went through apply_inverse
  CHECK(eig.iterations() > 0);
  // Also with the reference on the same matrices.
  Eigen::MatrixXd Vd(60, 4);
  CHECK(loft::DenseEigen<double>().compute(fam, Vd, params) == loft::Info::Success);
  for (Eigen::Index j = 0; j < 4; ++j) CHECK(std::abs(V.col(j).dot(Vd.col(j))) > 1 - 1e-8);
}

TEST_CASE("adapters.spectra: tiny matrices and an iteration cap", "[vipss][adapters]") {
  loft::VipssParams<double> params;
  SECTION("order 2") {
    Eigen::MatrixXd H(2, 2);
    H << 2, 1, 1, 2;  // eigenvalues 1 (vector (1,-1)/sqrt2) and 3
    const vipss_policy::ExplicitFamily fam({H});
    Eigen::MatrixXd V(2, 1);
    CHECK(loft::SpectraEigen<double>().compute(fam, V, params) == loft::Info::Success);
    CHECK(std::abs(V(0, 0) + V(1, 0)) < 1e-8);
    CHECK(V.col(0).norm() == Approx(1.0));
  }
  SECTION("no convergence within the cap is reported, with a unit vector") {
    // Clustered small eigenvalues and a cap of one restart.
    Eigen::VectorXd d = Eigen::VectorXd::LinSpaced(200, 1.0, 2.0);
    d(0) = 1.0 - 1e-9;
    const vipss_policy::ExplicitFamily fam({Eigen::MatrixXd(d.asDiagonal())});
    params.eigen_max_iterations = 1;
    params.eigen_tolerance = 1e-14;
    Eigen::MatrixXd V(200, 1);
    CHECK(loft::SpectraEigen<double>(4).compute(fam, V, params) == loft::Info::NoConvergence);
    CHECK(V.col(0).norm() == Approx(1.0));
  }
}

TEST_CASE("adapters.spectra: bad input is a loft error", "[vipss][adapters]") {
  CHECK_THROWS_AS(loft::SpectraEigen<double>(1), loft::InvalidInput);
  const vipss_policy::ExplicitFamily fam(vipss_policy::random_spd(10, 2, 3u));
  Eigen::MatrixXd V(10, 3);  // one column too many
  loft::VipssParams<double> params;
  CHECK_THROWS_AS(loft::SpectraEigen<double>().compute(fam, V, params), loft::InvalidInput);
  Eigen::MatrixXd W(9, 2);
  CHECK_THROWS_WITH(loft::SpectraEigen<double>().compute(fam, W, params),
                    Catch::Contains("loft::SpectraEigen::compute") && Catch::Contains("9 x 2"));
}
