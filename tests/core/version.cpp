#include "loft/core/version.hpp"

#include <catch2/catch.hpp>
#include <string>

TEST_CASE("header version equals the CMake project version", "[core]") {
  CHECK(std::string(LOFT_VERSION_STRING) == LOFT_CMAKE_VERSION);
  CHECK(std::string(loft::version_string()) == LOFT_CMAKE_VERSION);
  CHECK(LOFT_VERSION == LOFT_VERSION_MAJOR * 10000 + LOFT_VERSION_MINOR * 100 + LOFT_VERSION_PATCH);
}
