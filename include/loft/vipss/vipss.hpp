/// \file
/// \brief `loft::Vipss`: variational implicit point set surfaces (dissertation ch. 4) — unit
/// normals and Duchon's Hermite interpolant from unoriented points, in any dimension.
#ifndef LOFT_VIPSS_VIPSS_HPP
#define LOFT_VIPSS_VIPSS_HPP

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SVD>

#include "loft/core/constants.hpp"
#include "loft/core/detail/union_find.hpp"
#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/progress.hpp"
#include "loft/core/validate.hpp"
#include "loft/vipss/cholesky_solver.hpp"
#include "loft/vipss/detail/schur_system.hpp"
#include "loft/vipss/hermite_interpolant.hpp"
#include "loft/vipss/lanczos_eigen.hpp"
#include "loft/vipss/sphere_lbfgs.hpp"
#include "loft/vipss/triharmonic_kernel.hpp"
#include "loft/vipss/vipss_params.hpp"

namespace loft {

namespace detail {
/// For each point the lowest index of a point within `tol` of it (transitively), by a sweep
/// along the coordinate of largest extent.
template <class Matrix>
std::vector<Eigen::Index> duplicate_representatives(const Matrix& X, double tol) {
  using Index = Eigen::Index;
  const Index n = X.rows();
  Index axis = 0;
  (X.colwise().maxCoeff() - X.colwise().minCoeff()).maxCoeff(&axis);
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Index(0));
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return X(a, axis) < X(b, axis); });
  BasicUnionFind<Index> uf(static_cast<std::size_t>(n));  // representatives: smallest indices
  for (std::size_t a = 0; a < order.size(); ++a)
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const Index i = order[a], j = order[b];
      if (static_cast<double>(X(j, axis) - X(i, axis)) > tol) break;
      if (static_cast<double>((X.row(i) - X.row(j)).norm()) <= tol) uf.unite_to_smaller(i, j);
    }
  for (Index i = 0; i < n; ++i) uf.p[static_cast<std::size_t>(i)] = uf.find(i);
  return uf.p;
}

template <class Opt, class Obj, class Mat, class Par, class = void>
struct has_minimize_batch : std::false_type {};
template <class Opt, class Obj, class Mat, class Par>
struct has_minimize_batch<
    Opt, Obj, Mat, Par,
    std::void_t<decltype(std::declval<Opt&>().minimize_batch(
        std::declval<const Obj&>(), std::declval<Eigen::Ref<Mat>>(), std::declval<const Par&>()))>>
    : std::true_type {};

/// The family of offset operators \f$S_j=H(\lambda_j)^{-1}\f$ handed to an eigen policy.
template <class System, class LinearSolver, class Scalar>
class OffsetFamily {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  OffsetFamily(const System& sys, std::vector<Scalar> lambdas, std::vector<LinearSolver> g)
      : m_sys(sys), m_lambdas(std::move(lambdas)), m_g(std::move(g)) {}
  Eigen::Index count() const { return static_cast<Eigen::Index>(m_lambdas.size()); }
  Eigen::Index rows() const { return m_sys.rows(); }
  Scalar lambda(Eigen::Index j) const { return m_lambdas[static_cast<std::size_t>(j)]; }
  const LinearSolver& g_factor(Eigen::Index j) const { return m_g[static_cast<std::size_t>(j)]; }
  /// Moves the factor of offset `j` out and frees all the others (the family is unusable after).
  LinearSolver release(Eigen::Index j) {
    LinearSolver out = std::move(m_g[static_cast<std::size_t>(j)]);
    m_g.clear();
    m_g.shrink_to_fit();
    return out;
  }
  void apply_inverse(const Eigen::Ref<const Matrix>& X, Eigen::Ref<Matrix> Y) const {
    const int threads = m_sys.threads();
    parallel_product(m_sys.C(), X, Y, threads);
    m_sys.add_theta(X, Y, m_lambdas);
    Matrix T(m_sys.W().rows(), X.cols());
    parallel_product(m_sys.W(), X, T, threads);
    for (Eigen::Index j = 0; j < X.cols(); ++j) {  // each solve splits its panels over threads
      Eigen::Ref<Matrix> col = T.col(j);
      m_g[static_cast<std::size_t>(j)].solve_in_place(col);
    }
    parallel_product_t(m_sys.W(), T, Y, threads, -1);
  }
  Matrix dense(Eigen::Index j) const {
    const Matrix S = m_sys.dense_s(lambda(j), g_factor(j));
    return S.llt().solve(Matrix::Identity(S.rows(), S.cols()));
  }

 private:
  const System& m_sys;
  std::vector<Scalar> m_lambdas;
  std::vector<LinearSolver> m_g;
};

/// \f$g\mapsto g^THg\f$ with \f$H=S^{-1}\f$ from a factor of \f$S\f$.
template <class LinearSolver, class Scalar>
class InverseObjective {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  InverseObjective(const LinearSolver& s, int dim) : m_s(s), m_dim(dim) {}
  Eigen::Index rows() const { return m_s.rows(); }
  int dim() const { return m_dim; }
  Scalar energy(const Eigen::Ref<const Vector>& g, Eigen::Ref<Vector> hg) const {
    hg = g;
    Eigen::Map<Matrix> m(hg.data(), hg.size(), 1);
    Eigen::Ref<Matrix> r(m);
    m_s.solve_in_place(r);
    return g.dot(hg);
  }
  /// Y = H X for several vectors.
  void apply(const Eigen::Ref<const Matrix>& X, Eigen::Ref<Matrix> Y) const {
    Y = X;
    m_s.solve_in_place(Y);
  }

 private:
  const LinearSolver& m_s;
  int m_dim;
};
}  // namespace detail

/// Variational implicit point set surface (Definition 1, Proposition 1; dissertation ch. 4).
///
/// For `n` points \f$x_i\in\mathbb R^d\f$ it finds unit vectors \f$g_i\f$ minimising
/// \f$g^TH(\lambda)g\f$ (eq. 4.9, \f$H\f$ of eq. 4.10), the values \f$s\f$ of eq. 4.11 and Duchon's
/// interpolant \f$f_{s,g}\f$ (eq. 4.4) whose zero set is the VIPSS. Sign convention: \f$f<0\f$
/// inside, \f$f>0\f$ outside, \f$\nabla f(x_i)=g_i\f$ outward (decided by the sign of \f$f\f$ at
/// points around the bounding box).
///
/// Pipeline (docs/vipss.md): normalise the data into \f$[-1,1]^d\f$ (\f$\tilde x=w(x-t)\f$,
/// \f$\tilde\lambda=w^3\lambda\f$, appendix A.3); eliminate the polynomial block through a null
/// space and build \f$S(\lambda)=H(\lambda)^{-1}\f$; for each offset \f$\lambda_i\f$ find the
/// smallest eigenvector of \f$H(\tilde\lambda+\lambda_i)\f$ (EigenPolicy, section 4.4.1);
/// optimise from each (Optimizer) with \f$H(\tilde\lambda)\f$ applied through a Cholesky factor
/// of \f$S\f$ (LinearSolver); keep the least energy; recover \f$s\f$ and the coefficients.
/// Points on a hyperplane give that hyperplane exactly (appendix A.2).
///
/// \tparam Dim dimension (1, 2, 3, …) or `loft::Dynamic`
/// \tparam Scalar floating-point type
/// \tparam Kernel radial kernel (`loft::TriharmonicKernel`)
/// \tparam LinearSolver SPD solver policy (`loft::CholeskySolver`)
/// \tparam EigenPolicy smallest-eigenvector policy (`loft::LanczosEigen`)
/// \tparam Optimizer optimiser policy (`loft::SphereLbfgs`)
template <int Dim = 3, class Scalar = double, class Kernel = TriharmonicKernel,
          class LinearSolver = CholeskySolver<Scalar>, class EigenPolicy = LanczosEigen<Scalar>,
          class Optimizer = SphereLbfgs<Scalar>>
class Vipss {
  static_assert(std::is_floating_point<Scalar>::value,
                "loft::Vipss: Scalar must be floating point");
  static_assert(Dim == Dynamic || Dim >= 1, "loft::Vipss: Dim must be >= 1 or loft::Dynamic");

 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector
  /// `#P × Dim` points or normals.
  using PointMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>;
  using Point = Eigen::Matrix<Scalar, Dim, 1>;  ///< one point
  /// The interpolant type returned by `function()`.
  using Function = HermiteInterpolant<Dim, Scalar, Kernel>;

  /// An empty object; call `compute`.
  Vipss() = default;
  /// With policy objects (copied).
  explicit Vipss(LinearSolver solver, EigenPolicy eigen = EigenPolicy(),
                 Optimizer optimizer = Optimizer())
      : m_solver(std::move(solver)), m_eigen(std::move(eigen)), m_optimizer(std::move(optimizer)) {}
  /// Computes at once; see `compute`.
  template <class Derived>
  explicit Vipss(const Eigen::MatrixBase<Derived>& P, const VipssParams<Scalar>& params = {}) {
    compute(P, params);
  }

  /// Computes the VIPSS of the `#P × Dim` points `P` (input coordinates).
  /// \return `*this`
  /// \throws loft::InvalidInput on a bad parameter (named), a column count other than `Dim`,
  ///   NaN/Inf (row named), fewer than `Dim + 1` points, all points equal, duplicate points (the
  ///   indices named; see `VipssParams::merge_duplicates`), or points spanning less than a
  ///   hyperplane
  /// \throws loft::NumericalError if a factorisation breaks down; loft::Cancelled if the progress
  ///   callback cancels
  template <class Derived>
  Vipss& compute(const Eigen::MatrixBase<Derived>& P, const VipssParams<Scalar>& params = {}) {
    const auto t_start = std::chrono::steady_clock::now();
    m_info = Info::NotComputed;
    m_stats = VipssStats<Scalar>{};
    params.check();
    const std::string where = "loft::Vipss::compute";
    if (Dim != Dynamic && P.cols() != Dim)
      throw InvalidInput(where, "points have " + std::to_string(P.cols()) +
                                    " columns, Vipss<Dim> expects " + std::to_string(Dim));
    if (P.cols() < 1) throw InvalidInput(where, "points have no columns");
    check_finite(P, where, "point");
    return compute_matrix(P.template cast<Scalar>(), params, t_start);
  }

  /// The outcome of the last `compute`:
  /// - `NotComputed` before `compute`, or after a `compute` that threw;
  /// - `NoConvergence` when the optimiser of the winning start stopped at
  ///   `VipssParams::max_iterations` (or was dropped), or the eigen policy did not converge
  ///   (its best approximations were used); every result is available and is the best found;
  /// - `Success` otherwise.
  Info info() const noexcept { return m_info; }
  /// `#P × Dim` unit normals \f$g_i\f$, input order, outward for closed surfaces.
  /// \throws loft::LogicError before `compute`
  const PointMatrix& normals() const {
    ensure();
    return m_normals;
  }
  /// `#P` values \f$s_i=f(x_i)\f$ (eq. 4.11; 0 at \f$\lambda=0\f$), input coordinates.
  /// \throws loft::LogicError before `compute`
  const Vector& values() const {
    ensure();
    return m_values;
  }
  /// Final energy \f$g^THg\f$ (eq. 4.9) with \f$H\f$ built on the input coordinates
  /// (\f$w\,\tilde g^T\tilde H\tilde g\f$, appendix A.3).
  /// \throws loft::LogicError before `compute`
  Scalar energy() const {
    ensure();
    return m_energy;
  }
  /// The interpolant \f$f_{s,g}\f$ (eq. 4.4), a copyable value.
  /// \throws loft::LogicError before `compute`
  const Function& function() const {
    ensure();
    return m_function;
  }
  /// The normalisation scale \f$w\f$ (input → \f$[-1,1]^d\f$).
  /// \throws loft::LogicError before `compute`
  Scalar scale() const {
    ensure();
    return m_scale;
  }
  /// Statistics of the last `compute` (iterations, per-start energies, policy statuses, timings).
  /// \throws loft::LogicError before `compute`
  const VipssStats<Scalar>& stats() const {
    ensure();
    return m_stats;
  }
  /// Optimiser iterations of the winning start (`stats().iterations`).
  /// \throws loft::LogicError before `compute`
  int iterations() const { return stats().iterations; }
  /// Wall-clock seconds per stage (`stats().timings`).
  /// \throws loft::LogicError before `compute`
  const VipssTimings& timings() const { return stats().timings; }
  /// Final energy of each start, one per offset, input coordinates (`stats().start_energies`).
  /// \throws loft::LogicError before `compute`
  const std::vector<Scalar>& start_energies() const { return stats().start_energies; }
  /// Index of the offset whose start won (`stats().winning_start`).
  /// \throws loft::LogicError before `compute`
  Eigen::Index winning_start() const { return stats().winning_start; }
  /// Status of the eigen policy (`stats().eigen_info`; `NoConvergence`: its best approximations
  /// were used).
  /// \throws loft::LogicError before `compute`
  Info eigen_info() const { return stats().eigen_info; }
  /// The policy objects.
  EigenPolicy& eigen_policy() noexcept { return m_eigen; }
  /// The policy objects.
  Optimizer& optimizer() noexcept { return m_optimizer; }
  /// The policy objects.
  LinearSolver& linear_solver() noexcept { return m_solver; }

 private:
  // The part of `compute` that does not depend on the input's expression type: defined below
  // the class (not inline), so that `LOFT_VIPSS_EXTERN_TEMPLATES` can keep it out of a
  // translation unit.
  Vipss& compute_matrix(const Matrix& X, const VipssParams<Scalar>& params,
                        std::chrono::steady_clock::time_point t_start);

  void ensure() const {
    if (m_info == Info::NotComputed)
      throw LogicError("loft::Vipss", "compute() has not been called or did not finish");
  }

  template <class TP>
  void run_general(const Matrix& Xn, Scalar lam, const VipssParams<Scalar>& params, Vector& g,
                   Vector& s, Vector& a, Vector& b, Vector& c, Scalar& dconst, Scalar& energy_n,
                   TP t_start) {
    using Index = Eigen::Index;
    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::time_point x, Clock::time_point y) {
      return std::chrono::duration<double>(y - x).count();
    };
    using System = detail::SchurSystem<Kernel, Scalar, LinearSolver>;
    const Index n = Xn.rows(), d = Xn.cols(), N = d * n;
    System sys(Xn, m_solver, params.threads);
    auto t1 = Clock::now();
    m_stats.timings.build_h = seconds(t_start, t1);
    report_progress(params.progress, "vipss.build_h", 1.0);
    report_progress(params.progress, "vipss.init", 0.0);

    // Offsets: lambda0 + lambda_i; share the factor of G for equal values.
    std::vector<Scalar> lambdas;
    for (Scalar o : params.offsets) lambdas.push_back(lam + o);
    std::vector<LinearSolver> gf;
    for (Scalar l : lambdas) gf.push_back(sys.factor_g(l));
    detail::OffsetFamily<System, LinearSolver, Scalar> family(sys, lambdas, std::move(gf));
    Matrix V(N, family.count());
    m_stats.eigen_info = m_eigen.compute(family, V, params);
    if (m_stats.eigen_info != Info::Success && m_stats.eigen_info != Info::NoConvergence)
      throw NumericalError("loft::Vipss", "the eigen policy failed", m_stats.eigen_info);
    auto t2 = Clock::now();
    m_stats.timings.init = seconds(t1, t2);
    report_progress(params.progress, "vipss.init", 1.0);
    report_progress(params.progress, "vipss.optimize", 0.0);

    // H(lambda0) through a factor of S(lambda0).
    Index j0 = -1;
    for (std::size_t j = 0; j < lambdas.size(); ++j)
      if (lambdas[j] == lam) j0 = static_cast<Index>(j);
    // Keep only the factor of G0 + lambda0 I (the others would cost memory: n = 4000 gives
    // 128 MB per offset).
    LinearSolver g0 = j0 >= 0 ? family.release(j0) : sys.factor_g(lam);
    if (j0 < 0) family.release(0);
    const LinearSolver sfac = sys.factor_s_in_place(lam, g0);
    detail::InverseObjective<LinearSolver, Scalar> obj(sfac, static_cast<int>(d));

    Scalar best = std::numeric_limits<Scalar>::infinity();
    for (Index j = 0; j < V.cols(); ++j)
      for (Index i = 0; i < n; ++i) {
        auto seg = V.col(j).segment(i * d, d);
        const Scalar nrm = seg.norm();
        if (nrm > Scalar(0) && std::isfinite(static_cast<double>(nrm))) {
          seg /= nrm;
        } else {
          seg.setZero();
          seg(0) = 1;
        }
      }
    std::vector<OptimizerResult<Scalar>> results;
    using Obj = detail::InverseObjective<LinearSolver, Scalar>;
    if constexpr (detail::has_minimize_batch<Optimizer, Obj, Matrix, VipssParams<Scalar>>::value) {
      results = m_optimizer.minimize_batch(obj, V, params);
    } else {
      for (Index j = 0; j < V.cols(); ++j) {
        Vector gj = V.col(j);
        results.push_back(m_optimizer.minimize(obj, gj, params));
        V.col(j) = gj;
        report_progress(params.progress, "vipss.optimize", double(j + 1) / double(V.cols()));
      }
    }
    for (Index j = 0; j < V.cols(); ++j) {
      const OptimizerResult<Scalar>& r = results[static_cast<std::size_t>(j)];
      if (r.info == Info::NumericalIssue || r.info == Info::InvalidInput)
        throw NumericalError("loft::Vipss", "the optimiser failed", r.info);
      Vector gj = V.col(j), hg(N);
      for (Index i = 0; i < n; ++i) gj.segment(i * d, d).normalize();
      const Scalar e = obj.energy(gj, hg);
      m_stats.start_energies.push_back(e);
      if (e < best) {
        best = e;
        g = gj;
        b = hg;
        m_stats.iterations = r.iterations;
        m_stats.optimizer_info = r.info;
        m_stats.winning_start = j;
      }
    }
    energy_n = g.dot(b);
    auto t3 = Clock::now();
    m_stats.timings.optimize = seconds(t2, t3);
    report_progress(params.progress, "vipss.optimize", 1.0);
    report_progress(params.progress, "vipss.build_function", 0.0);

    // b = H g; (a; c, d) = -P^{-1} Q b; s = -lambda a (eq. 4.11).
    const Vector v1 = sys.m01_times(b);
    Vector v2 = Vector::Zero(d + 1);
    for (Index i = 0; i < n; ++i) v2.head(d) += b.segment(i * d, d);
    Vector x, y;
    sys.solve_p(v1, v2, lam, g0, x, y);
    a = -x;
    c = -y.head(d);
    dconst = -y(d);
    s = lam * x;
    m_stats.timings.build_function = seconds(t3, Clock::now());
    report_progress(params.progress, "vipss.build_function", 1.0);
  }

  LinearSolver m_solver{};
  EigenPolicy m_eigen{};
  Optimizer m_optimizer{};
  Info m_info = Info::NotComputed;
  PointMatrix m_normals;
  Vector m_values;
  Scalar m_energy = 0;
  Scalar m_scale = 1;
  VipssStats<Scalar> m_stats;
  Function m_function;
};

template <int Dim, class Scalar, class Kernel, class LinearSolver, class EigenPolicy,
          class Optimizer>
Vipss<Dim, Scalar, Kernel, LinearSolver, EigenPolicy, Optimizer>&
Vipss<Dim, Scalar, Kernel, LinearSolver, EigenPolicy, Optimizer>::compute_matrix(
    const Matrix& X, const VipssParams<Scalar>& params,
    std::chrono::steady_clock::time_point t_start) {
  using Index = Eigen::Index;
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const std::string where = "loft::Vipss::compute";
  const Index d = X.cols(), n_in = X.rows();
  if (n_in < d + 1)
    throw InvalidInput(where, "need at least Dim + 1 = " + std::to_string(d + 1) +
                                  " points for the linear polynomial part, got " +
                                  std::to_string(n_in));
  const Vector lo = X.colwise().minCoeff().transpose(), hi = X.colwise().maxCoeff().transpose();
  const Scalar diag = (hi - lo).norm();
  if (!(diag > Scalar(0))) throw InvalidInput(where, "all points are equal");

  // Duplicates.
  const std::vector<Index> rep =
      detail::duplicate_representatives(X, static_cast<double>(params.duplicate_tolerance * diag));
  std::vector<Index> unique, slot(static_cast<std::size_t>(n_in), -1);
  for (Index i = 0; i < n_in; ++i) {
    const Index r = rep[static_cast<std::size_t>(i)];
    if (r == i) {
      slot[static_cast<std::size_t>(i)] = static_cast<Index>(unique.size());
      unique.push_back(i);
    } else if (!params.merge_duplicates) {
      throw InvalidInput(where, "points " + std::to_string(r) + " and " + std::to_string(i) +
                                    " are duplicates (closer than duplicate_tolerance × "
                                    "bounding-box diagonal); set merge_duplicates to merge them");
    }
  }
  for (Index i = 0; i < n_in; ++i)
    slot[static_cast<std::size_t>(i)] =
        slot[static_cast<std::size_t>(rep[static_cast<std::size_t>(i)])];
  const Index n = static_cast<Index>(unique.size());
  if (n < d + 1)
    throw InvalidInput(where, "after merging duplicates " + std::to_string(n) +
                                  " points remain, fewer than Dim + 1 = " + std::to_string(d + 1));

  // Normalisation into [-1, 1]^d.
  const Vector shift = (lo + hi) / Scalar(2);
  const Scalar w = Scalar(2) / (hi - lo).maxCoeff();
  Matrix Xn(n, d);
  for (Index i = 0; i < n; ++i)
    Xn.row(i) = w * (X.row(unique[static_cast<std::size_t>(i)]) - shift.transpose());
  const Scalar lam = params.lambda * std::pow(w, Scalar(Kernel::homogeneity));
  m_scale = w;

  Vector g(d * n), s = Vector::Zero(n), a = Vector::Zero(n), b = Vector::Zero(d * n);
  Vector c = Vector::Zero(d);
  Scalar dconst = 0, energy_n = 0;
  m_stats.start_energies.clear();
  m_stats.winning_start = 0;
  m_stats.eigen_info = Info::Success;
  m_stats.optimizer_info = Info::Success;

  // Affine rank: points on a hyperplane give that hyperplane (appendix A.2).
  const Vector mean = Xn.colwise().mean().transpose();
  const Matrix centered = Xn.rowwise() - mean.transpose();
  Eigen::JacobiSVD<Matrix> svd(centered, Eigen::ComputeFullV);
  const Vector sv = svd.singularValues();
  const Scalar rank_tol = Scalar(1e-9) * sv(0);
  if (d >= 2 && sv(d - 2) <= rank_tol)
    throw InvalidInput(where,
                       "the points span an affine subspace of dimension < Dim - 1: no unique "
                       "implicit surface");
  report_progress(params.progress, "vipss.build_h", 0.0);
  if (d >= 2 && sv(d - 1) <= rank_tol) {
    Vector nv = svd.matrixV().col(d - 1);
    Index big = 0;
    nv.cwiseAbs().maxCoeff(&big);
    if (nv(big) < 0) nv = -nv;
    for (Index i = 0; i < n; ++i) g.segment(i * d, d) = nv;
    c = nv;
    dconst = -nv.dot(mean);
    m_stats.timings.build_h = seconds(t_start, Clock::now());
    report_progress(params.progress, "vipss.build_h", 1.0);
  } else {
    run_general(Xn, lam, params, g, s, a, b, c, dconst, energy_n, t_start);
  }

  // Orientation: f > 0 around the bounding box.
  PointMatrix Bm(n, d);
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < d; ++k) Bm(i, k) = b(i * d + k);
  PointMatrix centers = Xn;
  Point cp = c, zero_shift = Point::Zero(d);
  Function fn(centers, a, Bm, cp, dconst, zero_shift, Scalar(1));
  std::vector<Point> probes;
  for (Index k = 0; k < d; ++k)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      Point q = Point::Zero(d);
      q(k) = Scalar(1.5) * sgn;
      probes.push_back(q);
    }
  if (d <= 6)
    for (Index mask = 0; mask < (Index(1) << d); ++mask) {
      Point q(d);
      for (Index k = 0; k < d; ++k) q(k) = ((mask >> k) & 1) ? Scalar(1.5) : Scalar(-1.5);
      probes.push_back(q);
    }
  int votes = 0;
  Scalar sum = 0;
  for (const auto& q : probes) {
    const Scalar f = fn.value(q);
    votes += f > 0 ? 1 : (f < 0 ? -1 : 0);
    sum += f;
  }
  if (votes < 0 || (votes == 0 && sum < 0)) {
    g = -g;
    s = -s;
    a = -a;
    Bm = -Bm;
    cp = -cp;
    dconst = -dconst;
  }
  Point shift_p = shift;
  m_function = Function(centers, a, Bm, cp, dconst, shift_p, w);

  // Outputs in input order and coordinates.
  m_normals.resize(n_in, d);
  m_values.resize(n_in);
  for (Index i = 0; i < n_in; ++i) {
    const Index u = slot[static_cast<std::size_t>(i)];
    m_normals.row(i) = g.segment(u * d, d).transpose();
    m_values(i) = s(u) / w;
  }
  m_energy = energy_n * w;
  for (auto& e : m_stats.start_energies) e *= w;
  m_stats.timings.total = seconds(t_start, Clock::now());
  m_info = (m_stats.optimizer_info == Info::Success && m_stats.eigen_info == Info::Success)
               ? Info::Success
               : Info::NoConvergence;
  return *this;
}

}  // namespace loft

// The project's own build compiles the default VIPSS pipelines once (see
// docs/development.md) and declares them here so that other translation units do not.
#ifdef LOFT_VIPSS_EXTERN_TEMPLATES
extern template class loft::Vipss<2>;
extern template class loft::Vipss<3>;
#endif

#endif  // LOFT_VIPSS_VIPSS_HPP
