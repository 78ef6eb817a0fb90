// Benchmarks of per-label topology, one ray and a full enumeration (b = 1) on Kuhn
// tetrahedralisations of 10^4, 10^5 and 2*10^5 tetrahedra with 4 and 8 labels.
// Run: bench_topology --benchmark_out=bench_topology.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/interface/labels.hpp"
#include "loft/topology/enumerate_topologies.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/ray_sampling.hpp"

namespace {
struct Problem {
  loft::GridMesh<double, 3> grid;
  std::unique_ptr<loft::SimplicialComplex> cx;
  Eigen::MatrixXd F;
  Eigen::VectorXd w;
};

// Grid resolution per size index: 6 n^3 tetrahedra = 10368, 105456, 196608.
int resolution(int size_index) {
  static const int r[3] = {12, 26, 32};
  return r[size_index];
}

// A smooth probability field: normalised Gaussians around n random centres (like the harmonic
// indicator functions of 2.4.1, each in (0, 1) and summing to one).
const Problem& problem(int size_index, int n) {
  static std::map<std::pair<int, int>, std::unique_ptr<Problem>> cache;
  auto& p = cache[{size_index, n}];
  if (p) return *p;
  p = std::make_unique<Problem>();
  const int r = resolution(size_index);
  p->grid = loft::grid_tetrahedralization<double>(r, r, r, Eigen::Vector3d(-1, -1, -1),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(p->grid.V, p->grid.S);
  p->cx = std::make_unique<loft::SimplicialComplex>(mesh);
  std::mt19937 rng(42 + n);
  std::uniform_real_distribution<double> U(-0.8, 0.8);
  std::vector<Eigen::Vector3d> centres(static_cast<std::size_t>(n));
  for (auto& c : centres) c = Eigen::Vector3d(U(rng), U(rng), U(rng));
  p->F.resize(p->grid.V.rows(), n);
  for (int v = 0; v < p->grid.V.rows(); ++v) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d x = p->grid.V.row(v).transpose();
      p->F(v, i) = std::exp(-(x - centres[static_cast<std::size_t>(i)]).squaredNorm() / 0.3);
      sum += p->F(v, i);
    }
    for (int i = 0; i < n; ++i) p->F(v, i) /= sum;
  }
  p->w = loft::vertex_weights(mesh);
  return *p;
}

void set_counters(benchmark::State& state, const Problem& p) {
  state.counters["tets"] = static_cast<double>(p.cx->num_simplices());
  state.counters["labels"] = static_cast<double>(p.F.cols());
}

void BM_LabelTopology(benchmark::State& state) {
  const auto& p = problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Eigen::VectorXi L = loft::labels(p.F, Eigen::VectorXd::Zero(p.F.cols()));
  for (auto _ : state) {
    auto t = loft::label_topology(*p.cx, L, static_cast<int>(p.F.cols()));
    benchmark::DoNotOptimize(t);
  }
  set_counters(state, p);
}

void BM_OneRay(benchmark::State& state) {
  const auto& p = problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto dirs = loft::ray_directions(static_cast<int>(p.F.cols()), 1);
  std::size_t k = 0, events = 0, critical = 0, rays = 0;
  for (auto _ : state) {
    auto r = loft::sample_ray(*p.cx, p.F, dirs[k]);
    k = (k + 97) % dirs.size();
    events += r.events.size();
    critical += static_cast<std::size_t>(r.num_critical());
    ++rays;
    benchmark::DoNotOptimize(r);
  }
  set_counters(state, p);
  state.counters["events_per_ray"] = double(events) / double(rays);
  state.counters["critical_per_ray"] = double(critical) / double(rays);
}

void BM_Enumeration(benchmark::State& state) {
  const auto& p = problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  loft::EnumerationOptions o;
  o.rays.threads = 2;
  std::size_t found = 0;
  for (auto _ : state) {
    auto c = loft::enumerate_topologies(*p.cx, p.F, p.w, o);
    found = c.size();
    benchmark::DoNotOptimize(c);
  }
  set_counters(state, p);
  state.counters["rays"] =
      static_cast<double>(loft::ray_directions(static_cast<int>(p.F.cols())).size());
  state.counters["topologies"] = static_cast<double>(found);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int s = 0; s < 3; ++s)
    for (int n : {4, 8}) b->Args({s, n});
}

// The full enumeration with 8 labels shoots 2186 rays; on 10^5 and 2*10^5 tetrahedra it takes
// far longer than a benchmark run can afford on this machine (see docs/interface-sets.md), so
// it is registered for 10^4 tetrahedra only; 4 labels (26 rays) run at all sizes.
void enumeration_sizes(benchmark::internal::Benchmark* b) {
  for (int s = 0; s < 3; ++s) b->Args({s, 4});
  b->Args({0, 8});
}
}  // namespace

BENCHMARK(BM_LabelTopology)->Apply(sizes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OneRay)->Apply(sizes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Enumeration)
    ->Apply(enumeration_sizes)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

BENCHMARK_MAIN();
