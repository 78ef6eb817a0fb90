#include <catch2/catch.hpp>

#include "loft/interface/labels.hpp"

TEST_CASE("labels: argmax with offsets, lowest index wins ties", "[interface]") {
  SECTION("n = 2 fixed") {
    Eigen::Matrix<double, Eigen::Dynamic, 2> F(4, 2);
    F << 1, 0, 0, 1, 0.5, 0.5, 0.2, 0.3;
    Eigen::Vector2d c(0, 0);
    const Eigen::VectorXi L = loft::labels(F, c);
    CHECK(L(0) == 0);
    CHECK(L(1) == 1);
    CHECK(L(2) == 0);  // tie -> lowest index
    CHECK(L(3) == 1);
    c << 0.2, 0;  // now row 3: 0.4 vs 0.3
    CHECK(loft::labels(F, c)(3) == 0);
  }
  SECTION("n = 3 and n = 4 fixed, row offsets") {
    Eigen::Matrix<double, Eigen::Dynamic, 3> F(2, 3);
    F << 0, 1, 1, 3, 1, 2;
    Eigen::RowVector3d c(0, 0, 0.5);
    const Eigen::VectorXi L = loft::labels(F, c);
    CHECK(L(0) == 2);
    CHECK(L(1) == 0);
    Eigen::Matrix<float, Eigen::Dynamic, 4> G(1, 4);
    G << 1, 1, 1, 1;
    CHECK(loft::labels(G, Eigen::Vector4f(0, 0, 0, 0))(0) == 0);
    CHECK(loft::labels(G, Eigen::Vector4f(0, 0, 1, 1))(0) == 2);
    CHECK(loft::labels(G, Eigen::Vector4f(0, 0, 0, 1e-6f))(0) == 3);
  }
  SECTION("Dynamic labels") {
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(5, 6);
    for (int v = 0; v < 5; ++v) F(v, v) = 1;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(6);
    c(5) = 1.0;  // ties between v's own label and label 5 -> the lower one
    const Eigen::VectorXi L = loft::labels(F, c);
    for (int v = 0; v < 5; ++v) CHECK(L(v) == v);
    c(5) = 1.5;
    CHECK((loft::labels(F, c).array() == 5).all());
  }
  SECTION("bad input throws") {
    Eigen::MatrixXd F(2, 3);
    F.setZero();
    CHECK_THROWS_AS(loft::labels(F, Eigen::Vector2d(0, 0)), loft::InvalidInput);
    F(1, 2) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(loft::labels(F, Eigen::Vector3d(0, 0, 0)), loft::InvalidInput);
    Eigen::MatrixXd E(3, 0);
    CHECK_THROWS_AS(loft::labels(E, Eigen::VectorXd(0)), loft::InvalidInput);
  }
}
