/// \file
/// \brief Includes `<lapacke.h>` for C++ (complex types as `std::complex`, so that `-Wpedantic`
/// sees no C99 `_Complex`) and checks index ranges for LAPACK. Used by the LAPACKE adapters
/// (`loft::LapackeCholesky`, `loft::LapackeEigen`); needs the CMake target `loft::lapacke`.
#ifndef LOFT_ADAPTERS_LAPACKE_CONFIG_HPP
#define LOFT_ADAPTERS_LAPACKE_CONFIG_HPP

#include <complex>
#include <limits>
#include <string>

/// \cond LOFT_INTERNAL
// LAPACKE's complex types as the C++ ones (must precede <lapacke.h>).
#ifndef lapack_complex_float
#define lapack_complex_float std::complex<float>
#endif
#ifndef lapack_complex_double
#define lapack_complex_double std::complex<double>
#endif
/// \endcond
#include <lapacke.h>

#include <Eigen/Core>

#include "loft/core/error.hpp"

namespace loft {
namespace detail {
/// `i` as a `lapack_int`.
/// \throws loft::InvalidInput naming `where` and `what` if `i` does not fit
inline lapack_int to_lapack_int(Eigen::Index i, const std::string& where, const char* what) {
  if (i < 0 || i > static_cast<Eigen::Index>(std::numeric_limits<lapack_int>::max()))
    throw InvalidInput(where, std::string(what) + " = " + std::to_string(i) +
                                  " does not fit LAPACK's integer type");
  return static_cast<lapack_int>(i);
}
}  // namespace detail
}  // namespace loft

#endif  // LOFT_ADAPTERS_LAPACKE_CONFIG_HPP
