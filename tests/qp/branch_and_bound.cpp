#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "loft/repair/branch_and_bound.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/qp/admm_qp.hpp"
#include "qp_test_util.hpp"

using qptest::Mat;
using qptest::Vec;

namespace {

// A toy version of the reduced repair problem (eqs. 3.6, 3.8): P planes share V vertices of an
// intersection line, each with L labels; the energy couples neighbouring vertices (a chain
// Laplacian plus a dense random SPD part); the signed-distance values f disagree between planes.
struct Toy {
  int P, V, L;
  double eps = 1e-3;
  std::vector<Mat> N;
  std::vector<Mat> f;  // f[p](v, l)

  Toy(int planes, int vertices, int labels, unsigned seed) : P(planes), V(vertices), L(labels) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> G(0.0, 1.0);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    const int s = V * L;
    for (int p = 0; p < P; ++p) {
      Mat lap = Mat::Zero(V, V);
      for (int v = 0; v + 1 < V; ++v) {
        lap(v, v) += 1;
        lap(v + 1, v + 1) += 1;
        lap(v, v + 1) -= 1;
        lap(v + 1, v) -= 1;
      }
      Mat K = Mat::Zero(s, s);
      for (int a = 0; a < V; ++a)
        for (int b = 0; b < V; ++b)
          K.block(a * L, b * L, L, L) = (lap(a, b) + (a == b ? 0.3 : 0.0)) * Mat::Identity(L, L);
      Mat R(s, s);
      for (int i = 0; i < s; ++i)
        for (int j = 0; j < s; ++j) R(i, j) = G(rng);
      N.push_back(K + 0.2 * R * R.transpose() / s);
      Mat fp(V, L);
      for (int v = 0; v < V; ++v)
        for (int l = 0; l < L; ++l) fp(v, l) = U(rng);
      f.push_back(fp);
    }
  }
  int index(int p, int v, int l) const { return (p * V + v) * L + l; }
  int n() const { return P * V * L; }

  // The builder: assigned vertices get the constraints of their label, unassigned ones none.
  loft::QpProblem<double> operator()(const std::vector<int>& a) const {
    loft::QpProblem<double> qp;
    qp.H = Mat::Zero(n(), n());
    for (int p = 0; p < P; ++p) qp.H.block(p * V * L, p * V * L, V * L, V * L) = 2.0 * N[p];
    qp.g = Vec::Zero(n());
    int rows = 0;
    for (int v = 0; v < V; ++v)
      if (a[v] >= 0) rows += P * (L - 1);
    qp.A = Mat::Zero(rows, n());
    qp.b = Vec::Zero(rows);
    int r = 0;
    for (int v = 0; v < V; ++v) {
      if (a[v] < 0) continue;
      const int l = a[v];
      for (int p = 0; p < P; ++p)
        for (int i = 0; i < L; ++i) {
          if (i == l) continue;
          qp.A(r, index(p, v, l)) = 1.0;
          qp.A(r, index(p, v, i)) = -1.0;
          qp.b(r) = f[p](v, i) - f[p](v, l) + eps;
          ++r;
        }
    }
    return qp;
  }
  std::vector<std::vector<int>> candidates() const {
    std::vector<int> all(L);
    for (int l = 0; l < L; ++l) all[l] = l;
    return std::vector<std::vector<int>>(V, all);
  }
  // The same problem as a loft::LabelProblem (for the repair's fast path).
  loft::LabelProblem<double> label_problem() const {
    loft::LabelProblem<double> lp;
    lp.epsilon = eps;
    std::vector<int> labels(L);
    for (int l = 0; l < L; ++l) labels[l] = l;
    for (int p = 0; p < P; ++p) {
      lp.blocks.push_back(N[p]);
      lp.block_offset.push_back(p * V * L);
      lp.block_labels.push_back(labels);
    }
    lp.entries.resize(std::size_t(V));
    for (int v = 0; v < V; ++v)
      for (int p = 0; p < P; ++p) {
        loft::LabelProblem<double>::Entry e;
        e.block = p;
        e.offset = index(p, v, 0);
        for (int l = 0; l < L; ++l) e.f.push_back(f[p](v, l));
        lp.entries[std::size_t(v)].push_back(e);
      }
    lp.candidates = candidates();
    return lp;
  }
  // The energy sum_p g_p^T N_p g_p of x.
  double energy(const Vec& x) const {
    double e = 0;
    for (int p = 0; p < P; ++p) {
      const Vec xp = x.segment(p * V * L, V * L);
      e += xp.dot(N[p] * xp);
    }
    return e;
  }
};

// Exhaustive enumeration of all L^V labellings with the given backend.
template <class Backend>
double exhaustive(const Toy& toy, Backend& backend, std::vector<int>* best_labels = nullptr) {
  std::vector<int> a(toy.V, 0);
  double best = std::numeric_limits<double>::infinity();
  for (;;) {
    const auto qp = toy(a);
    Vec x = Vec::Zero(toy.n());
    if (backend.solve(qp, x) != loft::Info::Success) FAIL("exhaustive: a QP failed");
    const double e = qp.objective(x);
    if (e < best) {
      best = e;
      if (best_labels) *best_labels = a;
    }
    int k = 0;
    while (k < toy.V && ++a[k] == toy.L) a[k++] = 0;
    if (k == toy.V) break;
  }
  return best;
}

}  // namespace

TEST_CASE("BranchAndBoundLabels matches exhaustive enumeration", "[qp]") {
  struct Case {
    int P, V, L;
    unsigned seed;
  };
  for (const Case c : {Case{2, 8, 3, 1}, Case{2, 12, 2, 2}, Case{3, 10, 2, 3}, Case{1, 7, 3, 4}}) {
    const Toy toy(c.P, c.V, c.L, c.seed);
    loft::ActiveSetQp<double> as;
    std::vector<int> ex_labels;
    const double ex = exhaustive(toy, as, &ex_labels);
    loft::BranchAndBoundLabels<double> bb;
    bb.compute(toy.candidates(), toy);
    INFO("P " << c.P << " V " << c.V << " L " << c.L << ": " << bb.qp_solves() << " QP solves");
    REQUIRE(bb.info() == loft::Info::Success);
    CHECK(bb.proven_optimal());
    CHECK(bb.objective() == Approx(ex).epsilon(1e-9));
    if (c.P > 1) CHECK(bb.objective() > 0.0);  // the planes disagree
    REQUIRE(bb.labels().size() == static_cast<std::size_t>(c.V));
    // The solution is feasible for its labels and its energy is g^T N g = objective (H = 2N).
    const auto qp = toy(bb.labels());
    CHECK(qp.max_violation(bb.solution()) < 1e-9);
    CHECK(toy.energy(bb.solution()) == Approx(bb.objective()).epsilon(1e-9));
    CHECK(bb.root_bound() <= bb.objective());
    long all = 1;
    for (int v = 0; v < c.V; ++v) all *= c.L;
    CHECK(bb.qp_solves() < all);  // the bounds prune
  }
}

TEST_CASE("BranchAndBoundLabels on a LabelProblem matches exhaustive enumeration", "[qp]") {
  struct Case {
    int P, V, L;
    unsigned seed;
  };
  // Exhaustive enumeration solves L^V QPs per case (3^9 = 19683 took most of a minute under
  // the sanitizers): up to 6561 here.
  for (const Case c : {Case{2, 8, 3, 1}, Case{2, 11, 2, 2}, Case{3, 10, 2, 3}, Case{1, 7, 3, 4},
                       Case{3, 7, 3, 5}, Case{2, 8, 3, 6}}) {
    const Toy toy(c.P, c.V, c.L, c.seed);
    loft::ActiveSetQp<double> as;
    std::vector<int> ex_labels;
    const double ex = exhaustive(toy, as, &ex_labels);
    const auto lp = toy.label_problem();
    loft::BranchAndBoundLabels<double> bb;
    bb.compute(lp);
    INFO("P " << c.P << " V " << c.V << " L " << c.L << ": " << bb.qp_solves() << " QP solves");
    REQUIRE(bb.info() == loft::Info::Success);
    CHECK(bb.objective() == Approx(ex).epsilon(1e-7));
    REQUIRE(bb.labels().size() == static_cast<std::size_t>(c.V));
    const auto qp = toy(bb.labels());
    CHECK(qp.max_violation(bb.solution()) < 1e-6);
    CHECK(toy.energy(bb.solution()) == Approx(bb.objective()).epsilon(1e-9));
    CHECK(bb.root_bound() <= bb.objective());
    // the greedy result as the first incumbent: same optimum
    loft::BranchAndBoundLabels<double> warm;
    warm.compute(lp, {}, ex_labels);
    CHECK(warm.objective() == Approx(ex).epsilon(1e-7));
  }
  // a budget of one QP solve stops the search
  const Toy toy(2, 8, 3, 1);
  loft::BranchAndBoundParams<double> p;
  p.max_qp_solves = 1;
  loft::BranchAndBoundLabels<double> bb;
  bb.compute(toy.label_problem(), p);
  CHECK(bb.info() == loft::Info::NoConvergence);
  auto bad = toy.label_problem();
  bad.candidates[2].clear();
  CHECK_THROWS_WITH(bb.compute(bad), Catch::Contains("vertex 2 has no candidate"));
}

TEST_CASE("BranchAndBoundLabels with the ADMM backend reaches the same optimum", "[qp]") {
  const Toy toy(2, 7, 2, 11);
  loft::BranchAndBoundLabels<double> ref;
  ref.compute(toy.candidates(), toy);
  loft::BranchAndBoundLabels<double, loft::AdmmQp<double>> bb;
  bb.compute(toy.candidates(), toy);
  REQUIRE(bb.info() == loft::Info::Success);
  CHECK(bb.objective() == Approx(ref.objective()).epsilon(1e-7));
}

TEST_CASE("BranchAndBoundLabels: a hand-written mock backend plugs in", "[qp]") {
  const Toy toy(1, 4, 2, 21);  // n = 8, at most 4 rows: brute force over 16 active sets
  qptest::BruteForceQp mock;
  const double ex = exhaustive(toy, mock);
  loft::BranchAndBoundLabels<double, qptest::BruteForceQp> bb;
  bb.compute(toy.candidates(), toy);
  REQUIRE(bb.info() == loft::Info::Success);
  CHECK(bb.objective() == Approx(ex).epsilon(1e-9));
  CHECK(bb.backend().solves == bb.qp_solves());
}

TEST_CASE("BranchAndBoundLabels: an optimal initial labelling expands no more nodes", "[qp]") {
  const Toy toy(2, 9, 2, 31);
  loft::BranchAndBoundLabels<double> cold, warm;
  cold.compute(toy.candidates(), toy);
  REQUIRE(cold.info() == loft::Info::Success);
  warm.compute(toy.candidates(), toy, {}, cold.labels());
  REQUIRE(warm.info() == loft::Info::Success);
  CHECK(warm.objective() == Approx(cold.objective()).epsilon(1e-12));
  CHECK(warm.nodes() <= cold.nodes());
}

TEST_CASE("BranchAndBoundLabels: builder with an output argument", "[qp]") {
  const Toy toy(2, 6, 3, 41);
  int calls = 0;
  auto builder = [&](const std::vector<int>& a, loft::QpProblem<double>& qp) {
    ++calls;
    qp = toy(a);
  };
  loft::BranchAndBoundLabels<double> bb, ref;
  bb.compute(toy.candidates(), builder);
  ref.compute(toy.candidates(), toy);
  REQUIRE(bb.info() == loft::Info::Success);
  CHECK(bb.objective() == Approx(ref.objective()).epsilon(1e-12));
  CHECK(calls == bb.qp_solves());
}

TEST_CASE("BranchAndBoundLabels: restricted candidates, infeasible labels, limits", "[qp]") {
  const Toy toy(2, 6, 3, 51);
  SECTION("candidate sets restrict the search") {
    auto cand = toy.candidates();
    cand[2] = {1};
    cand[4] = {0, 2};
    loft::BranchAndBoundLabels<double> bb;
    bb.compute(cand, toy);
    REQUIRE(bb.info() == loft::Info::Success);
    CHECK(bb.labels()[2] == 1);
    CHECK(bb.labels()[4] != 1);
    // Brute force over the restricted set.
    loft::ActiveSetQp<double> as;
    double best = std::numeric_limits<double>::infinity();
    std::vector<int> a(6);
    for (int code = 0; code < 729; ++code) {
      int c = code;
      bool ok = true;
      for (int v = 0; v < 6; ++v, c /= 3) {
        a[v] = c % 3;
        ok = ok && std::find(cand[v].begin(), cand[v].end(), a[v]) != cand[v].end();
      }
      if (!ok) continue;
      Vec x = Vec::Zero(toy.n());
      REQUIRE(as.solve(toy(a), x) == loft::Info::Success);
      best = std::min(best, toy(a).objective(x));
    }
    CHECK(bb.objective() == Approx(best).epsilon(1e-9));
  }
  SECTION("labellings with an infeasible QP are skipped") {
    // Label 0 at vertex 3 gets a contradictory pair of rows.
    auto builder = [&](const std::vector<int>& a) {
      auto qp = toy(a);
      if (a[3] == 0) {
        const int m = static_cast<int>(qp.b.size());
        qp.A.conservativeResize(m + 2, Eigen::NoChange);
        qp.b.conservativeResize(m + 2);
        qp.A.bottomRows(2).setZero();
        qp.A(m, 0) = 1.0;
        qp.A(m + 1, 0) = -1.0;
        qp.b(m) = 1.0;
        qp.b(m + 1) = 0.0;
      }
      return qp;
    };
    loft::BranchAndBoundLabels<double> bb;
    bb.compute(toy.candidates(), builder);
    REQUIRE(bb.info() == loft::Info::Success);
    CHECK(bb.labels()[3] != 0);
    auto only0 = toy.candidates();
    only0[3] = {0};
    bb.compute(only0, builder);
    CHECK(bb.info() == loft::Info::InvalidInput);
    CHECK(bb.labels().empty());
  }
  SECTION("the QP budget stops the search") {
    loft::BranchAndBoundParams<double> p;
    p.max_qp_solves = 5;
    loft::BranchAndBoundLabels<double> bb;
    bb.compute(toy.candidates(), toy, p);
    CHECK(bb.info() == loft::Info::NoConvergence);
    CHECK_FALSE(bb.proven_optimal());
    CHECK(bb.qp_solves() == 5);
  }
  SECTION("progress reaches 1 and can cancel") {
    std::vector<double> fr;
    loft::BranchAndBoundParams<double> p;
    p.progress = [&](const std::string& stage, double f) {
      CHECK(stage == "repair.branch_and_bound");
      fr.push_back(f);
      return true;
    };
    loft::BranchAndBoundLabels<double> bb;
    bb.compute(toy.candidates(), toy, p);
    REQUIRE(!fr.empty());
    CHECK(fr.back() == Approx(1.0));
    CHECK(std::is_sorted(fr.begin(), fr.end()));
    p.progress = [](const std::string&, double) { return false; };
    CHECK_THROWS_AS(bb.compute(toy.candidates(), toy, p), loft::Cancelled);
  }
  SECTION("bad input throws") {
    loft::BranchAndBoundLabels<double> bb;
    auto cand = toy.candidates();
    cand[1].clear();
    CHECK_THROWS_WITH(bb.compute(cand, toy), Catch::Contains("vertex 1 has no candidate"));
    CHECK_THROWS_WITH(bb.compute(toy.candidates(), toy, {}, {0, 1}),
                      Catch::Contains("initial has 2 labels"));
    CHECK_THROWS_WITH(bb.compute(toy.candidates(), toy, {}, {0, 1, 2, 3, 0, 0}),
                      Catch::Contains("initial label 3 of vertex 3"));
    loft::BranchAndBoundParams<double> p;
    p.relative_gap = -1;
    CHECK_THROWS_WITH(bb.compute(toy.candidates(), toy, p), Catch::Contains("relative_gap"));
  }
}

// docs/concepts.md, section 1: result accessors throw LogicError until compute returned, and
// again after a compute that threw; the backend (a policy object) is always readable.
TEST_CASE("BranchAndBoundLabels: accessors need a compute", "[qp]") {
  loft::BranchAndBoundLabels<double> bb;
  CHECK(bb.info() == loft::Info::NotComputed);
  CHECK_FALSE(bb.proven_optimal());
  CHECK_THROWS_AS(bb.labels(), loft::LogicError);
  CHECK_THROWS_AS(bb.objective(), loft::LogicError);
  CHECK_THROWS_AS(bb.solution(), loft::LogicError);
  CHECK_THROWS_AS(bb.root_bound(), loft::LogicError);
  CHECK_THROWS_AS(bb.nodes(), loft::LogicError);
  CHECK_THROWS_AS(bb.qp_solves(), loft::LogicError);
  CHECK_NOTHROW(bb.backend());
  const Toy toy(1, 5, 2, 7);
  bb.compute(toy.candidates(), toy);
  REQUIRE(bb.info() == loft::Info::Success);
  CHECK(bb.labels().size() == 5u);
  CHECK(bb.qp_solves() > 0);
  CHECK_THROWS_AS(bb.compute(toy.candidates(), toy, {}, std::vector<int>{0}), loft::InvalidInput);
  CHECK(bb.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(bb.labels(), loft::LogicError);
}
