// The shared test body of the VIPSS policy tests (tests/vipss/policies.cpp and
// tests/vipss/adapters_*.cpp): the same circle (2D), sphere and torus (3D) reconstructions run with
// any policy set; normals, interpolation and zero set are checked against the known shapes and
// the energy against the default policies' energy on the same input.
#ifndef LOFT_TESTS_VIPSS_POLICY_CHECKS_HPP
#define LOFT_TESTS_VIPSS_POLICY_CHECKS_HPP

#include <catch2/catch.hpp>

#include <cmath>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "loft/vipss.hpp"
#include "test_util.hpp"

namespace vipss_policy {

/// Relative tolerance for energies of different policies on the same input.
constexpr double kEnergyRel = 1e-5;

inline Eigen::MatrixXd circle() {
  return vipss_test::circle_points(40, 0.5);
}
inline Eigen::MatrixXd sphere() {
  return vipss_test::sphere_points(120, 2.0);
}
inline void torus(Eigen::MatrixXd& P, Eigen::MatrixXd& N) {
  vipss_test::torus_points(12, 6, 1.0, 0.45, P, N);
}

/// Energies of the default policies (computed once).
struct DefaultEnergies {
  double circle = 0, sphere = 0, torus = 0;
};
inline const DefaultEnergies& default_energies() {
  static const DefaultEnergies e = [] {
    DefaultEnergies r;
    r.circle = loft::Vipss<2>(circle()).energy();
    r.sphere = loft::Vipss<3>(sphere()).energy();
    Eigen::MatrixXd P, N;
    torus(P, N);
    r.torus = loft::Vipss<3>(P).energy();
    return r;
  }();
  return e;
}

template <class V>
void check_circle(V& v, double reference_energy) {
  const Eigen::MatrixXd P = circle();
  v.compute(P);
  REQUIRE(v.info() == loft::Info::Success);
  const auto& f = v.function();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    CHECK(std::abs(f.value(P.row(i).transpose())) < 1e-9);
    CHECK(v.normals().row(i).dot(P.row(i).normalized()) > 0.999);
  }
  for (int k = 0; k < 16; ++k) {
    const Eigen::Vector2d dir(std::cos(0.4 * k + 0.1), std::sin(0.4 * k + 0.1));
    CHECK(f.value(0.48 * dir) < 0);
    CHECK(f.value(0.52 * dir) > 0);
  }
  CHECK(v.energy() == Approx(reference_energy).epsilon(kEnergyRel));
}

template <class V>
void check_sphere(V& v, double reference_energy) {
  const Eigen::MatrixXd P = sphere();
  v.compute(P);
  REQUIRE(v.info() == loft::Info::Success);
  const auto& f = v.function();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::Vector3d x = P.row(i).transpose();
    CHECK(std::abs(f.value(x)) < 1e-9);
    CHECK(v.normals().row(i).dot(x.normalized()) > 0.999);
    CHECK(v.normals().row(i).norm() == Approx(1.0).epsilon(1e-12));
  }
  CHECK(f.value(Eigen::Vector3d::Zero()) < 0);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d dir =
        Eigen::Vector3d(std::sin(k * 1.3), std::cos(k * 0.7), std::sin(k * 2.1 + 0.4)).normalized();
    CHECK(f.value((2.0 * 0.97) * dir) < 0);
    CHECK(f.value((2.0 * 1.03) * dir) > 0);
  }
  CHECK(v.energy() == Approx(reference_energy).epsilon(kEnergyRel));
}

template <class V>
void check_torus(V& v, double reference_energy) {
  Eigen::MatrixXd P, N;
  torus(P, N);
  v.compute(P);
  REQUIRE(v.info() == loft::Info::Success);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    CHECK(v.normals().row(i).dot(N.row(i)) > 0.95);
    CHECK(std::abs(v.function().value(P.row(i).transpose())) < 1e-9);
  }
  CHECK(v.energy() == Approx(reference_energy).epsilon(kEnergyRel));
}

/// Vipss with the given policies.
template <int Dim, class LinearSolver, class EigenPolicy, class Optimizer>
using VipssWith =
    loft::Vipss<Dim, double, loft::TriharmonicKernel, LinearSolver, EigenPolicy, Optimizer>;

/// The 3D part of the body (sphere, torus) with the policy objects `ls`, `ep`, `op`.
template <class LinearSolver, class EigenPolicy, class Optimizer>
void run_3d(const LinearSolver& ls, const EigenPolicy& ep, const Optimizer& op) {
  const DefaultEnergies& e = default_energies();
  VipssWith<3, LinearSolver, EigenPolicy, Optimizer> v(ls, ep, op);
  check_sphere(v, e.sphere);
  check_torus(v, e.torus);
}
/// The 2D part of the body (circle).
template <class LinearSolver, class EigenPolicy, class Optimizer>
void run_2d(const LinearSolver& ls, const EigenPolicy& ep, const Optimizer& op) {
  VipssWith<2, LinearSolver, EigenPolicy, Optimizer> v(ls, ep, op);
  check_circle(v, default_energies().circle);
}
/// The whole body: circle, sphere, torus.
template <class LinearSolver, class EigenPolicy, class Optimizer>
void run_all(const LinearSolver& ls, const EigenPolicy& ep, const Optimizer& op) {
  run_2d(ls, ep, op);
  run_3d(ls, ep, op);
}

/// A family of explicit SPD matrices H_j for testing eigen policies on their own: `dense(j)` is
/// H_j, `apply_inverse` solves with an LLT of H_j (column j with H_j).
struct ExplicitFamily {
  using Matrix = Eigen::MatrixXd;
  std::vector<Matrix> H;
  std::vector<Eigen::LLT<Matrix>> llt;
  mutable int products = 0;
  explicit ExplicitFamily(std::vector<Matrix> h) : H(std::move(h)) {
    for (const auto& m : H) llt.emplace_back(m);
  }
  Eigen::Index count() const { return static_cast<Eigen::Index>(H.size()); }
  Eigen::Index rows() const { return H.front().rows(); }
  void apply_inverse(const Eigen::Ref<const Matrix>& X, Eigen::Ref<Matrix> Y) const {
    REQUIRE(X.cols() == count());
    for (Eigen::Index j = 0; j < count(); ++j)
      Y.col(j) = llt[static_cast<std::size_t>(j)].solve(X.col(j));
    ++products;
  }
  Matrix dense(Eigen::Index j) const { return H[static_cast<std::size_t>(j)]; }
};

/// `count` random SPD matrices of order `N` with a simple smallest eigenvalue.
inline std::vector<Eigen::MatrixXd> random_spd(int N, int count, unsigned seed) {
  std::vector<Eigen::MatrixXd> out;
  for (int j = 0; j < count; ++j) {
    const Eigen::MatrixXd B = vipss_test::random_points(N, N, seed + 17u * unsigned(j));
    Eigen::MatrixXd H = B * B.transpose() / N;
    H.diagonal().array() += 1e-3 * (j + 1);
    out.push_back(H);
  }
  return out;
}

/// Checks that column j of V is a unit eigenvector of the smallest eigenvalue of H_j (against a
/// full decomposition).
inline void check_smallest_eigenvectors(const ExplicitFamily& fam, const Eigen::MatrixXd& V,
                                        double tol) {
  for (Eigen::Index j = 0; j < fam.count(); ++j) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(fam.dense(j));
    const Eigen::VectorXd v = V.col(j);
    CHECK(v.norm() == Approx(1.0).epsilon(1e-10));
    CHECK(std::abs(v.dot(es.eigenvectors().col(0))) == Approx(1.0).epsilon(tol));
    const double rq = v.dot(fam.dense(j) * v);
    CHECK(rq == Approx(es.eigenvalues()(0)).epsilon(tol));
  }
}

/// An objective with an explicit PSD matrix H (for optimiser tests on their own).
struct ExplicitObjective {
  using Vector = Eigen::VectorXd;
  using Matrix = Eigen::MatrixXd;
  Matrix H;
  int d;
  Eigen::Index rows() const { return H.rows(); }
  int dim() const { return d; }
  double energy(const Eigen::Ref<const Vector>& g, Eigen::Ref<Vector> hg) const {
    hg.noalias() = H * g;
    return g.dot(hg);
  }
};

/// A random PSD objective on n points in `dim` dimensions (H = B B^T / N).
inline ExplicitObjective random_objective(int n, int dim, unsigned seed) {
  const int N = n * dim;
  const Eigen::MatrixXd B = vipss_test::random_points(N, N, seed);
  return ExplicitObjective{B * B.transpose() / N, dim};
}

/// Random unit start vectors (point-major).
inline Eigen::VectorXd random_unit_start(int n, int dim, unsigned seed) {
  Eigen::VectorXd g = Eigen::Map<const Eigen::VectorXd>(
      vipss_test::random_points(n * dim, 1, seed).data(), n * dim);
  for (int i = 0; i < n; ++i) g.segment(i * dim, dim).normalize();
  return g;
}

/// Stationarity on the spheres: the tangential part of (Hg)_i vanishes at a minimiser of 4.9,
/// relative to |Hg|.
inline double tangent_residual(const ExplicitObjective& obj, const Eigen::VectorXd& g) {
  const Eigen::VectorXd hg = obj.H * g;
  double worst = 0;
  for (Eigen::Index i = 0; i < g.size() / obj.d; ++i) {
    const Eigen::VectorXd gi = g.segment(i * obj.d, obj.d), hi = hg.segment(i * obj.d, obj.d);
    worst = std::max(worst, (hi - gi.dot(hi) * gi).norm());
  }
  return worst / hg.norm();
}

}  // namespace vipss_policy

#endif
