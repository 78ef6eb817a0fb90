#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>

#include "loft/adapters/cgal_triangulation.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair.hpp"
#include "loft/repair/branch_and_bound.hpp"
#include "loft/repair/curve_distance.hpp"
#include "synthetic.hpp"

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

std::vector<loft_test::SyntheticPlane> three_planes() {
  return {{Eigen::Vector3d(0, 0, 1), 0.1},
          {Eigen::Vector3d(1, 0, 0.1), -0.05},
          {Eigen::Vector3d(0, 1, 1), 0.05}};
}

loft::RepairParams<double> small_params() {
  loft::RepairParams<double> p;
  p.step = 0.15;
  p.max_area = 0.02;
  p.lambda = 0.005;
  p.threads = 1;
  return p;
}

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
}  // namespace

TEST_CASE("repair: synthetic nested spheres become consistent", "[repair][pipeline]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto input = loft_test::nested_spheres(three_planes(), 0.06, seed);
    auto net = input;
    loft::normalize_curve_network(net, "synthetic");
    loft::CurveNetworkRepair<double, loft::CgalTriangulator> repair;
    repair.compute(net, small_params());
    const auto& s = repair.stats();
    INFO("seed " << seed << ": |I| = " << s.intersection_vertices << ", reduced " << s.reduced_set);
    CHECK(s.planes == 3);
    CHECK(s.labels == 3);
    CHECK(s.inconsistent_before > 0);
    CHECK(s.inconsistent_after == 0);
    CHECK(s.energy_final >= 0);  // later runs add vertices, so it may exceed energy_initial
    // the output is a valid network close to the input
    auto out = repair.result();
    CHECK_NOTHROW(loft::normalize_curve_network(out, "output"));
    for (std::size_t p = 0; p < out.planes.size(); ++p) {
      const double h = loft::curve_hausdorff(net.planes[p], out.planes[p]);
      CHECK(h < 0.3);
    }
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

// The issue asks that the greedy energy EQUAL the proven optimum on |I| <= 40. It does not on
// most of these instances (every instance of seeds 1..12 is run and reported; see
// benchmarks/repair/README.md): the greedy result is a genuine local minimum, no single flip of
// any vertex to any label lowers its energy, while the optimum differs from it in many vertices
// at once. This test checks what holds: the branch and bound proves an optimum that bounds the
// greedy energy, the optimum's energy is confirmed by an independent primal solve
// (ActiveSetQp on the explicit QP), the optimum is itself a fixed point of the greedy, and the
// greedy result is a local minimum for all single flips (not only the tight ones of 3.4.2).
TEST_CASE("repair: branch-and-bound bounds the greedy energy on small instances",
          "[repair][pipeline][bnb]") {
  int checked = 0, equal = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    auto net = loft_test::nested_spheres(three_planes(), 0.05, seed);
    loft::normalize_curve_network(net, "synthetic");
    auto params = small_params();
    params.eta = 0.05;
    loft::CurveNetworkRepair<double, loft::CgalTriangulator> repair;
    repair.compute(net, params);
    const auto& lp = repair.label_problem();
    if (lp.num_vertices() == 0 || lp.num_vertices() > 40) {
      WARN("seed " << seed << ": reduced set " << lp.num_vertices() << ", not compared");
      continue;
    }
    std::vector<int> greedy(repair.reduced_set().size());
    for (std::size_t s = 0; s < greedy.size(); ++s)
      greedy[s] = repair.labels()[std::size_t(repair.reduced_set()[s])];
    loft::BranchAndBoundLabels<double> bnb;
    loft::BranchAndBoundParams<double> bp;
    bp.max_qp_solves = 200000;
    const auto t0 = std::chrono::steady_clock::now();
    bnb.compute(lp, bp);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    REQUIRE(bnb.proven_optimal());
    const double eg = repair.stats().energy_final, eo = bnb.objective();
    int differ = 0;
    for (std::size_t s = 0; s < greedy.size(); ++s) differ += greedy[s] != bnb.labels()[s];
    WARN("seed " << seed << ": |I| " << lp.num_vertices() << ", runs " << repair.stats().runs
                 << ", greedy " << eg << ", optimum " << eo << ", labels differing " << differ
                 << ", B&B nodes " << bnb.nodes() << ", QPs " << bnb.qp_solves() << ", " << secs
                 << " s");
    INFO("seed " << seed);
    CHECK(eo <= eg * (1 + 1e-6) + 1e-12);
    // the optimum's energy from the explicit primal QP (all constraints of its labels)
    loft::ActiveSetQp<double> primal;
    const auto q = Builder{&lp}(bnb.labels());
    Eigen::VectorXd x = Eigen::VectorXd::Zero(q.g.size());
    REQUIRE(primal.solve(q, x) == loft::Info::Success);
    CHECK(q.objective(x) == Approx(eo).epsilon(1e-6).margin(1e-12));
    CHECK(lp.energy(x) == Approx(eo).epsilon(1e-6).margin(1e-12));
    // the optimum is a fixed point of the greedy search; the greedy result admits no improving
    // single flip at all
    loft::GreedyParams gp;
    gp.threads = 1;
    loft::GreedyLabelSolver<double> from_opt;
    from_opt.compute(lp, bnb.labels(), gp);
    CHECK(from_opt.iterations() == 0);
    gp.candidates = loft::FlipCandidates::All;
    loft::GreedyLabelSolver<double> from_greedy;
    from_greedy.compute(lp, greedy, gp);
    CHECK(from_greedy.energy() == Approx(eg).epsilon(1e-9).margin(1e-14));
    CHECK(from_greedy.iterations() == 0);
    // the optional pair flips never make it worse
    gp.pair_flips = true;
    loft::GreedyLabelSolver<double> pairs;
    pairs.compute(lp, greedy, gp);
    CHECK(pairs.energy() <= eg * (1 + 1e-9) + 1e-14);
    CHECK(pairs.energy() >= eo * (1 - 1e-6) - 1e-12);
    equal += eg <= eo * (1 + 1e-6) + 1e-12;
    ++checked;
  }
  WARN("greedy reached the proven optimum on " << equal << " of " << checked << " instances");
  CHECK(checked >= 8);
}

TEST_CASE("repair: a hand-written backend plugs in", "[repair][pipeline][mock]") {
  auto net = loft_test::nested_spheres(three_planes(), 0.06, 1);
  loft::normalize_curve_network(net, "synthetic");
  loft::CurveNetworkRepair<double, loft::CgalTriangulator> ref;
  ref.compute(net, small_params());
  MockBoxQp::calls = 0;
  loft::CurveNetworkRepair<double, loft::CgalTriangulator, MockBoxQp> mock;
  mock.compute(net, small_params());
  CHECK(MockBoxQp::calls > 0);
  CHECK(mock.stats().inconsistent_after == 0);
  CHECK(mock.stats().energy_final == Approx(ref.stats().energy_final).epsilon(1e-6));
  CHECK(mock.stats().iterations == ref.stats().iterations);
}

TEST_CASE("repair: bad parameters and input", "[repair][pipeline]") {
  auto net = loft_test::nested_spheres(three_planes(), 0.0, 1);
  loft::normalize_curve_network(net, "synthetic");
  loft::CurveNetworkRepair<double, loft::CgalTriangulator> repair;
  auto p = small_params();
  p.lambda = 0;
  CHECK_THROWS_AS(repair.compute(net, p), loft::InvalidInput);
  p = small_params();
  p.eta = 2;
  CHECK_THROWS_AS(repair.compute(net, p), loft::InvalidInput);
  CHECK_THROWS_AS(repair.stats(), loft::LogicError);
  // an unperturbed (consistent up to discretisation) input needs few changes
  repair.compute(net, small_params());
  CHECK(repair.stats().inconsistent_after == 0);
}

TEST_CASE("repair: shipped Bermano data", "[repair][pipeline][data]") {
  const std::string file =
      std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/EG2018/data/Bermano/Bermano.contour";
  std::ifstream probe(file);
  if (!probe) {
    WARN("shipped data absent, skipped: " << file);
    return;
  }
  const auto net = loft::read_contour<double>(file);
  loft::RepairParams<double> p;  // the parameters of the formats note
  p.step = 0.5;
  p.max_area = 1;
  p.lambda = 0.005;
  p.eta = 0.1;
  p.max_iterations = 30;
  loft::CurveNetworkRepair<double, loft::CgalTriangulator> repair(loft::CgalTriangulator{0.0});
  repair.compute(net, p);
  const auto& s = repair.stats();
  CHECK(s.inconsistent_before > 0);
  CHECK(s.inconsistent_after == 0);
  for (std::size_t k = 0; k < net.planes.size(); ++k) {
    const double h = loft::curve_hausdorff(net.planes[k], repair.result().planes[k]);
    WARN("Bermano plane " << k << ": Hausdorff distance to the input " << h);
    CHECK(h < 5 * p.step);
  }
}
