/// \file
/// \brief The implicit-function concept that surfacing accepts, and its detection traits.
///
/// A type `F` models the **implicit function** concept in `Dim` dimensions over `Scalar` when a
/// `const F&` provides
///
/// ```cpp
/// void evaluate(const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>>& Q,
///               Eigen::Ref<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> values) const;
/// ```
///
/// writing `f(Q.row(i))` into `values(i)` for the `#Q × Dim` query points `Q`. Extra defaulted
/// parameters are allowed. If `evaluate(Q, values, int threads)` also compiles, surfacing passes
/// its thread count there and makes one call per batch; otherwise it splits each batch into
/// chunks and calls `evaluate` concurrently from several threads, so `evaluate` must then be safe
/// to call concurrently on one object (true of any `const` member that touches no shared mutable
/// state).
///
/// Sign convention (loft-wide, VIPSS included): `f < 0` inside, `f > 0` outside; the zero level
/// set is the surface and mesh normals point towards increasing `f` (outwards).
///
/// Models: `loft::HermiteInterpolant<Dim, Scalar>` (the VIPSS function, loft/vipss.hpp),
/// `loft::PointwiseFunction<Dim, Scalar, Fn>` (wraps a per-point lambda,
/// pointwise_function.hpp).
#ifndef LOFT_SURFACE_IMPLICIT_FUNCTION_HPP
#define LOFT_SURFACE_IMPLICIT_FUNCTION_HPP

#include <type_traits>
#include <utility>

#include <Eigen/Core>

namespace loft {

namespace detail {
template <class F, class Scalar, int Dim, class = void>
struct is_implicit_function_impl : std::false_type {};
template <class F, class Scalar, int Dim>
struct is_implicit_function_impl<
    F, Scalar, Dim,
    std::void_t<decltype(std::declval<const F&>().evaluate(
        std::declval<const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>>&>(),
        std::declval<Eigen::Ref<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>>()))>> : std::true_type {
};

template <class F, class Scalar, int Dim, class = void>
struct has_threaded_evaluate_impl : std::false_type {};
template <class F, class Scalar, int Dim>
struct has_threaded_evaluate_impl<
    F, Scalar, Dim,
    std::void_t<decltype(std::declval<const F&>().evaluate(
        std::declval<const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>>&>(),
        std::declval<Eigen::Ref<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>>(), 1))>>
    : std::true_type {};
}  // namespace detail

/// True when `F` models the implicit-function concept in `Dim` dimensions over `Scalar`.
template <class F, class Scalar, int Dim>
inline constexpr bool is_implicit_function_v =
    detail::is_implicit_function_impl<F, Scalar, Dim>::value;

/// True when `F::evaluate` also takes a thread count as third argument.
template <class F, class Scalar, int Dim>
inline constexpr bool has_threaded_evaluate_v =
    detail::has_threaded_evaluate_impl<F, Scalar, Dim>::value;

}  // namespace loft

#endif  // LOFT_SURFACE_IMPLICIT_FUNCTION_HPP
