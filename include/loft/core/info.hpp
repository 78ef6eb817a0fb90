/// \file
/// \brief The status enum `loft::Info` reported by loft's solvers.
#ifndef LOFT_CORE_INFO_HPP
#define LOFT_CORE_INFO_HPP

namespace loft {

/// Outcome of a numerical computation, in the manner of `Eigen::ComputationInfo`.
///
/// Solvers store the outcome of their last `compute()` and return it from `info()`. Bad input
/// and API misuse are not reported through `Info`: they throw a `loft::Error` instead.
enum class Info {
  Success,         ///< The computation succeeded.
  NotComputed,     ///< `compute()` has not been called (or was reset).
  NoConvergence,   ///< An iterative method stopped before meeting its tolerance.
  NumericalIssue,  ///< A factorisation or evaluation broke down (not positive definite, NaN, ...).
  InvalidInput  ///< The input was rejected; used by APIs that return a status instead of throwing.
};

/// A short English name for `info`, e.g. `"NoConvergence"`.
inline constexpr const char* to_string(Info info) noexcept {
  switch (info) {
    case Info::Success:
      return "Success";
    case Info::NotComputed:
      return "NotComputed";
    case Info::NoConvergence:
      return "NoConvergence";
    case Info::NumericalIssue:
      return "NumericalIssue";
    case Info::InvalidInput:
      return "InvalidInput";
  }
  return "Unknown";
}

}  // namespace loft

#endif  // LOFT_CORE_INFO_HPP
