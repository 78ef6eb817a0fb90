// .contour texts shared by the tests of several modules (tests/repair, tests/sections): the two
// orthogonal squares of docs/formats.md and their variants, written once, and their reading.
#ifndef LOFT_TESTS_SUPPORT_CONTOUR_TEXTS_HPP
#define LOFT_TESTS_SUPPORT_CONTOUR_TEXTS_HPP

#include <sstream>
#include <string>
#include <vector>

#include "loft/core/error.hpp"
#include "loft/io/contour.hpp"

namespace contour_text {

// One plane block of a .contour text: the plane line `plane` ("a b c d": a x + b y + c z + d = 0)
// and one closed polygon through `points` ("x y z" each), label 1 on its left, 0 on its right.
inline std::string polygon_block(const std::string& plane, const std::vector<std::string>& points) {
  const std::string n = std::to_string(points.size());
  std::string s = plane + "\n" + n + " " + n + "\n";
  for (const auto& p : points) s += p + "\n";
  for (std::size_t i = 0; i < points.size(); ++i)
    s += std::to_string(i) + " " + std::to_string((i + 1) % points.size()) + " 1 0\n";
  return s;
}

// The unit square [0, 1]^2 on the plane z = 0.
inline std::string square_z0_block() {
  return polygon_block("0 0 1 0", {"0 0 0", "1 0 0", "1 1 0", "0 1 0"});
}

// The square y in [y0, y1], z in [-0.5, 0.5] on the plane x = 0.5 (y0, y1 as written).
inline std::string square_x05_block(const std::string& y0, const std::string& y1) {
  return polygon_block("1 0 0 -0.5", {"0.5 " + y0 + " -0.5", "0.5 " + y1 + " -0.5",
                                      "0.5 " + y1 + " 0.5", "0.5 " + y0 + " 0.5"});
}

// docs/formats.md's two orthogonal unit squares, z = 0 and x = 0.5 (their line y = 0..1 at
// x = 0.5, z = 0 crosses both).
inline std::string two_squares() {
  return "2\n" + square_z0_block() + square_x05_block("0", "1");
}

// The two squares with the one on x = 0.5 shifted by 0.2 along y.
inline std::string two_squares_shifted() {
  return "2\n" + square_z0_block() + square_x05_block("0.2", "1.2");
}

// The two squares (n.x + d = 0 convention) between an empty plane without vertices
// (2 z - 0.5 = 0, i.e. z = 0.25) and an empty plane with vertices on x = 0.8.
inline std::string two_squares_and_empty_planes() {
  return "4\n0 0 2 -0.5\n0 0\n" + square_z0_block() + square_x05_block("0", "1") +
         "2 0 0 -9\n2 0\n0.8 0 0\n0.8 1 0\n";
}

// `text` read as the .contour file `name` (`flipped`: as for loft::read_contour).
inline loft::CurveNetwork<double> read(const std::string& text, const std::string& name,
                                       std::vector<bool>* flipped = nullptr) {
  std::istringstream in(text);
  return loft::read_contour<double>(in, name, flipped);
}

// what() of the loft::Error that reading `text` as the file `name` throws, or "" when it reads.
inline std::string error_of(const std::string& text, const std::string& name) {
  try {
    read(text, name);
  } catch (const loft::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace contour_text

#endif  // LOFT_TESTS_SUPPORT_CONTOUR_TEXTS_HPP
