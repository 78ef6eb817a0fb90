/// \file
/// \brief `loft::NloptOptimizer`: an *optimiser policy* of `loft::Vipss` for eq. 4.9 in 3D on
/// NLopt's `LD_LBFGS` over spherical angles \f$(\theta_i,\phi_i)\f$, as the published VIPSS
/// program does. Needs the CMake target `loft::nlopt` (NLopt 2.7, LGPL-2.1+).
#ifndef LOFT_ADAPTERS_NLOPT_OPTIMIZER_HPP
#define LOFT_ADAPTERS_NLOPT_OPTIMIZER_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <nlopt.hpp>

#include "loft/core/constants.hpp"
#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/vipss/vipss_params.hpp"

namespace loft {

/// Minimises \f$g^THg\f$ subject to \f$\|g_i\|=1\f$ (eq. 4.9) for `Dim = 3` with NLopt's
/// low-storage BFGS (`nlopt::LD_LBFGS`) on the \f$2n\f$ spherical angles,
/// \f$g_i=(\sin\theta_i\cos\phi_i,\ \sin\theta_i\sin\phi_i,\ \cos\theta_i)\f$, with the exact
/// gradient \f$\partial E/\partial\theta_i=2(Hg)_i\cdot\partial g_i/\partial\theta_i\f$ and
/// likewise for \f$\phi_i\f$. This is the parametrisation of the published VIPSS program; the
/// default `loft::SphereLbfgs` works in any dimension instead.
///
/// Models the **optimiser policy concept** documented at `loft::SphereLbfgs` (no
/// `minimize_batch`). NLopt settings: `ftol_rel = params.tolerance`, `maxeval =
/// params.max_iterations` (NLopt counts *evaluations*; `OptimizerResult::iterations` is NLopt's
/// evaluation count), `vector_storage = memory`. `info` is `Success` when NLopt reports success,
/// a tolerance reached or round-off limited progress (the best point is kept), `NoConvergence`
/// when `maxeval` was reached, `NumericalIssue` on another NLopt failure.
///
/// \tparam Dim must be 3 or `loft::Dynamic` (then `obj.dim()` is checked at run time)
/// \tparam Scalar_ must be `double` (NLopt's type)
template <int Dim = 3, class Scalar_ = double>
class NloptOptimizer {
  static_assert(Dim == 3 || Dim == Dynamic,
                "loft::NloptOptimizer: spherical angles need Dim = 3 (use loft::SphereLbfgs or "
                "loft::LbfgsppOptimizer in other dimensions)");
  static_assert(std::is_same<Scalar_, double>::value,
                "loft::NloptOptimizer: only Scalar = double is supported (NLopt works in double)");

 public:
  using Scalar = Scalar_;                                   ///< floating-point type
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< dense vector

  /// \param memory L-BFGS correction pairs (NLopt's `vector_storage`; 0 = NLopt's heuristic)
  /// \throws loft::InvalidInput if `memory < 0`
  explicit NloptOptimizer(int memory = 10) : m_memory(memory) {
    if (memory < 0) throw InvalidInput("loft::NloptOptimizer::memory", "must be >= 0");
  }

  /// Unit vector of the angles \f$(\theta,\phi)\f$.
  static Eigen::Matrix<Scalar, 3, 1> from_angles(Scalar theta, Scalar phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
  }

  /// See the optimiser policy concept at `loft::SphereLbfgs`: `g` (`3n`, point-major) holds
  /// unit start vectors on entry and the optimised unit vectors on exit.
  /// \throws loft::InvalidInput if `obj.dim() != 3`, `g` does not match `obj.rows()`, or a
  ///   block of `g` is zero or not finite
  template <class Objective>
  OptimizerResult<Scalar> minimize(const Objective& obj, Eigen::Ref<Vector> g,
                                   const VipssParams<Scalar>& params) const {
    const std::string where = "loft::NloptOptimizer::minimize";
    if (obj.dim() != 3)
      throw InvalidInput(where, "spherical angles need dim() = 3, the objective has dim() = " +
                                    std::to_string(obj.dim()));
    const Eigen::Index N = obj.rows();
    if (g.size() != N || N % 3 != 0)
      throw InvalidInput(where, "start vector has " + std::to_string(g.size()) +
                                    " entries, the objective has rows() = " + std::to_string(N));
    const Eigen::Index n = N / 3;
    std::vector<double> x(static_cast<std::size_t>(2 * n));
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Matrix<Scalar, 3, 1> b = g.template segment<3>(i * 3);
      const Scalar nb = b.norm();
      if (!b.allFinite() || !(nb > 0))
        throw InvalidInput(where, "start vector g_" + std::to_string(i) + " is zero or not finite");
      x[static_cast<std::size_t>(2 * i)] = std::acos(std::clamp(b(2) / nb, -1.0, 1.0));
      x[static_cast<std::size_t>(2 * i + 1)] = std::atan2(b(1), b(0));
    }

    struct Data {
      const Objective& obj;
      Eigen::Index n;
      Vector gv, hg, best;
      double best_f;
      int evaluations;
    };
    Data data{obj, n, Vector(N), Vector(N), Vector(g), std::numeric_limits<double>::infinity(), 0};
    auto func = [](unsigned, const double* a, double* grad, void* p) -> double {
      Data& d = *static_cast<Data*>(p);
      ++d.evaluations;
      for (Eigen::Index i = 0; i < d.n; ++i)
        d.gv.template segment<3>(i * 3) = from_angles(a[2 * i], a[2 * i + 1]);
      const double f = d.obj.energy(d.gv, d.hg);
      if (grad) {
        for (Eigen::Index i = 0; i < d.n; ++i) {
          const double t = a[2 * i], ph = a[2 * i + 1];
          const Eigen::Vector3d dt(std::cos(t) * std::cos(ph), std::cos(t) * std::sin(ph),
                                   -std::sin(t));
          const Eigen::Vector3d dp(-std::sin(t) * std::sin(ph), std::sin(t) * std::cos(ph), 0.0);
          const Eigen::Vector3d h = d.hg.template segment<3>(i * 3);
          grad[2 * i] = 2.0 * h.dot(dt);
          grad[2 * i + 1] = 2.0 * h.dot(dp);
        }
      }
      if (f < d.best_f) {
        d.best_f = f;
        d.best = d.gv;
      }
      return f;
    };

    OptimizerResult<Scalar> res;
    if (params.max_iterations == 0) {
      Vector hg(N);
      g = data.best;
      for (Eigen::Index i = 0; i < n; ++i) g.template segment<3>(i * 3).normalize();
      res.energy = obj.energy(g, hg);
      res.info = Info::Success;
      return res;
    }
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(2 * n));
    opt.set_min_objective(func, &data);
    opt.set_ftol_rel(static_cast<double>(params.tolerance));
    opt.set_maxeval(params.max_iterations);
    opt.set_vector_storage(static_cast<unsigned>(m_memory));
    double fmin = 0;
    try {
      const nlopt::result r = opt.optimize(x, fmin);
      res.info = r == nlopt::MAXEVAL_REACHED || r == nlopt::MAXTIME_REACHED ? Info::NoConvergence
                                                                            : Info::Success;
    } catch (const nlopt::roundoff_limited&) {
      res.info = Info::Success;  // no further progress at working precision; best point kept
    } catch (const nlopt::forced_stop&) {
      res.info = Info::NumericalIssue;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception&) {
      res.info = Info::NumericalIssue;
    }
    res.iterations = data.evaluations;
    if (!std::isfinite(data.best_f)) {
      res.info = Info::NumericalIssue;
      return res;
    }
    g = data.best;
    res.energy = data.best_f;
    return res;
  }

 private:
  int m_memory = 10;
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_NLOPT_OPTIMIZER_HPP
