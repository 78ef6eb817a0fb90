// Benchmarks of loft::Vipss on the planck point sets (data/points/planck_<n>.xyz), n = 500 ...
// 4000. Each stage of compute() is reported as a counter (seconds): build_h, init, optimize,
// build_function, total, and the final energy g^T H g in input coordinates. BM_Evaluate times
// 10^6 evaluations of the interpolant. Run (see README.md):
//   bench_vipss --benchmark_out=vipss.json --benchmark_out_format=json --benchmark_filter=...
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <string>

#include "loft/io/xyz.hpp"
#include "loft/vipss.hpp"

namespace {
Eigen::MatrixXd read_points(int n) {
  return loft::read_xyz(std::string(LOFT_TEST_DATA_DIR) + "/points/planck_" + std::to_string(n) +
                        ".xyz")
      .points;
}

// Peak resident set size of the process so far, in MB (Linux reports kB).
double peak_rss_mb() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return static_cast<double>(r.ru_maxrss) / 1024.0;
}

// CPU seconds (user + system) of the whole process, all threads.
double process_cpu_s() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return static_cast<double>(r.ru_utime.tv_sec + r.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(r.ru_utime.tv_usec + r.ru_stime.tv_usec);
}

void BM_Vipss(benchmark::State& state) {
  const Eigen::MatrixXd P = read_points(static_cast<int>(state.range(0)));
  loft::VipssTimings sum;
  double energy = 0, iterations = 0;
  double cpu = 0;
  for (auto _ : state) {
    loft::Vipss<3> v;
    const double c0 = process_cpu_s();
    v.compute(P);
    cpu += process_cpu_s() - c0;
    const auto& t = v.timings();
    sum.build_h += t.build_h;
    sum.init += t.init;
    sum.optimize += t.optimize;
    sum.build_function += t.build_function;
    sum.total += t.total;
    energy = v.energy();
    iterations = v.iterations();
  }
  const double k = static_cast<double>(state.iterations());
  state.counters["build_h_s"] = sum.build_h / k;
  state.counters["init_s"] = sum.init / k;
  state.counters["optimize_s"] = sum.optimize / k;
  state.counters["build_function_s"] = sum.build_function / k;
  state.counters["total_s"] = sum.total / k;
  state.counters["energy"] = energy;
  state.counters["iterations"] = iterations;
  state.counters["cpu_s"] = cpu / k;
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_Vipss)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(4000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_Evaluate(benchmark::State& state) {
  const Eigen::MatrixXd P = read_points(static_cast<int>(state.range(0)));
  loft::Vipss<3> v(P);
  const auto& f = v.function();
  const Eigen::Index m = 1000000;
  Eigen::Matrix<double, Eigen::Dynamic, 3> Q(m, 3);
  for (Eigen::Index i = 0; i < m; ++i)
    Q.row(i) << -1 + 2.0 * (i % 100) / 99, -1 + 2.0 * ((i / 100) % 100) / 99,
        -1 + 2.0 * (i / 10000) / 99;
  Eigen::VectorXd values(m);
  for (auto _ : state) {
    f.evaluate(Q, values);
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(m), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Evaluate)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(4000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_CholeskyFactor(benchmark::State& state) {
  const Eigen::Index N = state.range(0);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Random(N, N);
  const Eigen::MatrixXd A = R + R.transpose() + 2.0 * double(N) * Eigen::MatrixXd::Identity(N, N);
  for (auto _ : state) {
    loft::CholeskySolver<double> s;
    Eigen::MatrixXd C = A;
    benchmark::DoNotOptimize(s.compute(std::move(C)));
  }
}
BENCHMARK(BM_CholeskyFactor)
    ->Arg(1500)
    ->Arg(3000)
    ->Arg(6000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
}  // namespace
BENCHMARK_MAIN();
