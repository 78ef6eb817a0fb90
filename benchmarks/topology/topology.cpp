// Benchmarks of per-label topology, one ray and a full enumeration (b = 1) on Kuhn
// tetrahedralisations of 10^4, 10^5 and 2*10^5 tetrahedra with 4 and 8 labels, on two kinds of
// field (third argument):
//   0 "stress": normalised Gaussian bumps, which make hundreds of small spurious components
//     along each ray;
//   1 "harmonic": the dissertation's setting (2.4): label indicators prescribed on three
//     cross-section planes (synthetic multi-label images) and interpolated by the discrete
//     harmonic (uniform-weight Laplace) equation, one linear solve per label.
// Run: bench_topology --benchmark_out=bench_topology.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <tuple>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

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

// A smooth probability field: normalised Gaussians around n random centres, each in (0, 1) and
// summing to one (the stress case).
Eigen::MatrixXd gaussian_field(const Eigen::MatrixXd& V, int n) {
  std::mt19937 rng(42 + n);
  std::uniform_real_distribution<double> U(-0.8, 0.8);
  std::vector<Eigen::Vector3d> centres(static_cast<std::size_t>(n));
  for (auto& c : centres) c = Eigen::Vector3d(U(rng), U(rng), U(rng));
  Eigen::MatrixXd F(V.rows(), n);
  for (int v = 0; v < V.rows(); ++v) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d x = V.row(v).transpose();
      F(v, i) = std::exp(-(x - centres[static_cast<std::size_t>(i)]).squaredNorm() / 0.3);
      sum += F(v, i);
    }
    for (int i = 0; i < n; ++i) F(v, i) /= sum;
  }
  return F;
}

// The realistic case of 2.4: a synthetic n-label object (label 0 the background, labels 1..n-1
// blobs of random size, each centred near one of the planes so that it shows on a section), cut
// by the planes z = -1/2, z = 1/2 and x = 0 (grid layers). On the plane vertices F is the
// indicator of the object's label (the multi-label image of that section); elsewhere each column
// of F solves the uniform-weight discrete Laplace equation (each free value the mean of its
// neighbours; Neumann on the box), so F is harmonic, sums to one and has no interior extrema.
Eigen::MatrixXd harmonic_field(const Eigen::MatrixXd& V, const loft::SimplicialComplex& cx, int r,
                               int n) {
  std::mt19937 rng(7 + n);
  std::uniform_real_distribution<double> U(-1, 1);
  const double h = 2.0 / r;
  const double zlo = -1 + h * (r / 4), zhi = -1 + h * (3 * r / 4), x0 = -1 + h * (r / 2);
  struct Blob {
    Eigen::Vector3d c;
    double s;
  };
  std::vector<Blob> blobs;
  for (int i = 1; i < n; ++i) {
    Eigen::Vector3d c(0.6 * U(rng), 0.6 * U(rng), 0.6 * U(rng));
    const int plane = i % 3;
    if (plane == 0) c.x() = x0 + 0.15 * U(rng);
    if (plane == 1) c.z() = zlo + 0.15 * U(rng);
    if (plane == 2) c.z() = zhi + 0.15 * U(rng);
    blobs.push_back({c, 0.2 + 0.1 * U(rng)});
  }
  auto object_label = [&](const Eigen::Vector3d& x) {
    int best = 0;
    double bv = 0.5;
    for (int i = 1; i < n; ++i) {
      const auto& b = blobs[static_cast<std::size_t>(i - 1)];
      const double g = std::exp(-(x - b.c).squaredNorm() / b.s);
      if (g > bv) bv = g, best = i;
    }
    return best;
  };
  const int nv = static_cast<int>(V.rows());
  std::vector<int> fixed(static_cast<std::size_t>(nv), -1), index(static_cast<std::size_t>(nv), -1);
  int nf = 0;
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3d x = V.row(v).transpose();
    const double eps = 1e-9;
    if (std::abs(x.z() - zlo) < eps || std::abs(x.z() - zhi) < eps || std::abs(x.x() - x0) < eps)
      fixed[static_cast<std::size_t>(v)] = object_label(x);
    else
      index[static_cast<std::size_t>(v)] = nf++;
  }
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, n);
  for (int e = 0; e < cx.num_edges(); ++e)
    for (int side = 0; side < 2; ++side) {
      const int a = cx.edge(e)[side], b = cx.edge(e)[1 - side];
      const int ia = index[static_cast<std::size_t>(a)];
      if (ia < 0) continue;
      trip.emplace_back(ia, ia, 1.0);
      const int ib = index[static_cast<std::size_t>(b)];
      if (ib >= 0)
        trip.emplace_back(ia, ib, -1.0);
      else
        rhs(ia, fixed[static_cast<std::size_t>(b)]) += 1.0;
    }
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("harmonic_field: factorisation");
  const Eigen::MatrixXd X = ldlt.solve(rhs);
  Eigen::MatrixXd F(nv, n);
  for (int v = 0; v < nv; ++v)
    for (int i = 0; i < n; ++i)
      F(v, i) = index[static_cast<std::size_t>(v)] >= 0
                    ? X(index[static_cast<std::size_t>(v)], i)
                    : (fixed[static_cast<std::size_t>(v)] == i ? 1.0 : 0.0);
  return F;
}

const Problem& problem(int size_index, int n, int kind) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<Problem>> cache;
  auto& p = cache[{size_index, n, kind}];
  if (p) return *p;
  p = std::make_unique<Problem>();
  const int r = resolution(size_index);
  p->grid = loft::grid_tetrahedralization<double>(r, r, r, Eigen::Vector3d(-1, -1, -1),
                                                  Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(p->grid.V, p->grid.S);
  p->cx = std::make_unique<loft::SimplicialComplex>(mesh);
  const Eigen::MatrixXd V = p->grid.V;
  p->F = kind == 0 ? gaussian_field(V, n) : harmonic_field(V, *p->cx, r, n);
  p->w = loft::vertex_weights(mesh);
  return *p;
}

void set_counters(benchmark::State& state, const Problem& p) {
  state.counters["tets"] = static_cast<double>(p.cx->num_simplices());
  state.counters["labels"] = static_cast<double>(p.F.cols());
  state.counters["harmonic"] = static_cast<double>(state.range(2));
}

void BM_LabelTopology(benchmark::State& state) {
  const auto& p = problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                          static_cast<int>(state.range(2)));
  const Eigen::VectorXi L = loft::labels(p.F, Eigen::VectorXd::Zero(p.F.cols()));
  for (auto _ : state) {
    auto t = loft::label_topology(*p.cx, L, static_cast<int>(p.F.cols()));
    benchmark::DoNotOptimize(t);
  }
  set_counters(state, p);
}

void BM_OneRay(benchmark::State& state) {
  const auto& p = problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                          static_cast<int>(state.range(2)));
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
  const auto& p = problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                          static_cast<int>(state.range(2)));
  loft::EnumerationParams o;
  o.rays.threads = 2;
  loft::EnumerationStats st;
  std::size_t found = 0;
  for (auto _ : state) {
    auto c = loft::enumerate_topologies(*p.cx, p.F, p.w, o, &st);
    found = c.size();
    benchmark::DoNotOptimize(c);
  }
  set_counters(state, p);
  state.counters["events"] = static_cast<double>(st.events);
  state.counters["critical_sides"] = static_cast<double>(st.critical_sides);
  state.counters["local_updates"] = static_cast<double>(st.local_updates);
  state.counters["flood_updates"] = static_cast<double>(st.flood_updates);
  state.counters["reanalyses"] = static_cast<double>(st.reanalyses);
  state.counters["gave_up_budget"] = static_cast<double>(st.over_budget);
  state.counters["gave_up_boundary"] = static_cast<double>(st.at_boundary);
  state.counters["gave_up_ambiguous"] = static_cast<double>(st.ambiguous);
  state.counters["rays"] =
      static_cast<double>(loft::ray_directions(static_cast<int>(p.F.cols())).size());
  state.counters["topologies"] = static_cast<double>(found);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int kind : {1, 0})
    for (int sz = 0; sz < 3; ++sz)
      for (int n : {4, 8}) b->Args({sz, n, kind});
}
}  // namespace

BENCHMARK(BM_LabelTopology)->Apply(sizes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OneRay)->Apply(sizes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Enumeration)
    ->Apply(sizes)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

BENCHMARK_MAIN();
