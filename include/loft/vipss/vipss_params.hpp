/// \file
/// \brief `loft::VipssParams`: the parameters of `loft::Vipss`; `loft::VipssTimings` and
/// `loft::VipssStats`: what a run reports.
#ifndef LOFT_VIPSS_VIPSS_PARAMS_HPP
#define LOFT_VIPSS_VIPSS_PARAMS_HPP

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/core/progress.hpp"

namespace loft {

/// Parameters of `loft::Vipss::compute`. A plain struct with defaults; `check()` throws
/// `loft::InvalidInput` whose `where()` names the bad field.
template <class Scalar = double>
struct VipssParams {
  /// \f$\lambda\ge0\f$ of eqs. 4.1/4.10 in the *input* coordinates: 0 interpolates, larger values
  /// approximate (noise). Internally \f$\tilde\lambda=w^3\lambda\f$ for the normalisation scale
  /// \f$w\f$ (appendix A.3).
  Scalar lambda = Scalar(0);
  /// Threads of loft's own loops (matrix assembly, batch evaluation); 0 = all cores. Eigen's
  /// products use OpenMP threads (`OMP_NUM_THREADS`) when loft is built with OpenMP.
  int threads = 0;
  /// Optional progress/cancel callback; stages `vipss.build_h`, `vipss.init`, `vipss.optimize`,
  /// `vipss.build_function`.
  ProgressCallback progress;
  /// Two points closer than `duplicate_tolerance` × bounding-box diagonal are duplicates.
  Scalar duplicate_tolerance = Scalar(1e-10);
  /// false: duplicates throw `loft::InvalidInput` naming their indices; true: each cluster of
  /// duplicates is merged into its lowest-index point (outputs still have one row per input point).
  bool merge_duplicates = false;
  /// Maximum optimiser iterations per start.
  int max_iterations = 3000;
  /// Optimiser stop: relative energy decrease per iteration below this.
  Scalar tolerance = Scalar(1e-10);
  /// Lockstep starts (one per offset): after `drop_after` iterations a start whose energy exceeds
  /// `drop_ratio` × the least current energy among the starts is stopped (it keeps its energy and
  /// can still win only if it is the least). 0 disables dropping. The published program's final
  /// per-offset energies differ by factors of 1.3–4 (planck 2000: 1488 / 861 / 863 / 501 / 383).
  Scalar drop_ratio = Scalar(1.3);
  /// Iterations a start runs before it may be dropped (see `drop_ratio`).
  int drop_after = 20;
  /// Initialisation offsets \f$\lambda_i\f$ added to \f$\tilde\lambda\f$ (section 4.4.1), in the
  /// normalised coordinates (data scaled into the \f$[-1,1]^d\f$ cube). One optimisation per
  /// offset.
  std::vector<Scalar> offsets{Scalar(0), Scalar(0.001), Scalar(0.01), Scalar(0.1), Scalar(1)};
  /// Relative residual \f$\|Sv-\theta v\|\le\epsilon\theta\f$ of iterative eigen policies.
  Scalar eigen_tolerance = Scalar(1e-8);
  /// Maximum operator applications of iterative eigen policies.
  int eigen_max_iterations = 2000;

  /// \throws loft::InvalidInput naming the field that is out of range
  void check() const {
    auto bad = [](const char* field, const std::string& msg) {
      throw InvalidInput(std::string("loft::VipssParams::") + field, msg);
    };
    if (!(lambda >= Scalar(0)) || !std::isfinite(static_cast<double>(lambda)))
      bad("lambda", "must be finite and >= 0");
    if (threads < 0) bad("threads", "must be >= 0 (0 = all cores)");
    if (!(duplicate_tolerance >= Scalar(0)) || !(duplicate_tolerance < Scalar(1)))
      bad("duplicate_tolerance", "must lie in [0, 1)");
    if (max_iterations < 0) bad("max_iterations", "must be >= 0");
    if (!(tolerance >= Scalar(0))) bad("tolerance", "must be >= 0");
    if (!(drop_ratio == Scalar(0) || drop_ratio >= Scalar(1)) ||
        !std::isfinite(static_cast<double>(drop_ratio)))
      bad("drop_ratio", "must be 0 (off) or finite and >= 1");
    if (drop_after < 0) bad("drop_after", "must be >= 0");
    if (offsets.empty()) bad("offsets", "needs at least one offset");
    for (Scalar o : offsets)
      if (!(o >= Scalar(0)) || !std::isfinite(static_cast<double>(o)))
        bad("offsets", "every offset must be finite and >= 0");
    if (!(eigen_tolerance > Scalar(0))) bad("eigen_tolerance", "must be > 0");
    if (eigen_max_iterations < 1) bad("eigen_max_iterations", "must be >= 1");
  }
};

/// Wall-clock seconds of the stages of `loft::Vipss::compute`.
struct VipssTimings {
  double build_h = 0;         ///< assembling the kernel blocks and H (eq. 4.10)
  double init = 0;            ///< smallest eigenvectors for every offset (section 4.4.1)
  double optimize = 0;        ///< optimisation of eq. 4.9 from every start
  double build_function = 0;  ///< s (eq. 4.11) and the coefficients of eq. 4.4
  double total = 0;           ///< the whole `compute`
};

/// Statistics of one `loft::Vipss::compute` (`loft::Vipss::stats()`).
template <class Scalar = double>
struct VipssStats {
  /// Optimiser iterations of the winning start (0 when the points lie on a hyperplane).
  int iterations = 0;
  /// Final energy of each start, one per offset, in the input coordinates (empty when the points
  /// lie on a hyperplane).
  std::vector<Scalar> start_energies;
  /// Index of the offset whose start won.
  Eigen::Index winning_start = 0;
  /// Status the eigen policy returned (`NoConvergence`: its best approximations were used).
  Info eigen_info = Info::NotComputed;
  /// Status the optimiser returned for the winning start (`NoConvergence`: the iteration cap was
  /// hit or the start was dropped).
  Info optimizer_info = Info::NotComputed;
  /// Wall-clock seconds per stage.
  VipssTimings timings;
};

/// What an optimiser policy reports for one start.
template <class Scalar = double>
struct OptimizerResult {
  Info info = Info::NotComputed;  ///< Success, or NoConvergence when the iteration cap was hit
  int iterations = 0;             ///< iterations used
  Scalar energy = Scalar(0);      ///< final \f$g^THg\f$ (in the operator's coordinates)
};

}  // namespace loft

#endif  // LOFT_VIPSS_VIPSS_PARAMS_HPP
