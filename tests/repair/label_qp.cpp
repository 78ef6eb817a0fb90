// Tests of loft::LabelQpSolver (include/loft/repair/label_qp.hpp): the fast path
// (LabelQpMethod::Direct) against the reference path (the backend on each working-set dual),
// against an independent primal QP solve, warm starts, the dual-bound cutoff and thread-count
// independence.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "loft/core/parallel.hpp"
#include "loft/repair/greedy_label_solver.hpp"
#include "loft/repair/label_problem.hpp"
#include "loft/repair/label_qp.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/admm_qp.hpp"

namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using Solver = loft::LabelQpSolver<double, loft::ActiveSetQp<double>>;

// A random reduced repair problem shaped like the real one: `planes` blocks, each with its own
// label set R_p (2..labels labels, always containing 0) and `per_plane` vertices on a line;
// some vertices (junctions) lie on two or three planes. Each block is a chain Laplacian over its
// vertices (coupling the labels as in eq. 3.4: K0 ⊗ P0 + K1 ⊗ P1) plus a small random SPD part.
loft::LabelProblem<double> random_problem(unsigned seed, int planes, int per_plane, int labels) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::normal_distribution<double> G(0.0, 1.0);
  loft::LabelProblem<double> lp;
  lp.epsilon = 1e-3;
  // vertices: per_plane per plane, plus shared junctions
  std::vector<std::vector<std::pair<int, int>>> holders;  // vertex -> (plane, local index)
  std::vector<int> count(std::size_t(planes), 0);
  for (int p = 0; p < planes; ++p)
    for (int k = 0; k < per_plane; ++k) holders.push_back({{p, count[std::size_t(p)]++}});
  const int junctions = std::max(1, per_plane / 5);
  for (int j = 0; j < junctions && planes > 1; ++j) {
    std::vector<std::pair<int, int>> h;
    const int p0 = int(rng() % unsigned(planes));
    const int on = planes > 2 && j % 2 ? 3 : 2;
    for (int q = 0; q < on; ++q) {
      const int p = (p0 + q) % planes;
      h.push_back({p, count[std::size_t(p)]++});
    }
    holders.push_back(h);
  }
  int offset = 0;
  for (int p = 0; p < planes; ++p) {
    std::vector<int> R{0};
    for (int l = 1; l < labels; ++l)
      if (l == 1 || rng() % 3 != 0) R.push_back(l);
    const int m = int(R.size()), nv = count[std::size_t(p)], s = nv * m;
    Mat lap = Mat::Zero(nv, nv);
    for (int v = 0; v + 1 < nv; ++v) {
      const double w = 0.5 + std::abs(G(rng));
      lap(v, v) += w;
      lap(v + 1, v + 1) += w;
      lap(v, v + 1) -= w;
      lap(v + 1, v) -= w;
    }
    const Mat P0 = Mat::Constant(m, m, 1.0 / m), P1 = Mat::Identity(m, m) - P0;
    Mat N = Mat::Zero(s, s);
    for (int a = 0; a < nv; ++a)
      for (int b = 0; b < nv; ++b)
        N.block(a * m, b * m, m, m) =
            (a == b ? 0.05 : 0.0) * P0 + (lap(a, b) * m + (a == b ? 0.05 : 0.0)) * P1;
    Mat Rr(s, 3);
    for (int i = 0; i < s; ++i)
      for (int j = 0; j < 3; ++j) Rr(i, j) = G(rng);
    N += 0.02 * Rr * Rr.transpose();
    lp.blocks.push_back(N);
    lp.block_offset.push_back(offset);
    lp.block_labels.push_back(R);
    offset += s;
  }
  lp.entries.resize(holders.size());
  lp.candidates.resize(holders.size());
  for (std::size_t v = 0; v < holders.size(); ++v) {
    std::vector<int> present;
    for (int l = 0; l < labels; ++l) {
      bool all = true;
      for (const auto& h : holders[v]) all = all && lp.local_label(h.first, l) >= 0;
      if (all) present.push_back(l);
    }
    lp.candidates[v] = present;
    for (const auto& h : holders[v]) {
      loft::LabelProblem<double>::Entry e;
      e.block = h.first;
      const int m = int(lp.block_labels[std::size_t(h.first)].size());
      e.offset = lp.block_offset[std::size_t(h.first)] + h.second * m;
      for (int k = 0; k < m; ++k) e.f.push_back(0.3 * U(rng));
      lp.entries[v].push_back(e);
    }
  }
  return lp;
}

// A random labelling; with `partial`, about a quarter of the vertices stay unassigned (-1).
std::vector<int> random_labels(const loft::LabelProblem<double>& lp, std::mt19937& rng,
                               bool partial) {
  std::vector<int> a(std::size_t(lp.num_vertices()));
  for (std::size_t v = 0; v < a.size(); ++v) {
    const auto& c = lp.candidates[v];
    a[v] = c[rng() % c.size()];
    if (partial && rng() % 4 == 0) a[v] = -1;
  }
  return a;
}

// The largest violation of the constraints (3.6) of `labels` at x, relative to 1 + |b|.
double max_violation(const loft::LabelProblem<double>& lp, const std::vector<int>& labels,
                     const Vec& x) {
  double worst = 0;
  Solver::for_each_row(lp, labels, [&](int, int, int, int plus, int minus, double b) {
    worst = std::max(worst, (b - (x(plus) - x(minus))) / (1 + std::abs(b)));
  });
  return worst;
}

struct CountingQp {  // a backend that counts its calls and delegates to ActiveSetQp
  using Scalar = double;
  loft::Info solve(const loft::QpProblem<double>& qp, Eigen::Ref<Eigen::VectorXd> x) {
    ++calls;
    return inner.solve(qp, x);
  }
  loft::ActiveSetQp<double> inner;
  static inline int calls = 0;
};

// the same backend declaring the optional capability of the QpBackend concept (qp_backend.hpp)
struct CountingDirectQp : CountingQp {
  static constexpr bool direct_label_dual = true;
};

}  // namespace

namespace {
// The fast path against the backend path on four labellings (the last one partial) of one
// random problem, and against an independent primal QP solve.
void check_paths_agree(int seed) {
  INFO("seed " << seed);
  const int planes = 2 + seed % 3, per_plane = 8 + (seed * 7) % 30, labels = 2 + seed % 3;
  const auto lp = random_problem(unsigned(seed), planes, per_plane, labels);
  Solver direct, plain;
  direct.set_method(loft::LabelQpMethod::Direct);
  plain.set_method(loft::LabelQpMethod::Backend);
  REQUIRE(direct.uses_direct());
  REQUIRE_FALSE(plain.uses_direct());
  direct.prepare(lp);
  plain.prepare(lp);
  std::mt19937 rng(unsigned(100 + seed));
  for (int trial = 0; trial < 4; ++trial) {
    const bool partial = trial == 3;
    const auto labels_v = random_labels(lp, rng, partial);
    loft::ActiveSetQp<double> be;
    Solver::Result a, b;
    REQUIRE(plain.solve(lp, labels_v, {}, be, a) == loft::Info::Success);
    REQUIRE(direct.solve(lp, labels_v, {}, be, b) == loft::Info::Success);
    CHECK(b.direct);
    CHECK_FALSE(a.direct);
    CHECK_FALSE(b.cut_off);
    const double scale = std::max(1.0, a.x.cwiseAbs().maxCoeff());
    CHECK(std::abs(a.energy - b.energy) <= 1e-9 * std::max(1e-12, std::abs(a.energy)));
    CHECK((a.x - b.x).cwiseAbs().maxCoeff() <= 1e-7 * scale);
    CHECK(max_violation(lp, labels_v, b.x) <= 1e-7);
    CHECK(b.energy == Approx(lp.energy(b.x)).epsilon(1e-10));
    if (!partial) {
      // an independent primal solve of the explicit QP (H = 2 blockdiag N_p, A x >= b)
      const auto qp = lp.qp(labels_v);
      Vec x = Vec::Zero(lp.num_variables());
      loft::ActiveSetQp<double> primal;
      REQUIRE(primal.solve(qp, x) == loft::Info::Success);
      CHECK(std::abs(primal.objective() - b.energy) <= 1e-9 * std::max(1e-12, std::abs(b.energy)));
    }
  }
}
}  // namespace

// Seeds 1..6 cover 2..4 planes, 2..4 labels and 13..36 vertices per plane; the [.slow] cases
// (Release only: tests/repair/CMakeLists.txt) run more instances of the same check.
TEST_CASE("label_qp: the fast path and the backend path give the same QP solutions",
          "[repair][label_qp]") {
  for (int seed = 1; seed <= 6; ++seed) check_paths_agree(seed);
}

TEST_CASE("label_qp: the fast path and the backend path agree on 18 more instances",
          "[repair][label_qp][.slow]") {
  for (int seed = 7; seed <= 24; ++seed) check_paths_agree(seed);
}

namespace {
// Warm starts on problems `first..last`: from the parent's working set and from every row (a
// deliberately bad guess) the solver finds the cold-start solution.
void check_warm_starts(int first, int last) {
  for (int seed = first; seed <= last; ++seed) {
    INFO("seed " << seed);
    const auto lp = random_problem(unsigned(40 + seed), 3, 25, 3);
    Solver s;
    s.prepare(lp);
    REQUIRE(s.uses_direct());  // Auto with ActiveSetQp takes the fast path
    std::mt19937 rng{unsigned(seed)};
    const auto base = random_labels(lp, rng, false);
    loft::ActiveSetQp<double> be;
    Solver::Result parent;
    REQUIRE(s.solve(lp, base, {}, be, parent) == loft::Info::Success);
    REQUIRE_FALSE(parent.working.empty());
    // every key of the full row set: a deliberately bad guess
    std::vector<long> all;
    Solver::for_each_row(lp, base, [&](int v, int k, int i, int, int, double) {
      all.push_back(Solver::row_key(v, k, i));
    });
    for (int t = 0; t < 6; ++t) {
      auto lab = base;
      const int v = int(rng() % lab.size());
      const auto& c = lp.candidates[std::size_t(v)];
      lab[std::size_t(v)] = c[rng() % c.size()];
      Solver::Result cold, warm, bad;
      REQUIRE(s.solve(lp, lab, {}, be, cold) == loft::Info::Success);
      REQUIRE(s.solve(lp, lab, parent.working, be, warm) == loft::Info::Success);
      REQUIRE(s.solve(lp, lab, all, be, bad) == loft::Info::Success);
      const double tol = 1e-9 * std::max(1e-12, std::abs(cold.energy));
      CHECK(std::abs(warm.energy - cold.energy) <= tol);
      CHECK(std::abs(bad.energy - cold.energy) <= tol);
      CHECK((warm.x - cold.x).cwiseAbs().maxCoeff() <= 1e-7 * (1 + cold.x.cwiseAbs().maxCoeff()));
      CHECK(warm.direct);
      CHECK(bad.direct);
    }
  }
}

// The dual-bound cutoff on problems `first..last`; returns how many solves it cut off.
int check_cutoff(int first, int last) {
  int cut = 0;
  for (int seed = first; seed <= last; ++seed) {
    INFO("seed " << seed);
    const auto lp = random_problem(unsigned(70 + seed), 3, 30, 4);
    Solver s;
    s.prepare(lp);
    std::mt19937 rng{unsigned(seed)};
    const auto lab = random_labels(lp, rng, false);
    loft::ActiveSetQp<double> be;
    Solver::Result full;
    REQUIRE(s.solve(lp, lab, {}, be, full) == loft::Info::Success);
    REQUIRE(full.energy > 0);
    for (double f : {0.1, 0.5, 0.9, 0.999}) {
      Solver::Result r;
      REQUIRE(s.solve(lp, lab, {}, be, r, f * full.energy) == loft::Info::Success);
      if (r.cut_off) {
        ++cut;
        CHECK(r.energy > f * full.energy);                     // it beat the cutoff ...
        CHECK(r.energy <= full.energy * (1 + 1e-12) + 1e-15);  // ... and is a lower bound
      } else {
        CHECK(std::abs(r.energy - full.energy) <= 1e-12 * full.energy);
      }
    }
    // a cutoff above the optimum never cuts
    Solver::Result r;
    REQUIRE(s.solve(lp, lab, {}, be, r, 1.01 * full.energy) == loft::Info::Success);
    CHECK_FALSE(r.cut_off);
    CHECK(r.energy == Approx(full.energy).epsilon(1e-12));
    // the backend path ignores the cutoff
    Solver plain;
    plain.set_method(loft::LabelQpMethod::Backend);
    plain.prepare(lp);
    REQUIRE(plain.solve(lp, lab, {}, be, r, 0.1 * full.energy) == loft::Info::Success);
    CHECK_FALSE(r.cut_off);
    CHECK(r.energy == Approx(full.energy).epsilon(1e-9));
  }
  return cut;
}

// Every single flip of one random problem with `per_plane` vertices on each of its 4 planes,
// evaluated on 1 and on 2 threads, and the greedy on top of it.
void check_thread_independence(int per_plane) {
  const auto lp = random_problem(7u, 4, per_plane, 3);
  Solver s;
  s.prepare(lp);
  std::mt19937 rng(3u);
  const auto base = random_labels(lp, rng, false);
  loft::ActiveSetQp<double> be0;
  Solver::Result parent;
  REQUIRE(s.solve(lp, base, {}, be0, parent) == loft::Info::Success);
  // every single flip, evaluated on 1 and on 2 threads by one shared (const) solver
  std::vector<std::pair<int, int>> flips;
  for (int v = 0; v < lp.num_vertices(); ++v)
    for (int l : lp.candidates[std::size_t(v)])
      if (l != base[std::size_t(v)]) flips.push_back({v, l});
  auto run = [&](int threads) {
    std::vector<Solver::Result> out(flips.size());
    loft::parallel_for(
        0, std::ptrdiff_t(flips.size()),
        [&](std::ptrdiff_t b, std::ptrdiff_t e) {
          loft::ActiveSetQp<double> be;
          for (std::ptrdiff_t k = b; k < e; ++k) {
            auto lab = base;
            lab[std::size_t(flips[std::size_t(k)].first)] = flips[std::size_t(k)].second;
            s.solve(lp, lab, parent.working, be, out[std::size_t(k)]);
          }
        },
        threads, 1);
    return out;
  };
  const auto one = run(1), two = run(2);
  REQUIRE(one.size() == two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    CHECK(one[k].info == two[k].info);
    CHECK(one[k].energy == two[k].energy);  // bitwise
    CHECK(one[k].working == two[k].working);
  }
  // the greedy search on top of it: same labels and energy on 1 and 2 threads
  loft::GreedyParams gp;
  gp.max_iterations = 10;
  loft::GreedyLabelSolver<double> g1, g2;
  gp.threads = 1;
  g1.compute(lp, base, gp);
  gp.threads = 2;
  g2.compute(lp, base, gp);
  CHECK(g1.labels() == g2.labels());
  CHECK(g1.energy() == g2.energy());
  CHECK(g1.energy() <= parent.energy);
}
}  // namespace

TEST_CASE("label_qp: warm starts from related labellings give the cold-start solution",
          "[repair][label_qp]") {
  check_warm_starts(1, 3);
}

TEST_CASE("label_qp: warm starts give the cold-start solution on 7 more instances",
          "[repair][label_qp][.slow]") {
  check_warm_starts(4, 10);
}

// the low cutoffs do cut (a cold start begins at bound 0)
TEST_CASE("label_qp: the dual-bound cutoff stops only candidates that cannot beat it",
          "[repair][label_qp]") {
  CHECK(check_cutoff(1, 3) > 0);
}

TEST_CASE("label_qp: the dual-bound cutoff on 7 more instances", "[repair][label_qp][.slow]") {
  CHECK(check_cutoff(4, 10) > 0);
}

TEST_CASE("label_qp: results do not depend on the thread count", "[repair][label_qp]") {
  check_thread_independence(15);
}

TEST_CASE("label_qp: results do not depend on the thread count at 35 vertices a plane",
          "[repair][label_qp][.slow]") {
  check_thread_independence(35);
}

TEST_CASE("label_qp: method selection and the backend policy", "[repair][label_qp]") {
  const auto lp = random_problem(11u, 2, 12, 3);
  std::mt19937 rng(5u);
  const auto lab = random_labels(lp, rng, false);
  loft::LabelQpSolver<double, CountingQp> s;
  CHECK(s.method() == loft::LabelQpMethod::Auto);
  CHECK_FALSE(s.uses_direct());  // Auto with another backend: the reference path
  s.prepare(lp);
  CountingQp be;
  loft::LabelQpSolver<double, CountingQp>::Result a, b;
  CountingQp::calls = 0;
  REQUIRE(s.solve(lp, lab, {}, be, a) == loft::Info::Success);
  CHECK(CountingQp::calls > 0);
  CHECK_FALSE(a.direct);
  s.set_method(loft::LabelQpMethod::Direct);
  CHECK(s.uses_direct());
  CountingQp::calls = 0;
  REQUIRE(s.solve(lp, lab, {}, be, b) == loft::Info::Success);
  CHECK(CountingQp::calls == 0);  // the fast path does not need the backend
  CHECK(b.direct);
  CHECK(b.energy == Approx(a.energy).epsilon(1e-9));
  // an unconstrained labelling (all -1) has the zero solution on both paths
  const std::vector<int> none(std::size_t(lp.num_vertices()), -1);
  REQUIRE(s.solve(lp, none, {}, be, b) == loft::Info::Success);
  CHECK(b.energy == 0);
  CHECK(b.working.empty());
}

TEST_CASE("label_qp: a tolerance that is not > 0 and finite is refused", "[repair][label_qp]") {
  for (double t : {0.0, -1e-7, std::nan(""), std::numeric_limits<double>::infinity()})
    CHECK_THROWS_AS(Solver(t), loft::InvalidInput);
  Solver s(1e-6);
  CHECK(s.tolerance() == 1e-6);
  CHECK_THROWS_AS(s.set_tolerance(0.0), loft::InvalidInput);
  CHECK_THROWS_AS(s.set_tolerance(std::nan("")), loft::InvalidInput);
  CHECK(s.tolerance() == 1e-6);  // unchanged by the refused values
  s.set_tolerance(1e-8);
  CHECK(s.tolerance() == 1e-8);
}

// docs/concepts.md, section 5: LabelQpMethod::Auto follows the capability a backend declares
// (`direct_label_dual`), never its type; GreedyParams::qp_method chooses the method.
TEST_CASE("label_qp: Auto reads the backend's declared capability, not its type",
          "[repair][label_qp]") {
  static_assert(loft::has_direct_label_dual_v<loft::ActiveSetQp<double>>);
  static_assert(!loft::has_direct_label_dual_v<loft::AdmmQp<double>>);
  static_assert(!loft::has_direct_label_dual_v<CountingQp>);
  static_assert(loft::has_direct_label_dual_v<CountingDirectQp>);
  const auto lp = random_problem(12u, 2, 12, 3);
  std::mt19937 rng(6u);
  const auto lab = random_labels(lp, rng, false);
  loft::LabelQpSolver<double, CountingDirectQp> s;
  REQUIRE(s.method() == loft::LabelQpMethod::Auto);
  CHECK(s.uses_direct());  // a user backend gets the fast path by declaring it
  s.prepare(lp);
  CountingDirectQp be;
  loft::LabelQpSolver<double, CountingDirectQp>::Result a, b;
  CountingQp::calls = 0;
  REQUIRE(s.solve(lp, lab, {}, be, a) == loft::Info::Success);
  CHECK(a.direct);
  CHECK(CountingQp::calls == 0);
  s.set_method(loft::LabelQpMethod::Backend);
  CHECK_FALSE(s.uses_direct());
  REQUIRE(s.solve(lp, lab, {}, be, b) == loft::Info::Success);
  CHECK_FALSE(b.direct);
  CHECK(CountingQp::calls > 0);
  CHECK(b.energy == Approx(a.energy).epsilon(1e-9));
  // the greedy forwards GreedyParams::qp_method: the backend path calls the backend, Auto not
  std::vector<int> init(std::size_t(lp.num_vertices()));
  for (int v = 0; v < lp.num_vertices(); ++v)
    init[std::size_t(v)] = lp.candidates[std::size_t(v)][0];
  loft::GreedyParams gp;
  gp.threads = 1;
  gp.max_iterations = 3;
  loft::GreedyLabelSolver<double, CountingDirectQp> g;
  CountingQp::calls = 0;
  g.compute(lp, init, gp);
  const int auto_calls = CountingQp::calls;
  const double auto_energy = g.initial_energy();
  gp.qp_method = loft::LabelQpMethod::Backend;
  CountingQp::calls = 0;
  g.compute(lp, init, gp);
  CHECK(auto_calls == 0);
  CHECK(CountingQp::calls > 0);
  CHECK(g.initial_energy() == Approx(auto_energy).epsilon(1e-9));
}
