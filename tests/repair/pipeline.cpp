#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "grid_fixture.hpp"
#include "line_agreement.hpp"
#include "loft/curves/curve_distance.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair.hpp"
#include "loft/repair/branch_and_bound.hpp"
#include "loft/repair/line_agreement.hpp"
#include "loft/repair/native_triangulation.hpp"
#include "loft/repair/repair_report.hpp"
#include "loft/repair/topology_sites.hpp"
#include "repair_checks.hpp"

namespace {
// A hand-written QP backend: projected coordinate descent for bound-constrained problems
// (A = I, b = 0), the only shape the greedy solver and the initial labels hand to a backend.
struct MockBoxQp {
  using Scalar = double;
  static inline int calls = 0;
  loft::Info solve(const loft::QpProblem<double>& qp, Eigen::Ref<Eigen::VectorXd> x) {
    ++calls;
    const Eigen::Index n = qp.g.size();
    if (qp.A.rows() != n || !qp.A.isIdentity() || !qp.b.isZero()) return loft::Info::InvalidInput;
    x = x.cwiseMax(0.0);
    for (int sweep = 0; sweep < 100000; ++sweep) {
      double change = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double gi = qp.H.row(i).dot(x) + qp.g(i);
        const double xi = std::max(0.0, x(i) - gi / qp.H(i, i));
        change = std::max(change, std::abs(xi - x(i)));
        x(i) = xi;
      }
      if (change < 1e-14) return loft::Info::Success;
    }
    return loft::Info::NoConvergence;
  }
};
static_assert(loft::is_qp_backend_v<MockBoxQp>, "the mock models the QpBackend concept");

using loft_test::small_params;

// B&B builder over a LabelProblem: assigned vertices carry their constraints, others none.
struct Builder {
  const loft::LabelProblem<double>* lp;
  loft::QpProblem<double> operator()(const std::vector<int>& a) const {
    std::vector<int> full(a.size());
    for (std::size_t v = 0; v < a.size(); ++v) full[v] = a[v] >= 0 ? a[v] : lp->candidates[v][0];
    std::vector<std::array<int, 3>> rows;
    auto q = lp->qp(full, &rows);
    std::vector<int> keep;
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (a[std::size_t(rows[r][0])] >= 0) keep.push_back(int(r));
    loft::QpProblem<double> out;
    out.H = q.H;
    out.g = q.g;
    out.A.resize(Eigen::Index(keep.size()), q.A.cols());
    out.b.resize(Eigen::Index(keep.size()));
    for (std::size_t k = 0; k < keep.size(); ++k) {
      out.A.row(Eigen::Index(k)) = q.A.row(keep[k]);
      out.b(Eigen::Index(k)) = q.b(keep[k]);
    }
    return out;
  }
};

// One instance of the greedy-versus-optimum comparison: the reduced problem of the last run of
// CurveNetworkRepair (3.4.1 initial labels, 3.4.2 greedy, re-runs) against the proven optimum.
struct OptimalityRow {
  unsigned seed = 0;
  int vertices = 0;        // |I| of the last run
  int runs = 0;            // greedy runs
  double initial = 0;      // E of the labels of 3.4.1 (eqs. 3.11-3.14) on that I
  double greedy = 0;       // E of the greedy result (the pipeline's final energy)
  double pairs = 0;        // E after continuing the greedy with the optional pair flips
  double region = 0;       // E after continuing the greedy with the optional region moves
  double region_init = 0;  // E of the greedy with region moves from the labels of 3.4.1
  double optimum = 0;      // proven branch-and-bound optimum
  int differ = 0;          // labels in which the greedy result and the optimum differ
  bool compared = false;
  bool equal(double e) const { return e <= optimum * (1 + 1e-9) + 1e-15; }
};

// Runs the repair on the nested spheres (noise 0.05, eta 0.05, lambda 0.005), scaled by `scale`
// (vertices, offsets, line step and triangle area), and, when the
// last reduced set has at most 40 vertices, checks everything that must hold whether or not the
// greedy reaches the optimum: the optimum is proven, bounds the greedy and the 3.4.1 labels,
// agrees with an independent primal QP, and is a fixed point of the greedy; the greedy result
// admits no improving single flip of any vertex to any allowed label.
OptimalityRow compare_with_optimum(unsigned seed, double scale) {
  OptimalityRow row;
  row.seed = seed;
  auto net = loft_test::nested_network(0.05, seed);
  for (auto& plane : net.planes) {
    plane.vertices *= scale;
    plane.offset *= scale;
  }
  auto params = small_params();
  params.eta = 0.05;
  params.step *= scale;
  params.max_area *= scale * scale;
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, params);
  const auto& lp = repair.label_problem();
  row.vertices = lp.num_vertices();
  row.runs = repair.stats().runs;
  if (row.vertices == 0 || row.vertices > 40) return row;
  row.compared = true;
  INFO("seed " << seed << ", scale " << scale);
  const auto& S = repair.reduced_set();
  std::vector<int> greedy(S.size());
  for (std::size_t s = 0; s < S.size(); ++s) greedy[s] = repair.labels()[std::size_t(S[s])];
  loft::BranchAndBoundLabels<double> bnb;
  loft::BranchAndBoundParams<double> bp;
  bp.max_qp_solves = 200000;
  bnb.compute(lp, bp);
  REQUIRE(bnb.proven_optimal());
  row.greedy = repair.stats().energy_final;
  row.optimum = bnb.objective();
  for (std::size_t s = 0; s < S.size(); ++s) row.differ += greedy[s] != bnb.labels()[s];
  CHECK(row.optimum <= row.greedy * (1 + 1e-9) + 1e-15);
  // the optimum's energy from the explicit primal QP (all constraints of its labels)
  loft::ActiveSetQp<double> primal;
  const auto q = Builder{&lp}(bnb.labels());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(q.g.size());
  REQUIRE(primal.solve(q, x) == loft::Info::Success);
  CHECK(q.objective(x) == Approx(row.optimum).epsilon(1e-6).margin(1e-12));
  CHECK(lp.energy(x) == Approx(row.optimum).epsilon(1e-6).margin(1e-12));
  // the optimum is a fixed point of the greedy; the greedy result admits no improving single
  // flip at all (FlipCandidates::All, not only the tight constraints of 3.4.2)
  loft::GreedyParams gp;
  gp.threads = 1;
  loft::GreedyLabelSolver<double> from_opt;
  from_opt.compute(lp, bnb.labels(), gp);
  CHECK(from_opt.iterations() == 0);
  gp.candidates = loft::FlipCandidates::All;
  loft::GreedyLabelSolver<double> from_greedy;
  from_greedy.compute(lp, greedy, gp);
  CHECK(from_greedy.energy() == Approx(row.greedy).epsilon(1e-9).margin(1e-14));
  CHECK(from_greedy.iterations() == 0);
  // the labels of 3.4.1 restricted to this I: one labelling, so no better than the optimum
  const auto& disc = repair.discretization();
  std::vector<Eigen::MatrixXd> F;
  for (std::size_t p = 0; p < disc.planes.size(); ++p) F.push_back(repair.initial_function(int(p)));
  const auto init_all = loft::initial_labels<double>(disc, F, params.lambda, params.epsilon);
  std::vector<int> init(S.size());
  for (std::size_t s = 0; s < S.size(); ++s) init[s] = init_all[std::size_t(S[s])];
  REQUIRE(from_greedy.energy_of(lp, init, row.initial) == loft::Info::Success);
  CHECK(row.initial >= row.optimum * (1 - 1e-9) - 1e-15);
  // the optional pair flips never make it worse and never beat the optimum
  gp.pair_flips = true;
  loft::GreedyLabelSolver<double> pairs;
  pairs.compute(lp, greedy, gp);
  row.pairs = pairs.energy();
  CHECK(row.pairs <= row.greedy * (1 + 1e-9) + 1e-15);
  CHECK(row.pairs >= row.optimum * (1 - 1e-9) - 1e-15);
  // the optional region moves, continued from the greedy result and started from 3.4.1
  gp.pair_flips = false;
  gp.candidates = loft::FlipCandidates::Tight;
  gp.region_moves = true;
  gp.max_iterations = 1000;
  loft::GreedyLabelSolver<double> region;
  region.compute(lp, greedy, gp);
  row.region = region.energy();
  CHECK(row.region <= row.greedy * (1 + 1e-9) + 1e-15);
  CHECK(row.region >= row.optimum * (1 - 1e-9) - 1e-15);
  loft::GreedyLabelSolver<double> region_init;
  region_init.compute(lp, init, gp);
  row.region_init = region_init.energy();
  CHECK(row.region_init >= row.optimum * (1 - 1e-9) - 1e-15);
  char line[400];
  std::snprintf(line, sizeof line,
                "scale %g seed %2u: |I| %2d, runs %d, E initial %.6g, greedy %.6g, pairs %.6g, "
                "region %.6g (from 3.4.1: %.6g), optimum %.6g (greedy/optimum %.4f, %d labels "
                "differ; B&B %ld QPs)",
                scale, seed, row.vertices, row.runs, row.initial, row.greedy, row.pairs, row.region,
                row.region_init, row.optimum, row.greedy / row.optimum, row.differ,
                bnb.qp_solves());
  WARN(line);
  return row;
}
}  // namespace

TEST_CASE("repair: coincident output points are merged and their edges dropped", "[repair]") {
  // A square loop whose corner 1 is doubled (1 and 4 coincide, joined by a zero-length edge),
  // plus an unused vertex 5.
  loft::CurvePlane<double> p;
  p.vertices.resize(6, 3);
  p.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0, 0, 9, 9, 0;
  p.edges.resize(5, 2);
  p.edges << 0, 1, 1, 4, 4, 2, 2, 3, 3, 0;
  p.labels.resize(5, 2);
  p.labels << 0, 1, 0, 1, 0, 1, 0, 1, 0, 1;
  const int dropped =
      loft::CurveNetworkRepair<double, loft::NativeTriangulator>::collapse_coincident(p);
  CHECK(dropped == 1);
  REQUIRE(p.vertices.rows() == 4);
  REQUIRE(p.edges.rows() == 4);
  double length = 0;
  std::vector<int> degree(4, 0);
  for (Eigen::Index e = 0; e < 4; ++e) {
    length += (p.vertices.row(p.edges(e, 0)) - p.vertices.row(p.edges(e, 1))).norm();
    ++degree[static_cast<std::size_t>(p.edges(e, 0))];
    ++degree[static_cast<std::size_t>(p.edges(e, 1))];
    CHECK(p.labels(e, 0) == 0);
    CHECK(p.labels(e, 1) == 1);
  }
  CHECK(length == Approx(4.0));
  for (int d : degree) CHECK(d == 2);
  // nothing to merge: unchanged
  const auto before = p.edges;
  CHECK(loft::CurveNetworkRepair<double, loft::NativeTriangulator>::collapse_coincident(p) == 0);
  CHECK(p.edges == before);
}

TEST_CASE("repair: synthetic nested spheres become consistent", "[repair][pipeline]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto net = loft_test::nested_network(0.06, seed);
    loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
    repair.compute(net, small_params());
    const auto& s = repair.stats();
    INFO("seed " << seed << ": |I| = " << s.intersection_vertices << ", reduced " << s.reduced_set);
    CHECK(s.planes == 3);
    CHECK(s.labels == 3);
    CHECK(s.inconsistent_before > 0);
    // the final energy is the optimum of the explicit QP of the final labels on the last reduced
    // problem, solved here by the primal active-set method; it is > 0: the input is
    // inconsistent, so the change g is not zero
    {
      const auto& lp = repair.label_problem();
      const auto& S = repair.reduced_set();
      std::vector<int> last_labels(S.size());
      for (std::size_t k = 0; k < S.size(); ++k)
        last_labels[k] = repair.labels()[std::size_t(S[k])];
      const auto q = lp.qp(last_labels);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(q.g.size());
      loft::ActiveSetQp<double> primal;
      REQUIRE(primal.solve(q, x) == loft::Info::Success);
      CHECK(s.energy_final > 0);
      CHECK(lp.energy(x) == Approx(s.energy_final).epsilon(1e-6).margin(1e-12));
    }
    // the output is a valid network close to the input, without zero-length edges (coincident
    // PL edge points are merged by the output stage)
    auto out = repair.result();
    for (const auto& p : out.planes)
      for (Eigen::Index e = 0; e < p.edges.rows(); ++e)
        CHECK((p.vertices.row(p.edges(e, 0)) - p.vertices.row(p.edges(e, 1))).norm() > 0);
    CHECK_NOTHROW(loft::normalize_curve_network(out, "output"));
    for (std::size_t p = 0; p < out.planes.size(); ++p) {
      const double h = loft::curve_hausdorff(net.planes[p], out.planes[p]);
      CHECK(h < 0.3);
    }
    // the planes agree exactly along their lines (measured from the curves alone): the input
    // does not, the output does; every crossing is one point with the same coordinates in both
    // planes' vertex lists
    CHECK(loft_test::line_disagreement(net).fraction() > 0.01);
    CHECK(loft_test::line_crossings(net).edge_crossings > 0);
    const auto agree = loft_test::check_repaired(repair, 1.0);
    CHECK(agree.labels.pairs == 3);
    CHECK(agree.crossings.on_line >= 8);  // each plane's shell and core cross its two lines
    CHECK(s.line_crossings * 2 == agree.crossings.on_line);
    CHECK(s.line_edges_skipped == 0);
    // the change of every plane is the extension of its values on the reduced set: the modified
    // functions agree on the labels at all shared vertices
    const auto& d = repair.discretization();
    for (std::size_t g = 0; g < d.holders.size(); ++g) {
      int first = -1;
      for (const auto& h : d.holders[g]) {
        const Eigen::RowVectorXd f =
            repair.initial_function(h.first).row(h.second) + repair.change(h.first).row(h.second);
        Eigen::Index arg;
        f.maxCoeff(&arg);
        if (first < 0) first = int(arg);
        CHECK(int(arg) == first);
      }
    }
  }
}

namespace {
// The greedy-versus-optimum comparison at scale 1 on seeds `first..last`; returns the instances
// compared (those whose last reduced set has at most 40 vertices).
int optimality_at_scale_1(unsigned first, unsigned last) {
  int checked = 0, equal = 0;
  for (unsigned seed = first; seed <= last; ++seed) {
    const OptimalityRow row = compare_with_optimum(seed, 1.0);
    if (!row.compared) {
      WARN("scale 1 seed " << seed << ": reduced set " << row.vertices << ", not compared");
      continue;
    }
    INFO("seed " << seed << ": region moves " << row.region << ", from 3.4.1 " << row.region_init
                 << ", optimum " << row.optimum);
    CHECK(row.equal(row.region));
    CHECK(row.equal(row.region_init));
    equal += row.equal(row.greedy);
    ++checked;
  }
  WARN("scale 1, seeds " << first << ".." << last << ": single flips (3.4.2) reached the proven "
                         << "optimum on " << equal << " of " << checked
                         << " instances, region moves on all of them");
  return checked;
}

// The same comparison at scale 30 on seeds `first..last`; returns the instances compared.
int optimality_at_scale_30(unsigned first, unsigned last) {
  int checked = 0, equal = 0;
  for (unsigned seed = first; seed <= last; ++seed) {
    const OptimalityRow row = compare_with_optimum(seed, 30.0);
    if (!row.compared) {
      WARN("scale 30 seed " << seed << ": reduced set " << row.vertices << ", not compared");
      continue;
    }
    INFO("seed " << seed << ": greedy " << row.greedy << ", optimum " << row.optimum);
    CHECK(row.initial <= 1.25 * row.optimum);
    CHECK(row.equal(row.greedy));
    CHECK(row.equal(row.pairs));
    CHECK(row.equal(row.region));
    CHECK(row.equal(row.region_init));
    equal += row.equal(row.greedy);
    ++checked;
  }
  WARN("scale 30, seeds " << first << ".." << last << ": greedy reached the proven optimum on "
                          << equal << " of " << checked << " instances");
  return checked;
}

// The whole pipeline with RepairParams::region_moves (every run, re-runs included) on seeds
// `first..last`: consistent, and where the last reduced set is small, its energy is the proven
// optimum of that set. Returns the instances compared with the optimum (measured: 3 of seeds
// 1..4, 4 of seeds 5..9).
int pipeline_region_moves(unsigned first, unsigned last) {
  int compared = 0;
  for (unsigned seed = first; seed <= last; ++seed) {
    const auto net = loft_test::nested_network(0.05, seed);
    auto params = small_params();
    params.eta = 0.05;
    params.region_moves = true;
    loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
    repair.compute(net, params);
    INFO("seed " << seed);
    CHECK(repair.stats().inconsistent_after == 0);
    const auto& lp = repair.label_problem();
    if (lp.num_vertices() > 40) continue;
    loft::BranchAndBoundLabels<double> bnb;
    loft::BranchAndBoundParams<double> bp;
    bp.max_qp_solves = 200000;
    bnb.compute(lp, bp);
    REQUIRE(bnb.proven_optimal());
    CHECK(repair.stats().energy_final <= bnb.objective() * (1 + 1e-9) + 1e-15);
    ++compared;
  }
  WARN("region moves in the pipeline, seeds " << first << ".." << last << ": " << compared
                                              << " compared with the proven optimum");
  return compared;
}
}  // namespace

// The issue asks that the greedy energy EQUAL the proven optimum on |I| <= 40. With the
// parameters of the small synthetic networks (lambda 0.005 on shapes of radius 1, like
// newliver's size at its published lambda) the single flips of 3.4.2 do not reach it on most
// instances (every instance of seeds 1..12 is run and reported; docs/repair.md, "Optimality"):
// a change of the functions decays over sqrt(m / (6 lambda)) = 10 (m = 3 labels; eq. 3.4), far
// more than the whole shape, so the cheap changes are near-constant offsets of a label over a
// whole plane, which move all interface points of a curve on all its lines at once. The greedy
// with the optional region moves (GreedyParams::region_moves: grow or shrink one label on one
// plane or on all planes at once, then single flips again) reaches the proven optimum on every
// instance, both continued from the greedy result and started from the labels of 3.4.1.
// Seeds 1..6 here, 7..12 in the [.slow] case (Release only: tests/repair/CMakeLists.txt). Every
// instance had a reduced set of at most 40 vertices when measured (seed 12: 40), so at most one
// of six may pass the bound on another compiler.
TEST_CASE("repair: branch-and-bound bounds the greedy energy on small instances",
          "[repair][pipeline][bnb]") {
  CHECK(optimality_at_scale_1(1, 6) >= 5);
}

TEST_CASE("repair: branch-and-bound bounds the greedy energy, seeds 7..12",
          "[repair][pipeline][bnb][.slow]") {
  CHECK(optimality_at_scale_1(7, 12) >= 5);
}

// The same instances scaled by 30 (domain diagonal about 110, like Bermano's 93), at the same
// lambda 0.005: the energy becomes s^2 (lambda s^2 int g^2 + int |grad g|^2), as for lambda 4.5
// at scale 1 (up to the fixed margin epsilon), and the decay length 10 is now small against the
// shape (radius 30). There the dissertation's claims hold as in its table 3.2: the initial labels
// of 3.4.1 are close to the optimum (table 3.2: within 2-22 %), and the greedy of 3.4.2 reaches the
// proven optimum on every instance.
TEST_CASE("repair: at a local energy scale the greedy reaches the proven optimum",
          "[repair][pipeline][bnb]") {
  CHECK(optimality_at_scale_30(1, 6) >= 5);
}

TEST_CASE("repair: at a local energy scale the greedy reaches the proven optimum, seeds 7..12",
          "[repair][pipeline][bnb][.slow]") {
  CHECK(optimality_at_scale_30(7, 12) >= 5);
}

TEST_CASE("repair: the pipeline with region moves reaches the proven optimum",
          "[repair][pipeline][bnb]") {
  CHECK(pipeline_region_moves(1, 4) >= 2);
}

TEST_CASE("repair: the pipeline with region moves reaches the proven optimum, seeds 5..9",
          "[repair][pipeline][bnb][.slow]") {
  CHECK(pipeline_region_moves(5, 9) >= 3);
}

// With no re-runs allowed, the vertices the first run leaves inconsistent are taken care of by
// the closing run over every shared line vertex, which is consistent by construction.
TEST_CASE("repair: a closing run makes the result consistent when the re-runs are exhausted",
          "[repair][pipeline]") {
  int closed = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const auto net = loft_test::nested_network(0.05, seed);
    auto params = small_params();
    params.eta = 0;  // the inconsistent vertices alone: their neighbours become inconsistent
    params.max_reruns = 0;
    loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
    repair.compute(net, params);
    const auto& s = repair.stats();
    INFO("seed " << seed << ": runs " << s.runs << ", reduced set " << s.reduced_set);
    CHECK(s.inconsistent_after == 0);
    if (s.closing_run) {
      ++closed;
      CHECK(s.runs == 2);
      CHECK(s.reduced_set == s.intersection_vertices);
    } else {
      CHECK(s.runs == 1);
    }
  }
  CHECK(closed >= 1);
}

// Fixed labels off the lines join every run's reduced problem with one candidate: the output
// labels them so, and bad entries are rejected with the entry named.
TEST_CASE("repair: fixed labels off the lines are kept", "[repair][pipeline]") {
  const auto net = loft_test::nested_network(0.06, 1);
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, small_params());
  const auto& d = repair.discretization();
  // on every plane, the off-line vertex nearest to a curve vertex, fixed to the label the
  // repair did NOT give it (its runner-up among the plane's labels)
  std::vector<loft::FixedLabel> fixed;
  int shared_vertex = -1;
  for (int p = 0; p < int(d.planes.size()); ++p) {
    const Eigen::MatrixXd F = repair.initial_function(p) + repair.change(p);
    int best = -1;
    double gap = 1e300;
    int second = -1;
    for (Eigen::Index v = 0; v < F.rows(); ++v) {
      if (d.planes[std::size_t(p)].shared[std::size_t(v)] >= 0) {
        if (shared_vertex < 0 && p == 0) shared_vertex = int(v);
        continue;
      }
      Eigen::Index a;
      const double top = F.row(v).maxCoeff(&a);
      for (Eigen::Index i = 0; i < F.cols(); ++i)
        if (i != a && std::isfinite(F(v, i)) && top - F(v, i) < gap) {
          gap = top - F(v, i);
          best = int(v);
          second = int(i);
        }
    }
    REQUIRE(best >= 0);
    fixed.push_back({p, best, second});
  }
  repair.compute(net, small_params(), fixed);
  CHECK(repair.stats().inconsistent_after == 0);
  CHECK(repair.fixed_labels().size() == fixed.size());
  // the second compute reuses the first one's preprocessing (same network and sizes, as in
  // keep_unforced_topology) and gives exactly what a fresh repair with the same fixed labels
  // gives; another network or another step on the same object is preprocessed afresh
  CHECK(repair.stats().preprocessing_reused);
  {
    loft::CurveNetworkRepair<double, loft::NativeTriangulator> fresh;
    fresh.compute(net, small_params(), fixed);
    CHECK_FALSE(fresh.stats().preprocessing_reused);
    CHECK(fresh.stats().energy_final == repair.stats().energy_final);
    CHECK(fresh.stats().vertices == repair.stats().vertices);
    for (std::size_t k = 0; k < net.planes.size(); ++k) {
      CHECK(fresh.result().planes[k].vertices == repair.result().planes[k].vertices);
      CHECK(fresh.result().planes[k].edges == repair.result().planes[k].edges);
    }
    const auto other = loft_test::nested_network(0.06, 2);
    fresh.compute(other, small_params());
    CHECK_FALSE(fresh.stats().preprocessing_reused);
    loft::CurveNetworkRepair<double, loft::NativeTriangulator> fresh2;
    fresh2.compute(other, small_params());
    CHECK(fresh.stats().energy_final == fresh2.stats().energy_final);
    CHECK(fresh.stats().inconsistent_before == fresh2.stats().inconsistent_before);
    auto coarser = small_params();
    coarser.step = 0.12;
    fresh.compute(other, coarser);
    CHECK_FALSE(fresh.stats().preprocessing_reused);
    fresh2.compute(other, coarser);
    CHECK(fresh2.stats().preprocessing_reused == false);
    CHECK(fresh.stats().energy_final == fresh2.stats().energy_final);
  }
  CHECK(repair.label_problem().num_vertices() == int(repair.reduced_set().size() + fixed.size()));
  for (const auto& f : fixed) {
    const Eigen::RowVectorXd F =
        repair.initial_function(f.plane).row(f.vertex) + repair.change(f.plane).row(f.vertex);
    Eigen::Index arg;
    F.maxCoeff(&arg);
    CHECK(int(arg) == f.label);
  }
  auto bad = [&](loft::FixedLabel f) {
    loft::CurveNetworkRepair<double, loft::NativeTriangulator> r;
    CHECK_THROWS_AS(r.compute(net, small_params(), {f}), loft::InvalidInput);
  };
  bad({5, 0, 0});                                      // plane out of range
  bad({0, -1, 0});                                     // vertex out of range
  bad({0, fixed[0].vertex, 7});                        // label not on the plane
  if (shared_vertex >= 0) bad({0, shared_vertex, 0});  // on an intersection line
  CHECK_THROWS_AS(repair.compute(net, small_params(), {fixed[0], fixed[0]}), loft::InvalidInput);
}

TEST_CASE("repair: a hand-written backend plugs in", "[repair][pipeline][mock]") {
  const auto net = loft_test::nested_network(0.06, 1);
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> ref;
  ref.compute(net, small_params());
  MockBoxQp::calls = 0;
  loft::CurveNetworkRepair<double, loft::NativeTriangulator, MockBoxQp> mock;
  mock.compute(net, small_params());
  CHECK(MockBoxQp::calls > 0);
  CHECK(mock.stats().inconsistent_after == 0);
  CHECK(mock.stats().intersection_vertices == ref.stats().intersection_vertices);
  // the mock solves each label QP as exactly as the default backend: the energy of the mock's
  // final labels, re-solved with ActiveSetQp, is the mock's energy. (The greedy paths may differ:
  // candidates whose energies tie to rounding can be taken in another order.)
  const auto& lp = mock.label_problem();
  std::vector<int> labels(mock.reduced_set().size());
  for (std::size_t s = 0; s < labels.size(); ++s)
    labels[s] = mock.labels()[std::size_t(mock.reduced_set()[s])];
  loft::GreedyLabelSolver<double> check;
  check.prepare(lp);
  double e = 0;
  REQUIRE(check.energy_of(lp, labels, e) == loft::Info::Success);
  CHECK(e == Approx(mock.stats().energy_final).epsilon(1e-6).margin(1e-12));
}

TEST_CASE("repair: bad parameters and input", "[repair][pipeline]") {
  const auto net = loft_test::nested_network(0.0, 1);
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  auto p = small_params();
  p.lambda = 0;
  CHECK_THROWS_AS(repair.compute(net, p), loft::InvalidInput);
  p = small_params();
  p.eta = 2;
  try {  // where() names the field (docs/concepts.md, section 2)
    repair.compute(net, p);
    FAIL("no error");
  } catch (const loft::InvalidInput& e) {
    CHECK(e.where() == "loft::RepairParams::eta");
  }
  CHECK(repair.info() == loft::Info::NotComputed);
  CHECK_THROWS_AS(repair.stats(), loft::LogicError);
  {  // a plane without curves (read_contour accepts it for the sections) is refused, named
    auto with_empty = net;
    loft::CurvePlane<double> empty;
    empty.normal = Eigen::Vector3d::UnitX();
    empty.offset = 0.1;
    with_empty.planes.push_back(empty);
    try {
      repair.compute(with_empty, small_params());
      FAIL("no error");
    } catch (const loft::InvalidInput& e) {
      CHECK(e.where() == "loft::CurveNetworkRepair: plane " + std::to_string(net.planes.size()));
      CHECK(e.message().find("no curves") != std::string::npos);
    }
  }
  // an unperturbed (consistent up to discretisation) input needs few changes
  repair.compute(net, small_params());
  CHECK(repair.stats().inconsistent_after == 0);
}

// docs/concepts.md, section 1: info() is NoConvergence when a cap was hit (a greedy run stopped
// at max_iterations), and the results stay available; Success only when the result is
// consistent and no run was capped.
TEST_CASE("repair: info() reports a greedy run stopped at max_iterations", "[repair][pipeline]") {
  const auto net = loft_test::nested_network(0.06, 1);
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  CHECK(repair.info() == loft::Info::NotComputed);
  auto p = small_params();
  repair.compute(net, p);
  const auto free_run = repair.stats();
  REQUIRE(free_run.inconsistent_before > 0);
  REQUIRE(free_run.iterations > 0);  // the input needs flips
  CHECK(repair.info() == (free_run.inconsistent_after == 0 && free_run.capped_runs == 0
                              ? loft::Info::Success
                              : loft::Info::NoConvergence));
  p.max_iterations = 0;  // every greedy run is stopped before its first flip
  repair.compute(net, p);
  const auto& s = repair.stats();
  CHECK(s.iterations == 0);
  CHECK(s.runs >= 1);
  CHECK(s.capped_runs == s.runs);
  CHECK(repair.info() == loft::Info::NoConvergence);
  CHECK_NOTHROW(repair.result());  // best effort, still available
  CHECK(repair.result().planes.size() == net.planes.size());
}

// Three planes through the z axis (and one across it): their three pairs share one line, which
// every plane through it samples with the same vertices (the line was sampled per pair before,
// and CGAL failed on the overlapping constraints). The curves of all three cross it at common
// points.
TEST_CASE("repair: three planes through one line agree on it", "[repair][pipeline][agree]") {
  const std::vector<loft::SyntheticPlane> planes = {{Eigen::Vector3d(1, 0, 0), 0.0},
                                                    {Eigen::Vector3d(0, 1, 0), 0.0},
                                                    {Eigen::Vector3d(1, 1, 0), 0.0},
                                                    {Eigen::Vector3d(0, 0.2, 1), 0.1}};
  auto net = loft::synthetic_sphere_network(loft_test::nested_shape(), planes, 0.05, 3, 32);
  loft::normalize_curve_network(net, "synthetic");
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, small_params());
  const auto& s = repair.stats();
  CHECK(s.inconsistent_before > 0);
  // the pairs (0,1), (0,2), (1,2) have the same shared vertices
  const auto& d = repair.discretization();
  std::vector<const loft::IntersectionLine*> z;
  for (const auto& l : d.lines)
    if (l.plane_a < 3 && l.plane_b < 3) z.push_back(&l);
  REQUIRE(z.size() == 3);
  CHECK(z[0]->points.size() > 10);
  CHECK(z[1]->points == z[0]->points);
  CHECK(z[2]->points == z[0]->points);
  for (int g : z[0]->points) CHECK(d.holders[std::size_t(g)].size() >= 3);
  CHECK(loft_test::line_disagreement(net).differ > 0);
  CHECK(loft_test::check_repaired(repair).labels.pairs == 6);
}

// A curve that touches a line without crossing it: on one plane, the function of an off-line
// vertex next to a shared vertex is raised so far that the PL interface puts its edge point on
// the shared vertex itself (the other planes have no curve there). The output stage keeps such
// points off the line, so every curve point on a line is still a common crossing.
TEST_CASE("repair: a curve touching a line is kept off it", "[repair][pipeline][agree]") {
  const auto net = loft_test::nested_network(0.06, 1);
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, small_params());
  REQUIRE(repair.stats().inconsistent_after == 0);
  const auto& d = repair.discretization();
  std::vector<Eigen::MatrixXd> F(d.planes.size());
  for (std::size_t p = 0; p < F.size(); ++p)
    F[p] = repair.initial_function(int(p)) + repair.change(int(p));
  CHECK(loft::agree_on_shared_vertices(d, F) == 0);
  // plane 0: a triangle with a shared vertex v and an off-line vertex w of another label
  const auto& pm = d.planes[0];
  auto label = [&](int v) {
    Eigen::Index i;
    F[0].row(v).maxCoeff(&i);
    return int(i);
  };
  int v = -1, w = -1;
  for (Eigen::Index t = 0; t < pm.triangles.rows() && v < 0; ++t)
    for (int k = 0; k < 3 && v < 0; ++k) {
      const int a = pm.triangles(t, k), b = pm.triangles(t, (k + 1) % 3);
      if (pm.shared[std::size_t(a)] >= 0 && pm.shared[std::size_t(b)] < 0 && label(a) != label(b)) {
        v = a;
        w = b;
      }
    }
  REQUIRE(v >= 0);
  F[0](w, label(w)) += 1e20;  // the edge point of (v, w) lands on v
  const auto crossings = loft::line_crossing_points(d, F);
  loft::CurveNetwork<double> out;
  for (std::size_t p = 0; p < F.size(); ++p)
    out.planes.push_back(loft::extract_agreeing_curves(d, int(p), F[p], crossings, 0));
  // the touching point is there, within a tiny fraction of an edge of v, but not on v
  const Eigen::RowVector3d xv = pm.positions().row(v);
  double nearest = 1e300;
  for (Eigen::Index q = 0; q < out.planes[0].vertices.rows(); ++q)
    nearest = std::min(nearest, (out.planes[0].vertices.row(q) - xv).norm());
  CHECK(nearest > 0);
  CHECK(nearest < 1e-4);
  loft_test::check_agrees_on_lines(out);
}

// The defect of issue 14, part 2: a plane whose repaired label reaches the boundary of its
// domain. Plane 0 (z = 0) has two label-1 squares touching at a corner, plane 1 (x = 0.1) a
// square reaching the top and bottom of the curves' bounding box, plane 2 (y = 0.05) a smaller
// one. The repair grows plane 1's label 1 up to its domain boundary, where the PL interface used
// to end as an open curve (loft-repair wrote the file, then --stats failed with "the boundary
// cycle through edge 0 changes label from 0 to 1"). The output stage keeps the input labels on
// the domain boundary, so every curve is closed and the report works.
namespace {
loft::CurveNetwork<double> boundary_defect_network() {
  auto plane = [](const Eigen::Vector3d& n,
                  const std::vector<std::vector<Eigen::Vector3d>>& loops) {
    loft::CurvePlane<double> p;
    p.normal = n;
    int nv = 0;
    for (const auto& l : loops) nv += int(l.size());
    p.vertices.resize(nv, 3);
    p.edges.resize(nv, 2);
    p.labels.resize(nv, 2);
    int v = 0;
    for (const auto& l : loops) {
      const int first = v;
      for (std::size_t k = 0; k < l.size(); ++k, ++v) {
        p.vertices.row(v) = l[k].transpose();
        p.edges.row(v) << v, k + 1 == l.size() ? first : v + 1;
        p.labels.row(v) << 1, 0;
      }
    }
    return p;
  };
  using V = Eigen::Vector3d;
  loft::CurveNetwork<double> net;
  net.planes.push_back(
      plane(V::UnitZ(), {{V(-0.9, -0.9, 0), V(0, -0.9, 0), V(0, 0, 0), V(-0.9, 0, 0)},
                         {V(0, 0, 0), V(0.9, 0, 0), V(0.9, 0.9, 0), V(0, 0.9, 0)}}));
  net.planes.push_back(plane(
      V::UnitX(), {{V(0.1, -0.8, -0.8), V(0.1, 0.8, -0.8), V(0.1, 0.8, 0.8), V(0.1, -0.8, 0.8)}}));
  net.planes.push_back(plane(V::UnitY(), {{V(-0.7, 0.05, -0.7), V(-0.7, 0.05, 0.7),
                                           V(0.7, 0.05, 0.7), V(0.7, 0.05, -0.7)}}));
  loft::normalize_curve_network(net, "boundary defect");
  return net;
}
}  // namespace

TEST_CASE("repair: a label reaching the domain boundary still gives closed curves",
          "[repair][pipeline][report]") {
  const auto net = boundary_defect_network();
  auto p = small_params();
  p.step = 0.05;
  p.max_area = 0.005;
  p.lambda = 0.001;  // the default; at 0.005 the label stays inside the domain
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, p);
  const auto& s = repair.stats();
  CHECK(s.inconsistent_before > 0);
  CHECK(s.inconsistent_after == 0);
  CHECK(s.boundary_labels_kept > 0);  // the repair did reach the boundary
  // every curve is closed: no vertex of degree 1 (the reader's normalisation accepts it) ...
  auto out = repair.result();
  for (const auto& q : out.planes) {
    std::vector<int> degree(std::size_t(q.vertices.rows()), 0);
    for (Eigen::Index e = 0; e < q.edges.rows(); ++e) {
      ++degree[std::size_t(q.edges(e, 0))];
      ++degree[std::size_t(q.edges(e, 1))];
    }
    for (int d : degree) CHECK(d >= 2);
  }
  CHECK_NOTHROW(loft::normalize_curve_network(out, "output"));
  // ... so the report (region topology from the curves) accepts it
  loft::RepairReport report;
  REQUIRE_NOTHROW(report = loft::repair_report(net, repair.result(), s.labels));
  CHECK(report.planes.size() == 3);
  // and the planes still agree exactly on their lines
  loft_test::check_agrees_on_lines(repair.result());
}

// newliver at sizes relative to its diagonal D = 2.973 (step 0.01 D, area 1e-4 D^2, the default
// lambda 0.001: what loft-repair does without parameters). The CGAL adapter leaves unshared
// Steiner points on lines (the native triangulator: none, all shared in the sharing rounds,
// measured 2026-12-17), and curves cross the lines on edges split by them. Their function values
// are the interpolation between the shared vertices around them, and the crossings on the split
// edges are the common points, so the agreement is exact there too.
TEST_CASE("repair: newliver at relative sizes agrees exactly on its lines",
          "[repair][pipeline][data][agree][.slow]") {
  const auto input = loft_test::shipped_network("newliver");
  if (!input) return;
  const auto& net = *input;
  loft::RepairParams<double> p;
  p.step = 0.029731031391724373;    // 0.01 D
  p.max_area = 0.0008839342276157;  // 1e-4 D^2
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, p);
  const auto& s = repair.stats();
  WARN("newliver at relative sizes: " << s.unshared_line_points << " unshared line points");
  const auto steiner = loft::line_steiner_points(repair.discretization());
  int on_lines = 0;
  for (const auto& plane : steiner)
    for (const auto& seg : plane) on_lines += seg.first >= 0;
  CHECK(on_lines == s.unshared_line_points);
  loft_test::check_repaired(repair);
}

// issue 14, part 3: sizes relative to the input (loft-repair's defaults)
TEST_CASE("repair: step and area relative to the input's size", "[repair][pipeline]") {
  auto net = loft_test::nested_network(0.05, 1);
  const double D = loft_test::network_diagonal(net);
  CHECK(loft::curve_network_diagonal(net) == Approx(D).epsilon(1e-12));
  loft::RepairParams<double> base;
  base.lambda = 0.004;
  const auto p = loft::with_relative_sizes(base, net);
  CHECK(p.step == Approx(0.01 * D).epsilon(1e-12));
  CHECK(p.max_area == Approx(1e-4 * D * D).epsilon(1e-12));
  CHECK(p.lambda == 0.004);  // other fields kept
  // the same shape in other units gets the same discretisation relative to its size
  auto big = net;
  for (auto& plane : big.planes) {
    plane.vertices *= 30;
    plane.offset *= 30;
  }
  const auto q = loft::with_relative_sizes(base, big);
  CHECK(q.step == Approx(30 * p.step).epsilon(1e-12));
  CHECK(q.max_area == Approx(900 * p.max_area).epsilon(1e-12));
  loft::RelativeSizes<double> rel;
  rel.step = 0.02;
  rel.max_area = 0;
  const auto r = loft::with_relative_sizes(base, net, rel);
  CHECK(r.step == Approx(0.02 * D).epsilon(1e-12));
  CHECK(r.max_area == 0);  // no bound
  rel.step = 0;
  CHECK_THROWS_AS(loft::with_relative_sizes(base, net, rel), loft::InvalidInput);
  CHECK_THROWS_AS(loft::with_relative_sizes(base, loft::CurveNetwork<double>{}),
                  loft::InvalidInput);
}

// Bermano with no parameter but the defaults (relative sizes, lambda 0.001, the quality
// bound 0.125), as `loft-repair -i Bermano.contour -o out.contour` runs it: consistent, exact on
// the lines.
TEST_CASE("repair: shipped Bermano data at the default parameters",
          "[repair][pipeline][data][.slow]") {
  const auto shipped = loft_test::repaired_shipped("Bermano", loft_test::ShippedSizes::Relative,
                                                   loft::NativeTriangulator{0.125});
  if (!shipped) return;
  auto& [net, p, repair] = *shipped;
  CHECK(p.step == Approx(0.01 * loft_test::network_diagonal(net)));
  CHECK(repair.stats().inconsistent_before > 0);
  loft_test::check_repaired(repair);
}

TEST_CASE("repair: shipped Bermano data", "[repair][pipeline][data]") {
  const auto shipped = loft_test::repaired_shipped("Bermano", loft_test::ShippedSizes::Published,
                                                   loft::NativeTriangulator{0.0});
  if (!shipped) return;
  auto& [net, p, repair] = *shipped;
  const auto& s = repair.stats();
  CHECK(s.inconsistent_before > 0);
  for (std::size_t k = 0; k < net.planes.size(); ++k) {
    const double h = loft::curve_hausdorff(net.planes[k], repair.result().planes[k]);
    WARN("Bermano plane " << k << ": Hausdorff distance to the input " << h);
    CHECK(h < 5 * p.step);
    // issue 14: at most 1.25x the published program's 0.027 of the bounding-box diagonal
    CHECK(h <= 0.034 * loft_test::network_diagonal(net));
  }
  // issue 14: the input disagrees on 10.6 % of its labelled line length, the output nowhere,
  // and every crossing is one point in both planes' vertex lists
  const auto before = loft_test::line_disagreement(net);
  CHECK(before.fraction() == Approx(0.106).margin(0.005));
  const auto after = loft_test::check_repaired(repair, 150).labels;
  WARN("Bermano line disagreement: input " << 100 * before.fraction() << " %, output "
                                           << 100 * after.fraction() << " %");
  // loft-repair's default then keeps the topology changes that consistency does not force:
  // Bermano has none (every plane keeps one label-1 disk), so the default path is this repair
  const double e_plain = s.energy_final;
  const auto kept = loft::keep_unforced_topology(repair, net, p);
  CHECK(kept.rounds == 0);
  CHECK(kept.changed.empty());
  CHECK(repair.stats().energy_final == e_plain);
}

// issue 14, third row: a 10-plane, 2-label network (the published one is not in the shared
// data). Two separate balls of label 1 cut by four near-horizontal planes and three planes in
// each of two other directions, every plane's circles perturbed independently: the repair is
// consistent, the output curves agree exactly on all 45 pairs of planes (test-side measurement
// from the curves alone), and every crossing is one point in both planes' vertex lists.
TEST_CASE("repair: a 10-plane 2-label network agrees exactly on its lines",
          "[repair][pipeline][agree][.slow]") {
  const std::vector<loft::SyntheticSphere> balls = {{Eigen::Vector3d(-0.45, 0, 0), 0.6, 1, 0},
                                                    {Eigen::Vector3d(0.7, 0.1, 0), 0.35, 1, 0}};
  std::vector<loft::SyntheticPlane> planes;
  for (double off : {-0.75, -0.3, -0.15, 0.6}) planes.push_back({Eigen::Vector3d(1, 0, 0.15), off});
  for (double off : {-0.3, 0.0, 0.3}) planes.push_back({Eigen::Vector3d(0, 0.1, 1), off});
  for (double off : {-0.25, 0.2, 0.35}) planes.push_back({Eigen::Vector3d(0.1, 1, 0), off});
  auto net = loft::synthetic_sphere_network(balls, planes, 0.04, 7, 24);
  loft::normalize_curve_network(net, "ten planes");
  REQUIRE(net.planes.size() == 10);
  CHECK(net.num_labels() == 2);
  auto p = loft_test::small_params();
  p.step = 0.06;
  p.max_area = 0.005;
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, p);
  const auto& s = repair.stats();
  CHECK(s.inconsistent_before > 0);
  CHECK(s.line_edges_skipped == 0);
  const auto before = loft_test::line_disagreement(net);
  const auto after = loft_test::check_repaired(repair).labels;
  WARN("10 planes, 2 labels: " << s.inconsistent_before << " inconsistent vertices, line "
                               << "disagreement input " << 100 * before.fraction() << " %, output "
                               << 100 * after.fraction() << " %");
  CHECK(before.fraction() > 0.02);
  // the output is a valid network (closed curves, consistent labels around every vertex) whose
  // report is complete, and no plane's curves moved far
  auto out = repair.result();
  CHECK_NOTHROW(loft::normalize_curve_network(out, "ten planes, output"));
  const auto report = loft::repair_report(net, repair.result(), 2);
  CHECK(report.complete());
  CHECK(report.max_hausdorff < 5 * p.step);
}

TEST_CASE("reduced run: the repair's last problem rebuilt, re-solved and extended",
          "[repair][reduced_run]") {
  // the component that runs the repair's reduced problems (detail/reduced_run.hpp), checked
  // against the repair's own result and against the full energy of eq. 3.4 (independent of the
  // Schur reduction): the extension is the minimiser with the kept values, its full energy is
  // the reduced problem's
  const auto net = loft_test::nested_network(0.04, 7);
  const auto params = loft_test::small_params();
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, params);
  REQUIRE(repair.stats().runs >= 1);
  const auto& disc = repair.discretization();
  const int np = int(disc.planes.size());
  const auto planes = static_cast<std::size_t>(np);
  std::vector<Eigen::MatrixXd> F(planes);
  std::vector<Eigen::SparseMatrix<double>> W(planes), L(planes);
  std::vector<std::vector<int>> R(planes);
  for (int p = 0; p < np; ++p) {
    F[std::size_t(p)] = repair.initial_function(p);
    for (Eigen::Index i = 0; i < F[std::size_t(p)].cols(); ++i)
      if (std::isfinite(F[std::size_t(p)](0, i))) R[std::size_t(p)].push_back(int(i));
    loft::plane_energy_matrices(disc.planes[std::size_t(p)], W[std::size_t(p)], L[std::size_t(p)]);
  }
  const loft::detail::ReducedPlanes<double> d{disc, F, W, L, R, params.lambda, params.epsilon};
  const auto& S = repair.reduced_set();
  const auto& fixed = repair.fixed_labels();
  loft::detail::ReducedRun<double> rr;
  CHECK(rr.set_vertices(d, S, fixed, 1) == int(repair.label_problem().blocks.size()));
  const auto lp = rr.problem(d, S, fixed, loft::allowed_labels(disc, F));
  const auto& rlp = repair.label_problem();
  REQUIRE(lp.blocks.size() == rlp.blocks.size());
  CHECK(lp.candidates == rlp.candidates);
  CHECK(lp.block_offset == rlp.block_offset);
  // the repair's last run from its start labels: the same labels
  std::vector<int> init = repair.initial_reduced_labels();
  for (const auto& f : fixed) init.push_back(f.label);
  loft::GreedyParams gp;
  gp.max_iterations = params.max_iterations;
  gp.threads = 1;
  loft::GreedyLabelSolver<double> greedy;
  greedy.compute(lp, init, gp);
  for (std::size_t s = 0; s < S.size(); ++s)
    CHECK(greedy.labels()[s] == repair.labels()[std::size_t(S[s])]);
  double full = 0;
  for (int p = 0; p < np; ++p) {
    Eigen::MatrixXd G;
    rr.extend(d, greedy.solution(), lp, p, G);
    CHECK((G - repair.change(p)).cwiseAbs().maxCoeff() < 1e-9);
    const int m = int(R[std::size_t(p)].size());
    if (rr.block_of(p) < 0) {
      CHECK(G.cwiseAbs().maxCoeff() == 0);
      continue;
    }
    // g vertex-major over the present labels; kept values are those of x
    const Eigen::Index nv = G.rows();
    Eigen::VectorXd g(nv * m);
    for (Eigen::Index v = 0; v < nv; ++v)
      for (int i = 0; i < m; ++i) g(v * m + i) = G(v, R[std::size_t(p)][std::size_t(i)]);
    const int o = lp.block_offset[std::size_t(rr.block_of(p))];
    const auto& kept = rr.kept(p);
    for (std::size_t k = 0; k < kept.size(); ++k)
      for (int i = 0; i < m; ++i)
        CHECK(g(kept[k] * m + i) == Approx(greedy.solution()(o + int(k) * m + i)).margin(1e-12));
    const auto M =
        loft::deformation_energy_matrix(W[std::size_t(p)], L[std::size_t(p)], m, params.lambda);
    const Eigen::VectorXd Mg = M * g;
    std::vector<char> is_kept(std::size_t(nv), 0);
    for (int v : kept) is_kept[std::size_t(v)] = 1;
    double grad = 0, scale = 0;
    for (Eigen::Index v = 0; v < nv; ++v)
      for (int i = 0; i < m; ++i) {
        scale = std::max(scale, std::abs(Mg(v * m + i)));
        if (!is_kept[std::size_t(v)]) grad = std::max(grad, std::abs(Mg(v * m + i)));
      }
    CHECK(grad <= 1e-8 * std::max(scale, 1.0));  // minimiser: no gradient on the free vertices
    full += g.dot(Mg);
  }
  CHECK(full == Approx(double(lp.energy(greedy.solution()))).epsilon(1e-8));
  CHECK(double(greedy.energy()) == Approx(repair.stats().energy_final).epsilon(1e-10));
}

TEST_CASE("repair: the discretisation parameters are forwarded", "[repair][params]") {
  const auto net = loft_test::nested_network(0.04, 3);
  auto params = loft_test::small_params();
  params.margin = 0.2;
  params.snap = 0.1;
  params.share_rounds = 1;
  loft::CurveNetworkRepair<double, loft::NativeTriangulator> repair;
  repair.compute(net, params);
  loft::DiscretizationParams<double> dp;
  dp.step = params.step;
  dp.max_area = params.max_area;
  dp.margin = 0.2;
  dp.snap = 0.1;
  dp.share_rounds = 1;
  const auto disc = loft::discretize_planes(net, dp, loft::NativeTriangulator{});
  REQUIRE(disc.planes.size() == repair.discretization().planes.size());
  for (std::size_t p = 0; p < disc.planes.size(); ++p) {
    CHECK(disc.planes[p].vertices == repair.discretization().planes[p].vertices);
    CHECK(disc.planes[p].triangles == repair.discretization().planes[p].triangles);
  }
  CHECK(disc.unshared_line_points == repair.stats().unshared_line_points);
  // the default margin gives another domain; a compute with it does not reuse the preprocessing
  loft::DiscretizationParams<double> dflt;  // the default margin, the other two as above
  dflt.step = params.step;
  dflt.max_area = params.max_area;
  dflt.snap = 0.1;
  dflt.share_rounds = 1;
  const auto defaults = loft::discretize_planes(net, dflt, loft::NativeTriangulator{});
  CHECK(defaults.planes[0].vertices.rows() != disc.planes[0].vertices.rows());
  auto q = params;
  q.margin = 0.05;
  repair.compute(net, q);
  CHECK_FALSE(repair.stats().preprocessing_reused);
  CHECK(repair.discretization().planes[0].vertices == defaults.planes[0].vertices);
  repair.compute(net, q);
  CHECK(repair.stats().preprocessing_reused);
  q.snap = 0.5;
  CHECK_THROWS_AS(repair.compute(net, q), loft::InvalidInput);
  q.snap = 0.05;
  q.margin = 0;
  CHECK_THROWS_AS(repair.compute(net, q), loft::InvalidInput);
  q.margin = 0.05;
  q.share_rounds = -1;
  CHECK_THROWS_AS(repair.compute(net, q), loft::InvalidInput);
  // max_vertices reaches the discretisation, also where the preprocessing could be reused
  q.share_rounds = 1;
  repair.compute(net, q);
  long long total = 0;
  for (const auto& m : repair.discretization().planes) total += m.vertices.rows();
  q.max_vertices = -1;
  CHECK_THROWS_AS(repair.compute(net, q), loft::InvalidInput);
  q.max_vertices = int(total) - 1;
  CHECK_THROWS_AS(repair.compute(net, q), loft::InvalidInput);
  q.max_vertices = int(total);
  CHECK_NOTHROW(repair.compute(net, q));
}
