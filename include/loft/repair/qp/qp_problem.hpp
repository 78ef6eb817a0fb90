/// \file
/// \brief `loft::QpProblem`: a dense strictly convex quadratic program with linear inequalities.
#ifndef LOFT_REPAIR_QP_QP_PROBLEM_HPP
#define LOFT_REPAIR_QP_QP_PROBLEM_HPP

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "loft/core/error.hpp"

namespace loft {

/// A quadratic program
/// \f[ \min_x \tfrac12 x^T H x + g^T x \quad \text{s.t.} \quad A x \ge b. \f]
///
/// This is the shape of the label-fixed problem of the curve-network repair (dissertation
/// eq. 3.8 with the constraints 3.6, and the 1D problems 3.12–3.13): `H` is twice the reduced
/// energy matrix (the Schur complement \f$N_p\f$ of eq. 3.8, block-diagonal over the planes),
/// `g` is zero or a linear term, and every row of `A x >= b` says that at an intersection vertex
/// the function of the chosen label exceeds the function of another label by the margin
/// \f$\varepsilon\f$.
///
/// The backends (`loft::ActiveSetQp`, `loft::AdmmQp`, or any model of the `QpBackend` concept,
/// see qp_backend.hpp) require `H` symmetric positive definite. A problem with `m = 0` rows is
/// allowed (unconstrained).
///
/// \tparam Scalar floating-point type
template <class Scalar>
struct QpProblem {
  /// Dense column vector.
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  /// Dense matrix.
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  Matrix H;  ///< `n × n` symmetric positive definite Hessian.
  Vector g;  ///< `n` linear term.
  Matrix A;  ///< `m × n` constraint matrix (row `i` is \f$a_i^T\f$).
  Vector b;  ///< `m` right-hand side: \f$a_i^T x \ge b_i\f$.

  /// The number of variables `n` (the size of `g`).
  Eigen::Index num_variables() const noexcept { return g.size(); }
  /// The number of inequality rows `m` (the size of `b`).
  Eigen::Index num_constraints() const noexcept { return b.size(); }

  /// Checks shapes and finiteness, and that `H` is symmetric to a relative tolerance of
  /// `1e-8 · max|H|`. Positive definiteness is checked by the backends (they report
  /// `Info::NumericalIssue`), not here.
  /// \throws loft::InvalidInput naming the field (`H`, `g`, `A` or `b`) and the bad entry
  void check() const {
    const char* where = "loft::QpProblem::check";
    const Eigen::Index n = g.size();
    if (H.rows() != n || H.cols() != n)
      throw InvalidInput(where,
                         "H is " + std::to_string(H.rows()) + " x " + std::to_string(H.cols()) +
                             ", expected n x n with n = " + std::to_string(n) + " (the size of g)");
    if (A.cols() != n && !(A.rows() == 0 && b.size() == 0))
      throw InvalidInput(where, "A has " + std::to_string(A.cols()) +
                                    " columns, expected n = " + std::to_string(n));
    if (A.rows() != b.size())
      throw InvalidInput(where, "A has " + std::to_string(A.rows()) + " rows but b has " +
                                    std::to_string(b.size()) + " entries");
    check_matrix(H, "H");
    check_matrix(g, "g");
    check_matrix(A, "A");
    check_matrix(b, "b");
    Scalar hmax(0);
    if (n > 0) hmax = H.cwiseAbs().maxCoeff();
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = j + 1; i < n; ++i)
        if (std::abs(H(i, j) - H(j, i)) > Scalar(1e-8) * hmax)
          throw InvalidInput(where, "H is not symmetric: H(" + std::to_string(i) + ", " +
                                        std::to_string(j) + ") != H(" + std::to_string(j) + ", " +
                                        std::to_string(i) + ")");
  }

  /// The objective \f$\tfrac12 x^T H x + g^T x\f$ at `x` (size `n`).
  template <class Derived>
  Scalar objective(const Eigen::MatrixBase<Derived>& x) const {
    return Scalar(0.5) * x.dot(H * x) + g.dot(x);
  }

  /// The largest constraint violation \f$\max_i \max(0, b_i - a_i^T x)\f$ at `x` (0 if `m = 0`).
  template <class Derived>
  Scalar max_violation(const Eigen::MatrixBase<Derived>& x) const {
    if (b.size() == 0) return Scalar(0);
    return std::max(Scalar(0), (b - A * x).maxCoeff());
  }

 private:
  template <class M>
  static void check_matrix(const M& m, const char* name) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i)
        if (!std::isfinite(static_cast<double>(m(i, j))))
          throw InvalidInput("loft::QpProblem::check", std::string(name) + "(" + std::to_string(i) +
                                                           ", " + std::to_string(j) +
                                                           ") is not finite");
  }
};

}  // namespace loft

#endif  // LOFT_REPAIR_QP_QP_PROBLEM_HPP
