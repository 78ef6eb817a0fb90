/// \file
/// \brief `loft::HermiteInterpolant`: Duchon's Hermite interpolant \f$f_{s,g}\f$ (dissertation
/// eq. 4.4) as a copyable value type with point and batch evaluation.
#ifndef LOFT_VIPSS_HERMITE_INTERPOLANT_HPP
#define LOFT_VIPSS_HERMITE_INTERPOLANT_HPP

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "loft/core/constants.hpp"
#include "loft/core/error.hpp"
#include "loft/core/parallel.hpp"
#include "loft/vipss/triharmonic_kernel.hpp"

namespace loft {

/// Duchon's Hermite interpolant (eq. 4.4)
/// \f[ f(x)=\tfrac1w\Big(\sum_i a_i\,\psi(\tilde x-\tilde x_i)-\sum_i b_i^T\nabla\psi(\tilde
/// x-\tilde x_i)
///      +c^T\tilde x+d\Big),\qquad \tilde x=w\,(x-t), \f]
/// where \f$-\nabla\psi(\tilde x-\tilde x_i)=D^{0,1}\varphi(\tilde x,\tilde x_i)\f$. The centers
/// \f$\tilde x_i\f$ and coefficients live in *normalised* coordinates (shift \f$t\f$, scale
/// \f$w\f$); the division by \f$w\f$ makes \f$f\f$ commute with the similarity (appendix A.3), so
/// \f$\nabla f\f$ at the data points is the unit normal in input coordinates as well.
///
/// It models the implicit-function concept of the surfacing module: `evaluate(Q, values)`.
///
/// \tparam Dim dimension, or `loft::Dynamic`
/// \tparam Scalar floating-point type
/// \tparam Kernel a radial kernel (see `loft::TriharmonicKernel`)
template <int Dim = 3, class Scalar = double, class Kernel = TriharmonicKernel>
class HermiteInterpolant {
 public:
  /// Column vector of size `Dim`.
  using Point = Eigen::Matrix<Scalar, Dim, 1>;
  /// `#P × Dim` matrix of points.
  using PointMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>;
  /// Column vector of dynamic size.
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// An empty interpolant (`num_centers() == 0`); `value()` of it is `c·x + d` = 0.
  HermiteInterpolant() : m_c(Point::Zero(Dim == Dynamic ? 0 : Dim)), m_shift(m_c) {}

  /// Builds the interpolant from its coefficients, all in normalised coordinates.
  /// \param centers `#C × Dim` normalised centers \f$\tilde x_i\f$
  /// \param a `#C` coefficients \f$a_i\f$
  /// \param b `#C × Dim` coefficients \f$b_i\f$ (row i)
  /// \param c `Dim` linear coefficients
  /// \param d constant term
  /// \param shift `Dim` shift \f$t\f$ of the normalisation
  /// \param scale scale \f$w>0\f$ of the normalisation
  /// \throws loft::InvalidInput on inconsistent sizes or a scale that is not positive and finite
  HermiteInterpolant(PointMatrix centers, Vector a, PointMatrix b, Point c, Scalar d, Point shift,
                     Scalar scale)
      : m_centers(std::move(centers)),
        m_a(std::move(a)),
        m_b(std::move(b)),
        m_c(std::move(c)),
        m_d(d),
        m_shift(std::move(shift)),
        m_scale(scale) {
    const Eigen::Index n = m_centers.rows(), dim = m_centers.cols();
    if (m_a.size() != n || m_b.rows() != n || m_b.cols() != dim || m_c.size() != dim ||
        m_shift.size() != dim)
      throw InvalidInput("loft::HermiteInterpolant", "coefficient sizes do not match the centers");
    if (!(scale > Scalar(0)) || !std::isfinite(static_cast<double>(scale)))
      throw InvalidInput("loft::HermiteInterpolant", "scale must be positive and finite");
  }

  /// Number of centers (data points).
  Eigen::Index num_centers() const noexcept { return m_centers.rows(); }
  /// The dimension of the domain.
  Eigen::Index dimension() const noexcept { return m_c.size(); }
  /// `#C × Dim` centers in normalised coordinates \f$\tilde x_i=w(x_i-t)\f$.
  const PointMatrix& centers() const noexcept { return m_centers; }
  /// `#C` coefficients \f$a_i\f$ (normalised coordinates).
  const Vector& a() const noexcept { return m_a; }
  /// `#C × Dim` coefficients \f$b_i\f$ (normalised coordinates).
  const PointMatrix& b() const noexcept { return m_b; }
  /// Linear coefficients \f$c\f$ (normalised coordinates).
  const Point& c() const noexcept { return m_c; }
  /// Constant \f$d\f$ (normalised coordinates).
  Scalar d() const noexcept { return m_d; }
  /// Normalisation shift \f$t\f$ (input coordinates).
  const Point& shift() const noexcept { return m_shift; }
  /// Normalisation scale \f$w\f$.
  Scalar scale() const noexcept { return m_scale; }

  /// \f$f(x)\f$ at one point.
  /// \param x point of size `Dim`
  /// \throws loft::InvalidInput if `x` has the wrong size
  template <class Derived>
  Scalar value(const Eigen::MatrixBase<Derived>& x) const {
    check_size(x.size(), "value");
    Point xt = (m_scale * (x.template cast<Scalar>() - m_shift)).eval();
    Scalar f = m_c.dot(xt) + m_d;
    for (Eigen::Index i = 0; i < num_centers(); ++i) {
      const Point r = xt - m_centers.row(i).transpose();
      const Scalar rho = r.norm();
      f += m_a(i) * Kernel::phi(rho) - Kernel::d1(rho) * m_b.row(i).dot(r.transpose());
    }
    return f / m_scale;
  }

  /// \f$\nabla f(x)\f$ at one point.
  /// \param x point of size `Dim`
  /// \throws loft::InvalidInput if `x` has the wrong size
  template <class Derived>
  Point gradient(const Eigen::MatrixBase<Derived>& x) const {
    check_size(x.size(), "gradient");
    Point xt = (m_scale * (x.template cast<Scalar>() - m_shift)).eval();
    Point g = m_c;
    for (Eigen::Index i = 0; i < num_centers(); ++i) {
      const Point r = xt - m_centers.row(i).transpose();
      const Scalar rho = r.norm();
      const Scalar rinv = rho > Scalar(0) ? Scalar(1) / rho : Scalar(0);
      const Scalar k1 = Kernel::d1(rho), k2 = Kernel::d2(rho, rinv);
      const Scalar rb = m_b.row(i).dot(r.transpose());
      g += (m_a(i) * k1 - k2 * rb) * r - k1 * m_b.row(i).transpose();
    }
    return g;
  }

  /// Batch evaluation of \f$f\f$: `values(q) = f(Q.row(q))`. Vectorised over the centers and
  /// split over `threads` threads (0: all cores) with `loft::parallel_for`.
  /// \param Q `#Q × Dim` query points
  /// \param values `#Q` output
  /// \param threads number of threads, 0 for all cores
  /// \throws loft::InvalidInput on mismatched sizes
  void evaluate(const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>>& Q,
                Eigen::Ref<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> values,
                int threads = 0) const {
    check_size(Q.cols(), "evaluate");
    if (values.size() != Q.rows())
      throw InvalidInput("loft::HermiteInterpolant::evaluate",
                         "values has size " + std::to_string(values.size()) + ", expected " +
                             std::to_string(Q.rows()));
    run_batch(
        Q, threads, [&](Eigen::Index q, Scalar f, const Point&) { values(q) = f; }, false);
  }

  /// Batch evaluation of \f$f\f$ and \f$\nabla f\f$ at `#Q × Dim` points `Q`.
  /// \param Q `#Q × Dim` query points
  /// \param values `#Q` output values
  /// \param gradients `#Q × Dim` output gradients
  /// \param threads number of threads, 0 for all cores
  /// \throws loft::InvalidInput on mismatched sizes
  void evaluate(const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>>& Q,
                Eigen::Ref<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> values,
                Eigen::Ref<Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>> gradients,
                int threads = 0) const {
    check_size(Q.cols(), "evaluate");
    if (values.size() != Q.rows() || gradients.rows() != Q.rows() || gradients.cols() != Q.cols())
      throw InvalidInput("loft::HermiteInterpolant::evaluate", "output sizes do not match Q");
    run_batch(
        Q, threads,
        [&](Eigen::Index q, Scalar f, const Point& g) {
          values(q) = f;
          gradients.row(q) = g.transpose();
        },
        true);
  }

 private:
  void check_size(Eigen::Index size, const char* what) const {
    if (size != dimension())
      throw InvalidInput(std::string("loft::HermiteInterpolant::") + what,
                         "point has dimension " + std::to_string(size) + ", expected " +
                             std::to_string(dimension()));
  }

  template <class Sink>
  void run_batch(const Eigen::Ref<const Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>>& Q, int threads,
                 Sink&& sink, bool with_gradient) const {
    using Array = Eigen::Array<Scalar, Eigen::Dynamic, 1>;
    const Eigen::Index n = num_centers(), dim = dimension();
    parallel_for(
        0, Q.rows(),
        [&](std::ptrdiff_t begin, std::ptrdiff_t end) {
          Array rho2(n), rho(n), rb(n), k1(n), w(n), rinv(n);
          Eigen::Array<Scalar, Eigen::Dynamic, Dim> R(n, dim);
          Point xt(dim), g(dim);
          for (std::ptrdiff_t q = begin; q < end; ++q) {
            xt = m_scale * (Q.row(q).transpose() - m_shift);
            Scalar f = m_c.dot(xt) + m_d;
            if (n > 0) {
              rho2.setZero();
              rb.setZero();
              for (Eigen::Index k = 0; k < dim; ++k) {
                R.col(k) = xt(k) - m_centers.col(k).array();
                rho2 += R.col(k).square();
                rb += R.col(k) * m_b.col(k).array();
              }
              rho = rho2.sqrt();
              k1 = Kernel::d1(rho);
              f += (m_a.array() * Kernel::phi(rho) - k1 * rb).sum();
              if (with_gradient) {
                rinv = (rho > Scalar(0)).select(rho.inverse(), Scalar(0));
                w = m_a.array() * k1 - Kernel::d2(rho, rinv) * rb;
                for (Eigen::Index k = 0; k < dim; ++k)
                  g(k) = m_c(k) + (w * R.col(k) - k1 * m_b.col(k).array()).sum();
              }
            } else if (with_gradient) {
              g = m_c;
            }
            sink(q, f / m_scale, g);
          }
        },
        threads, 256);
  }

  PointMatrix m_centers;
  Vector m_a;
  PointMatrix m_b;
  Point m_c;
  Scalar m_d = Scalar(0);
  Point m_shift;
  Scalar m_scale = Scalar(1);
};

}  // namespace loft

#endif  // LOFT_VIPSS_HERMITE_INTERPOLANT_HPP
