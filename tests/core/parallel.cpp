#include "loft/core/parallel.hpp"

#include <atomic>
#include <catch2/catch.hpp>
#include <numeric>
#include <stdexcept>
#include <vector>

TEST_CASE("parallel_for covers the range exactly once", "[core]") {
  for (int threads : {1, 2, 3, 8}) {
    for (std::ptrdiff_t n : {0, 1, 5, 1000, 12345}) {
      std::vector<int> hits(static_cast<size_t>(n), 0);
      loft::parallel_for(
          0, n,
          [&](std::ptrdiff_t b, std::ptrdiff_t e) {
            for (std::ptrdiff_t i = b; i < e; ++i) ++hits[static_cast<size_t>(i)];
          },
          threads, 7);
      CHECK(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
    }
  }
}

TEST_CASE("parallel_for rethrows a chunk's exception", "[core]") {
  auto body = [](std::ptrdiff_t b, std::ptrdiff_t e) {
    for (std::ptrdiff_t i = b; i < e; ++i)
      if (i == 777) throw std::runtime_error("boom");
  };
  CHECK_THROWS_WITH(loft::parallel_for(0, 1000, body, 4, 10), "boom");
}
