// Surfacing speed (issue 4). The published VIPSS program spent 35 s (n = 1000) and 72 s
// (n = 2000) surfacing at grid 100 on the same machine
// (benchmarks/surface/README.md); the target is at least 20x less. Run:
//   bench_surface --benchmark_out=bench_surface.json --benchmark_out_format=json
// Wall time (UseRealTime) is what the anchors report; the machine is shared, so compare quiet runs.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "loft/io/xyz.hpp"
#include "loft/surface/marching_cubes.hpp"
#include "loft/surface/mesh_topology.hpp"
#include "loft/surface/pointwise_function.hpp"
#ifdef LOFT_BENCH_HAVE_VIPSS
#include "loft/vipss.hpp"
#endif

namespace {

void report_mesh(benchmark::State& state, const loft::TriangleMesh<double>& m,
                 const loft::SurfaceStats& st) {
  const auto T = loft::mesh_topology(m.vertices, m.faces);
  state.counters["vertices"] = static_cast<double>(m.vertices.rows());
  state.counters["faces"] = static_cast<double>(m.faces.rows());
  state.counters["evaluations"] = static_cast<double>(st.evaluations);
  state.counters["grid_evaluations"] = static_cast<double>(st.grid_evaluations);
  state.counters["components"] = T.components;
  state.counters["genus0"] = T.genus.empty() ? -1 : T.genus[0];
  state.counters["closed"] = T.closed;
  state.counters["manifold"] = T.manifold;
}

// Analytic sphere at grid 100: the cost of the walk itself (evaluations are nearly free).
void BM_SurfaceSphere(benchmark::State& state) {
  const auto f = loft::make_pointwise_function<3, double>(
      [](const Eigen::Vector3d& x) { return x.norm() - 1; });
  Eigen::MatrixXd seeds(2, 3);
  seeds << -1, 0, 0, 1, 0, 0;
  loft::SurfaceParams<double> p;
  p.resolution = 100;
  p.box_min = Eigen::Vector3d::Constant(-1.1);
  p.box_max = Eigen::Vector3d::Constant(1.1);
  p.refine_iterations = static_cast<int>(state.range(0));
  loft::TriangleMesh<double> m;
  loft::SurfaceStats st;
  for (auto _ : state) {
    m = loft::marching_cubes(f, seeds, p, &st);
    benchmark::DoNotOptimize(m.vertices.data());
  }
  report_mesh(state, m, st);
}
BENCHMARK(BM_SurfaceSphere)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef LOFT_BENCH_HAVE_VIPSS
std::string planck(int n) {
  return std::string(LOFT_TEST_DATA_DIR) + "/points/planck_" + std::to_string(n) + ".xyz";
}

// One VIPSS solution per n, computed once (not timed).
const loft::Vipss<3, double>& vipss_for(int n) {
  static std::map<int, std::unique_ptr<loft::Vipss<3, double>>> cache;
  auto& v = cache[n];
  if (!v) {
    const Eigen::MatrixXd P = loft::read_xyz(planck(n)).points;
    v = std::make_unique<loft::Vipss<3, double>>();
    v->compute(P, loft::VipssParams<double>{});
  }
  return *v;
}

// Surfacing a VIPSS function at grid 100 (args: n, refinement steps).
void BM_SurfaceVipss(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::MatrixXd P = loft::read_xyz(planck(n)).points;
  const auto& v = vipss_for(n);
  loft::SurfaceParams<double> p;
  p.resolution = 100;
  p.refine_iterations = static_cast<int>(state.range(1));
  loft::TriangleMesh<double> m;
  loft::SurfaceStats st;
  for (auto _ : state) {
    m = loft::marching_cubes(v.function(), P, p, &st);
    benchmark::DoNotOptimize(m.vertices.data());
  }
  report_mesh(state, m, st);
  state.counters["published_s"] = n == 1000 ? 35.2 : 71.6;
}
BENCHMARK(BM_SurfaceVipss)
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Args({2000, 1})
    ->Args({2000, 2})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(2);

// The whole loft-vipss pipeline (read, VIPSS, grid-100 surface) at n = 1000 and 2000.
void BM_EndToEnd(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  loft::TriangleMesh<double> m;
  loft::SurfaceStats st;
  double energy = 0;
  loft::VipssTimings tm;
  for (auto _ : state) {
    const Eigen::MatrixXd P = loft::read_xyz(planck(n)).points;
    loft::Vipss<3, double> v;
    v.compute(P, loft::VipssParams<double>{});
    loft::SurfaceParams<double> p;
    p.resolution = 100;
    m = loft::marching_cubes(v.function(), P, p, &st);
    energy = v.energy();
    tm = v.timings();
  }
  report_mesh(state, m, st);
  state.counters["energy"] = energy;
  state.counters["vipss_s"] = tm.total;
  state.counters["surface_s"] = st.seconds;
  state.counters["published_total_s"] = n == 1000 ? 63.6 : 225.9;
  state.counters["published_energy"] = n == 1000 ? 198.8172 : 382.5424;
}
BENCHMARK(BM_EndToEnd)
    ->Arg(1000)
    ->Arg(2000)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
#endif

}  // namespace

BENCHMARK_MAIN();
