#include "loft/surface/marching_squares.hpp"

#include <catch2/catch.hpp>

#include "loft/surface/pointwise_function.hpp"

namespace {
double signed_area(const loft::Polylines<double>& p, const std::vector<int>& l) {
  double a = 0;
  for (std::size_t k = 0; k + 1 < l.size(); ++k) {
    const auto u = p.vertices.row(l[k]), v = p.vertices.row(l[k + 1]);
    a += (u(0) * v(1) - u(1) * v(0)) / 2;
  }
  return a;
}
}  // namespace

TEST_CASE("marching squares: circle is one closed counter-clockwise loop on the curve",
          "[surface]") {
  const auto f = loft::make_pointwise_function<2, double>(
      [](const Eigen::Vector2d& x) { return x.norm() - 1; });
  Eigen::MatrixXd seeds(1, 2);
  seeds << 1, 0;
  loft::SurfaceParams<double> p;
  p.resolution = 20;
  p.refine_iterations = 2;
  p.box_min = Eigen::VectorXd::Constant(2, -1.2);
  p.box_max = Eigen::VectorXd::Constant(2, 1.2);
  const auto c = loft::marching_squares(f, seeds, p);
  REQUIRE(c.lines.size() == 1);
  CHECK(c.closed());
  CHECK(c.lines[0].size() == static_cast<std::size_t>(c.vertices.rows()) + 1);
  const double a = signed_area(c, c.lines[0]);
  CHECK(a > 0);
  CHECK(std::abs(a - M_PI) < 0.02);
  for (Eigen::Index i = 0; i < c.vertices.rows(); ++i)
    CHECK(std::abs(c.vertices.row(i).norm() - 1) < 1e-6);
}

TEST_CASE("marching squares: annulus gives an outer CCW loop and a CW hole", "[surface]") {
  const auto f = loft::make_pointwise_function<2, double>([](const Eigen::Vector2d& x) {
    const double r = x.norm();
    return std::max(r - 1.0, 0.5 - r);
  });
  Eigen::MatrixXd seeds(2, 2);
  seeds << 1, 0, 0, 0.5;
  loft::SurfaceParams<double> p;
  p.resolution = 40;
  auto c = loft::marching_squares(f, seeds, p);
  REQUIRE(c.lines.size() == 2);
  CHECK(c.closed());
  std::vector<double> areas = {signed_area(c, c.lines[0]), signed_area(c, c.lines[1])};
  std::sort(areas.begin(), areas.end());
  CHECK(std::abs(areas[0] + M_PI * 0.25) < 0.02);  // hole: clockwise
  CHECK(std::abs(areas[1] - M_PI) < 0.02);         // outer: counter-clockwise
  // Full grid finds the same two loops.
  p.mode = loft::SurfaceMode::FullGrid;
  p.box_min = Eigen::VectorXd::Constant(2, -1.2);
  p.box_max = Eigen::VectorXd::Constant(2, 1.2);
  CHECK(loft::marching_squares(f, Eigen::MatrixXd(0, 2), p).lines.size() == 2);
}

TEST_CASE("marching squares: rejects 3D seeds", "[surface]") {
  const auto f = loft::make_pointwise_function<2, double>(
      [](const Eigen::Vector2d& x) { return x.norm() - 1; });
  CHECK_THROWS_AS(loft::marching_squares(f, Eigen::MatrixXd::Zero(1, 3)), loft::InvalidInput);
}
