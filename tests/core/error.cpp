#include "loft/core/error.hpp"

#include <catch2/catch.hpp>
#include <string>

#include "loft/core/progress.hpp"

TEST_CASE("errors say what and where", "[core]") {
  const loft::InvalidInput e("loft::Vipss::compute", "points 3 and 7 coincide");
  CHECK(std::string(e.what()) == "loft::Vipss::compute: points 3 and 7 coincide");
  CHECK(e.where() == "loft::Vipss::compute");
  CHECK(e.message() == "points 3 and 7 coincide");
  const loft::IoError io("a.xyz", 12, "expected 3 numbers, found 2");
  CHECK(std::string(io.what()) == "a.xyz:12: expected 3 numbers, found 2");
  const loft::NumericalError n("cholesky", "not positive definite", loft::Info::NumericalIssue);
  CHECK(n.info() == loft::Info::NumericalIssue);
}

TEST_CASE("every loft exception is a loft::Error and a std::exception", "[core]") {
  CHECK_THROWS_AS(throw loft::InvalidInput("w", "m"), loft::Error);
  CHECK_THROWS_AS(throw loft::IoError("f", 1, "m"), loft::Error);
  CHECK_THROWS_AS(throw loft::NumericalError("w", "m"), loft::Error);
  CHECK_THROWS_AS(throw loft::Cancelled("stage"), std::exception);
  CHECK_THROWS_AS(throw loft::LogicError("w", "m"), loft::Error);
}

TEST_CASE("progress callback can cancel", "[core]") {
  int calls = 0;
  loft::ProgressCallback keep_going = [&](const std::string&, double) {
    ++calls;
    return true;
  };
  loft::ProgressCallback stop = [](const std::string&, double f) { return f < 0.5; };
  CHECK_NOTHROW(loft::report_progress(keep_going, "s", 0.1));
  CHECK(calls == 1);
  CHECK_NOTHROW(loft::report_progress(loft::ProgressCallback{}, "s", 0.9));
  CHECK_NOTHROW(loft::report_progress(stop, "s", 0.2));
  CHECK_THROWS_AS(loft::report_progress(stop, "vipss.init", 0.7), loft::Cancelled);
}
