// Benchmarks of the QP backends: ActiveSetQp vs AdmmQp on random strictly convex QPs with
// m = 2n rows, and warm vs cold starts on a perturbed problem (the situation of the greedy
// label updates of dissertation 3.4.2, where consecutive QPs differ in a few rows).
// Run: bench_qp --benchmark_out=bench_qp.json --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <random>

#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/admm_qp.hpp"

namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

loft::QpProblem<double> random_qp(int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  loft::QpProblem<double> qp;
  Mat B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = N(rng);
  qp.H = B * B.transpose() / n + 0.1 * Mat::Identity(n, n);
  qp.H = 0.5 * (qp.H + qp.H.transpose()).eval();
  qp.g.resize(n);
  for (int i = 0; i < n; ++i) qp.g(i) = 3.0 * N(rng);
  qp.A.resize(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) qp.A(i, j) = N(rng);
  Vec xf(n);
  for (int i = 0; i < n; ++i) xf(i) = N(rng);
  qp.b = qp.A * xf;
  for (int i = 0; i < m; ++i)
    if (i % 3 != 0) qp.b(i) -= U(rng);
  return qp;
}

// The same problem with 2 % of the rows moved (a label flip changes a few constraints).
loft::QpProblem<double> perturbed(const loft::QpProblem<double>& qp) {
  auto q = qp;
  const Eigen::Index m = q.b.size();
  for (Eigen::Index i = 0; i < m; i += 50) q.b(i) += 0.2;
  return q;
}

template <class Backend>
void run(benchmark::State& state, Backend& backend, const loft::QpProblem<double>& qp,
         const Vec& hint) {
  Vec x = hint;
  long iters = 0, solves = 0;
  for (auto _ : state) {
    x = hint;
    const loft::Info info = backend.solve(qp, x);
    if (info != loft::Info::Success) state.SkipWithError(loft::to_string(info));
    benchmark::DoNotOptimize(x.data());
    iters += backend.iterations();
    ++solves;
  }
  state.counters["n"] = static_cast<double>(qp.g.size());
  state.counters["m"] = static_cast<double>(qp.b.size());
  state.counters["iterations"] = static_cast<double>(iters) / static_cast<double>(solves);
  state.counters["active"] = static_cast<double>(backend.active_set().size());
  state.counters["objective"] = qp.objective(x);
}

void BM_ActiveSet(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto qp = random_qp(n, 2 * n, 7);
  loft::ActiveSetQp<double>::Params p;
  p.warm_start = loft::WarmStart::None;
  loft::ActiveSetQp<double> s(p);
  run(state, s, qp, Vec::Zero(n));
}

void BM_Admm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto qp = random_qp(n, 2 * n, 7);
  loft::AdmmQp<double>::Params p;
  p.warm_start = false;
  loft::AdmmQp<double> s(p);
  run(state, s, qp, Vec::Zero(n));
  state.counters["polished"] = s.polished() ? 1.0 : 0.0;
}

// Solve qp, then time the perturbed problem cold or warm-started from qp's solution.
void BM_ActiveSetPerturbed(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool warm = state.range(1) != 0;
  const auto qp = random_qp(n, 2 * n, 7);
  const auto q2 = perturbed(qp);
  loft::ActiveSetQp<double> first;
  Vec x0 = Vec::Zero(n);
  first.solve(qp, x0);
  loft::ActiveSetQp<double>::Params p;
  p.warm_start = warm ? loft::WarmStart::FromHint : loft::WarmStart::None;
  loft::ActiveSetQp<double> s(p);
  run(state, s, q2, warm ? x0 : Vec(Vec::Zero(n)));
  state.SetLabel(warm ? "warm" : "cold");
}

void BM_AdmmPerturbed(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool warm = state.range(1) != 0;
  const auto qp = random_qp(n, 2 * n, 7);
  const auto q2 = perturbed(qp);
  loft::AdmmQp<double> first;
  Vec x0 = Vec::Zero(n);
  first.solve(qp, x0);
  loft::AdmmQp<double>::Params p;
  p.warm_start = warm;
  // The warm solver starts each timed solve from qp's dual as well (copy of `first`).
  loft::AdmmQp<double> s = warm ? first : loft::AdmmQp<double>(p);
  Vec x = warm ? x0 : Vec(Vec::Zero(n));
  long iters = 0, solves = 0;
  for (auto _ : state) {
    state.PauseTiming();
    loft::AdmmQp<double> t = s;  // same dual state at every repetition
    Vec xi = x;
    state.ResumeTiming();
    if (t.solve(q2, xi) != loft::Info::Success) state.SkipWithError("admm failed");
    benchmark::DoNotOptimize(xi.data());
    iters += t.iterations();
    ++solves;
  }
  state.counters["n"] = n;
  state.counters["iterations"] = static_cast<double>(iters) / static_cast<double>(solves);
  state.SetLabel(warm ? "warm" : "cold");
}

}  // namespace

BENCHMARK(BM_ActiveSet)->Arg(50)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Admm)->Arg(50)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ActiveSetPerturbed)
    ->Args({200, 0})
    ->Args({200, 1})
    ->Args({1000, 0})
    ->Args({1000, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AdmmPerturbed)->Args({200, 0})->Args({200, 1})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
