/// \file
/// \brief The `QpBackend` concept: how the repair pipeline solves its label-fixed QPs.
///
/// A QP backend solves a `loft::QpProblem` (strictly convex, \f$A x \ge b\f$). The greedy label
/// solver and `loft::BranchAndBoundLabels` take the backend as a template parameter (a
/// compile-time policy) and hold an instance of it, so a backend may keep state between solves
/// (factorisations, the last active set).
///
/// | member | required | meaning |
/// | --- | --- | --- |
/// | `using Scalar` | yes | the floating-point type of the problems it solves |
/// | `Info solve(const QpProblem<Scalar>& qp, Eigen::Ref<Eigen::Matrix<Scalar, -1, 1>> x)` | yes | solve; `x` (size `n`) is the warm-start hint on entry and the solution on exit; returns `Info::Success`, `Info::InvalidInput` (infeasible), `Info::NumericalIssue` (`H` not positive definite, breakdown) or `Info::NoConvergence` |
/// | `int iterations() const` | no | iterations of the last solve |
/// | `const std::vector<int>& active_set() const` | no | rows of `A` active at the solution |
/// | `const Eigen::Matrix<Scalar, -1, 1>& multipliers() const` | no | `m` Lagrange multipliers \f$\lambda \ge 0\f$ with \f$H x + g = A^T \lambda\f$ |
/// | `static constexpr bool direct_label_dual` | no | `true`: under `LabelQpMethod::Auto`, `loft::LabelQpSolver` solves the repair's label-fixed duals by its own Lawson–Hanson method (`LabelQpMethod::Direct`) and calls the backend only if that breaks down; absent or `false`: the backend solves every working-set dual (`LabelQpMethod::Backend`) |
///
/// Models: `loft::ActiveSetQp` (dense dual active set, the default) and `loft::AdmmQp`
/// (OSQP-style ADMM with polishing). docs/qp.md shows how to write one.
///
/// `loft::is_qp_backend_v<B>` tells whether `B` models the concept, `LOFT_ASSERT_QP_BACKEND(B)`
/// fails compilation with a readable message when it does not, and the `has_*_v` traits tell
/// which optional members are present (`loft::qp_iterations(b)` etc. read them, or return a
/// neutral value). A capability is always read from such a documented member, never from the
/// backend's type (docs/concepts.md, section 5).
#ifndef LOFT_REPAIR_QP_QP_BACKEND_HPP
#define LOFT_REPAIR_QP_QP_BACKEND_HPP

#include <type_traits>
#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
#include <concepts>
#endif
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/info.hpp"
#include "loft/repair/qp/qp_problem.hpp"

namespace loft {

namespace detail {
template <class B, class = void>
struct is_qp_backend_impl : std::false_type {};

template <class B>
struct is_qp_backend_impl<
    B, std::void_t<
           typename B::Scalar,
           decltype(std::declval<B&>().solve(
               std::declval<const QpProblem<typename B::Scalar>&>(),
               std::declval<Eigen::Ref<Eigen::Matrix<typename B::Scalar, Eigen::Dynamic, 1>>>()))>>
    : std::is_same<
          decltype(std::declval<B&>().solve(
              std::declval<const QpProblem<typename B::Scalar>&>(),
              std::declval<Eigen::Ref<Eigen::Matrix<typename B::Scalar, Eigen::Dynamic, 1>>>())),
          Info> {};

template <class B, class = void>
struct direct_label_dual_impl : std::false_type {};

template <class B>
struct direct_label_dual_impl<B, std::void_t<decltype(B::direct_label_dual)>>
    : std::bool_constant<static_cast<bool>(B::direct_label_dual)> {};

template <class B, class = void>
struct has_iterations_impl : std::false_type {};
template <class B>
struct has_iterations_impl<B, std::void_t<decltype(std::declval<const B&>().iterations())>>
    : std::true_type {};

template <class B, class = void>
struct has_active_set_impl : std::false_type {};
template <class B>
struct has_active_set_impl<B, std::void_t<decltype(std::declval<const B&>().active_set())>>
    : std::true_type {};

template <class B, class = void>
struct has_multipliers_impl : std::false_type {};
template <class B>
struct has_multipliers_impl<B, std::void_t<decltype(std::declval<const B&>().multipliers())>>
    : std::true_type {};
}  // namespace detail

/// True when `B` models the `QpBackend` concept (see the file documentation).
template <class B>
inline constexpr bool is_qp_backend_v = detail::is_qp_backend_impl<B>::value;

/// True when the backend `B` has the optional `int iterations() const`.
template <class B>
inline constexpr bool has_iterations_v = detail::has_iterations_impl<B>::value;
/// True when the backend `B` has the optional `active_set() const`.
template <class B>
inline constexpr bool has_active_set_v = detail::has_active_set_impl<B>::value;
/// True when the backend `B` has the optional `multipliers() const`.
template <class B>
inline constexpr bool has_multipliers_v = detail::has_multipliers_impl<B>::value;

/// True when the backend `B` declares the optional `static constexpr bool direct_label_dual =
/// true` (see the concept table): `LabelQpMethod::Auto` then takes `LabelQpMethod::Direct`.
template <class B>
inline constexpr bool has_direct_label_dual_v = detail::direct_label_dual_impl<B>::value;

/// The iterations of the last solve of `backend`, or -1 when it has no `iterations()`.
template <class B>
int qp_iterations(const B& backend) {
  if constexpr (has_iterations_v<B>)
    return static_cast<int>(backend.iterations());
  else
    return (void)backend, -1;
}

#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
/// C++20 concept form of the `QpBackend` requirements (file documentation).
template <class B>
concept QpBackend = requires(B& b, const QpProblem<typename B::Scalar>& qp,
                             Eigen::Ref<Eigen::Matrix<typename B::Scalar, Eigen::Dynamic, 1>> x) {
  typename B::Scalar;
  { b.solve(qp, x) } -> std::same_as<Info>;
};
#endif

}  // namespace loft

/// Fails compilation with a readable message when `B` does not model the `QpBackend` concept.
#define LOFT_ASSERT_QP_BACKEND(B)                                              \
  static_assert(                                                               \
      ::loft::is_qp_backend_v<B>,                                              \
      "loft: this type does not model the QpBackend concept; it needs `using " \
      "Scalar` and `loft::Info solve(const loft::QpProblem<Scalar>&, "         \
      "Eigen::Ref<Eigen::Matrix<Scalar, -1, 1>> x)` (see loft/repair/qp/qp_backend.hpp)")

#endif  // LOFT_REPAIR_QP_QP_BACKEND_HPP
