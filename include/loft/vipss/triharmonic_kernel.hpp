/// \file
/// \brief `loft::TriharmonicKernel`: the radial basis \f$\phi(x,y)=\|x-y\|^3\f$ of Duchon's
/// interpolant (dissertation eq. 4.4), and the kernel concept it models.
#ifndef LOFT_VIPSS_TRIHARMONIC_KERNEL_HPP
#define LOFT_VIPSS_TRIHARMONIC_KERNEL_HPP

#include <type_traits>

#include <Eigen/Core>

namespace loft {

namespace detail {
template <class T, class = void>
struct kernel_scalar {
  using type = T;
};
template <class T>
struct kernel_scalar<T, std::void_t<typename T::Scalar>> {
  using type = typename T::Scalar;
};
}  // namespace detail

/// The triharmonic radial kernel \f$\psi(r)=\|r\|^3\f$, \f$r=x-y\f$ (eq. 4.4), a model of the
/// *radial kernel concept* used by `loft::Vipss` and `loft::HermiteInterpolant`.
///
/// A radial kernel \f$\psi(r)=\varphi(\rho)\f$, \f$\rho=\|r\|\f$, provides static member templates
/// that accept a scalar or an `Eigen::Array` of distances (element-wise):
///
/// | member | value |
/// | --- | --- |
/// | `phi(rho)` | \f$\varphi(\rho)\f$ |
/// | `d1(rho)` | \f$\varphi'(\rho)/\rho\f$, so that \f$\nabla\psi(r)=\mathrm{d1}\,r\f$ |
/// | `d2(rho, rho_inv)` | \f$(\varphi''(\rho)-\varphi'(\rho)/\rho)/\rho^2\f$, so that the Hessian is \f$\nabla^2\psi(r)=\mathrm{d1}\,I+\mathrm{d2}\,rr^T\f$; `rho_inv` is \f$1/\rho\f$, or 0 at \f$\rho=0\f$, where `d2`\f$\cdot rr^T\f$ must vanish |
/// | `static constexpr int homogeneity` | \f$h\f$ with \f$\psi(wr)=w^h\psi(r)\f$ (appendix A.3: \f$\lambda\f$ scales by \f$w^h\f$) |
///
/// The kernel must be conditionally positive definite of order at most 2 (the polynomial part of
/// the interpolant is linear). For the triharmonic kernel \f$\varphi=\rho^3\f$,
/// \f$\mathrm{d1}=3\rho\f$, \f$\mathrm{d2}=3/\rho\f$ and \f$h=3\f$.
struct TriharmonicKernel {
  /// \f$\psi(wr)=w^3\psi(r)\f$.
  static constexpr int homogeneity = 3;
  /// \f$\varphi(\rho)=\rho^3\f$.
  template <class T>
  static T phi(const T& rho) {
    return rho * rho * rho;
  }
  /// \f$\varphi'(\rho)/\rho=3\rho\f$.
  template <class T>
  static T d1(const T& rho) {
    using S = typename detail::kernel_scalar<T>::type;
    return S(3) * rho;
  }
  /// \f$(\varphi''-\varphi'/\rho)/\rho^2=3/\rho\f$ (0 where `rho_inv` is 0).
  template <class T>
  static T d2(const T& /*rho*/, const T& rho_inv) {
    using S = typename detail::kernel_scalar<T>::type;
    return S(3) * rho_inv;
  }
};

}  // namespace loft

#endif  // LOFT_VIPSS_TRIHARMONIC_KERNEL_HPP
