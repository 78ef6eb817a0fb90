/// \file
/// \brief `loft::SphereLbfgs`: the default *optimiser policy* of `loft::Vipss` — L-BFGS for
/// eq. 4.9 on the product of unit spheres, in any dimension, through the normalised
/// parametrisation \f$g_i=u_i/\|u_i\|\f$.
#ifndef LOFT_VIPSS_SPHERE_LBFGS_HPP
#define LOFT_VIPSS_SPHERE_LBFGS_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "loft/core/info.hpp"
#include "loft/vipss/vipss_params.hpp"

namespace loft {

namespace detail {
/// Normalises each `dim`-block of `u` into `g`; returns false if a block is zero or not finite.
template <class Vec, class Out>
bool normalize_blocks(const Vec& u, Out& g, Eigen::Index dim) {
  const Eigen::Index n = u.size() / dim;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto nrm = u.segment(i * dim, dim).norm();
    if (!(nrm > 0) || !std::isfinite(static_cast<double>(nrm))) return false;
    g.segment(i * dim, dim) = u.segment(i * dim, dim) / nrm;
  }
  return true;
}
}  // namespace detail

/// Minimises \f$g^THg\f$ subject to \f$\|g_i\|=1\f$ (eq. 4.9) with L-BFGS on
/// \f$u\mapsto\hat g(u)^TH\hat g(u)\f$, \f$\hat g_i=u_i/\|u_i\|\f$, whose gradient
/// \f$2(I-\hat g_i\hat g_i^T)(H\hat g)_i/\|u_i\|\f$ is tangent to the spheres. Backtracking
/// Armijo line search; stops when the relative energy decrease per iteration falls below
/// `params.tolerance` twice in a row, or after `params.max_iterations`.
///
/// **Optimiser policy concept** (what `loft::Vipss` asks of its `Optimizer`):
/// `OptimizerResult<Scalar> minimize(const Objective& obj, Eigen::Ref<Vector> g,
/// const VipssParams<Scalar>& params)`, where `g` (`Dim·n`, point-major: \f$g_i\f$ is
/// `g.segment(i*Dim, Dim)`) holds unit start vectors on entry and must hold unit vectors on exit,
/// and `Objective` provides
///
/// | member | meaning |
/// | --- | --- |
/// | `Eigen::Index rows() const` | `N = Dim·n` |
/// | `int dim() const` | `Dim` |
/// | `Scalar energy(const Eigen::Ref<const Vector>& g, Eigen::Ref<Vector> hg) const` | returns \f$g^THg\f$ and sets `hg` \f$=Hg\f$ (the Euclidean gradient is `2 hg`) |
///
/// Models: this class. An optional `minimize_batch(obj, G, params)` (all starts as the columns of
/// `G`, returning one result per column) is used when present. This class's `minimize_batch`
/// stops clearly losing starts early (`VipssParams::drop_ratio`, `drop_after`; their result is
/// `NoConvergence`).
template <class Scalar_ = double>
class SphereLbfgs {
 public:
  using Scalar = Scalar_;                                                ///< floating-point type
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix

  /// \param memory number of L-BFGS correction pairs
  explicit SphereLbfgs(int memory = 10) : m_memory(std::max(1, memory)) {}

  /// The parametrised objective \f$F(u)=\hat g^TH\hat g\f$, \f$\hat g_i=u_i/\|u_i\|\f$, and its
  /// gradient `grad` \f$=\partial F/\partial u\f$; `ghat` and `hg` \f$=H\hat g\f$ are by-products.
  /// \return false if a block of `u` is zero or the energy is not finite
  template <class Objective>
  static bool objective(const Objective& obj, const Vector& u, Vector& ghat, Vector& hg,
                        Vector& grad, Scalar& f) {
    const Eigen::Index dim = obj.dim(), N = u.size();
    ghat.resize(N);
    hg.resize(N);
    grad.resize(N);
    if (!detail::normalize_blocks(u, ghat, dim)) return false;
    f = obj.energy(ghat, hg);
    for (Eigen::Index i = 0; i < N / dim; ++i) {
      const auto gi = ghat.segment(i * dim, dim);
      const auto hi = hg.segment(i * dim, dim);
      const Scalar nu = u.segment(i * dim, dim).norm();
      grad.segment(i * dim, dim) = Scalar(2) * (hi - gi.dot(hi) * gi) / nu;
    }
    return std::isfinite(static_cast<double>(f));
  }

  /// See the optimiser policy concept above.
  template <class Objective>
  OptimizerResult<Scalar> minimize(const Objective& obj, Eigen::Ref<Vector> g,
                                   const VipssParams<Scalar>& params) const {
    Matrix G = g;
    auto eval = [&obj](const Matrix& X, Matrix& HX) {
      for (Eigen::Index j = 0; j < X.cols(); ++j) {
        Vector hx(X.rows());
        obj.energy(X.col(j), hx);
        HX.col(j) = hx;
      }
    };
    const auto r = run(obj.dim(), G, eval, params);
    g = G.col(0);
    return r[0];
  }

  /// Optional batch form: all starts (columns of `G`, `Dim·n × J`) in lockstep, so that each
  /// round is one product with \f$H\f$ for every start. Needs `obj.apply(X, Y)` (\f$Y=HX\f$).
  template <class Objective>
  std::vector<OptimizerResult<Scalar>> minimize_batch(const Objective& obj, Eigen::Ref<Matrix> G,
                                                      const VipssParams<Scalar>& params) const {
    Matrix Gm = G;
    auto eval = [&obj](const Matrix& X, Matrix& HX) { obj.apply(X, HX); };
    auto r = run(obj.dim(), Gm, eval, params);
    G = Gm;
    return r;
  }

 private:
  struct Start {
    Vector u, gh, hg, grad, u_try, gh_try, dir;
    Matrix S, Y;
    Vector rho, alpha;
    int stored = 0, head = 0, small_steps = 0, ls = 0;
    Scalar f = 0, t = 1, slope = 0;
    bool active = true, pending = false;
    OptimizerResult<Scalar> res;
  };

  static void tangent_gradient(const Vector& u, const Vector& gh, const Vector& hg, Vector& grad,
                               Eigen::Index dim) {
    for (Eigen::Index i = 0; i < u.size() / dim; ++i) {
      const auto gi = gh.segment(i * dim, dim);
      const auto hi = hg.segment(i * dim, dim);
      grad.segment(i * dim, dim) =
          Scalar(2) * (hi - gi.dot(hi) * gi) / u.segment(i * dim, dim).norm();
    }
  }

  void direction(Start& s) const {
    s.dir = -s.grad;
    for (int k = 0; k < s.stored; ++k) {
      const int idx = (s.head - 1 - k + m_memory) % m_memory;
      s.alpha(idx) = s.rho(idx) * s.S.col(idx).dot(s.dir);
      s.dir.noalias() -= s.alpha(idx) * s.Y.col(idx);
    }
    if (s.stored > 0) {
      const int last = (s.head - 1 + m_memory) % m_memory;
      s.dir *= s.S.col(last).dot(s.Y.col(last)) / s.Y.col(last).squaredNorm();
    }
    for (int k = s.stored - 1; k >= 0; --k) {
      const int idx = (s.head - 1 - k + m_memory) % m_memory;
      const Scalar beta = s.rho(idx) * s.Y.col(idx).dot(s.dir);
      s.dir.noalias() += (s.alpha(idx) - beta) * s.S.col(idx);
    }
    s.slope = s.grad.dot(s.dir);
    if (!(s.slope < 0)) {
      s.dir = -s.grad;
      s.slope = -s.grad.squaredNorm();
      s.stored = 0;
      s.head = 0;
    }
    const Eigen::Index N = s.u.size();
    s.t = s.stored == 0 ? std::min(Scalar(1), Scalar(0.1) / std::sqrt(s.grad.squaredNorm() / N))
                        : Scalar(1);
    s.ls = 0;
  }

  // Stops the starts that are clearly losing (several starts in lockstep only): after
  // `params.drop_after` iterations, a start whose energy exceeds `params.drop_ratio` times the
  // least current energy of all starts. Energies only decrease, so such a start would have to
  // fall by far more than the leader does from then on to win.
  static void drop_losing(std::vector<Start>& st, const VipssParams<Scalar>& params) {
    if (st.size() < 2 || !(params.drop_ratio > Scalar(0))) return;
    Scalar best = std::numeric_limits<Scalar>::infinity();
    for (const auto& s : st)
      if (s.res.info != Info::NumericalIssue && std::isfinite(static_cast<double>(s.f)))
        best = std::min(best, s.f);
    if (!(best > Scalar(0)) || !std::isfinite(static_cast<double>(best))) return;
    for (auto& s : st)
      if (s.active && s.res.iterations >= params.drop_after && s.f > params.drop_ratio * best) {
        s.active = false;
        s.pending = false;
        s.res.info = Info::NoConvergence;
      }
  }

  template <class Eval>
  std::vector<OptimizerResult<Scalar>> run(Eigen::Index dim, Matrix& G, Eval&& eval,
                                           const VipssParams<Scalar>& params) const {
    using Index = Eigen::Index;
    const Index N = G.rows(), J = G.cols();
    std::vector<Start> st(static_cast<std::size_t>(J));
    Matrix X(N, J), HX(N, J);
    for (Index j = 0; j < J; ++j) {
      auto& s = st[static_cast<std::size_t>(j)];
      s.u = G.col(j);
      s.gh.resize(N);
      if (!detail::normalize_blocks(s.u, s.gh, dim)) {
        s.active = false;
        s.res.info = Info::NumericalIssue;
        s.gh = s.u;
      }
      X.col(j) = s.gh;
      s.S.resize(N, m_memory);
      s.Y.resize(N, m_memory);
      s.rho.resize(m_memory);
      s.alpha.resize(m_memory);
      s.grad.resize(N);
      s.res.info = s.active ? Info::NoConvergence : s.res.info;
    }
    eval(X, HX);
    for (Index j = 0; j < J; ++j) {
      auto& s = st[static_cast<std::size_t>(j)];
      if (!s.active) continue;
      s.hg = HX.col(j);
      s.f = s.gh.dot(s.hg);
      tangent_gradient(s.u, s.gh, s.hg, s.grad, dim);
      if (params.max_iterations == 0) s.active = false;
    }
    std::vector<Index> act;
    for (;;) {
      act.clear();
      for (Index j = 0; j < J; ++j) {
        auto& s = st[static_cast<std::size_t>(j)];
        if (!s.active) continue;
        if (!s.pending) {
          direction(s);
          if (!(s.slope < 0)) {  // zero gradient: stationary
            s.active = false;
            s.res.info = Info::Success;
            continue;
          }
          s.pending = true;
        }
        s.u_try = s.u + s.t * s.dir;
        s.gh_try.resize(N);
        if (!detail::normalize_blocks(s.u_try, s.gh_try, dim)) s.gh_try = s.gh;
        act.push_back(j);
      }
      if (act.empty()) break;
      drop_losing(st, params);
      act.erase(std::remove_if(act.begin(), act.end(),
                               [&](Index j) { return !st[static_cast<std::size_t>(j)].active; }),
                act.end());
      if (act.empty()) break;
      X.resize(N, static_cast<Index>(act.size()));
      HX.resize(N, X.cols());
      for (std::size_t a = 0; a < act.size(); ++a)
        X.col(static_cast<Index>(a)) = st[static_cast<std::size_t>(act[a])].gh_try;
      eval(X, HX);
      for (std::size_t a = 0; a < act.size(); ++a) {
        auto& s = st[static_cast<std::size_t>(act[a])];
        const Vector hg_try = HX.col(static_cast<Index>(a));
        const Scalar f_try = s.gh_try.dot(hg_try);
        if (std::isfinite(static_cast<double>(f_try)) &&
            f_try <= s.f + Scalar(1e-4) * s.t * s.slope) {
          s.pending = false;
          ++s.res.iterations;
          Vector grad_try(N);
          tangent_gradient(s.u_try, s.gh_try, hg_try, grad_try, dim);
          const Scalar decrease = s.f - f_try;
          s.S.col(s.head) = s.u_try - s.u;
          s.Y.col(s.head) = grad_try - s.grad;
          const Scalar sy = s.S.col(s.head).dot(s.Y.col(s.head));
          if (sy > std::numeric_limits<Scalar>::epsilon() * s.S.col(s.head).norm() *
                       s.Y.col(s.head).norm()) {
            s.rho(s.head) = Scalar(1) / sy;
            s.head = (s.head + 1) % m_memory;
            s.stored = std::min(s.stored + 1, m_memory);
          }
          s.u = s.u_try;
          s.gh = s.gh_try;
          s.hg = hg_try;
          s.grad = grad_try;
          s.f = f_try;
          // Keep |u_i| near 1 (the objective is scale invariant per block).
          bool rescale = false;
          for (Index i = 0; i < N / dim && !rescale; ++i) {
            const Scalar nu = s.u.segment(i * dim, dim).norm();
            rescale = nu > Scalar(4) || nu < Scalar(0.25);
          }
          if (rescale) {
            s.u = s.gh;
            tangent_gradient(s.u, s.gh, s.hg, s.grad, dim);
            s.stored = 0;
            s.head = 0;
          }
          if (decrease <=
              params.tolerance * std::max(std::abs(s.f), std::numeric_limits<Scalar>::min())) {
            if (++s.small_steps >= 2) {
              s.active = false;
              s.res.info = Info::Success;
            }
          } else {
            s.small_steps = 0;
          }
          if (s.res.iterations >= params.max_iterations) s.active = false;
        } else {
          s.t *= Scalar(0.5);
          if (++s.ls >= 60) {  // no decrease possible at working precision
            s.active = false;
            s.pending = false;
            s.res.info = Info::Success;
          }
        }
      }
    }
    std::vector<OptimizerResult<Scalar>> out;
    for (Index j = 0; j < J; ++j) {
      auto& s = st[static_cast<std::size_t>(j)];
      G.col(j) = s.gh;
      s.res.energy = s.f;
      out.push_back(s.res);
    }
    return out;
  }

  int m_memory = 10;
};

}  // namespace loft

#endif  // LOFT_VIPSS_SPHERE_LBFGS_HPP
