/// \file
/// \brief `loft::CurveNetworkRepair`: the whole repair pipeline of dissertation chapter 3, from
/// an inconsistent curve network to a consistent one.
#ifndef LOFT_REPAIR_CURVE_NETWORK_REPAIR_HPP
#define LOFT_REPAIR_CURVE_NETWORK_REPAIR_HPP

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/detail/union_find.hpp"
#include "loft/core/error.hpp"
#include "loft/core/info.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/progress.hpp"
#include "loft/curves/curve_network.hpp"
#include "loft/curves/flood_labels.hpp"
#include "loft/interface/pl_interface.hpp"
#include "loft/interface/taubin_fair.hpp"
#include "loft/repair/deformation_energy.hpp"
#include "loft/repair/detail/reduced_run.hpp"
#include "loft/repair/discretize_planes.hpp"
#include "loft/repair/greedy_label_solver.hpp"
#include "loft/repair/initial_labels.hpp"
#include "loft/repair/label_problem.hpp"
#include "loft/repair/line_agreement.hpp"
#include "loft/repair/native_triangulation.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/schur_reduction.hpp"
#include "loft/repair/signed_distances.hpp"

namespace loft {

/// Parameters of `loft::CurveNetworkRepair` (the `fcm` options in brackets).
template <class Scalar = double>
struct RepairParams {
  Scalar lambda = Scalar(0.001);  ///< λ of eq. 3.2 (`-l`), > 0
  /// Sampling step along intersection lines (`-s`), > 0, in input units; `with_relative_sizes`
  /// sets it (and `max_area`) relative to the input's size.
  Scalar step = Scalar(0.02);
  Scalar max_area = Scalar(0.001);  ///< largest triangle area (`-t ...a<A>`), <= 0: none
  Scalar eta = Scalar(0.1);         ///< fraction η of the line vertices added to I (`-p`), [0, 1]
  int max_iterations = 30;          ///< greedy flips at most per run (`-m`), >= 0
  Scalar epsilon = Scalar(1e-4);    ///< margin ε of eq. 3.6 and magnitude on curve vertices, > 0
  /// Re-runs with newly inconsistent vertices added to I, >= 0. If vertices are still
  /// inconsistent after the last one, a closing run takes every shared line vertex into I
  /// (consistent by construction, larger QPs; `RepairStats::closing_run`).
  int max_reruns = 5;
  int fairing_iterations = 10;  ///< Taubin fairing steps of the output curves, >= 0
  /// Discretisation: the margin of every plane's domain around the bounding box of all curve
  /// vertices, as a fraction of its diagonal (`DiscretizationParams::margin`), > 0. (The
  /// triangles' shape bound is the triangulator's: `NativeTriangulator{b}`, `CgalTriangulator{b}`,
  /// given to the repair's constructor.)
  Scalar margin = Scalar(0.05);
  /// Discretisation: points on a line closer than `snap * step` are merged, curve vertices that
  /// close to a line moved onto it (`DiscretizationParams::snap`), in [0, 0.5).
  Scalar snap = Scalar(0.05);
  /// Discretisation: rounds of sharing the Steiner points that the triangulator put on
  /// intersection lines (`DiscretizationParams::share_rounds`), >= 0.
  int share_rounds = 4;
  /// Discretisation: most plane-mesh vertices, all planes together, 0: no limit
  /// (`DiscretizationParams::max_vertices`, a resource limit for untrusted input), >= 0.
  int max_vertices = 0;
  int threads = 0;  ///< worker threads (0: all cores)
  /// The greedy's optional region moves (`GreedyParams::region_moves`, `--region-moves`): off by
  /// default (the dissertation's 3.4.2); on, the greedy escapes single-flip local minima by
  /// growing or shrinking a label over a plane or all planes at once, which reaches the proven
  /// optimum where the energy is not local (small shapes at small λ, docs/repair.md).
  bool region_moves = false;
  /// How the greedy solves its label-fixed QPs (`GreedyParams::qp_method`): `Auto` takes the
  /// fast dual method when the backend declares `direct_label_dual` (`loft::ActiveSetQp` does),
  /// `Backend` hands every working-set dual to the backend.
  LabelQpMethod qp_method = LabelQpMethod::Auto;
  ProgressCallback progress;  ///< stages `repair.discretize`, `repair.update`, ...

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(lambda > 0) || !std::isfinite(double(lambda)))
      throw InvalidInput("loft::RepairParams::lambda", "must be > 0");
    if (!(step > 0) || !std::isfinite(double(step)))
      throw InvalidInput("loft::RepairParams::step", "must be > 0");
    if (!std::isfinite(double(max_area)))
      throw InvalidInput("loft::RepairParams::max_area", "must be finite");
    if (!(eta >= 0 && eta <= 1)) throw InvalidInput("loft::RepairParams::eta", "must be in [0, 1]");
    if (max_iterations < 0)
      throw InvalidInput("loft::RepairParams::max_iterations", "must be >= 0");
    if (!(epsilon > 0)) throw InvalidInput("loft::RepairParams::epsilon", "must be > 0");
    if (max_reruns < 0) throw InvalidInput("loft::RepairParams::max_reruns", "must be >= 0");
    if (fairing_iterations < 0)
      throw InvalidInput("loft::RepairParams::fairing_iterations", "must be >= 0");
    if (!(margin > 0) || !std::isfinite(double(margin)))
      throw InvalidInput("loft::RepairParams::margin", "must be > 0");
    if (!(snap >= 0) || !(snap < Scalar(0.5)))
      throw InvalidInput("loft::RepairParams::snap", "must be in [0, 0.5)");
    if (share_rounds < 0) throw InvalidInput("loft::RepairParams::share_rounds", "must be >= 0");
    if (max_vertices < 0) throw InvalidInput("loft::RepairParams::max_vertices", "must be >= 0");
  }

  /// The discretisation parameters of the repair (`step`, `max_area`, `margin`, `snap`,
  /// `share_rounds`, `max_vertices`, `progress`).
  DiscretizationParams<Scalar> discretization_params() const {
    DiscretizationParams<Scalar> dp;
    dp.step = step;
    dp.max_area = max_area;
    dp.margin = margin;
    dp.snap = snap;
    dp.share_rounds = share_rounds;
    dp.max_vertices = max_vertices;
    dp.progress = progress;
    return dp;
  }
};

/// The diagonal of the bounding box of all curve vertices of a network (0 if it has none).
template <class Scalar>
Scalar curve_network_diagonal(const CurveNetwork<Scalar>& net) {
  Eigen::Matrix<Scalar, 3, 1> lo =
      Eigen::Matrix<Scalar, 3, 1>::Constant(std::numeric_limits<Scalar>::max());
  Eigen::Matrix<Scalar, 3, 1> hi = -lo;
  bool any = false;
  for (const auto& p : net.planes)
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      lo = lo.cwiseMin(p.vertices.row(i).transpose());
      hi = hi.cwiseMax(p.vertices.row(i).transpose());
      any = true;
    }
  return any ? (hi - lo).norm() : Scalar(0);
}

/// Sizes of the discretisation relative to the input (`with_relative_sizes`), so that the same
/// values suit inputs in any unit. The defaults are close to the published parameters of the
/// shipped inputs: Bermano (diagonal D = 93.0) step 0.5 = 0.0054 D, area 1 = 1.2e-4 D²;
/// newliver (D = 2.97) step 0.03 = 0.0101 D, area 0.001 = 1.1e-4 D².
template <class Scalar = double>
struct RelativeSizes {
  Scalar step = Scalar(0.01);      ///< line sampling step as a fraction of D, > 0
  Scalar max_area = Scalar(1e-4);  ///< largest triangle area as a fraction of D², <= 0: none

  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!(step > 0) || !std::isfinite(double(step)))
      throw InvalidInput("loft::RelativeSizes::step", "must be > 0");
    if (!std::isfinite(double(max_area)))
      throw InvalidInput("loft::RelativeSizes::max_area", "must be finite");
  }
};

/// `params` with `step = rel.step · D` and `max_area = rel.max_area · D²` (no bound if
/// `rel.max_area <= 0`), D the bounding-box diagonal of the curve vertices of `net`
/// (`curve_network_diagonal`); the other fields are kept.
/// \throws loft::InvalidInput on bad fractions or a network without vertices
template <class Scalar>
RepairParams<Scalar> with_relative_sizes(RepairParams<Scalar> params,
                                         const CurveNetwork<Scalar>& net,
                                         const RelativeSizes<Scalar>& rel = {}) {
  rel.check();
  const Scalar d = curve_network_diagonal(net);
  if (!(d > 0))
    throw InvalidInput("loft::with_relative_sizes", "the network has no extent (no vertices)");
  params.step = rel.step * d;
  params.max_area = rel.max_area > 0 ? rel.max_area * d * d : Scalar(0);
  return params;
}

/// Counters and timings of one repair.
struct RepairStats {
  int planes = 0;                 ///< number of planes
  int labels = 0;                 ///< number of labels `n`
  long vertices = 0;              ///< triangulation vertices over all planes
  int intersection_vertices = 0;  ///< `|I|` before reduction
  int reduced_set = 0;            ///< size of the reduced set used in the last run
  int inconsistent_before = 0;    ///< shared vertices whose planes disagree, in the input
  int inconsistent_after = 0;     ///< the same after the repair
  double energy_initial = 0;      ///< energy of the initial labels (first run)
  double energy_final = 0;        ///< final energy
  int iterations = 0;             ///< accepted label flips over all runs
  int qp_solves = 0;              ///< QPs solved by the greedy search
  int runs = 0;                   ///< greedy runs (1 + re-runs)
  /// Greedy runs that stopped at `RepairParams::max_iterations` flips (each makes `info()`
  /// `NoConvergence`).
  int capped_runs = 0;
  /// Whether the re-runs were exhausted with inconsistent vertices left, so that a closing run
  /// took every shared line vertex into `I` (`RepairParams::max_reruns`).
  bool closing_run = false;
  int reductions = 0;  ///< Schur reductions computed (a plane is reduced again in a re-run only
                       ///< if its kept vertices changed)
  int unshared_line_points = 0;  ///< Steiner points on lines that could not be shared
  /// Points where the output curves cross intersection lines, each written with the same
  /// coordinates in every plane through its line (`line_crossing_points`).
  int line_crossings = 0;
  /// Line segments left without a common crossing because their ends are inconsistent (0 when
  /// `inconsistent_after == 0`).
  int line_edges_skipped = 0;
  /// Vertices on the boundary of a plane's domain given back their input label so that the
  /// output curves are closed (`keep_boundary_labels`; 0 unless a label reached the boundary).
  int boundary_labels_kept = 0;
  /// The preprocessing (discretisation, functions, energy matrices) of the previous `compute`
  /// was reused: same network, discretisation parameters (`step`, `max_area`, `margin`, `snap`,
  /// `share_rounds`) and `epsilon` (e.g. the re-repairs of
  /// `keep_unforced_topology`); `time_preprocess` is then only the checks.
  bool preprocessing_reused = false;
  double time_preprocess = 0;  ///< seconds: discretisation, functions, energies
  double time_initial = 0;     ///< seconds: initial labels
  double time_update = 0;      ///< seconds: reductions and greedy updates
  double time_reduction = 0;   ///< seconds of `time_update` in Schur reductions (all runs)
  double time_greedy = 0;      ///< seconds of `time_update` in the greedy searches (all runs)
  double time_output = 0;      ///< seconds: interface extraction and fairing
  double time_total = 0;       ///< seconds: everything
};

/// Repairs an inconsistent curve network (dissertation ch. 3).
///
/// Pipeline: `discretize_planes` (3.3.1) → `flood_labels` + `signed_distances` (3.3.1) →
/// `plane_energy_matrices` (eq. 3.4) → `initial_labels` (3.4.1) → reduced set `I` (inconsistent
/// vertices plus the fraction η of the line vertices nearest to them, 3.5) → `SchurReduction`
/// (eqs. 3.7–3.8) → `GreedyLabelSolver` (3.4.2) → extension to all vertices → re-run with the
/// newly inconsistent vertices until none is left → `pl_interface` + `taubin_fair` per plane,
/// from `f + g` with the input labels on the domain boundary (`keep_boundary_labels`, so the
/// curves are closed) made equal on the shared vertices (`agree_on_shared_vertices`), with every
/// crossing of a curve with an intersection line at one common point written identically in
/// all planes through the line (`line_crossing_points`, `extract_agreeing_curves`).
///
/// \tparam Scalar floating-point type
/// \tparam Triangulator a model of the triangulator concept (planar_triangulation.hpp); default
///         `loft::NativeTriangulator` (MIT), `loft::CgalTriangulator` (GPL-3) is optional
/// \tparam QpBackend a model of the `QpBackend` concept (default constructible)
template <class Scalar, class Triangulator = NativeTriangulator,
          class QpBackend = ActiveSetQp<Scalar>>
class CurveNetworkRepair {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector

  /// \param triangulate the triangulator
  explicit CurveNetworkRepair(Triangulator triangulate = Triangulator())
      : m_triangulate(std::move(triangulate)) {}

  /// Runs the repair.
  /// \param net a normalised network (`read_contour` or `normalize_curve_network`)
  /// \param params parameters (checked)
  /// \param fixed labels fixed at vertices off the lines: each joins every run's reduced problem
  ///        with its label as the only candidate (so `argmax (f + g)` keeps it), after the
  ///        shared vertices (`label_problem()` has `reduced_set().size() + fixed.size()`
  ///        vertices). The vertex numbers are those of `discretization()` of a previous
  ///        `compute` with the same `net` and `params` (the discretisation is deterministic);
  ///        e.g. `keep_unforced_topology` (topology_sites.hpp) fixes the vertices of topology
  ///        changes that consistency does not force.
  /// \return `*this`
  /// \throws loft::InvalidInput on bad parameters, input (naming the plane; also a plane without
  ///         curves) or fixed labels (naming the entry); loft::NumericalError if a
  ///         factorisation or QP fails;
  ///         loft::Cancelled
  CurveNetworkRepair& compute(const CurveNetwork<Scalar>& net, const RepairParams<Scalar>& params,
                              const std::vector<FixedLabel>& fixed = {}) {
    using clock = std::chrono::steady_clock;
    params.check();
    for (std::size_t k = 0; k < net.planes.size(); ++k)  // read_contour accepts empty planes
      if (net.planes[k].edges.rows() == 0)
        throw InvalidInput("loft::CurveNetworkRepair: plane " + std::to_string(k),
                           "the plane has no curves (the repair needs curves on every plane; "
                           "empty planes are input of the reconstruction from cross-sections)");
    m_info = Info::NotComputed;
    m_stats = RepairStats{};
    m_lp = LabelProblem<Scalar>{};
    m_fixed.clear();
    m_reduced.clear();
    m_initial_reduced.clear();
    const auto t0 = clock::now();
    // the preprocessing depends only on the network, the discretisation parameters and epsilon
    // (and the triangulator): a compute with the same ones (e.g. the re-repairs of
    // keep_unforced_topology) reuses the previous one's
    const bool reuse = m_pre_valid && same_preprocessing(net, params);
    const int n = std::max(net.num_labels(), 1);
    const int threads = params.threads <= 0 ? default_thread_count() : params.threads;
    if (!reuse) preprocess(net, params, n, threads);
    const int np = int(m_disc.planes.size());
    m_stats.planes = np;
    m_stats.labels = n;
    m_stats.unshared_line_points = m_disc.unshared_line_points;
    m_stats.preprocessing_reused = reuse;
    for (int p = 0; p < np; ++p)
      m_stats.vertices += long(m_disc.planes[std::size_t(p)].vertices.rows());
    m_stats.intersection_vertices = int(m_disc.holders.size());
    check_fixed(fixed);
    const auto allowed = allowed_labels(m_disc, m_F);
    std::vector<char> bad = inconsistent(m_F);
    for (char b : bad) m_stats.inconsistent_before += b;
    const auto t1 = clock::now();
    m_stats.time_preprocess = seconds(t0, t1);
    m_fixed = fixed;
    m_params = params;

    m_labels = initial_labels<Scalar, QpBackend>(m_disc, m_F, params.lambda, params.epsilon);
    const auto t2 = clock::now();
    m_stats.time_initial = seconds(t1, t2);

    std::vector<char> in_set = initial_reduced_set(bad, allowed, params.eta);
    m_G.assign(std::size_t(np), Matrix());
    for (int p = 0; p < np; ++p) m_G[std::size_t(p)] = Matrix::Zero(m_F[std::size_t(p)].rows(), n);
    run_reduced_problems(params, fixed, allowed, in_set, threads);
    std::vector<Matrix> Fm = modified_functions();
    for (char b : inconsistent(Fm)) m_stats.inconsistent_after += b;
    const auto t3 = clock::now();
    m_stats.time_update = seconds(t2, t3);

    write_output(net, params, Fm, threads);
    const auto t4 = clock::now();
    m_stats.time_output = seconds(t3, t4);
    m_stats.time_total = seconds(t0, t4);
    // docs/concepts.md, section 1: a promised property that does not hold (consistency) or a
    // cap that was hit (a greedy run stopped at max_iterations) -> NoConvergence
    m_info = m_stats.inconsistent_after > 0 || m_stats.capped_runs > 0 ? Info::NoConvergence
                                                                       : Info::Success;
    return *this;
  }

  /// `Info::Success` when the result is consistent (`stats().inconsistent_after == 0`) and no
  /// greedy run stopped at `RepairParams::max_iterations`; `Info::NoConvergence` otherwise (the
  /// results are then the best the repair found); `Info::NotComputed` before `compute` or after
  /// it threw.
  Info info() const noexcept { return m_info; }
  /// The repaired network (same planes, in order).
  const CurveNetwork<Scalar>& result() const {
    check();
    return m_result;
  }
  /// Counters and timings.
  const RepairStats& stats() const {
    check();
    return m_stats;
  }
  /// The discretisation of the planes.
  const Discretization<Scalar>& discretization() const {
    check();
    return m_disc;
  }
  /// The initial vector function of plane `p` (`#V × n`, `−∞` for absent labels).
  const Matrix& initial_function(int p) const {
    check();
    return m_F.at(std::size_t(p));
  }
  /// The change `g` of plane `p` (`#V × n`, 0 for absent labels).
  const Matrix& change(int p) const {
    check();
    return m_G.at(std::size_t(p));
  }
  /// The combinatorics of the triangulation of plane `p` (`SimplicialComplex` of
  /// `discretization().planes[p]`), built once per discretisation.
  const SimplicialComplex& plane_complex(int p) const {
    check();
    return m_cx.at(std::size_t(p));
  }
  /// The reduced problem of the last greedy run (for checks against `BranchAndBoundLabels`).
  const LabelProblem<Scalar>& label_problem() const {
    check();
    return m_lp;
  }
  /// The shared vertices of the reduced set of the last run (indices into the discretisation).
  const std::vector<int>& reduced_set() const {
    check();
    return m_reduced;
  }
  /// The fixed labels of the last `compute` (the vertices after the reduced set in
  /// `label_problem()`).
  const std::vector<FixedLabel>& fixed_labels() const {
    check();
    return m_fixed;
  }
  /// The parameters of the last `compute` (what `TopologySiteAnalysis` re-solves the repair
  /// with).
  const RepairParams<Scalar>& params() const {
    check();
    return m_params;
  }
  /// The labels the last greedy run started from (one per vertex of `reduced_set()`).
  const std::vector<int>& initial_reduced_labels() const {
    check();
    return m_initial_reduced;
  }
  /// The labels of the shared vertices (`#I`; the final labels on the reduced set).
  const std::vector<int>& labels() const {
    check();
    return m_labels;
  }

  /// The PL interface of a vector function on a plane mesh, faired, as a curve plane in space
  /// (`labels(e, 0)` on the left of each edge seen from `+normal`).
  static CurvePlane<Scalar> extract_curves(const PlaneMesh<Scalar>& pm, const Matrix& F,
                                           int fairing_iterations) {
    Matrix Ff = F;
    Scalar lo = 0;
    for (Eigen::Index i = 0; i < Ff.size(); ++i)
      if (std::isfinite(double(Ff.data()[i]))) lo = std::min(lo, -std::abs(Ff.data()[i]));
    for (Eigen::Index i = 0; i < Ff.size(); ++i)
      if (!std::isfinite(double(Ff.data()[i]))) Ff.data()[i] = 10 * lo - 1;
    const Vector c = Vector::Zero(Ff.cols());
    auto iface = pl_interface(pm, Ff, c);
    if (fairing_iterations > 0 && iface.vertices.rows() > 0) {
      FairingParams fo;
      fo.iterations = fairing_iterations;
      taubin_fair(pm, iface, fo);
    }
    CurvePlane<Scalar> out;
    out.normal = pm.normal;
    out.vertices.resize(iface.vertices.rows(), 3);
    for (Eigen::Index i = 0; i < iface.vertices.rows(); ++i) {
      const Eigen::Matrix<Scalar, 3, 1> x =
          pm.origin + iface.vertices(i, 0) * pm.axis_u + iface.vertices(i, 1) * pm.axis_v;
      out.vertices.row(i) = x.transpose();
    }
    out.edges = iface.cells;
    out.labels = iface.cell_labels;
    out.offset = pm.normal.dot(pm.origin);
    collapse_coincident(out);
    return out;
  }

  /// Merges the endpoints of zero-length edges (PL edge points that coincide, e.g. where a
  /// function difference vanishes at a mesh vertex), drops those edges and unused vertices.
  /// \return the number of edges dropped
  static int collapse_coincident(CurvePlane<Scalar>& p) {
    const Eigen::Index nv = p.vertices.rows();
    detail::UnionFind uf(static_cast<std::size_t>(nv));
    auto find = [&](int v) { return uf.find(v); };
    bool any = false;
    for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
      const int a = find(p.edges(e, 0)), b = find(p.edges(e, 1));
      if (a != b && p.vertices.row(a) == p.vertices.row(b)) {
        uf.unite(b, a);  // a represents the merged point
        any = true;
      }
    }
    if (!any) return 0;
    std::vector<int> index(static_cast<std::size_t>(nv), -1);
    int used = 0;
    std::vector<Eigen::Index> kept;
    for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
      const int a = find(p.edges(e, 0)), b = find(p.edges(e, 1));
      if (a == b) continue;
      kept.push_back(e);
      for (int x : {a, b})
        if (index[static_cast<std::size_t>(x)] < 0) index[static_cast<std::size_t>(x)] = used++;
    }
    Eigen::Matrix<Scalar, Eigen::Dynamic, 3> V(used, 3);
    for (Eigen::Index v = 0; v < nv; ++v)
      if (index[static_cast<std::size_t>(v)] >= 0)
        V.row(index[static_cast<std::size_t>(v)]) = p.vertices.row(v);
    Eigen::Matrix<int, Eigen::Dynamic, 2> E(static_cast<Eigen::Index>(kept.size()), 2),
        Lb(static_cast<Eigen::Index>(kept.size()), 2);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const auto r = static_cast<Eigen::Index>(k);
      E(r, 0) = index[static_cast<std::size_t>(find(p.edges(kept[k], 0)))];
      E(r, 1) = index[static_cast<std::size_t>(find(p.edges(kept[k], 1)))];
      Lb.row(r) = p.labels.row(kept[k]);
    }
    const int dropped = static_cast<int>(p.edges.rows()) - static_cast<int>(kept.size());
    p.vertices = V;
    p.edges = E;
    p.labels = Lb;
    return dropped;
  }

 private:
  void check() const {
    if (m_info == Info::NotComputed)
      throw LogicError("loft::CurveNetworkRepair", "compute() has not run");
  }
  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  }
  // the data the reduced problems are built from
  detail::ReducedPlanes<Scalar> reduced_planes(const RepairParams<Scalar>& params) const {
    return {m_disc, m_F, m_W, m_L, m_R, params.lambda, params.epsilon};
  }
  // f + g per plane
  std::vector<Matrix> modified_functions() const {
    std::vector<Matrix> Fm(m_F.size());
    for (std::size_t p = 0; p < m_F.size(); ++p) Fm[p] = m_F[p] + m_G[p];
    return Fm;
  }
  // The reduced set I of the first run (3.5): the inconsistent shared vertices with an allowed
  // label, and the fraction eta of all shared vertices nearest to them.
  std::vector<char> initial_reduced_set(const std::vector<char>& bad,
                                        const std::vector<std::vector<int>>& allowed,
                                        Scalar eta) const {
    const int nI = int(m_disc.holders.size());
    std::vector<char> in_set(std::size_t(nI), 0);
    std::vector<int> seeds;
    for (int g = 0; g < nI; ++g)
      if (bad[std::size_t(g)] && !allowed[std::size_t(g)].empty()) {
        in_set[std::size_t(g)] = 1;
        seeds.push_back(g);
      }
    if (seeds.empty()) return in_set;
    std::vector<std::pair<Scalar, int>> dist;
    for (int g = 0; g < nI; ++g) {
      if (in_set[std::size_t(g)] || allowed[std::size_t(g)].empty()) continue;
      Scalar d = std::numeric_limits<Scalar>::max();
      for (int s : seeds)
        d = std::min(d, (m_disc.points.row(g) - m_disc.points.row(s)).squaredNorm());
      dist.push_back({d, g});
    }
    std::sort(dist.begin(), dist.end());
    const std::size_t extra = std::min(dist.size(), std::size_t(std::ceil(double(eta) * nI)));
    for (std::size_t k = 0; k < extra; ++k) in_set[std::size_t(dist[k].second)] = 1;
    return in_set;
  }
  // The greedy runs (3.4.2, 3.5) from the reduced set `in_set`: each solves the reduced problem
  // of the set (ascending) and the fixed labels, extends the change to every vertex (m_G) and
  // adds the newly inconsistent shared vertices; after `max_reruns` re-runs a closing run takes
  // every shared vertex. Leaves m_labels, m_G, m_lp, m_reduced, m_initial_reduced and the stats.
  void run_reduced_problems(const RepairParams<Scalar>& params,
                            const std::vector<FixedLabel>& fixed,
                            const std::vector<std::vector<int>>& allowed, std::vector<char>& in_set,
                            int threads) {
    const int np = int(m_disc.planes.size()), nI = int(m_disc.holders.size());
    const auto d = reduced_planes(params);
    GreedyParams gp = detail::reduced_greedy_params(params.max_iterations, params.threads,
                                                    params.region_moves, params.qp_method);
    gp.progress = params.progress;
    detail::ReducedRun<Scalar> rr;  // its Schur reductions are kept across the re-runs
    bool closing = false;           // the final run over every shared vertex
    for (int run = 0; run <= params.max_reruns + 1; ++run) {
      std::vector<int> S;
      for (int g = 0; g < nI; ++g)
        if (in_set[std::size_t(g)]) S.push_back(g);
      if (S.empty()) break;
      ++m_stats.runs;
      m_stats.reduced_set = int(S.size());
      const auto tr0 = Clock::now();
      m_stats.reductions += rr.set_vertices(d, S, fixed, threads);
      LabelProblem<Scalar> lp = rr.problem(d, S, fixed, allowed);
      std::vector<int> init(S.size());
      for (std::size_t s = 0; s < S.size(); ++s) init[s] = m_labels[std::size_t(S[s])];
      for (const auto& f : fixed) init.push_back(f.label);
      const auto tr1 = Clock::now();
      m_stats.time_reduction += seconds(tr0, tr1);
      GreedyLabelSolver<Scalar, QpBackend> greedy;
      gp.region_moves = params.region_moves && !closing;
      greedy.compute(lp, init, gp);
      if (greedy.info() == Info::NoConvergence) ++m_stats.capped_runs;
      m_stats.time_greedy += seconds(tr1, Clock::now());
      m_initial_reduced.assign(init.begin(), init.begin() + std::ptrdiff_t(S.size()));
      m_reduced = S;
      if (run == 0) m_stats.energy_initial = double(greedy.initial_energy());
      m_stats.energy_final = double(greedy.energy());
      m_stats.iterations += greedy.iterations();
      m_stats.qp_solves += greedy.qp_solves();
      for (std::size_t s = 0; s < S.size(); ++s) m_labels[std::size_t(S[s])] = greedy.labels()[s];
      // extend to every vertex (planes as parallel tasks)
      const Vector& x = greedy.solution();
      parallel_tasks(
          np, [&](int p) { rr.extend(d, x, lp, p, m_G[std::size_t(p)]); },
          std::max(1, std::min(threads, np)));
      m_lp = std::move(lp);  // the reduced problem of the last run (moved, not copied)
      // newly inconsistent vertices join I, labelled by the largest sum of the modified functions
      const std::vector<Matrix> Fm = modified_functions();
      auto member = [&](int g) { return in_set[std::size_t(g)] != 0; };
      const auto add = detail::rerun_additions(m_disc, allowed, Fm, inconsistent(Fm), member);
      for (const auto& a : add) {
        in_set[std::size_t(a.first)] = 1;
        m_labels[std::size_t(a.first)] = a.second;
      }
      if (add.empty()) break;
      if (run == params.max_reruns) {
        // re-runs exhausted and still inconsistent: one closing run with every shared line
        // vertex in I, consistent by construction (its constraints hold on all planes); plain
        // single flips there, from the labels reached so far
        closing = true;
        m_stats.closing_run = true;
        const std::vector<char> all(std::size_t(nI), 1);
        for (const auto& a : detail::rerun_additions(m_disc, allowed, Fm, all, member)) {
          in_set[std::size_t(a.first)] = 1;
          m_labels[std::size_t(a.first)] = a.second;
        }
      }
    }
  }
  // The preprocessing of `net` (depends only on the network, the sizes and epsilon): the
  // discretisation, and per plane the initial function, its labels, the energy matrices and
  // the complex.
  void preprocess(const CurveNetwork<Scalar>& net, const RepairParams<Scalar>& params, int n,
                  int threads) {
    m_pre_valid = false;
    m_disc = discretize_planes(net, params.discretization_params(), m_triangulate);
    const int np = int(m_disc.planes.size());
    m_F.assign(std::size_t(np), Matrix());
    m_W.assign(std::size_t(np), Eigen::SparseMatrix<Scalar>());
    m_L.assign(std::size_t(np), Eigen::SparseMatrix<Scalar>());
    m_R.assign(std::size_t(np), {});
    m_cx.assign(std::size_t(np), SimplicialComplex());
    // the planes are independent: one task per plane (each writes only its own slots)
    const int plane_threads = std::max(1, std::min(threads, np));
    const int inner_threads = std::max(1, threads / plane_threads);
    parallel_tasks(
        np,
        [&](int p) {
          const auto& pm = m_disc.planes[std::size_t(p)];
          const auto reg =
              flood_labels(pm, pm.curve_edges, pm.curve_labels, "plane " + std::to_string(p));
          m_F[std::size_t(p)] = signed_distances(pm, pm.curve_edges, pm.curve_labels, reg, n,
                                                 params.epsilon, inner_threads);
          for (int i = 0; i < n; ++i)
            if (pm.vertices.rows() > 0 && std::isfinite(double(m_F[std::size_t(p)](0, i))))
              m_R[std::size_t(p)].push_back(i);
          plane_energy_matrices(pm, m_W[std::size_t(p)], m_L[std::size_t(p)]);
          m_cx[std::size_t(p)] = SimplicialComplex(pm);  // built once, used by every output
        },
        plane_threads);
    m_pre_net = net;
    m_pre_params = params;
    m_pre_valid = true;
  }
  // Throws loft::InvalidInput naming the first bad entry of `fixed` (after the preprocessing).
  void check_fixed(const std::vector<FixedLabel>& fixed) const {
    const int np = int(m_disc.planes.size());
    std::set<std::pair<int, int>> seen;
    for (std::size_t k = 0; k < fixed.size(); ++k) {
      const auto& f = fixed[k];
      const std::string w = "loft::CurveNetworkRepair::compute";
      const std::string e = "fixed label " + std::to_string(k) + ": ";
      if (f.plane < 0 || f.plane >= np) throw InvalidInput(w, e + "plane out of range");
      const auto& pm = m_disc.planes[std::size_t(f.plane)];
      if (f.vertex < 0 || f.vertex >= int(pm.vertices.rows()))
        throw InvalidInput(w, e + "vertex out of range on plane " + std::to_string(f.plane));
      if (pm.shared[std::size_t(f.vertex)] >= 0)
        throw InvalidInput(w, e + "vertex " + std::to_string(f.vertex) + " of plane " +
                                  std::to_string(f.plane) + " is on an intersection line");
      const auto& r = m_R[std::size_t(f.plane)];
      if (!std::binary_search(r.begin(), r.end(), f.label))
        throw InvalidInput(w, e + "label " + std::to_string(f.label) + " is not present on plane " +
                                  std::to_string(f.plane));
      if (!seen.insert({f.plane, f.vertex}).second) throw InvalidInput(w, e + "vertex fixed twice");
    }
  }
  // The repaired curves (m_result) of the functions `Fm` = f + g of every plane.
  void write_output(const CurveNetwork<Scalar>& net, const RepairParams<Scalar>& params,
                    std::vector<Matrix>& Fm, int threads) {
    const int np = int(m_disc.planes.size());
    // output curves: the input labels kept on the domain boundary (closed curves), the
    // functions made equal on the shared vertices, the crossings of the curves with the lines
    // computed once, written identically in every plane through a line
    m_stats.boundary_labels_kept = keep_boundary_labels(m_disc, m_F, Fm, params.epsilon);
    const auto steiner = line_steiner_points(m_disc);
    agree_on_shared_vertices(m_disc, Fm, &steiner);
    const auto crossings = line_crossing_points(m_disc, Fm, Scalar(1e-5), &steiner);
    m_stats.line_crossings = int(crossings.points.size());
    m_stats.line_edges_skipped = crossings.skipped;
    m_result = CurveNetwork<Scalar>{};
    m_result.planes.resize(std::size_t(np));
    report_progress(params.progress, "repair.output", 0.0);
    // the planes are independent here too: parallel tasks, each writing its own plane
    parallel_tasks(
        np,
        [&](int p) {
          auto& out = m_result.planes[std::size_t(p)];
          out = extract_agreeing_curves(m_disc, p, m_cx[std::size_t(p)], Fm[std::size_t(p)],
                                        crossings, params.fairing_iterations);
          out.offset = net.planes[std::size_t(p)].offset;
          collapse_coincident(out);
        },
        std::max(1, std::min(threads, np)));
  }
  // does compute(net, params) need the same preprocessing as the one held?
  bool same_preprocessing(const CurveNetwork<Scalar>& net,
                          const RepairParams<Scalar>& params) const {
    const auto& q = m_pre_params;
    if (params.step != q.step || params.max_area != q.max_area || params.margin != q.margin ||
        params.snap != q.snap || params.share_rounds != q.share_rounds ||
        params.max_vertices != q.max_vertices || params.epsilon != q.epsilon ||
        net.planes.size() != m_pre_net.planes.size())
      return false;
    for (std::size_t k = 0; k < net.planes.size(); ++k) {
      const auto &a = net.planes[k], &b = m_pre_net.planes[k];
      if (a.normal != b.normal || a.offset != b.offset || a.vertices.rows() != b.vertices.rows() ||
          a.edges.rows() != b.edges.rows() || a.labels.rows() != b.labels.rows() ||
          a.vertices != b.vertices || a.edges != b.edges || a.labels != b.labels)
        return false;
    }
    return true;
  }
  // per shared vertex: do the planes holding it disagree on its label?
  std::vector<char> inconsistent(const std::vector<Matrix>& F) const {
    std::vector<char> bad(m_disc.holders.size(), 0);
    for (std::size_t g = 0; g < m_disc.holders.size(); ++g) {
      int first = -1;
      for (const auto& h : m_disc.holders[g]) {
        const auto& Fp = F[std::size_t(h.first)];
        int best = -1;
        for (int i : m_R[std::size_t(h.first)])
          if (best < 0 || Fp(h.second, i) > Fp(h.second, best)) best = i;
        if (first < 0)
          first = best;
        else if (best != first)
          bad[g] = 1;
      }
    }
    return bad;
  }

  Triangulator m_triangulate;
  Info m_info = Info::NotComputed;
  RepairStats m_stats;
  Discretization<Scalar> m_disc;
  std::vector<Matrix> m_F, m_G;
  std::vector<Eigen::SparseMatrix<Scalar>> m_W, m_L;  // eq. 3.4 matrices per plane
  std::vector<std::vector<int>> m_R;
  std::vector<SimplicialComplex> m_cx;  // the complex of each plane mesh
  // the input of the preprocessing held in m_disc, m_F, m_W, m_L, m_R, m_cx (reused if equal)
  bool m_pre_valid = false;
  CurveNetwork<Scalar> m_pre_net;
  RepairParams<Scalar> m_pre_params;  // (its step, max_area, margin, snap, share_rounds, epsilon)
  RepairParams<Scalar> m_params;      // the parameters of the last compute
  std::vector<int> m_labels, m_reduced, m_initial_reduced;
  std::vector<FixedLabel> m_fixed;
  LabelProblem<Scalar> m_lp;
  CurveNetwork<Scalar> m_result;
};

}  // namespace loft

#endif  // LOFT_REPAIR_CURVE_NETWORK_REPAIR_HPP
