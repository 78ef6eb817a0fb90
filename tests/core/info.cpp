#include "loft/core/info.hpp"

#include <catch2/catch.hpp>
#include <set>
#include <string>

TEST_CASE("to_string names every Info value distinctly", "[core]") {
  using loft::Info;
  std::set<std::string> names;
  for (Info i : {Info::Success, Info::NotComputed, Info::NoConvergence, Info::NumericalIssue,
                 Info::InvalidInput})
    names.insert(loft::to_string(i));
  CHECK(names.size() == 5);
  CHECK(std::string(loft::to_string(Info::NoConvergence)) == "NoConvergence");
}
