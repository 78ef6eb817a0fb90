// Full repair of the shipped EG2018 inputs with the parameters of the formats note.
// The published program took 1.7 s (Bermano) and 10 s (newliver) on this machine.
// Arguments: threads, region moves (0: the dissertation's greedy, 1: RepairParams::region_moves),
// keep topology (1: then keep_unforced_topology, the analysis and its re-repairs included).
// The plane triangulator is loft::NativeTriangulator (MIT, the default); in a build with CGAL the
// *Cgal benchmarks run the same repairs with the CGAL adapter (GPL-3) for comparison.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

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
// The shipped inputs with the formats note's parameters. Bermano: fcm -s 0.5 -t pzQYYa1 (no
// quality bound); newliver: -s 0.03 -t pqzYYa0.001.
struct Input {
  const char* name;  // in the benchmark's name: BM_Repair<name>[Cgal]
  const char* rel;   // below EG2018/data
  double step, area, shape;
};
constexpr Input kInputs[] = {{"Bermano", "Bermano/Bermano.contour", 0.5, 1.0, 0.0},
                             {"Newliver", "newliver/newliver.contour", 0.03, 0.001, 0.125}};

// Registers BM_Repair<input><suffix> for both inputs with `Triangulator`, one run per argument
// triple (threads, region moves, keep topology).
template <class Triangulator>
void register_repairs(const std::string& suffix, const std::vector<std::vector<int64_t>>& args) {
  for (const Input& in : kInputs) {
    auto* b = benchmark::RegisterBenchmark(
        ("BM_Repair" + std::string(in.name) + suffix).c_str(),
        [in](benchmark::State& st) { run<Triangulator>(st, in.rel, in.step, in.area, in.shape); });
    for (const auto& a : args) b->Args(a);
    b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
  }
}
}  // namespace

int main(int argc, char** argv) {
  register_repairs<loft::NativeTriangulator>("", {{1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 0, 1}});
#ifdef LOFT_REPAIR_WITH_CGAL
  register_repairs<loft::CgalTriangulator>("Cgal", {{1, 0, 0}, {2, 0, 0}});
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
