/// \file
/// \brief Input checks shared by loft's modules; each throws `loft::InvalidInput` naming the
/// offending row and the caller.
#ifndef LOFT_CORE_VALIDATE_HPP
#define LOFT_CORE_VALIDATE_HPP

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "loft/core/error.hpp"

namespace loft {

/// Throws `InvalidInput(where, ...)` naming the first row of `M` that holds NaN or Inf.
template <class Derived>
void check_finite(const Eigen::MatrixBase<Derived>& M, const std::string& where,
                  const std::string& what = "input") {
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      if (!std::isfinite(static_cast<double>(M(i, j))))
        throw InvalidInput(where, what + " row " + std::to_string(i) + " column " +
                                      std::to_string(j) + " is not finite");
}

/// Throws `InvalidInput(where, ...)` unless `M` has `cols` columns (`cols < 0`: any).
template <class Derived>
void check_cols(const Eigen::MatrixBase<Derived>& M, Eigen::Index cols, const std::string& where,
                const std::string& what = "input") {
  if (cols >= 0 && M.cols() != cols)
    throw InvalidInput(where, what + " has " + std::to_string(M.cols()) + " columns, expected " +
                                  std::to_string(cols));
}

}  // namespace loft

#endif  // LOFT_CORE_VALIDATE_HPP
