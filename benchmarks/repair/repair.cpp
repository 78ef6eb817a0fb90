// Full repair of the shipped EG2018 inputs with the parameters of the formats note.
// The published program took 1.7 s (Bermano) and 10 s (newliver) on this machine.
// Arguments: threads, region moves (0: the dissertation's greedy, 1: RepairParams::region_moves),
// keep topology (1: then keep_unforced_topology, the analysis and its re-repairs included).
// The plane triangulator is loft::NativeTriangulator (MIT, the default); in a build with CGAL the
// *Cgal benchmarks run the same repairs with the CGAL adapter (GPL-3) for comparison.
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

#ifdef LOFT_REPAIR_WITH_CGAL
#include "loft/adapters/cgal_triangulation.hpp"
#endif
#include "loft/io/contour.hpp"
#include "loft/repair.hpp"
#include "loft/repair/native_triangulation.hpp"
#include "loft/repair/topology_sites.hpp"

namespace {
template <class Triangulator>
void run(benchmark::State& state, const char* rel, double step, double area, double shape) {
  const std::string file = std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/EG2018/data/" + rel;
  std::ifstream probe(file);
  if (!probe) {
    state.SkipWithError(("shipped data absent: " + file).c_str());
    return;
  }
  const auto net = loft::read_contour<double>(file);
  loft::RepairParams<double> p;
  p.step = step;
  p.max_area = area;
  p.lambda = 0.005;
  p.eta = 0.1;
  p.max_iterations = 30;
  p.threads = int(state.range(0));
  p.region_moves = state.range(1) != 0;
  const bool keep = state.range(2) != 0;
  loft::RepairStats s;
  loft::KeepTopologyResult kept;
  for (auto _ : state) {
    loft::CurveNetworkRepair<double, Triangulator> repair(Triangulator{shape});
    repair.compute(net, p);
    if (keep) kept = loft::keep_unforced_topology(repair, net, p);
    s = repair.stats();
    benchmark::ClobberMemory();  // (DoNotOptimize on a double member garbles it with GCC 12)
  }
  state.counters["vertices"] = double(s.vertices);
  state.counters["intersection_vertices"] = s.intersection_vertices;
  state.counters["inconsistent_before"] = s.inconsistent_before;
  state.counters["inconsistent_after"] = s.inconsistent_after;
  state.counters["iterations"] = s.iterations;
  state.counters["preprocess_s"] = s.time_preprocess;
  state.counters["initial_s"] = s.time_initial;
  state.counters["update_s"] = s.time_update;
  state.counters["reduction_s"] = s.time_reduction;  // part of update_s
  state.counters["greedy_s"] = s.time_greedy;        // part of update_s
  state.counters["output_s"] = s.time_output;
  state.counters["qp_solves"] = s.qp_solves;
  state.counters["reductions"] = s.reductions;
  state.counters["runs"] = s.runs;
  state.counters["closing_run"] = s.closing_run;
  state.counters["reduced_set"] = s.reduced_set;
  state.counters["energy_final"] = s.energy_final;
  state.counters["keep_rounds"] = kept.rounds;
  state.counters["keep_changed"] = double(kept.changed.size());
}
// Bermano: fcm -s 0.5 -t pzQYYa1 (no quality bound); newliver: -s 0.03 -t pqzYYa0.001
void BM_RepairBermano(benchmark::State& st) {
  run<loft::NativeTriangulator>(st, "Bermano/Bermano.contour", 0.5, 1.0, 0.0);
}
void BM_RepairNewliver(benchmark::State& st) {
  run<loft::NativeTriangulator>(st, "newliver/newliver.contour", 0.03, 0.001, 0.125);
}
#ifdef LOFT_REPAIR_WITH_CGAL
void BM_RepairBermanoCgal(benchmark::State& st) {
  run<loft::CgalTriangulator>(st, "Bermano/Bermano.contour", 0.5, 1.0, 0.0);
}
void BM_RepairNewliverCgal(benchmark::State& st) {
  run<loft::CgalTriangulator>(st, "newliver/newliver.contour", 0.03, 0.001, 0.125);
}
#endif
}  // namespace

BENCHMARK(BM_RepairBermano)
    ->Args({1, 0, 0})
    ->Args({2, 0, 0})
    ->Args({2, 1, 0})
    ->Args({2, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_RepairNewliver)
    ->Args({1, 0, 0})
    ->Args({2, 0, 0})
    ->Args({2, 1, 0})
    ->Args({2, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
#ifdef LOFT_REPAIR_WITH_CGAL
BENCHMARK(BM_RepairBermanoCgal)
    ->Args({1, 0, 0})
    ->Args({2, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_RepairNewliverCgal)
    ->Args({1, 0, 0})
    ->Args({2, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
#endif
BENCHMARK_MAIN();
