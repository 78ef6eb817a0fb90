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

TEST_CASE("parallel_tasks runs every task once, results independent of the thread count",
          "[core]") {
  // tasks of very uneven cost (task t sums 0..t*t), each writing its own slot
  auto run = [](int count, int threads) {
    std::vector<long long> out(static_cast<size_t>(count), -1);
    std::vector<std::atomic<int>> runs(static_cast<size_t>(count));
    loft::parallel_tasks(
        count,
        [&](int t) {
          ++runs[static_cast<size_t>(t)];
          long long s = 0;
          for (long long i = 0; i < static_cast<long long>(t) * t; ++i) s += i;
          out[static_cast<size_t>(t)] = s;
        },
        threads);
    for (const auto& r : runs) CHECK(r.load() == 1);
    return out;
  };
  for (int count : {0, 1, 2, 7, 64}) {
    const auto one = run(count, 1);
    for (int t = 0; t < count; ++t) {
      const long long m = static_cast<long long>(t) * t;
      CHECK(one[static_cast<size_t>(t)] == m * (m - 1) / 2);  // the closed form
    }
    for (int threads : {2, 3, 8, 0}) CHECK(run(count, threads) == one);
  }
}

TEST_CASE("parallel_tasks rethrows the exception of the lowest failing task", "[core]") {
  for (int threads : {1, 2, 4}) {
    std::vector<int> ran(40, 0);
    auto task = [&](int t) {
      ran[static_cast<size_t>(t)] = 1;
      if (t == 31) throw std::runtime_error("task 31");
      if (t == 17) throw std::runtime_error("task 17");
    };
    CHECK_THROWS_WITH(loft::parallel_tasks(40, task, threads), "task 17");
    // every task below the lowest failing one ran, as in a sequential loop
    for (int t = 0; t <= 17; ++t) CHECK(ran[static_cast<size_t>(t)] == 1);
  }
}
