/// \file
/// \brief Version macros of loft. CMake reads the version from this header.
#ifndef LOFT_CORE_VERSION_HPP
#define LOFT_CORE_VERSION_HPP

/// Major version: incremented on incompatible API changes.
#define LOFT_VERSION_MAJOR 0
/// Minor version: incremented when capabilities are added compatibly.
#define LOFT_VERSION_MINOR 1
/// Patch version: incremented for compatible bug fixes.
#define LOFT_VERSION_PATCH 0

/// The version as one integer, `major * 10000 + minor * 100 + patch`.
#define LOFT_VERSION (LOFT_VERSION_MAJOR * 10000 + LOFT_VERSION_MINOR * 100 + LOFT_VERSION_PATCH)

/// \cond LOFT_INTERNAL
#define LOFT_DETAIL_STR2(x) #x
#define LOFT_DETAIL_STR(x) LOFT_DETAIL_STR2(x)
/// \endcond
/// The version as a string literal, for example `"0.1.0"`.
#define LOFT_VERSION_STRING           \
  LOFT_DETAIL_STR(LOFT_VERSION_MAJOR) \
  "." LOFT_DETAIL_STR(LOFT_VERSION_MINOR) "." LOFT_DETAIL_STR(LOFT_VERSION_PATCH)

namespace loft {
/// The version string of the headers in use, e.g. `"0.1.0"`.
inline constexpr const char* version_string() noexcept {
  return LOFT_VERSION_STRING;
}
}  // namespace loft

#endif  // LOFT_CORE_VERSION_HPP
