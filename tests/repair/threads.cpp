// The repair's per-plane and per-run tasks run on loft::parallel_tasks: the result must not
// depend on the thread count.
#include <catch2/catch.hpp>

#include "grid_fixture.hpp"
#include "loft/repair.hpp"
#include "loft/repair/native_triangulation.hpp"

TEST_CASE("repair: the result does not depend on the thread count", "[repair][pipeline]") {
  const auto net = loft_test::nested_network(0.06, 2u);
  auto params = loft_test::small_params();
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> ref;
  ref.compute(net, params);  // one thread
  REQUIRE(ref.result().planes.size() == 3);
  // 2: planes on 2 threads; 6: all 3 planes at once, 2 threads each for the signed distances
  for (int threads : {2, 6}) {
    INFO(threads << " threads");
    params.threads = threads;
    loft::CurveNetworkRepair<double, loft::NativeTriangulator> r;
    r.compute(net, params);
    CHECK(r.info() == ref.info());
    CHECK(r.labels() == ref.labels());
    CHECK(r.stats().energy_final == ref.stats().energy_final);
    for (int p = 0; p < 3; ++p) {
      CHECK(r.change(p) == ref.change(p));
      const auto &a = r.result().planes[std::size_t(p)], &b = ref.result().planes[std::size_t(p)];
      CHECK(a.vertices == b.vertices);
      CHECK(a.edges == b.edges);
      CHECK(a.labels == b.labels);
    }
  }
}
