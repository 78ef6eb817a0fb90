/// \file
/// \brief `loft::labels`: the labelling of a vector function at an offset (eq. 2.2).
#ifndef LOFT_CORE_LABELS_HPP
#define LOFT_CORE_LABELS_HPP

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "loft/core/error.hpp"

namespace loft {

namespace detail {
/// Label of row `v` of `F` at offset `c`: the lowest index among the maxima of `F(v,i) + c_i`.
template <class DerivedF, class DerivedC>
inline int label_of(const Eigen::MatrixBase<DerivedF>& F, const Eigen::MatrixBase<DerivedC>& c,
                    Eigen::Index v) {
  int best = 0;
  auto best_value = F(v, 0) + c(0);
  for (Eigen::Index i = 1; i < F.cols(); ++i) {
    const auto x = F(v, i) + c(i);
    if (x > best_value) {
      best_value = x;
      best = static_cast<int>(i);
    }
  }
  return best;
}

/// Throws unless `F` (`#V × n`, n ≥ 1) and `c` (n entries) are finite and of matching sizes.
template <class DerivedF, class DerivedC>
void check_labels_input(const Eigen::MatrixBase<DerivedF>& F, const Eigen::MatrixBase<DerivedC>& c,
                        const std::string& where) {
  if (F.cols() < 1) throw InvalidInput(where, "F has no columns (need at least one label)");
  if (c.size() != F.cols())
    throw InvalidInput(where, "offset vector c has " + std::to_string(c.size()) +
                                  " entries, F has " + std::to_string(F.cols()) + " columns");
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (!std::isfinite(static_cast<double>(c(i))))
      throw InvalidInput(where, "offset c(" + std::to_string(i) + ") is not finite");
  for (Eigen::Index v = 0; v < F.rows(); ++v)
    for (Eigen::Index i = 0; i < F.cols(); ++i)
      if (!std::isfinite(static_cast<double>(F(v, i))))
        throw InvalidInput(where,
                           "F(" + std::to_string(v) + ", " + std::to_string(i) + ") is not finite");
}
}  // namespace detail

/// The label of every vertex at offset `c` (dissertation eq. 2.2):
/// \f$\mathrm{Label}(c, v) = \arg\max_i F(v, i) + c_i\f$.
///
/// Tie rule: when several labels share the maximum, the LOWEST index wins. The rule is
/// deterministic and is used by every loft function that labels vertices.
///
/// \param F `#V × n` per-vertex values of the vector function (n = `NumLabels`, fixed or dynamic)
/// \param c offset vector with n entries (row or column)
/// \return `#V` labels in `[0, n)`
/// \throws loft::InvalidInput if the sizes disagree, `n = 0`, or an entry is not finite
template <class DerivedF, class DerivedC>
Eigen::VectorXi labels(const Eigen::MatrixBase<DerivedF>& F, const Eigen::MatrixBase<DerivedC>& c) {
  detail::check_labels_input(F, c, "loft::labels");
  Eigen::VectorXi L(F.rows());
  for (Eigen::Index v = 0; v < F.rows(); ++v) L(v) = detail::label_of(F, c, v);
  return L;
}

}  // namespace loft

#endif  // LOFT_CORE_LABELS_HPP
