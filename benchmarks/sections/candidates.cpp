// Part 2 of loft-sections on the shipped Multitopo inputs (mug, liver) at the tool's defaults
// (native mesher, resolution 32, up to 2 refinement rounds): the frontier network, the harmonic
// vector functions of all cells (extraction + one LDLT per cell), and the enumeration of all
// cells' candidates, each stage timed alone on 1 thread and on all threads; plus per cell the
// field and the enumeration of the richest cell. Run with --benchmark_out=candidates.json
// --benchmark_out_format=json to write JSON.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "loft/io/contour.hpp"
#include "loft/sections.hpp"
#include "loft/sections/candidates.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/frontier.hpp"

namespace {
struct Prepared {
  loft::SectionInput<double> in;
  loft::PlaneArrangement<double> arr;
  loft::SectionMeshing<double> meshing;
  loft::FrontierNetwork net;
  std::vector<loft::CellField> fields;
};

// meshes each input once per process
const Prepared* prepared(const char* name) {
  static std::map<std::string, std::unique_ptr<Prepared>> cache;
  auto& slot = cache[name];
  if (slot) return slot.get();
  const std::string file =
      std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/Multitopo/data/" + name + ".contour";
  std::ifstream probe(file);
  if (!probe) return nullptr;
  slot = std::make_unique<Prepared>();
  slot->in = loft::validate_sections_input(loft::read_contour<double>(file));
  slot->arr.compute(slot->in);
  slot->meshing = loft::mesh_and_check(slot->arr, slot->in, loft::NativeMesher<double>(), 2);
  slot->net = loft::frontier_network(slot->arr, slot->meshing.mesh);
  slot->fields = loft::cell_fields(slot->arr, slot->meshing.mesh, slot->net);
  return slot.get();
}

void frontier(benchmark::State& state, const char* name) {
  const Prepared* p = prepared(name);
  if (!p) return state.SkipWithError("shipped data absent");
  for (auto _ : state) {
    const auto net = loft::frontier_network(p->arr, p->meshing.mesh);
    benchmark::DoNotOptimize(net.segments.data());
  }
  state.counters["tets"] = double(p->meshing.mesh.num_tets());
}

// state.range(0): threads
void fields(benchmark::State& state, const char* name) {
  const Prepared* p = prepared(name);
  if (!p) return state.SkipWithError("shipped data absent");
  for (auto _ : state) {
    const auto f = loft::cell_fields(p->arr, p->meshing.mesh, p->net, {}, int(state.range(0)));
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["cells"] = double(p->fields.size());
}

// state.range(0): threads, state.range(1): 0 dissertation, 1 published
void enumeration(benchmark::State& state, const char* name) {
  const Prepared* p = prepared(name);
  if (!p) return state.SkipWithError("shipped data absent");
  loft::CandidateParams cp;
  cp.threads = int(state.range(0));
  cp.rays = state.range(1) ? loft::RayLattice::published : loft::RayLattice::dissertation;
  std::size_t cands = 0, most = 0;
  for (auto _ : state) {
    const auto cc = loft::enumerate_cells(p->fields, p->net, cp);
    cands = most = 0;
    for (const auto& c : cc) {
      cands += c.candidates.size();
      most = std::max(most, c.candidates.size());
    }
  }
  state.counters["candidates"] = double(cands);
  state.counters["max_per_cell"] = double(most);
}

// one cell: field (extraction + solve) and enumeration (1 thread), state.range(0): the cell
void one_cell(benchmark::State& state, const char* name) {
  const Prepared* p = prepared(name);
  if (!p) return state.SkipWithError("shipped data absent");
  const int c = int(state.range(0));
  loft::CandidateParams cp;
  cp.threads = 1;
  double t_field = 0, t_enum = 0;
  loft::CellEnumerationStats es;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto f = loft::make_cell_field(p->arr, p->meshing.mesh, c, &p->net);
    loft::solve_cell_field(f);
    const auto t1 = std::chrono::steady_clock::now();
    const auto cc = loft::enumerate_cell(f, p->net, cp, &es);
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(cc.candidates.data());
    t_field += std::chrono::duration<double>(t1 - t0).count();
    t_enum += std::chrono::duration<double>(t2 - t1).count();
  }
  const auto& f = p->fields[std::size_t(c)];
  state.counters["tets"] = double(f.T.rows());
  state.counters["free"] = double(f.num_free());
  state.counters["labels"] = double(f.num_labels());
  state.counters["field_s"] = benchmark::Counter(t_field, benchmark::Counter::kAvgIterations);
  state.counters["enumeration_s"] = benchmark::Counter(t_enum, benchmark::Counter::kAvgIterations);
  state.counters["rays"] = double(es.rays);
  state.counters["reanalyses"] = double(es.reanalyses);  // labels rebuilt from scratch
}
}  // namespace

BENCHMARK_CAPTURE(frontier, mug, "mug")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(frontier, liver, "liver")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fields, mug, "mug")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(fields, liver, "liver")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(enumeration, mug, "mug")
    ->Args({1, 0})
    ->Args({0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(enumeration, liver, "liver")
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
// mug cell 14 (the largest), liver cell 6 (6 labels, 12 loops: the richest)
BENCHMARK_CAPTURE(one_cell, mug, "mug")->Arg(14)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(one_cell, liver, "liver")->Arg(6)->Unit(benchmark::kMillisecond)->Iterations(2);

BENCHMARK_MAIN();
