/// \file
/// \brief `loft::LbfgsppOptimizer`: an *optimiser policy* of `loft::Vipss` for eq. 4.9 on
/// LBFGS++ (`LBFGSpp::LBFGSSolver`, MIT), in any dimension, through the normalised
/// parametrisation \f$g_i=u_i/\|u_i\|\f$. Needs the CMake target `loft::lbfgspp`.
#ifndef LOFT_ADAPTERS_LBFGSPP_OPTIMIZER_HPP
#define LOFT_ADAPTERS_LBFGSPP_OPTIMIZER_HPP

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <LBFGS.h>
#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/vipss/vipss_params.hpp"

namespace loft {

namespace detail {
/// Checks an optimiser's start `g` against the objective: size `obj.rows()`, a multiple of
/// `dim`, finite, no zero block.
/// \throws loft::InvalidInput naming `where` and the offending block
template <class Vec>
void check_unit_start(const Vec& g, Eigen::Index rows, Eigen::Index dim, const std::string& where) {
  if (dim < 1) throw InvalidInput(where, "objective dim() must be >= 1");
  if (g.size() != rows || rows % dim != 0)
    throw InvalidInput(where, "start vector has " + std::to_string(g.size()) +
                                  " entries, the objective has rows() = " + std::to_string(rows) +
                                  " and dim() = " + std::to_string(dim));
  for (Eigen::Index i = 0; i < rows / dim; ++i) {
    const auto b = g.segment(i * dim, dim);
    if (!b.allFinite() || !(b.norm() > 0))
      throw InvalidInput(where, "start vector g_" + std::to_string(i) + " is zero or not finite");
  }
}
}  // namespace detail

/// Minimises \f$g^THg\f$ subject to \f$\|g_i\|=1\f$ (eq. 4.9) with LBFGS++ on
/// \f$F(u)=\hat g(u)^TH\hat g(u)/F_0\f$, \f$\hat g_i=u_i/\|u_i\|\f$, whose gradient
/// \f$2(I-\hat g_i\hat g_i^T)(H\hat g)_i/(\|u_i\|F_0)\f$ is tangent to the spheres (\f$F_0\f$ the
/// start energy, so that LBFGS++'s absolute-or-relative tests are relative to it). Same
/// parametrisation as the default `loft::SphereLbfgs`, with LBFGS++'s backtracking line search
/// under the Wolfe condition (`LBFGS_LINESEARCH_BACKTRACKING_WOLFE`).
///
/// Models the **optimiser policy concept** documented at `loft::SphereLbfgs` (no
/// `minimize_batch`: the starts run one after another). Stops when the energy decrease over one
/// iteration is at most `params.tolerance` \f$\cdot F_0\f$ (LBFGS++'s `past = 1`, `delta`), after
/// `params.max_iterations`, or when the line search can make no more progress at working
/// precision (LBFGS++ throws; the best point seen is kept and `info` is `Success`).
/// When the line search gives up while the energy still drops by more than the tolerance, LBFGS++
/// is restarted from the best point (at most 20 times). `OptimizerResult::iterations` sums
/// LBFGS++'s iteration counts, counting a run that ended in a line-search failure by its
/// evaluations that lowered the energy.
///
/// \tparam Scalar_ floating-point type (LBFGS++ is templated on it)
template <class Scalar_ = double>
class LbfgsppOptimizer {
  static_assert(std::is_floating_point<Scalar_>::value,
                "loft::LbfgsppOptimizer: Scalar must be a floating-point type");

 public:
  using Scalar = Scalar_;                                   ///< floating-point type
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< dense vector

  /// \param memory number of L-BFGS correction pairs (LBFGS++'s `m`)
  /// \param max_linesearch trial steps per line search (LBFGS++'s `max_linesearch`)
  /// \throws loft::InvalidInput if `memory < 1` or `max_linesearch < 1`
  explicit LbfgsppOptimizer(int memory = 10, int max_linesearch = 40)
      : m_memory(memory), m_max_linesearch(max_linesearch) {
    if (memory < 1) throw InvalidInput("loft::LbfgsppOptimizer::memory", "must be >= 1");
    if (max_linesearch < 1)
      throw InvalidInput("loft::LbfgsppOptimizer::max_linesearch", "must be >= 1");
  }

  /// See the optimiser policy concept at `loft::SphereLbfgs`: `g` (`Dim·n`, point-major) holds
  /// unit start vectors on entry and the optimised unit vectors on exit.
  /// \return the final energy \f$g^THg\f$, the iterations and `Success` / `NoConvergence`
  ///   (iteration cap reached)
  /// \throws loft::InvalidInput if `g` does not match `obj.rows()` / `obj.dim()`, or a block of
  ///   `g` is zero or not finite
  template <class Objective>
  OptimizerResult<Scalar> minimize(const Objective& obj, Eigen::Ref<Vector> g,
                                   const VipssParams<Scalar>& params) const {
    const std::string where = "loft::LbfgsppOptimizer::minimize";
    const Eigen::Index dim = obj.dim(), N = obj.rows();
    detail::check_unit_start(g, N, dim, where);
    const Eigen::Index n = N / dim;
    for (Eigen::Index i = 0; i < n; ++i) g.segment(i * dim, dim).normalize();

    OptimizerResult<Scalar> res;
    Vector hg(N);
    const Scalar f0 = obj.energy(g, hg);
    if (!std::isfinite(static_cast<double>(f0)))
      throw InvalidInput(where, "the energy at the start vector is not finite");
    res.energy = f0;
    if (params.max_iterations == 0 || !(f0 > Scalar(0))) {  // nothing to do (f >= 0: PSD H)
      res.info = Info::Success;
      return res;
    }

    struct Functor {
      const Objective& obj;
      Eigen::Index dim, n;
      Scalar scale;
      Vector ghat, hg;
      Vector best;
      Scalar best_f = std::numeric_limits<Scalar>::infinity();
      int improvements = 0;
      Scalar operator()(const Vector& u, Vector& grad) {
        grad.setZero(u.size());
        for (Eigen::Index i = 0; i < n; ++i) {
          const Scalar nu = u.segment(i * dim, dim).norm();
          if (!(nu > 0) || !std::isfinite(static_cast<double>(nu)))
            return std::numeric_limits<Scalar>::infinity();  // the line search backs off
          ghat.segment(i * dim, dim) = u.segment(i * dim, dim) / nu;
        }
        const Scalar f = obj.energy(ghat, hg);
        if (!std::isfinite(static_cast<double>(f))) return std::numeric_limits<Scalar>::infinity();
        for (Eigen::Index i = 0; i < n; ++i) {
          const auto gi = ghat.segment(i * dim, dim);
          const auto hi = hg.segment(i * dim, dim);
          grad.segment(i * dim, dim) =
              (Scalar(2) * scale / u.segment(i * dim, dim).norm()) * (hi - gi.dot(hi) * gi);
        }
        if (f < best_f) {
          best_f = f;
          best = ghat;
          ++improvements;
        }
        return scale * f;
      }
    };
    Functor fun{obj, dim, n, Scalar(1) / f0, Vector(N), Vector(N), Vector(g), f0, 0};

    LBFGSpp::LBFGSParam<Scalar> lp;
    lp.m = m_memory;
    lp.epsilon = Scalar(0);
    lp.epsilon_rel = Scalar(0);
    lp.past = 1;
    lp.delta = params.tolerance;
    lp.max_iterations = params.max_iterations;
    lp.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_WOLFE;
    lp.max_linesearch = m_max_linesearch;
    LBFGSpp::LBFGSSolver<Scalar> solver(lp);
    // LBFGS++'s backtracking line search can give up (it throws) before the energy has settled,
    // e.g. when the Wolfe condition asks for a longer step; restart from the best point while that
    // still lowers the energy by more than the tolerance.
    res.info = Info::Success;
    for (int restart = 0; restart < 20; ++restart) {
      Vector u = fun.best;
      const Scalar f_before = fun.best_f;
      const int left = params.max_iterations - res.iterations;
      if (left <= 0) {
        res.info = Info::NoConvergence;
        break;
      }
      lp.max_iterations = left;
      const int improvements_before = fun.improvements;
      Scalar fx = 0;
      try {
        const int it = solver.minimize(fun, u, fx);
        res.iterations += it;
        if (it >= left) res.info = Info::NoConvergence;
        break;                  // LBFGS++'s own stopping test (or the cap) ended the run
      } catch (const Error&) {  // the objective's own errors pass through
        throw;
      } catch (const std::runtime_error&) {  // line search exhausted
      } catch (const std::logic_error&) {    // not a descent direction
      }
      res.iterations += fun.improvements - improvements_before;
      if (!(f_before - fun.best_f > params.tolerance * f_before)) break;  // no real progress
    }
    g = fun.best;
    res.energy = fun.best_f;
    return res;
  }

 private:
  int m_memory = 10;
  int m_max_linesearch = 40;
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_LBFGSPP_OPTIMIZER_HPP
