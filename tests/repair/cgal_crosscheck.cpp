// Cross-check of loft::NativeTriangulator (MIT, the default) against the optional CGAL adapter
// (GPL-3): the same inputs give valid triangulations with the same constrained segments, the
// area bound met and similar triangle counts; on the shipped Bermano and newliver the repairs
// with either triangulator are consistent, with energies and curve displacements within a few
// percent of each other.
// test_repair_cgal, built only when CGAL is found (tests/repair/CMakeLists.txt), so never in the
// sanitizer build (scripts/test.sh configures it without CGAL).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "grid_fixture.hpp"
#include "loft/adapters/cgal_triangulation.hpp"
#include "loft/curves/curve_distance.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair.hpp"
#include "loft/repair/native_triangulation.hpp"
#include "repair_checks.hpp"
#include "triangulation_check.hpp"

TEST_CASE("cgal cross-check: the same PSLGs", "[repair][cgal]") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const int n = 40 + 20 * int(seed), ns = 4 * int(seed);
    // random points and segments inside a square whose sides are segments too: CGAL's mesher
    // refines only inside a region bounded by constraints, the native one the whole hull
    auto P = loft_test::tri_random_points(n, seed + 50);
    P.conservativeResize(n + 4, 2);
    P.row(n) << -0.1, -0.1;
    P.row(n + 1) << 1.1, -0.1;
    P.row(n + 2) << 1.1, 1.1;
    P.row(n + 3) << -0.1, 1.1;
    std::mt19937 rng(seed);
    loft_test::TriSegs S(ns + 4, 2);
    for (int s = 0; s < ns; ++s) {
      const int a = int(rng() % unsigned(n));
      S.row(s) << a, (a + 1 + int(rng() % unsigned(n - 1))) % n;
    }
    for (int k = 0; k < 4; ++k) S.row(ns + k) << n + k, n + (k + 1) % 4;
    for (double area : {0.0, 0.002, 0.0005}) {
      INFO("seed " << seed << " area " << area);
      const auto N = loft::NativeTriangulator{}(P, S, area);
      const auto C = loft::CgalTriangulator{}(P, S, area);
      loft_test::tri_require_valid(P, S, N);
      // CGAL's output passes the same independent checks except the exact constrained Delaunay
      // test (its rounded crossing points), so only the tiling and the segments are compared
      const auto rc = loft_test::tri_check(P, S, C);
      CHECK(rc.not_ccw == 0);
      CHECK(rc.segments_missing == 0);
      CHECK(rc.area == Approx(rc.hull).epsilon(1e-12));
      if (area > 0) {
        CHECK(loft_test::tri_quality(N).second <= area);
        CHECK(loft_test::tri_quality(C).second <= area);
      }
      const double ratio = double(N.triangles.rows()) / double(C.triangles.rows());
      WARN("seed " << seed << " area " << area << ": native " << N.triangles.rows()
                   << " triangles, CGAL " << C.triangles.rows());
      CHECK(ratio > 0.6);
      CHECK(ratio < 1.6);
    }
  }
}

namespace {
struct CrossRun {
  loft::CurveNetwork<double> result;
  loft::RepairStats stats;
};
template <class Tri>
CrossRun cross_run(const loft::CurveNetwork<double>& net, const loft::RepairParams<double>& p,
                   double shape) {
  loft::CurveNetworkRepair<double, Tri> repair(Tri{shape});
  repair.compute(net, p);
  return {repair.result(), repair.stats()};
}
}  // namespace

TEST_CASE("cgal cross-check: Bermano and newliver repairs", "[repair][cgal][data]") {
  for (const char* name : {"Bermano", "newliver"}) {
    const auto input = loft_test::shipped_network(name);
    if (!input) return;
    const auto& net = *input;
    const auto p = loft_test::published_params(name);
    const double shape = std::string(name) == "Bermano" ? 0.0 : 0.125;
    const auto nat = cross_run<loft::NativeTriangulator>(net, p, shape);
    const auto cg = cross_run<loft::CgalTriangulator>(net, p, shape);
    INFO(name);
    CHECK(nat.stats.inconsistent_after == 0);
    CHECK(cg.stats.inconsistent_after == 0);
    // energies within a few percent
    WARN(name << ": energy native " << nat.stats.energy_final << ", CGAL " << cg.stats.energy_final
              << "; vertices " << nat.stats.vertices << " / " << cg.stats.vertices);
    // measured with loft-repair (2026-12-18, published parameters, after the native meshes met
    // the area bound on every plane): Bermano energy -1.1 %, mean displacement -0.3 %; newliver
    // energy -7.5 % (the native run ends lower), mean displacement +5.6 %. newliver's greedy ends
    // in a single-flip local minimum that moves with the mesh (its energy varies as much between
    // resolutions of one triangulator; docs/repair.md, "Native against CGAL", five resolutions),
    // hence the wider bound there; the native energy must not be higher.
    const bool bermano = std::string(name) == "Bermano";
    const double tol = bermano ? 0.03 : 0.10;
    CHECK(std::abs(nat.stats.energy_final - cg.stats.energy_final) <=
          tol * std::abs(cg.stats.energy_final));
    CHECK(nat.stats.energy_final <= 1.02 * cg.stats.energy_final);
    // curve displacement: the mean over planes of the Hausdorff distance input -> output
    double dn = 0, dc = 0, between = 0;
    const double diag = loft::curve_network_diagonal(net);
    for (std::size_t k = 0; k < net.planes.size(); ++k) {
      dn += loft::curve_hausdorff(net.planes[k], nat.result.planes[k]);
      dc += loft::curve_hausdorff(net.planes[k], cg.result.planes[k]);
      between = std::max(between, loft::curve_hausdorff(nat.result.planes[k], cg.result.planes[k]));
    }
    WARN(name << ": mean displacement native " << dn / double(net.planes.size()) << ", CGAL "
              << dc / double(net.planes.size()) << "; largest native-CGAL distance " << between
              << " (diagonal " << diag << ")");
    CHECK(std::abs(dn - dc) <= tol * dc + 1e-12);
  }
}
