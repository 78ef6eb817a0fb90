// The selection of loft-sections part 3 (CandidateSelection::solve, dissertation 2.4.2): on
// synthetic grids of cells of growing size, and on the shipped mug and liver with the published
// protocols (the candidates are enumerated once in the setup, with the defaults of
// loft-sections). Table 2.1 of the dissertation: 11 ms, 83 ms, 56 s for its three inputs.
#include <benchmark/benchmark.h>

#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "loft/io/contour.hpp"
#include "loft/io/topology_protocol.hpp"
#include "loft/sections.hpp"
#include "loft/sections/candidates.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/frontier.hpp"
#include "loft/sections/selection.hpp"

namespace {
// An N x N grid of column cells; every face between two cells holds `per_face` closed curves,
// each bounding a disk of label 1 + (k mod 2) in label 0. Per cell up to 4 random candidates:
// per label a random grouping of its loops into patches of genus 0, random scores.
struct Synthetic {
  loft::FrontierNetwork net;
  std::vector<loft::CellCandidates> cells;
};

Synthetic grid(int N, int per_face, unsigned seed) {
  Synthetic s;
  std::mt19937 rng(seed);
  std::vector<std::vector<int>> cell_segs(std::size_t(N * N));
  const auto add_face = [&](int a, int b) {
    for (int k = 0; k < per_face; ++k) {
      loft::FrontierSegment seg;
      seg.closed = true;
      seg.labels = {{0, 1 + k % 2}};
      cell_segs[std::size_t(a)].push_back(int(s.net.segments.size()));
      cell_segs[std::size_t(b)].push_back(int(s.net.segments.size()));
      s.net.segments.push_back(seg);
    }
  };
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      if (i + 1 < N) add_face(i * N + j, (i + 1) * N + j);
      if (j + 1 < N) add_face(i * N + j, i * N + j + 1);
    }
  for (int c = 0; c < N * N; ++c) {
    loft::CellCandidates cc;
    cc.cell = c;
    cc.labels = per_face > 1 ? std::vector<int>{0, 1, 2} : std::vector<int>{0, 1};
    for (int s2 : cell_segs[std::size_t(c)]) {
      const int other = s.net.segments[std::size_t(s2)].labels[1];
      cc.loops.push_back({0, {s2}});
      cc.loops.push_back({other, {s2}});
    }
    std::vector<loft::CellCandidate> cs;
    const int want = 1 + int(rng() % 4);
    for (int r = 0; r < want; ++r) {
      loft::CellCandidate cand;
      cand.patches.resize(cc.labels.size());
      for (int k = 0; k < int(cc.labels.size()); ++k) {
        std::vector<int> loops;
        for (int l = 0; l < int(cc.loops.size()); ++l)
          if (cc.loops[std::size_t(l)].label == k) loops.push_back(l);
        std::map<int, loft::CandidatePatch> by;
        const int groups = 1 + int(rng() % 2);
        for (int l : loops) by[int(rng() % unsigned(groups))].loops.push_back(l);
        for (auto& e : by) {
          e.second.euler = 2 - int(e.second.loops.size());
          cand.patches[std::size_t(k)].push_back(e.second);
        }
      }
      cand.score = -double(rng() % 1000) / 100.0;
      cs.push_back(cand);
    }
    std::stable_sort(cs.begin(), cs.end(),
                     [](const auto& a, const auto& b) { return a.score > b.score; });
    for (std::size_t r = 0; r < cs.size(); ++r) cs[r].rank = int(r);
    cc.candidates = cs;
    s.cells.push_back(cc);
  }
  return s;
}

// state.range(0) = N, range(1) = curves per face; constraints = the unconstrained topology of
// labels 1 and 2 with every genus free (so it is feasible and needs the whole search)
void synthetic(benchmark::State& state) {
  const Synthetic s = grid(int(state.range(0)), int(state.range(1)), 7);
  loft::CandidateSelection sel(s.net, s.cells);
  const auto free_run = sel.solve({});
  loft::TopologyConstraints tc;
  for (int l = 1; l < sel.num_labels(); ++l)
    tc.set({l, std::vector<int>(free_run.labels[std::size_t(l)].genera.size(), loft::kAnyGenus)});
  loft::SelectionResult r;
  for (auto _ : state) {
    r = sel.solve(tc);
    benchmark::DoNotOptimize(r.score);
  }
  state.counters["cells"] = double(s.cells.size());
  state.counters["met"] = r.constraints_met;
  state.counters["states_max"] = double(r.dp_states_max);
  state.counters["states_total"] = double(r.dp_states_total);
  state.counters["front_max"] = double(r.dp_front_max);
}
BENCHMARK(synthetic)
    ->Args({3, 1})
    ->Args({4, 1})
    ->Args({5, 1})
    ->Args({6, 1})
    ->Args({3, 2})
    ->Args({4, 2})
    ->Args({5, 2})
    ->Unit(benchmark::kMillisecond);

// The shipped data: frontier and candidates once (defaults of loft-sections), then the solve.
struct Shipped {
  loft::FrontierNetwork net;
  std::vector<loft::CellCandidates> cells;
  int labels = 0;
};
const Shipped* shipped(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Shipped>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second.get();
  const std::string file =
      std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/Multitopo/data/" + name + ".contour";
  std::unique_ptr<Shipped> out;
  if (std::ifstream(file)) {
    out = std::make_unique<Shipped>();
    const auto in = loft::validate_sections_input(loft::read_contour<double>(file));
    loft::PlaneArrangement<double> arr;
    arr.compute(in);
    loft::NativeMesherParams<double> mp;
    mp.resolution = 32;
    mp.curve_resolution = 0;
    const auto meshing = loft::mesh_and_check(arr, in, loft::NativeMesher<double>(mp), 2);
    out->net = loft::frontier_network(arr, meshing.mesh);
    const auto fields = loft::cell_fields(arr, meshing.mesh, out->net);
    out->cells = loft::enumerate_cells(fields, out->net, loft::CandidateParams{});
    out->labels = in.num_labels;
  }
  return (cache[name] = std::move(out)).get();
}

void real(benchmark::State& state, const char* name) {
  const Shipped* s = shipped(name);
  if (!s) {
    state.SkipWithError("shipped data absent");
    return;
  }
  const std::string protocol =
      std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/Multitopo/protocal/" + name + ".txt";
  const auto tc = loft::read_topology_protocol(protocol, s->labels);
  loft::SelectionResult r;
  for (auto _ : state) {
    loft::CandidateSelection sel(s->net, s->cells);
    r = sel.solve(tc);
    benchmark::DoNotOptimize(r.score);
  }
  std::size_t most = 0;
  for (const auto& c : s->cells) most = std::max(most, c.candidates.size());
  state.counters["cells"] = double(s->cells.size());
  state.counters["max_candidates"] = double(most);
  state.counters["met"] = r.constraints_met;
  state.counters["states_max"] = double(r.dp_states_max);
  state.counters["front_max"] = double(r.dp_front_max);
}
BENCHMARK_CAPTURE(real, mug, "mug")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(real, liver, "liver")->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
