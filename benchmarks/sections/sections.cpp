// The stages of loft-sections part 1 on the shipped Multitopo inputs: read + checks +
// consistency report, plane arrangement, and mesh + labelling + per-plane check with local
// refinement (the defaults of loft-sections). The published program's whole run took 26 s (mug)
// and 3 min (liver) on this machine.
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

#include "loft/io/contour.hpp"
#include "loft/sections.hpp"
#ifdef LOFT_HAVE_TETGEN
#include <sys/resource.h>

#include "loft/adapters/tetgen_mesher.hpp"  // AGPL, only with loft::tetgen
#endif

namespace {
std::string shipped(const char* name) {
  const std::string file =
      std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/Multitopo/data/" + name + ".contour";
  std::ifstream probe(file);
  return probe ? file : std::string();
}

void read_and_check(benchmark::State& state, const char* name) {
  const std::string file = shipped(name);
  if (file.empty()) {
    state.SkipWithError("shipped data absent");
    return;
  }
  for (auto _ : state) {
    const auto in = loft::validate_sections_input(loft::read_contour<double>(file));
    const auto rep = loft::section_consistency(in);
    benchmark::DoNotOptimize(rep.lines.data());
  }
}

void arrangement(benchmark::State& state, const char* name) {
  const std::string file = shipped(name);
  if (file.empty()) {
    state.SkipWithError("shipped data absent");
    return;
  }
  const auto in = loft::validate_sections_input(loft::read_contour<double>(file));
  std::size_t cells = 0;
  for (auto _ : state) {
    loft::PlaneArrangement<double> arr;
    arr.compute(in);
    cells = arr.cells().size();
    benchmark::ClobberMemory();
  }
  state.counters["cells"] = double(cells);
}

// state.range(0): refinement rounds (0: the uniform lattice only)
void mesh(benchmark::State& state, const char* name) {
  const std::string file = shipped(name);
  if (file.empty()) {
    state.SkipWithError("shipped data absent");
    return;
  }
  const auto in = loft::validate_sections_input(loft::read_contour<double>(file));
  loft::PlaneArrangement<double> arr;
  arr.compute(in);
  const loft::NativeMesher<double> mesher;  // the defaults (resolution 16, grading 16)
  loft::SectionMeshing<double> r;
  for (auto _ : state) {
    r = loft::mesh_and_check(arr, in, mesher, int(state.range(0)));
    benchmark::ClobberMemory();
  }
  state.counters["tets"] = r.mesh.num_tets();
  state.counters["vertices"] = r.mesh.num_vertices();
  state.counters["rounds"] = r.rounds;
  state.counters["ok"] = r.ok();
  state.counters["mesh_s"] = r.time_mesh;
  state.counters["labelling_s"] = r.time_labelling;
}

#ifdef LOFT_HAVE_TETGEN
// user + system CPU seconds of the terminated and waited-for child processes so far
double children_cpu_s() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// the TetGen mesher (Multitopo's setup), state.range(0) refinement rounds as above
void mesh_tetgen(benchmark::State& state, const char* name) {
  const std::string file = shipped(name);
  if (file.empty()) {
    state.SkipWithError("shipped data absent");
    return;
  }
  const auto in = loft::validate_sections_input(loft::read_contour<double>(file));
  loft::PlaneArrangement<double> arr;
  arr.compute(in);
  const loft::TetgenMesher<double> mesher;
  loft::SectionMeshing<double> r;
  // TetGen runs in a child process, whose CPU time the CPU column does not include
  const double child0 = children_cpu_s();
  for (auto _ : state) {
    r = loft::mesh_and_check(arr, in, mesher, int(state.range(0)));
    benchmark::ClobberMemory();
  }
  state.counters["child_cpu_s"] = (children_cpu_s() - child0) / double(state.iterations());
  state.counters["tets"] = r.mesh.num_tets();
  state.counters["vertices"] = r.mesh.num_vertices();
  state.counters["rounds"] = r.rounds;
  state.counters["ok"] = r.ok();
  state.counters["mesh_s"] = r.time_mesh;
  // 1 when TetGen could not embed the crossing points and meshed without them (liver)
  state.counters["crossing_fallback"] = r.mesh.crossing_fallback.active;
  state.counters["crossing_points"] = r.mesh.crossing_fallback.points;
}
#endif
}  // namespace

BENCHMARK_CAPTURE(read_and_check, mug, "mug")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(read_and_check, liver, "liver")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(arrangement, mug, "mug")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(arrangement, liver, "liver")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(mesh, mug, "mug")->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(mesh, liver, "liver")
    ->Arg(0)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

#ifdef LOFT_HAVE_TETGEN
BENCHMARK_CAPTURE(mesh_tetgen, mug, "mug")->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(mesh_tetgen, liver, "liver")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
#endif

BENCHMARK_MAIN();
