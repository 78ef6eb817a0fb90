// Tests of loft::Vipss (include/loft/vipss/vipss.hpp): reconstruction, appendix A properties,
// parity with the published program, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "loft/vipss.hpp"
#include "test_util.hpp"

using vipss_test::circle_points;
using vipss_test::sphere_points;

TEST_CASE("vipss: sphere gives outward radial normals and interpolates", "[vipss]") {
  const Eigen::MatrixXd P = sphere_points(120, 2.0);
  loft::Vipss<3> v;
  v.compute(P);
  REQUIRE(v.info() == loft::Info::Success);
  const auto& f = v.function();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::Vector3d x = P.row(i).transpose();
    CHECK(std::abs(f.value(x)) < 1e-9);                     // A.1: exact interpolation
    CHECK(v.normals().row(i).dot(x.normalized()) > 0.999);  // outward radial
    CHECK(v.normals().row(i).norm() == Approx(1.0).epsilon(1e-12));
    CHECK((f.gradient(x) - v.normals().row(i).transpose()).norm() < 1e-8);
  }
  CHECK(v.values().cwiseAbs().maxCoeff() < 1e-12);  // s = 0 at lambda = 0
  CHECK(f.value(Eigen::Vector3d::Zero()) < 0);      // inside
  CHECK(f.value(Eigen::Vector3d(5, 1, 0)) > 0);     // outside
  // The zero set is close to the sphere of radius 2 along random directions.
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d dir =
        Eigen::Vector3d(std::sin(k * 1.3), std::cos(k * 0.7), std::sin(k * 2.1 + 0.4)).normalized();
    CHECK(f.value((2.0 * 0.97) * dir) < 0);
    CHECK(f.value((2.0 * 1.03) * dir) > 0);
  }
  // The statistics describe the run: one start per default offset, the reported energy is the
  // least start energy and belongs to the winning start, which converged within the cap.
  const loft::VipssParams<double> defaults;
  const auto& st = v.stats();
  REQUIRE(st.start_energies.size() == defaults.offsets.size());
  CHECK(v.energy() > 0);
  CHECK(v.energy() == Approx(st.start_energies[std::size_t(st.winning_start)]).epsilon(1e-12));
  for (double e : st.start_energies) CHECK(e >= v.energy() * (1 - 1e-12));
  CHECK(st.iterations > 0);
  CHECK(st.iterations < defaults.max_iterations);
  CHECK(st.optimizer_info == loft::Info::Success);
  CHECK(st.eigen_info == loft::Info::Success);
  CHECK(st.timings.total >= st.timings.optimize);
}

TEST_CASE("vipss: a hit cap gives NoConvergence and keeps every result", "[vipss]") {
  const Eigen::MatrixXd P = sphere_points(60);
  {
    loft::VipssParams<double> capped;
    capped.max_iterations = 1;
    capped.drop_ratio = 0;  // no start is dropped: the cap is the only reason to stop
    const loft::Vipss<3> v(P, capped);
    CHECK(v.info() == loft::Info::NoConvergence);
    CHECK(v.stats().optimizer_info == loft::Info::NoConvergence);
    CHECK(v.stats().eigen_info == loft::Info::Success);
    CHECK(v.iterations() <= 1);
    REQUIRE(v.normals().rows() == P.rows());
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      CHECK(v.normals().row(i).norm() == Approx(1.0).epsilon(1e-12));
      CHECK(std::abs(v.function().value(P.row(i).transpose())) < 1e-9);  // still interpolates
    }
  }
  {
    loft::VipssParams<double> eigen_capped;
    eigen_capped.eigen_max_iterations = 1;
    const loft::Vipss<3> v(P, eigen_capped);
    CHECK(v.stats().eigen_info == loft::Info::NoConvergence);
    CHECK(v.info() == loft::Info::NoConvergence);
    CHECK(v.normals().rows() == P.rows());
  }
}

TEST_CASE("vipss: every result accessor throws LogicError before compute", "[vipss]") {
  const loft::Vipss<3> v;
  CHECK(v.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(v.normals(), loft::LogicError);
  CHECK_THROWS_AS(v.values(), loft::LogicError);
  CHECK_THROWS_AS(v.energy(), loft::LogicError);
  CHECK_THROWS_AS(v.function(), loft::LogicError);
  CHECK_THROWS_AS(v.scale(), loft::LogicError);
  CHECK_THROWS_AS(v.stats(), loft::LogicError);
  CHECK_THROWS_AS(v.iterations(), loft::LogicError);
  CHECK_THROWS_AS(v.timings(), loft::LogicError);
  CHECK_THROWS_AS(v.start_energies(), loft::LogicError);
  CHECK_THROWS_AS(v.winning_start(), loft::LogicError);
  CHECK_THROWS_AS(v.eigen_info(), loft::LogicError);
}

TEST_CASE("vipss: circle in 2D", "[vipss]") {
  const Eigen::MatrixXd P = circle_points(40, 0.5);
  loft::Vipss<2> v(P);
  const auto& f = v.function();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    CHECK(std::abs(f.value(P.row(i).transpose())) < 1e-10);
    CHECK(v.normals().row(i).dot(P.row(i).normalized()) > 0.999);
  }
  for (int k = 0; k < 16; ++k) {
    const Eigen::Vector2d dir(std::cos(0.4 * k + 0.1), std::sin(0.4 * k + 0.1));
    CHECK(f.value(0.48 * dir) < 0);
    CHECK(f.value(0.52 * dir) > 0);
  }
}

TEST_CASE("vipss: torus normals agree with the true ones", "[vipss]") {
  Eigen::MatrixXd P, N;
  vipss_test::torus_points(16, 8, 1.0, 0.45, P, N);
  loft::Vipss<3> v(P);
  for (Eigen::Index i = 0; i < P.rows(); ++i) CHECK(v.normals().row(i).dot(N.row(i)) > 0.95);
  const auto& f = v.function();
  CHECK(f.value(Eigen::Vector3d(0, 0, 0)) > 0);  // the hole is outside
  CHECK(f.value(Eigen::Vector3d(1, 0, 0)) < 0);  // the tube is inside
  CHECK(f.value(Eigen::Vector3d(0, -1, 0)) < 0);
  CHECK(f.value(Eigen::Vector3d(1.6, 0, 0)) > 0);
}

TEST_CASE("vipss: 4D hypersphere runs, interpolates and points outward", "[vipss]") {
  const int n = 60;
  Eigen::MatrixXd P = vipss_test::random_points(n, 4, 7);
  for (int i = 0; i < n; ++i) P.row(i).normalize();
  loft::Vipss<4> v(P);
  for (int i = 0; i < n; ++i) {
    CHECK(std::abs(v.function().value(P.row(i).transpose())) < 1e-9);
    CHECK(v.normals().row(i).dot(P.row(i)) > 0.9);
  }
  CHECK(v.function().value(Eigen::Vector4d::Zero()) < 0);
  // Dynamic dimension gives the same result.
  loft::Vipss<loft::Dynamic> vd(P);
  CHECK(vd.energy() == Approx(v.energy()).epsilon(1e-8));
  CHECK((vd.normals() - v.normals()).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("vipss: linear reproduction on hyperplanes (A.2)", "[vipss]") {
  SECTION("line in 2D") {
    Eigen::MatrixXd P(7, 2);
    for (int i = 0; i < 7; ++i) P.row(i) << 0.3 * i - 1, 0.5 * (0.3 * i - 1) + 2;  // y = x/2 + 2
    loft::Vipss<2> v(P);
    const Eigen::Vector2d nrm = Eigen::Vector2d(-0.5, 1).normalized();
    for (int i = 0; i < 7; ++i) CHECK(std::abs(v.normals().row(i).dot(nrm)) == Approx(1.0));
    const double sgn = v.normals().row(0).dot(nrm) > 0 ? 1 : -1;
    for (int k = 0; k < 10; ++k) {
      const Eigen::Vector2d q(std::sin(k), 3 * std::cos(k));
      CHECK(v.function().value(q) == Approx(sgn * nrm.dot(q - P.row(0).transpose())).margin(1e-12));
    }
    CHECK(v.energy() == Approx(0).margin(1e-12));
  }
  SECTION("plane in 3D and hyperplane in 4D") {
    Eigen::MatrixXd Q = vipss_test::random_points(30, 3, 3);
    Q.col(2) = 0.2 * Q.col(0) - 0.7 * Q.col(1);
    Q.col(2).array() += 1.0;
    loft::Vipss<3> v(Q);
    const Eigen::Vector3d nrm = Eigen::Vector3d(0.2, -0.7, -1).normalized();
    for (int i = 0; i < 30; ++i) CHECK(std::abs(v.normals().row(i).dot(nrm)) == Approx(1.0));
    Eigen::MatrixXd R = vipss_test::random_points(20, 4, 4);
    R.col(3) = R.col(0) + R.col(1) - R.col(2);
    loft::Vipss<4> v4(R);
    const Eigen::Vector4d n4 = Eigen::Vector4d(1, 1, -1, -1).normalized();
    for (int i = 0; i < 20; ++i) CHECK(std::abs(v4.normals().row(i).dot(n4)) == Approx(1.0));
    const Eigen::Vector4d q(0.3, -2, 1, 5);
    CHECK(std::abs(v4.function().value(q)) == Approx(std::abs(n4.dot(q - R.row(0).transpose()))));
    CHECK(v4.function().gradient(q).norm() == Approx(1.0));
  }
}

TEST_CASE("vipss: commutes with rotation, translation and scaling (A.3)", "[vipss]") {
  Eigen::MatrixXd P, N;
  vipss_test::torus_points(10, 6, 1.0, 0.4, P, N);
  loft::VipssParams<double> prm;
  prm.lambda = 0.01;
  loft::Vipss<3> v(P, prm);
  const Eigen::Matrix3d Rm =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(3, -1, 0.5);
  const Eigen::MatrixXd P2 = (P * Rm.transpose()).rowwise() + t;
  loft::Vipss<3> v2(P2, prm);
  CHECK(v2.energy() == Approx(v.energy()).epsilon(1e-6));
  CHECK((v2.normals() - v.normals() * Rm.transpose()).cwiseAbs().maxCoeff() < 1e-5);
  const double w = 3.5;
  loft::VipssParams<double> prm3 = prm;
  prm3.lambda = prm.lambda * w * w * w;
  loft::Vipss<3> v3(w * P, prm3);
  CHECK(v3.energy() == Approx(v.energy() / w).epsilon(1e-6));  // H~ = H / w
  CHECK((v3.normals() - v.normals()).cwiseAbs().maxCoeff() < 1e-5);
  CHECK((v3.values() - w * v.values()).cwiseAbs().maxCoeff() < 1e-6);
  const Eigen::Vector3d q(0.3, 0.2, -0.1);
  CHECK(v3.function().value(w * q) == Approx(w * v.function().value(q)).epsilon(1e-6));
}

TEST_CASE("vipss: lambda > 0 approximates noisy points", "[vipss]") {
  Eigen::MatrixXd P = circle_points(48, 1.0);
  for (int i = 0; i < 48; ++i) P.row(i) *= 1.0 + 0.03 * std::sin(7.0 * i);
  loft::VipssParams<double> prm;
  prm.lambda = 0.05;
  loft::Vipss<2> v(P, prm);
  double maxs = 0;
  for (int i = 0; i < 48; ++i) {
    CHECK(v.function().value(P.row(i).transpose()) == Approx(v.values()(i)).margin(1e-9));
    maxs = std::max(maxs, std::abs(v.values()(i)));
  }
  CHECK(maxs > 1e-3);  // no longer interpolating
  loft::Vipss<2> v0(P);
  CHECK(v0.values().cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("vipss: bad input throws loft errors", "[vipss]") {
  Eigen::MatrixXd P = sphere_points(30);
  loft::Vipss<3> v;
  CHECK_THROWS_AS(v.normals(), loft::LogicError);
  loft::VipssParams<double> bad;
  bad.lambda = -1;
  CHECK_THROWS_WITH(v.compute(P, bad), Catch::Contains("lambda"));
  bad = {};
  bad.offsets.clear();
  CHECK_THROWS_WITH(v.compute(P, bad), Catch::Contains("offsets"));
  Eigen::MatrixXd Pn = P;
  Pn(4, 1) = std::nan("");
  CHECK_THROWS_WITH(v.compute(Pn), Catch::Contains("row 4"));
  Pn(4, 1) = INFINITY;
  CHECK_THROWS_AS(v.compute(Pn), loft::InvalidInput);
  CHECK_THROWS_WITH(v.compute(P.topRows(3)), Catch::Contains("at least"));
  CHECK_THROWS_WITH(v.compute(Eigen::MatrixXd::Ones(10, 3)),
                    Catch::Contains("all points are equal"));
  CHECK_THROWS_WITH(v.compute(P.leftCols(2)), Catch::Contains("columns"));
  Eigen::MatrixXd line(6, 3);
  for (int i = 0; i < 6; ++i) line.row(i) << i, 2 * i, 1;
  CHECK_THROWS_AS(v.compute(line), loft::InvalidInput);
  // Exact and near duplicates name their indices.
  Eigen::MatrixXd D = P;
  D.row(17) = D.row(5);
  CHECK_THROWS_WITH(v.compute(D), Catch::Contains("5") && Catch::Contains("17"));
  D.row(17) = D.row(5) + Eigen::RowVector3d(1e-13, 0, 0);
  CHECK_THROWS_AS(v.compute(D), loft::InvalidInput);
  CHECK(v.info() == loft::Info::NotComputed);
  loft::VipssParams<double> merge;
  merge.merge_duplicates = true;
  v.compute(D, merge);
  REQUIRE(v.normals().rows() == 30);
  CHECK(v.normals().row(17) == v.normals().row(5));
  Eigen::MatrixXd Pm(29, 3);  // D without row 17
  Pm << D.topRows(17), D.bottomRows(12);
  loft::Vipss<3> ref(Pm);
  CHECK(v.energy() == Approx(ref.energy()).epsilon(1e-10));
  CHECK(std::abs(v.function().value(P.row(5).transpose())) < 1e-9);
}

namespace {
double parity_energy(const std::string& file) {
  const Eigen::MatrixXd P =
      vipss_test::read_xyz(std::string(LOFT_TEST_DATA_DIR) + "/points/" + file);
  loft::Vipss<3> v(P);
  return v.energy();
}
}  // namespace

TEST_CASE("vipss: energy <= the published program's at lambda 0", "[vipss][parity]") {
  // Energies g^T H g that the published VIPSS program (github.com/adshhzy/VIPSS) reaches on
  // these files, with H on the input coordinates.
  CHECK(parity_energy("torus_n50.xyz") <= 4.763255);
  CHECK(parity_energy("torus_half241.xyz") <= 4.756683);
}

TEST_CASE("vipss: dropping losing starts keeps the least energy", "[vipss][parity]") {
  // Energies only decrease, so a start stopped early (VipssParams::drop_ratio) ends at or above
  // the energy it reaches when it runs to convergence, and the least energy must not change
  // (several starts may reach the same minimum, so the winning index may differ).
  const Eigen::MatrixXd P =
      vipss_test::read_xyz(std::string(LOFT_TEST_DATA_DIR) + "/points/torus_half241.xyz");
  loft::VipssParams<double> full, drop;
  full.drop_ratio = 0;  // every start to convergence
  drop.drop_ratio = 1.05;
  drop.drop_after = 5;
  const loft::Vipss<3> a(P, full), b(P, drop);
  REQUIRE(a.start_energies().size() == b.start_energies().size());
  CHECK(b.energy() == Approx(a.energy()).epsilon(1e-9));
  CHECK(b.energy() <= 4.756683);  // the published program's energy on this file
  for (std::size_t j = 0; j < a.start_energies().size(); ++j)
    CHECK(b.start_energies()[j] >= a.start_energies()[j] * (1 - 1e-9));
  loft::VipssParams<double> bad;
  bad.drop_ratio = 0.5;
  CHECK_THROWS_AS(loft::Vipss<3>(P, bad), loft::InvalidInput);
}

TEST_CASE("vipss: progress per stage with increasing fractions; cancelling throws", "[vipss]") {
  const Eigen::MatrixXd P = sphere_points(60);
  std::vector<std::pair<std::string, double>> calls;
  loft::VipssParams<double> params;
  params.progress = [&](const std::string& stage, double f) {
    calls.emplace_back(stage, f);
    return true;
  };
  const loft::Vipss<3> v(P, params);
  REQUIRE(v.info() == loft::Info::Success);
  const std::vector<std::string> order{"vipss.build_h", "vipss.init", "vipss.optimize",
                                       "vipss.build_function"};
  std::size_t k = 0;
  for (const auto& stage : order) {
    REQUIRE(k < calls.size());
    CHECK(calls[k].first == stage);
    CHECK(calls[k].second == 0.0);
    double last = 0;
    for (; k < calls.size() && calls[k].first == stage; ++k) {
      CHECK(calls[k].second >= last);
      CHECK(calls[k].second <= 1.0);
      last = calls[k].second;
    }
    CHECK(last == 1.0);
  }
  CHECK(k == calls.size());  // no other stage, nothing after build_function
  for (const auto& stage : order) {
    loft::VipssParams<double> cancel;
    cancel.progress = [&](const std::string& s, double) { return s != stage; };
    loft::Vipss<3> w;
    CHECK_THROWS_AS(w.compute(P, cancel), loft::Cancelled);
    CHECK(w.info() == loft::Info::NotComputed);
  }
}

TEST_CASE("vipss: Scalar = float interpolates a circle and a sphere to float tolerance",
          "[vipss]") {
  {
    const Eigen::MatrixXf P = circle_points(24, 0.5).cast<float>();
    loft::Vipss<2, float> v(P);
    REQUIRE(v.info() == loft::Info::Success);
    const auto& f = v.function();
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Eigen::Vector2f x = P.row(i).transpose();
      CHECK(std::abs(f.value(x)) < 2e-4f);  // |f(x_i)| relative to the diameter 1
      CHECK(v.normals().row(i).dot(x.normalized()) > 0.99f);
    }
    CHECK(f.value(Eigen::Vector2f::Zero()) < 0);
    CHECK(f.value(Eigen::Vector2f(0.6f, 0.1f)) > 0);
  }
  {
    const Eigen::MatrixXf P = sphere_points(60).cast<float>();
    loft::Vipss<3, float> v(P);
    REQUIRE(v.info() == loft::Info::Success);
    const auto& f = v.function();
    const loft::Vipss<3> vd(sphere_points(60));
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Eigen::Vector3f x = P.row(i).transpose();
      CHECK(std::abs(f.value(x)) < 2e-4f);
      CHECK(v.normals().row(i).dot(x) > 0.99f);
    }
    CHECK(static_cast<double>(v.energy()) == Approx(vd.energy()).epsilon(1e-3));
  }
}

TEST_CASE("vipss: blocked few-column Cholesky solves equal a dense LLT", "[vipss]") {
  // CholeskySolver switches to panel-parallel substitution for few right-hand sides.
  const Eigen::Index N = 700;
  const Eigen::MatrixXd R = Eigen::MatrixXd::Random(N, N);
  const Eigen::MatrixXd A = R * R.transpose() / double(N) + Eigen::MatrixXd::Identity(N, N);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(N, 5);
  loft::CholeskySolver<double> s(2, 64);
  Eigen::MatrixXd Af = A;
  REQUIRE(s.compute(std::move(Af)) == loft::Info::Success);
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  for (Eigen::Index m : {1, 3, 5}) {
    Eigen::MatrixXd X = B.leftCols(m);
    s.solve_in_place(X);
    CHECK((X - llt.solve(B.leftCols(m))).norm() < 1e-10 * X.norm());
    CHECK((A * X - B.leftCols(m)).norm() < 1e-10 * B.leftCols(m).norm());
    Eigen::MatrixXd Y = B.leftCols(m);
    s.solve_lower_in_place(Y);
    CHECK((llt.matrixL() * Y - B.leftCols(m)).norm() < 1e-10 * B.leftCols(m).norm());
  }
}
