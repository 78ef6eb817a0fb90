/// \file
/// \brief `loft::PointwiseFunction`: adapts a per-point callable to the implicit-function concept.
#ifndef LOFT_SURFACE_POINTWISE_FUNCTION_HPP
#define LOFT_SURFACE_POINTWISE_FUNCTION_HPP

#include <utility>

#include <Eigen/Core>

namespace loft {

/// Wraps a callable `Scalar fn(const Eigen::Matrix<Scalar, Dim, 1>& x)` as a model of the
/// implicit-function concept (loft/surface/implicit_function.hpp). `fn` must be safe to call
/// concurrently (surfacing calls it from several threads).
///
/// \tparam Dim the dimension of the points (fixed)
/// \tparam Scalar the coordinate and value type
/// \tparam Fn the callable type
template <int Dim, class Scalar, class Fn>
class PointwiseFunction {
 public:
  /// A point, `Dim × 1`.
  using Point = Eigen::Matrix<Scalar, Dim, 1>;
  /// \param fn the per-point function
  explicit PointwiseFunction(Fn fn) : m_fn(std::move(fn)) {}
  /// The value at one point.
  Scalar value(const Point& x) const { return m_fn(x); }
  /// Writes `fn(Q.row(i))` into `values(i)`. \param Q `#Q × Dim` points \param values `#Q` out
  void evaluate(const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>>& Q,
                Eigen::Ref<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> values) const {
    for (Eigen::Index i = 0; i < Q.rows(); ++i) values(i) = m_fn(Point(Q.row(i).transpose()));
  }

 private:
  Fn m_fn;
};

/// Makes a `PointwiseFunction<Dim, Scalar, Fn>` from `fn`, e.g.
/// `auto sphere = loft::make_pointwise_function<3, double>([](const auto& x) { return x.norm() - 1;
/// });`
template <int Dim, class Scalar, class Fn>
PointwiseFunction<Dim, Scalar, Fn> make_pointwise_function(Fn fn) {
  return PointwiseFunction<Dim, Scalar, Fn>(std::move(fn));
}

}  // namespace loft

#endif  // LOFT_SURFACE_POINTWISE_FUNCTION_HPP
