/// \file
/// \brief `loft::TopologySiteAnalysis`: where the repair changed the topology of a plane's
/// labelling, what the input of the crossing planes says there, and whether a repair that keeps
/// the topology at that place exists (a counterfactual with pinned labels).
#ifndef LOFT_REPAIR_TOPOLOGY_SITES_HPP
#define LOFT_REPAIR_TOPOLOGY_SITES_HPP

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "loft/core/error.hpp"
#include "loft/core/parallel.hpp"
#include "loft/repair/curve_network_repair.hpp"
#include "loft/repair/deformation_energy.hpp"
#include "loft/repair/detail/reduced_run.hpp"
#include "loft/repair/discretize_planes.hpp"
#include "loft/repair/greedy_label_solver.hpp"
#include "loft/repair/initial_labels.hpp"
#include "loft/repair/label_problem.hpp"
#include "loft/repair/qp/active_set_qp.hpp"
#include "loft/repair/schur_reduction.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/simplicial_complex.hpp"

namespace loft {

/// Which part of the plane a topology event concerns, for a label `l`.
enum class TopologySide {
  Region,     ///< the vertices of label `l`: an event changes the components of `l`
  Complement  ///< the vertices of any other label: an event changes the holes of `l`
};

/// How the components of one side changed from the input labelling to the output labelling.
enum class TopologyEvent {
  Merge,  ///< two input components are one output component (the site is the bridge)
  Split,  ///< one input component is two output components (the site is the cut)
  Birth,  ///< an output component overlaps no input component (the site is the component)
  Death   ///< an input component overlaps no output component (the site is the component)
};

/// Whether consistency forces a topology change (see `TopologySiteAnalysis`).
enum class SiteVerdict {
  Forced,       ///< keeping this plane's topology at the site changes another topology instead
  NotForced,    ///< a consistent repair keeps every topology (at the reported energy)
  Inconclusive  ///< the pins did not keep the site, nothing could be pinned, or inconsistent
};

/// `"region"` / `"complement"`.
inline const char* to_string(TopologySide s) {
  return s == TopologySide::Region ? "region" : "complement";
}
/// `"merge"`, `"split"`, `"birth"`, `"death"`.
inline const char* to_string(TopologyEvent e) {
  switch (e) {
    case TopologyEvent::Merge:
      return "merge";
    case TopologyEvent::Split:
      return "split";
    case TopologyEvent::Birth:
      return "birth";
    default:
      return "death";
  }
}
/// `"forced"`, `"not forced"`, `"inconclusive"`.
inline const char* to_string(SiteVerdict v) {
  return v == SiteVerdict::Forced ? "forced"
                                  : (v == SiteVerdict::NotForced ? "not forced" : "inconclusive");
}

/// Parameters of `loft::TopologySiteAnalysis`.
template <class Scalar = double>
struct TopologySiteParams {
  /// The neighbourhood of a site: intersection lines whose shared vertices come within `radius`
  /// of a site vertex are its evidence, events within it count as the site's, its changed
  /// reduced-set vertices are pinned and its changed vertices off the lines are fixed by
  /// `keep_cost`. <= 0: 5 times the repair's `step`.
  Scalar radius = 0;
  int max_iterations = 100;  ///< greedy flips at most in a counterfactual, >= 0
  int threads = 0;           ///< threads of the counterfactual greedy (0: all cores)
  /// Whether `compute` prices keeping every site (`TopologySite::keep`, a re-reduction and
  /// re-solve per site, most of the analysis's time).
  bool price_keep = true;
  /// Whether a site that the counterfactual calls forced or inconclusive is priced too (even
  /// with `price_keep` false): when keeping it with a smooth g is consistent and changes no
  /// topology on any plane, that repair is a witness that consistency does not force the change,
  /// and the verdict is NotForced. The counterfactual's least-change labelling is a heuristic
  /// that can make a change the smooth extension does not need.
  bool keep_witness = true;
  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (!std::isfinite(double(radius)))
      throw InvalidInput("loft::TopologySiteParams::radius", "must be finite");
    if (max_iterations < 0)
      throw InvalidInput("loft::TopologySiteParams::max_iterations", "must be >= 0");
    if (threads < 0) throw InvalidInput("loft::TopologySiteParams::threads", "must be >= 0");
  }
};

/// What one intersection line through (or near) a site says in the input.
struct SiteLineEvidence {
  int line = -1;         ///< index into `Discretization::lines`
  int other_plane = -1;  ///< the line's other plane
  double distance = 0;   ///< distance from the site to the nearest shared vertex of the line
  /// Shared vertices of the window (the line's vertices within the radius), in line order.
  std::vector<int> points;
  std::vector<int> this_input;   ///< input label of the site's plane at each window vertex
  std::vector<int> other_input;  ///< input label of the other plane at each window vertex
  std::vector<int> output;       ///< output label of the site's plane at each window vertex
  int disagreements = 0;         ///< window vertices where the two input labels differ
  /// The input pattern that makes the event necessary on one of the two planes (the run is a
  /// maximal run of vertices along the whole line that meets the window; "in" is membership of
  /// the event's side): Merge: this plane has a run of "out" between two "in" vertices where the
  /// other plane is "in" at every vertex (a gap the other plane lacks); Split: the same with the
  /// planes swapped; Death: this plane has a run of "in" where the other is "out" at every vertex;
  /// Birth: the same with the planes swapped.
  bool pattern = false;
  /// Runs of `this_input` / `other_input` / `output` as text, e.g. `"3|0|1"`.
  std::string this_runs;
  std::string other_runs;   ///< see `this_runs`
  std::string output_runs;  ///< see `this_runs`
};

/// A labelling of the reduced set with some vertices pinned, re-solved, and the topology of the
/// resulting labellings of all planes compared with the input's
/// (`TopologySiteAnalysis::counterfactual`).
struct PinCounterfactual {
  std::vector<int> pinned;      ///< shared vertices pinned (indices into the discretisation)
  std::vector<int> pin_labels;  ///< their labels
  bool feasible = true;         ///< every pin label is allowed at its vertex (else not solved)
  double energy_repair = 0;     ///< `E(L)` of the repair's final labels on the same problem
  double energy = std::numeric_limits<double>::infinity();  ///< the best energy with the pins
  int flips = 0;        ///< flips of the greedy run that found it
  bool capped = false;  ///< that greedy run stopped at `TopologySiteParams::max_iterations`
  /// Per plane, the least-change labelling of the counterfactual (see
  /// `TopologySiteAnalysis::counterfactual`).
  std::vector<std::vector<int>> labels;
  int inconsistent = 0;                 ///< shared vertices whose planes disagree in `labels`
  std::vector<LabelTopology> topology;  ///< per plane: topology of `labels`
  /// (plane, label) pairs whose topology in `labels` differs from the input's.
  std::vector<std::pair<int, int>> changed;
  /// Those of `changed` that the least-change labelling of the repair's own labels keeps
  /// (the changes the counterfactual causes instead).
  std::vector<std::pair<int, int>> new_changes;
  /// (plane, label) pairs whose topology differs from the input's for the labelling
  /// `argmax(f + g)` with `g` the energy-minimising extension of the counterfactual (for
  /// information: interior vertices follow the smooth `g`).
  std::vector<std::pair<int, int>> extended_changed;
};

/// The cheapest repair the greedy finds that keeps a site with a smooth (energy-minimising)
/// change: the vertices of the site's plane off the lines, within the radius, whose label the
/// repair changed, join the reduced problem with their input label as the only candidate, the
/// site's pins (if any) are applied, and newly inconsistent shared vertices are added in re-runs
/// as in the repair (`TopologySiteAnalysis::keep_cost`).
struct KeepCost {
  bool computed = false;     ///< false if nothing was constrained or a pin is not allowed
  int constrained = 0;       ///< vertices off the lines added with their input labels
  double energy_repair = 0;  ///< `E(L)` of the repair's labels
  double energy = std::numeric_limits<double>::infinity();  ///< energy of the kept repair
  int flips = 0;                                            ///< greedy flips (all runs)
  bool capped = false;   ///< a greedy run stopped at `TopologySiteParams::max_iterations`
  int runs = 0;          ///< greedy runs (1 + re-runs with newly inconsistent shared vertices)
  bool keeps = false;    ///< `argmax(f + g)` of the kept repair has no event at the site
  int inconsistent = 0;  ///< shared vertices whose planes disagree in `argmax(f + g)`
  /// (plane, label) pairs whose topology in `argmax(f + g)` differs from the input's.
  std::vector<std::pair<int, int>> changed;
  /// Per plane, `f + g` of the kept repair (`#V × n`, `−∞` for absent labels), e.g. for
  /// `CurveNetworkRepair::extract_curves`.
  std::vector<Eigen::MatrixXd> functions;
};

/// One place where the repair changed a plane's topology for one label.
template <class Scalar = double>
struct TopologySite {
  int plane = -1;  ///< the plane
  int label = -1;  ///< the label whose components (Region) or holes (Complement) changed
  TopologySide side = TopologySide::Region;    ///< which side's components changed
  TopologyEvent event = TopologyEvent::Merge;  ///< how
  std::vector<int> vertices;                   ///< plane mesh vertices of the bridge/cut/component
  Eigen::Matrix<Scalar, 3, 1> position;        ///< centroid of `vertices` in space
  double inconsistent_distance = std::numeric_limits<double>::infinity();  ///< see below
  /// The shared vertex of this plane, inconsistent in the input, nearest to the site (-1 if
  /// none); `inconsistent_distance` is its distance to the nearest site vertex.
  int nearest_inconsistent = -1;
  std::vector<SiteLineEvidence> evidence;  ///< lines near the site, nearest first
  PinCounterfactual counterfactual;        ///< this plane's input labels pinned at the site
  KeepCost keep;                           ///< the energy of keeping the site with a smooth g
  SiteVerdict verdict = SiteVerdict::Inconclusive;  ///< see `TopologySiteAnalysis`
  std::string reason;                               ///< one line: why this verdict
  std::string summary;                              ///< one line for people
};

/// Locates the topology changes of a finished `CurveNetworkRepair` and tests whether each is
/// required by consistency.
///
/// **Labellings.** Input labels of plane `p` at its mesh vertices are `argmax_i f_p(v, i)`, output
/// labels `argmax_i (f_p + g_p)(v, i)` (lowest label on ties, absent labels skipped), the
/// labellings the repair itself tests for consistency. Their per-label topology is
/// `label_topology` (K = 2) of the plane's triangulation: the PL region of a label
/// deformation-retracts onto the subcomplex of its vertices, so this counts the components and
/// holes of the labelling's interface set (the output curves before fairing).
///
/// **Sites.** For every (plane, label `l`) whose topology changed, the components of both sides
/// (`l`, and all other labels: the holes of `l`) are computed on the input and on the output
/// labelling and matched by the vertices they have in common. An output component that meets two
/// input components is a Merge; its site is the bridge, the vertices new to the side on a shortest
/// mesh path between them. Likewise Split (the cut), Birth and Death (the whole component).
///
/// **Evidence.** For each line of the plane within `radius` of the site: both planes' input
/// labels on its shared vertices near the site, and whether they show the pattern that forces
/// the event on one of the two planes (`SiteLineEvidence::pattern`), and the distance to the
/// nearest shared vertex that was inconsistent in the input.
///
/// **Why line labels matter.** Consistency constrains only the shared vertices; the label of a
/// vertex off the lines is free (some change `g` reaches any labelling there). So an event is
/// *caused by the line labels* only if it persists in the *least-change labelling*: the input
/// labels off the lines, the repair's labels on the shared vertices (`counterfactual`).
///
/// **Counterfactual and verdict.** If the repair's least-change labelling has no event of `l`
/// within `radius` of the site, the event comes from the smooth extension of `g` off the lines:
/// NotForced. Otherwise the shared vertices of the reduced set within `radius` whose repaired
/// label differs from this plane's input label are pinned to it, the repair's last reduced
/// problem (`CurveNetworkRepair::label_problem`) is re-solved by `GreedyLabelSolver` with those
/// candidate sets reduced to the pin (from the repair's labels), and the least-change labelling
/// of the result is compared with the input topology on every plane:
/// * Forced: a pin label is absent on another plane of its vertex, or the site is kept and a
///   (plane, label) that the repair's least-change labelling keeps changes instead;
/// * NotForced: the site is kept, nothing new changes and every shared vertex is consistent;
/// * Inconclusive: nothing to pin, or the site is not kept, or some shared vertex disagrees.
///
/// In addition `keep_cost` prices keeping the site with a smooth `g` (the site's changed vertices
/// off the lines fixed to their input labels, the pins applied, the plane's Schur reduction
/// recomputed with them, eqs. 3.7–3.8): its energy against the repair's, and the topology of
/// `argmax(f + g)` on every plane. A site that the counterfactual calls Forced or Inconclusive is
/// NotForced after all when that kept repair is consistent, was not capped and changes no
/// topology on any plane (a witness; `TopologySiteParams::keep_witness`, on by default, prices
/// those sites even when `price_keep` is off).
///
/// The counterfactual is a greedy search, not a proof over all labellings: "Forced" means the
/// best labelling the greedy finds with the plane kept changes another plane.
///
/// \tparam Scalar floating-point type
/// \tparam QpBackend the QP backend of the counterfactual greedy (`QpBackend` concept)
template <class Scalar = double, class QpBackend = ActiveSetQp<Scalar>>
class TopologySiteAnalysis {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< dense matrix
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;               ///< dense vector
  using Site = TopologySite<Scalar>;                                     ///< one topology site

  TopologySiteAnalysis() = default;

  /// Analyses a finished repair, with the parameters it ran with (`repair.params()`: λ, `step`,
  /// `region_moves` and `qp_method` are used).
  /// \param repair a repair after `compute`
  /// \param site_params parameters (checked)
  /// \return `*this`
  /// \throws loft::LogicError if `repair` has not run or its data do not fit together;
  ///         loft::InvalidInput on bad parameters; loft::NumericalError if a reduction fails
  template <class Triangulator, class Backend>
  TopologySiteAnalysis& compute(const CurveNetworkRepair<Scalar, Triangulator, Backend>& repair,
                                const TopologySiteParams<Scalar>& site_params = {}) {
    const RepairParams<Scalar>& params = repair.params();
    site_params.check();
    m_computed = false;
    m_info = Info::NotComputed;
    struct Reset {  // a compute that throws leaves the object not computed
      bool* computed;
      ~Reset() {
        if (computed) *computed = false;
      }
    } reset{&m_computed};
    m_sp = site_params;
    m_radius = site_params.radius > 0 ? site_params.radius : 5 * params.step;
    m_disc = repair.discretization();
    m_lp = repair.label_problem();
    m_S = repair.reduced_set();
    m_fixed = repair.fixed_labels();
    m_final = repair.labels();
    const int np = int(m_disc.planes.size());
    m_n = repair.stats().labels;
    m_F.assign(std::size_t(np), Matrix());
    m_G.assign(std::size_t(np), Matrix());
    m_R.assign(std::size_t(np), {});
    m_pos.assign(std::size_t(np), {});
    m_cx.assign(std::size_t(np), SimplicialComplex());
    m_adj_start.assign(std::size_t(np), {});
    m_adj.assign(std::size_t(np), {});
    m_before.assign(std::size_t(np), {});
    m_after.assign(std::size_t(np), {});
    m_topo_before.assign(std::size_t(np), LabelTopology());
    m_topo_after.assign(std::size_t(np), LabelTopology());
    m_run = detail::ReducedRun<Scalar>();
    m_W.assign(std::size_t(np), Eigen::SparseMatrix<Scalar>());
    m_L.assign(std::size_t(np), Eigen::SparseMatrix<Scalar>());
    m_lambda = params.lambda;
    m_region_moves = params.region_moves;
    m_qp_method = params.qp_method;
    for (int p = 0; p < np; ++p) {
      const auto& pm = m_disc.planes[std::size_t(p)];
      m_F[std::size_t(p)] = repair.initial_function(p);
      for (int i = 0; i < m_n; ++i)
        if (pm.vertices.rows() > 0 && std::isfinite(double(m_F[std::size_t(p)](0, i))))
          m_R[std::size_t(p)].push_back(i);
      m_pos[std::size_t(p)] = pm.positions();
      plane_energy_matrices(pm, m_W[std::size_t(p)], m_L[std::size_t(p)]);
      m_cx[std::size_t(p)] = repair.plane_complex(p);  // a copy: built once by the repair
      build_adjacency(p);
      m_before[std::size_t(p)] = argmax_labels(m_F[std::size_t(p)]);
      m_G[std::size_t(p)] = repair.change(p);
      const Matrix Fm = m_F[std::size_t(p)] + m_G[std::size_t(p)];
      m_after[std::size_t(p)] = argmax_labels(Fm);
      m_topo_before[std::size_t(p)] = topology(p, m_before[std::size_t(p)]);
      m_topo_after[std::size_t(p)] = topology(p, m_after[std::size_t(p)]);
    }
    // input-inconsistent shared vertices
    m_bad_input.assign(m_disc.holders.size(), 0);
    for (std::size_t g = 0; g < m_disc.holders.size(); ++g) {
      int first = -1;
      for (const auto& h : m_disc.holders[g]) {
        const int l = m_before[std::size_t(h.first)][std::size_t(h.second)];
        if (first < 0)
          first = l;
        else if (l != first)
          m_bad_input[g] = 1;
      }
    }
    m_spos.assign(m_disc.holders.size(), -1);
    for (std::size_t s = 0; s < m_S.size(); ++s) m_spos[std::size_t(m_S[s])] = int(s);
    {  // the least-change labelling of the repair's own labels
      m_least = least_change(repair_labels());
      m_topo_least.assign(std::size_t(np), LabelTopology());
      for (int p = 0; p < np; ++p)
        m_topo_least[std::size_t(p)] = topology(p, m_least[std::size_t(p)]);
    }
    // the Schur reductions of the last run (kept vertices in the repair's order)
    m_run.set_vertices(reduced_planes(), m_S, m_fixed, reduction_threads());
    for (int p = 0; p < np; ++p) {
      const int b = m_run.block_of(p);
      const auto rows = Eigen::Index(m_run.kept(p).size() * m_R[std::size_t(p)].size());
      if (b >= 0 && (b >= int(m_lp.blocks.size()) || m_lp.blocks[std::size_t(b)].rows() != rows))
        throw LogicError("loft::TopologySiteAnalysis",
                         "the repair's reduced problem does not match its reduced set");
    }
    // the repair's own solution, re-extended: must reproduce change(p)
    GreedyLabelSolver<Scalar, QpBackend> solver;
    solver.prepare(m_lp);
    m_reconstruction_error = 0;
    m_energy_repair = 0;
    if (!m_S.empty()) {
      const std::vector<int> lab = repair_labels();
      Scalar e = 0;
      Vector x;
      const Info info = solver.energy_of(m_lp, lab, e, &x);
      if (info != Info::Success)
        throw NumericalError(
            "loft::TopologySiteAnalysis",
            std::string("the QP of the repair's labels failed: ") + to_string(info), info);
      m_energy_repair = double(e);
      const auto G = extend(x, m_lp);
      for (int p = 0; p < np; ++p)
        m_reconstruction_error =
            std::max(m_reconstruction_error,
                     double((G[std::size_t(p)] - repair.change(p)).cwiseAbs().maxCoeff()));
    }
    m_computed = true;
    // sites
    m_sites.clear();
    for (int p = 0; p < np; ++p) {
      const auto sb = m_topo_before[std::size_t(p)].signature();
      const auto sa = m_topo_after[std::size_t(p)].signature();
      for (int l = 0; l < m_n; ++l) {
        if (sb[std::size_t(l)] == sa[std::size_t(l)]) continue;
        for (TopologySide side : {TopologySide::Region, TopologySide::Complement})
          for (auto& e : events(p, l, side, m_before[std::size_t(p)], m_after[std::size_t(p)]))
            m_sites.push_back(std::move(e));
      }
    }
    SiteCache cache;
    for (auto& s : m_sites) analyse(s, cache);
    m_info = Info::Success;  // docs/concepts.md, section 1: a cap hit -> NoConvergence
    for (const auto& s : m_sites)
      if (s.counterfactual.capped || s.keep.capped) m_info = Info::NoConvergence;
    reset.computed = nullptr;
    return *this;
  }

  /// Analyses a finished repair (the old form: `params` is checked, then the repair's own
  /// parameters are used, as by `compute(repair, site_params)`).
  /// \throws as `compute(repair, site_params)`; loft::InvalidInput on bad `params`
  template <class Triangulator, class Backend>
  [[deprecated(
      "the repair's own parameters are used: call compute(repair, "
      "site_params)")]] TopologySiteAnalysis&
  compute(const CurveNetworkRepair<Scalar, Triangulator, Backend>& repair,
          const RepairParams<Scalar>& params, const TopologySiteParams<Scalar>& site_params = {}) {
    params.check();
    return compute(repair, site_params);
  }

  /// `Info::Success` after `compute` when no greedy run of a site's counterfactual or keep cost
  /// stopped at `TopologySiteParams::max_iterations`, `Info::NoConvergence` when one did (its
  /// `capped` flag is set; the results are then the best found), `Info::NotComputed` before
  /// `compute` or after it threw.
  Info info() const noexcept { return m_info; }

  /// The sites, plane by plane, label by label (Region events before Complement events).
  const std::vector<Site>& sites() const {
    check();
    return m_sites;
  }
  /// Input topology of plane `p` (of the vertex labelling, see the class comment).
  const LabelTopology& topology_before(int p) const {
    check();
    return m_topo_before.at(std::size_t(p));
  }
  /// Output topology of plane `p`.
  const LabelTopology& topology_after(int p) const {
    check();
    return m_topo_after.at(std::size_t(p));
  }
  /// Input labels of the mesh vertices of plane `p`.
  const std::vector<int>& labels_before(int p) const {
    check();
    return m_before.at(std::size_t(p));
  }
  /// Output labels of the mesh vertices of plane `p`.
  const std::vector<int>& labels_after(int p) const {
    check();
    return m_after.at(std::size_t(p));
  }
  /// Per shared vertex: inconsistent in the input (its planes' input labels differ).
  const std::vector<char>& inconsistent_input() const {
    check();
    return m_bad_input;
  }
  /// (plane, label) pairs whose topology the repair changed.
  std::vector<std::pair<int, int>> changed() const {
    check();
    std::vector<std::pair<int, int>> out;
    for (std::size_t p = 0; p < m_topo_before.size(); ++p) {
      const auto sb = m_topo_before[p].signature(), sa = m_topo_after[p].signature();
      for (int l = 0; l < m_n; ++l)
        if (sb[std::size_t(l)] != sa[std::size_t(l)]) out.push_back({int(p), l});
    }
    return out;
  }
  /// `E(L)` of the repair's final labels on its last reduced problem.
  double energy_repair() const {
    check();
    return m_energy_repair;
  }
  /// Largest difference between `CurveNetworkRepair::change(p)` and the re-extension of the
  /// repair's labels by this analysis (a self-check; ~1e-10 when everything fits together).
  double reconstruction_error() const {
    check();
    return m_reconstruction_error;
  }

  /// Re-solves the repair's last reduced problem with shared vertices pinned to labels, and
  /// evaluates the topology of every plane's *least-change labelling*: the input labels at every
  /// vertex off the intersection lines, the counterfactual labels on the reduced set, the
  /// repair's output labels on the other shared vertices (a consistent labelling whenever the
  /// repair's output is consistent; interior vertices are free in the repair problem, so their
  /// input labels are always reachable by some change `g`).
  /// \param pinned shared vertices (indices into the discretisation), each in the reduced set;
  ///        may be empty (then the repair's labels are re-evaluated without a new search)
  /// \param labels one label per pinned vertex
  /// \return the counterfactual (energies, consistency, topology of every plane)
  /// \throws loft::InvalidInput if a vertex is not in the reduced set or the sizes differ;
  ///         loft::NumericalError if the QP of the pinned labels fails
  PinCounterfactual counterfactual(const std::vector<int>& pinned,
                                   const std::vector<int>& labels) const {
    check();
    const std::string where = "loft::TopologySiteAnalysis::counterfactual";
    if (pinned.size() != labels.size())
      throw InvalidInput(where, "expected one label per pinned vertex");
    PinCounterfactual cf;
    cf.pinned = pinned;
    cf.pin_labels = labels;
    cf.energy_repair = m_energy_repair;
    auto lp = m_lp;
    std::vector<int> lab = repair_labels();
    for (std::size_t k = 0; k < pinned.size(); ++k) {
      const int g = pinned[k];
      if (g < 0 || g >= int(m_spos.size()) || m_spos[std::size_t(g)] < 0)
        throw InvalidInput(where, "shared vertex " + std::to_string(g) +
                                      " is not in the reduced set of the repair");
      const auto s = std::size_t(m_spos[std::size_t(g)]);
      const auto& c = lp.candidates[s];
      if (std::find(c.begin(), c.end(), labels[k]) == c.end()) {
        cf.feasible = false;
        continue;
      }
      lp.candidates[s] = {labels[k]};
      lab[s] = labels[k];
    }
    if (!cf.feasible) return cf;
    const int np = int(m_disc.planes.size());
    std::vector<Matrix> G;
    if (pinned.empty()) {
      cf.energy = m_energy_repair;
      G = m_G;
    } else {
      GreedyLabelSolver<Scalar, QpBackend> greedy;
      greedy.compute(lp, lab, greedy_params());
      cf.capped = greedy.info() == Info::NoConvergence;
      cf.energy = double(greedy.energy());
      cf.flips = greedy.iterations();
      lab = greedy.labels();
      G = extend(greedy.solution(), m_lp);
    }
    cf.labels = least_change(lab);
    cf.topology.resize(std::size_t(np));
    for (int p = 0; p < np; ++p) {
      cf.topology[std::size_t(p)] = topology(p, cf.labels[std::size_t(p)]);
      const auto sb = m_topo_before[std::size_t(p)].signature();
      const auto sr = m_topo_least[std::size_t(p)].signature();
      const auto sc = cf.topology[std::size_t(p)].signature();
      const auto se =
          topology(p, argmax_labels(Matrix(m_F[std::size_t(p)] + G[std::size_t(p)]))).signature();
      for (int l = 0; l < m_n; ++l) {
        if (sc[std::size_t(l)] != sb[std::size_t(l)]) {
          cf.changed.push_back({p, l});
          if (sr[std::size_t(l)] == sb[std::size_t(l)]) cf.new_changes.push_back({p, l});
        }
        if (se[std::size_t(l)] != sb[std::size_t(l)]) cf.extended_changed.push_back({p, l});
      }
    }
    for (const auto& hs : m_disc.holders) {
      int first = -1;
      bool bad = false;
      for (const auto& h : hs) {
        const int l = cf.labels[std::size_t(h.first)][std::size_t(h.second)];
        if (first < 0)
          first = l;
        else if (l != first)
          bad = true;
      }
      cf.inconsistent += bad;
    }
    return cf;
  }

  /// The labels that keep a site with a smooth change: the vertices of the site's plane off
  /// the intersection lines, within the radius of the site, whose label the repair changed,
  /// each with its input label (for `keep_cost` and `CurveNetworkRepair::compute`'s `fixed`).
  std::vector<FixedLabel> keep_labels(const Site& site) const {
    check();
    std::vector<FixedLabel> out;
    const int p = site.plane;
    if (p < 0 || p >= int(m_disc.planes.size()))
      throw InvalidInput("loft::TopologySiteAnalysis::keep_labels", "plane out of range");
    const auto& B = m_before[std::size_t(p)];
    const auto& A = m_after[std::size_t(p)];
    const auto& shared = m_disc.planes[std::size_t(p)].shared;
    for (std::size_t v = 0; v < B.size(); ++v)
      if (shared[v] < 0 && B[v] != A[v] &&
          site_distance(site, m_pos[std::size_t(p)].row(Eigen::Index(v)).transpose()) <= m_radius)
        out.push_back({p, int(v), B[v]});
    return out;
  }

  /// The energy of keeping a site with a smooth change. The vertices of the site's plane off the
  /// intersection lines, within the radius of the site, whose label the repair changed, join the
  /// repair's reduced set with their input label as the only candidate, the pins (any shared
  /// vertices) get theirs; every plane is reduced again with its kept vertices (eqs. 3.7–3.8) and
  /// `GreedyLabelSolver` solves the problem from the repair's labels. As in the repair, shared
  /// vertices that the extension makes inconsistent are added (labelled by the largest sum of the
  /// modified functions) and the problem is solved again, up to `max_reruns` times. The result
  /// `argmax(f + g)` is checked on every plane.
  /// \param site a site of `sites()` (or one built the same way)
  /// \param pinned shared vertices pinned to labels (the site's `counterfactual.pinned` when the
  ///        repair's line labels make the event)
  /// \param labels one label per pinned vertex
  /// \param max_reruns re-runs with newly inconsistent shared vertices, >= 0
  /// \return the cost; `computed` is false when there is nothing to constrain or a pin label is
  ///         not allowed at its vertex
  /// \throws loft::InvalidInput on bad pins; loft::NumericalError if a reduction or the QP of
  ///         the start labels fails
  KeepCost keep_cost(const Site& site, const std::vector<int>& pinned = {},
                     const std::vector<int>& labels = {}, int max_reruns = 5) const {
    check();
    const std::string where = "loft::TopologySiteAnalysis::keep_cost";
    const int p = site.plane;
    if (p < 0 || p >= int(m_disc.planes.size())) throw InvalidInput(where, "plane out of range");
    if (pinned.size() != labels.size())
      throw InvalidInput(where, "expected one label per pinned vertex");
    if (max_reruns < 0) throw InvalidInput(where, "max_reruns must be >= 0");
    std::vector<int> L;
    KeepCost kc = kept_repair(p, keep_labels(site), pinned, labels, max_reruns, L);
    if (kc.computed) kc.keeps = !near_event(site, L);
    return kc;
  }

 private:
  void check() const {
    if (!m_computed) throw LogicError("loft::TopologySiteAnalysis", "compute() has not run");
  }

  // keep_cost without its site: the repair with `site_fixed` (plane p's kept vertices) and the
  // pins added; `Lp` gets argmax(f + g) of plane p (`keeps` is left to the caller)
  KeepCost kept_repair(int p, const std::vector<FixedLabel>& site_fixed,
                       const std::vector<int>& pinned, const std::vector<int>& labels,
                       int max_reruns, std::vector<int>& Lp) const {
    const std::string where = "loft::TopologySiteAnalysis::keep_cost";
    KeepCost kc;
    kc.energy_repair = m_energy_repair;
    const int np = int(m_disc.planes.size());
    const int nI = int(m_disc.holders.size());
    if (site_fixed.empty()) return kc;
    // the repair's own fixed labels, then the site's
    std::vector<FixedLabel> extra = m_fixed;
    extra.insert(extra.end(), site_fixed.begin(), site_fixed.end());
    const auto allowed = allowed_labels(m_disc, m_F);
    // the shared vertices of the problem, their labels, and the pins
    std::vector<int> S = m_S, lab(m_S.size());
    std::vector<int> in_s(std::size_t(nI), -1), pin(std::size_t(nI), -1);
    for (std::size_t s = 0; s < S.size(); ++s) {
      lab[s] = m_final[std::size_t(S[s])];
      in_s[std::size_t(S[s])] = int(s);
    }
    for (std::size_t k = 0; k < pinned.size(); ++k) {
      const int g = pinned[k];
      if (g < 0 || g >= nI)
        throw InvalidInput(where, "shared vertex " + std::to_string(g) + " out of range");
      const auto& c = allowed[std::size_t(g)];
      if (std::find(c.begin(), c.end(), labels[k]) == c.end()) return kc;
      pin[std::size_t(g)] = labels[k];
      if (in_s[std::size_t(g)] < 0) {
        in_s[std::size_t(g)] = int(S.size());
        S.push_back(g);
        lab.push_back(labels[k]);
      }
      lab[std::size_t(in_s[std::size_t(g)])] = labels[k];
    }
    const auto d = reduced_planes();
    const GreedyParams gp = greedy_params();
    detail::ReducedRun<Scalar> rr;
    std::vector<std::vector<int>> L(static_cast<std::size_t>(np));
    std::vector<Matrix> Fm(static_cast<std::size_t>(np));
    for (int run = 0;; ++run) {
      rr.set_vertices(d, S, extra, reduction_threads());
      const LabelProblem<Scalar> lp = rr.problem(d, S, extra, allowed, &pin);
      std::vector<int> init = lab;
      for (const auto& f : extra) init.push_back(f.label);
      GreedyLabelSolver<Scalar, QpBackend> greedy;
      greedy.compute(lp, init, gp);
      kc.capped = kc.capped || greedy.info() == Info::NoConvergence;
      kc.energy = double(greedy.energy());
      kc.flips += greedy.iterations();
      ++kc.runs;
      for (std::size_t s = 0; s < S.size(); ++s) lab[s] = greedy.labels()[s];
      for (int q = 0; q < np; ++q) {
        Matrix G;
        rr.extend(d, greedy.solution(), lp, q, G);
        Fm[std::size_t(q)] = m_F[std::size_t(q)] + G;
        L[std::size_t(q)] = argmax_labels(Fm[std::size_t(q)]);
      }
      // newly inconsistent shared vertices join the problem
      const std::vector<char> bad = disagreeing(L);
      kc.inconsistent = int(std::count(bad.begin(), bad.end(), char(1)));
      if (run >= max_reruns) break;
      auto member = [&](int g) { return in_s[std::size_t(g)] >= 0; };
      const auto add = detail::rerun_additions(m_disc, allowed, Fm, bad, member);
      for (const auto& a : add) {
        in_s[std::size_t(a.first)] = int(S.size());
        S.push_back(a.first);
        lab.push_back(a.second);
      }
      if (add.empty()) break;
    }
    kc.computed = true;
    kc.constrained = int(site_fixed.size());
    for (int q = 0; q < np; ++q) {
      kc.functions.push_back(Fm[std::size_t(q)].template cast<double>());
      const auto sb = m_topo_before[std::size_t(q)].signature();
      const auto sc = topology(q, L[std::size_t(q)]).signature();
      for (int l = 0; l < m_n; ++l)
        if (sc[std::size_t(l)] != sb[std::size_t(l)]) kc.changed.push_back({q, l});
    }
    Lp = L[std::size_t(p)];
    return kc;
  }

  // the counterfactuals and kept repairs of one compute() by their inputs: the sites of one
  // plane and label often pin the same vertices and keep the same labels
  struct SiteCache {
    std::map<std::vector<int>, PinCounterfactual> counterfactuals;
    std::map<std::vector<int>, std::pair<KeepCost, std::vector<int>>> kept;
  };

  PinCounterfactual cached_counterfactual(const std::vector<int>& pins,
                                          const std::vector<int>& labels, SiteCache& cache) const {
    std::vector<int> key = pins;
    key.insert(key.end(), labels.begin(), labels.end());
    auto it = cache.counterfactuals.find(key);
    if (it == cache.counterfactuals.end())
      it = cache.counterfactuals.emplace(std::move(key), counterfactual(pins, labels)).first;
    return it->second;
  }

  KeepCost cached_keep_cost(const Site& s, const std::vector<int>& pins,
                            const std::vector<int>& labels, SiteCache& cache) const {
    const std::vector<FixedLabel> fixed = keep_labels(s);
    std::vector<int> key{s.plane, int(fixed.size())};
    for (const auto& f : fixed) key.insert(key.end(), {f.plane, f.vertex, f.label});
    key.insert(key.end(), pins.begin(), pins.end());
    key.insert(key.end(), labels.begin(), labels.end());
    auto it = cache.kept.find(key);
    if (it == cache.kept.end()) {
      std::vector<int> L;
      KeepCost kc = kept_repair(s.plane, fixed, pins, labels, 5, L);
      it = cache.kept.emplace(std::move(key), std::make_pair(std::move(kc), std::move(L))).first;
    }
    KeepCost kc = it->second.first;
    if (kc.computed) kc.keeps = !near_event(s, it->second.second);
    return kc;
  }

  // argmax over the finite columns, lowest label on ties
  static std::vector<int> argmax_labels(const Matrix& F) {
    std::vector<int> out(static_cast<std::size_t>(F.rows()), 0);
    for (Eigen::Index v = 0; v < F.rows(); ++v) {
      int best = -1;
      for (Eigen::Index i = 0; i < F.cols(); ++i)
        if (std::isfinite(double(F(v, i))) && (best < 0 || F(v, i) > F(v, best))) best = int(i);
      out[std::size_t(v)] = std::max(best, 0);
    }
    return out;
  }

  // the repair's labels of its last reduced problem: the reduced set, then the fixed labels
  std::vector<int> repair_labels() const {
    std::vector<int> lab(m_S.size());
    for (std::size_t s = 0; s < m_S.size(); ++s) lab[s] = m_final[std::size_t(m_S[s])];
    for (const auto& f : m_fixed) lab.push_back(f.label);
    return lab;
  }

  // per plane: input labels off the lines, `lab` on the reduced set, output labels elsewhere
  std::vector<std::vector<int>> least_change(const std::vector<int>& lab) const {
    std::vector<std::vector<int>> out(m_before.size());
    for (std::size_t p = 0; p < m_before.size(); ++p) {
      out[p] = m_before[p];
      const auto& shared = m_disc.planes[p].shared;
      for (std::size_t v = 0; v < out[p].size(); ++v) {
        const int g = shared[v];
        if (g < 0) continue;
        const int s = m_spos[std::size_t(g)];
        out[p][v] = s >= 0 ? lab[std::size_t(s)] : m_after[p][v];
      }
    }
    return out;
  }

  LabelTopology topology(int p, const std::vector<int>& lab) const {
    Eigen::VectorXi L(Eigen::Index(lab.size()));
    for (std::size_t v = 0; v < lab.size(); ++v) L(Eigen::Index(v)) = lab[v];
    return label_topology(m_cx[std::size_t(p)], L, m_n);
  }

  void build_adjacency(int p) {
    const auto& cx = m_cx[std::size_t(p)];
    const int nv = cx.num_vertices();
    auto& st = m_adj_start[std::size_t(p)];
    auto& adj = m_adj[std::size_t(p)];
    st.assign(std::size_t(nv + 1), 0);
    for (int e = 0; e < cx.num_edges(); ++e) {
      ++st[std::size_t(cx.edge(e)[0] + 1)];
      ++st[std::size_t(cx.edge(e)[1] + 1)];
    }
    for (int v = 0; v < nv; ++v) st[std::size_t(v + 1)] += st[std::size_t(v)];
    adj.assign(std::size_t(st.back()), 0);
    std::vector<int> fill(st.begin(), st.end() - 1);
    for (int e = 0; e < cx.num_edges(); ++e) {
      const int a = cx.edge(e)[0], c = cx.edge(e)[1];
      adj[std::size_t(fill[std::size_t(a)]++)] = c;
      adj[std::size_t(fill[std::size_t(c)]++)] = a;
    }
  }

  template <class Fn>
  void for_neighbours(int p, int v, Fn&& fn) const {
    const auto& st = m_adj_start[std::size_t(p)];
    const auto& adj = m_adj[std::size_t(p)];
    for (int k = st[std::size_t(v)]; k < st[std::size_t(v + 1)]; ++k) fn(adj[std::size_t(k)]);
  }

  // components of the vertices with in[v] (-1 elsewhere)
  std::vector<int> components(int p, const std::vector<char>& in, int& count) const {
    std::vector<int> comp(in.size(), -1);
    count = 0;
    std::vector<int> stack;
    for (std::size_t v0 = 0; v0 < in.size(); ++v0) {
      if (!in[v0] || comp[v0] >= 0) continue;
      comp[v0] = count;
      stack.assign(1, int(v0));
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for_neighbours(p, v, [&](int u) {
          if (in[std::size_t(u)] && comp[std::size_t(u)] < 0) {
            comp[std::size_t(u)] = count;
            stack.push_back(u);
          }
        });
      }
      ++count;
    }
    return comp;
  }

  // One event per component joined (or split off): the vertices of `from` missing in `into` on
  // the shortest path, inside the component `target` of `compT`, between the reached parts.
  // compT/inT: the side of the component that holds both parts (output for a merge); compP/inP:
  // the side whose components are the parts (input for a merge).
  std::vector<std::vector<int>> bridges(int p, int target, const std::vector<int>& compT,
                                        const std::vector<int>& compP, const std::vector<char>& inP,
                                        const std::vector<int>& parts) const {
    std::vector<std::vector<int>> out;
    std::set<int> reached{parts.front()};
    const std::size_t nv = compT.size();
    for (std::size_t round = 1; round < parts.size(); ++round) {
      std::vector<int> parent(nv, -2);
      std::deque<int> q;
      for (std::size_t v = 0; v < nv; ++v)
        if (compT[v] == target && inP[v] && reached.count(compP[v])) {
          parent[v] = -1;
          q.push_back(int(v));
        }
      int hit = -1;
      while (!q.empty() && hit < 0) {
        const int v = q.front();
        q.pop_front();
        for_neighbours(p, v, [&](int u) {
          if (hit >= 0 || compT[std::size_t(u)] != target || parent[std::size_t(u)] != -2) return;
          parent[std::size_t(u)] = v;
          if (inP[std::size_t(u)] && !reached.count(compP[std::size_t(u)]))
            hit = u;
          else
            q.push_back(u);
        });
      }
      if (hit < 0) break;  // cannot happen for a connected target
      std::vector<int> path;
      for (int v = hit; v >= 0; v = parent[std::size_t(v)])
        if (!inP[std::size_t(v)]) path.push_back(v);
      std::reverse(path.begin(), path.end());
      reached.insert(compP[std::size_t(hit)]);
      out.push_back(std::move(path));
    }
    return out;
  }

  // the events of (p, l, side) from the labelling B to the labelling A of plane p
  std::vector<Site> events(int p, int l, TopologySide side, const std::vector<int>& B,
                           const std::vector<int>& A) const {
    std::vector<Site> found;
    const std::size_t nv = B.size();
    std::vector<char> inB(nv), inA(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      inB[v] = (B[v] == l) == (side == TopologySide::Region);
      inA[v] = (A[v] == l) == (side == TopologySide::Region);
    }
    int nb = 0, na = 0;
    const auto cb = components(p, inB, nb), ca = components(p, inA, na);
    std::vector<std::set<int>> b_to_a(static_cast<std::size_t>(nb)),
        a_to_b(static_cast<std::size_t>(na));
    for (std::size_t v = 0; v < nv; ++v)
      if (inB[v] && inA[v]) {
        b_to_a[std::size_t(cb[v])].insert(ca[v]);
        a_to_b[std::size_t(ca[v])].insert(cb[v]);
      }
    auto add = [&](TopologyEvent ev, std::vector<int> verts) {
      Site s;
      s.plane = p;
      s.label = l;
      s.side = side;
      s.event = ev;
      s.vertices = std::move(verts);
      s.position.setZero();
      for (int v : s.vertices) s.position += m_pos[std::size_t(p)].row(v).transpose();
      if (!s.vertices.empty()) s.position /= Scalar(s.vertices.size());
      found.push_back(std::move(s));
    };
    for (int k = 0; k < na; ++k) {
      const auto& parts = a_to_b[std::size_t(k)];
      if (parts.empty()) {
        std::vector<int> vs;
        for (std::size_t v = 0; v < nv; ++v)
          if (ca[v] == k) vs.push_back(int(v));
        add(TopologyEvent::Birth, std::move(vs));
      } else if (parts.size() > 1) {
        for (auto& br : bridges(p, k, ca, cb, inB, {parts.begin(), parts.end()}))
          add(TopologyEvent::Merge, std::move(br));
      }
    }
    for (int k = 0; k < nb; ++k) {
      const auto& parts = b_to_a[std::size_t(k)];
      if (parts.empty()) {
        std::vector<int> vs;
        for (std::size_t v = 0; v < nv; ++v)
          if (cb[v] == k) vs.push_back(int(v));
        add(TopologyEvent::Death, std::move(vs));
      } else if (parts.size() > 1) {
        for (auto& br : bridges(p, k, cb, ca, inA, {parts.begin(), parts.end()}))
          add(TopologyEvent::Split, std::move(br));
      }
    }
    return found;
  }

  // distance from a point of space to the nearest site vertex
  Scalar site_distance(const Site& s, const Eigen::Matrix<Scalar, 3, 1>& x) const {
    Scalar d = std::numeric_limits<Scalar>::infinity();
    for (int v : s.vertices)
      d = std::min(d, (m_pos[std::size_t(s.plane)].row(v).transpose() - x).norm());
    return d;
  }

  static std::string runs(const std::vector<int>& lab) {
    std::string out;
    for (std::size_t k = 0; k < lab.size(); ++k)
      if (k == 0 || lab[k] != lab[k - 1]) out += (out.empty() ? "" : "|") + std::to_string(lab[k]);
    return out;
  }

  // the mesh vertex of plane p holding shared vertex g (-1)
  int holder(int g, int p) const {
    for (const auto& h : m_disc.holders[std::size_t(g)])
      if (h.first == p) return h.second;
    return -1;
  }

  void line_evidence(Site& s) const {
    const int p = s.plane;
    const bool region = s.side == TopologySide::Region;
    auto in = [&](int lab) { return (lab == s.label) == region; };
    for (std::size_t li = 0; li < m_disc.lines.size(); ++li) {
      const auto& line = m_disc.lines[li];
      if (line.plane_a != p && line.plane_b != p) continue;
      const int q = line.plane_a == p ? line.plane_b : line.plane_a;
      const std::size_t np = line.points.size();
      std::vector<int> tin(np), oin(np), out(np);
      std::vector<Scalar> d(np);
      Scalar dmin = std::numeric_limits<Scalar>::infinity();
      for (std::size_t k = 0; k < np; ++k) {
        const int g = line.points[k];
        const int vp = holder(g, p), vq = holder(g, q);
        if (vp < 0 || vq < 0) throw LogicError("loft::TopologySiteAnalysis", "bad line holders");
        tin[k] = m_before[std::size_t(p)][std::size_t(vp)];
        oin[k] = m_before[std::size_t(q)][std::size_t(vq)];
        out[k] = m_after[std::size_t(p)][std::size_t(vp)];
        d[k] = site_distance(s, m_disc.points.row(g).transpose());
        dmin = std::min(dmin, d[k]);
      }
      if (!(dmin <= m_radius)) continue;
      SiteLineEvidence e;
      e.line = int(li);
      e.other_plane = q;
      e.distance = double(dmin);
      std::vector<int> wt, wo, wa;
      std::vector<char> win(np, 0);
      for (std::size_t k = 0; k < np; ++k)
        if (d[k] <= m_radius) {
          win[k] = 1;
          e.points.push_back(line.points[k]);
          wt.push_back(tin[k]);
          wo.push_back(oin[k]);
          wa.push_back(out[k]);
          e.disagreements += tin[k] != oin[k];
        }
      e.this_input = wt;
      e.other_input = wo;
      e.output = wa;
      e.this_runs = runs(wt);
      e.other_runs = runs(wo);
      e.output_runs = runs(wa);
      // the forcing pattern on the whole line, for runs meeting the window
      const bool merge_like = s.event == TopologyEvent::Merge || s.event == TopologyEvent::Split;
      const bool swap = s.event == TopologyEvent::Split || s.event == TopologyEvent::Birth;
      const auto& a = swap ? oin : tin;  // the plane with the run
      const auto& b = swap ? tin : oin;  // the plane that lacks it
      for (std::size_t i = 0; i < np && !e.pattern;) {
        // a run where `a` is "out" (merge/split) or "in" (birth/death)
        const bool want = !merge_like;
        if (in(a[i]) != want) {
          ++i;
          continue;
        }
        std::size_t j = i;
        while (j + 1 < np && in(a[j + 1]) == want) ++j;
        bool meets = false, other_lacks = true;
        for (std::size_t k = i; k <= j; ++k) {
          meets = meets || win[k];
          other_lacks = other_lacks && in(b[k]) != want;
        }
        const bool bounded = !merge_like || (i > 0 && j + 1 < np);
        e.pattern = meets && other_lacks && bounded;
        i = j + 1;
      }
      s.evidence.push_back(std::move(e));
    }
    std::sort(s.evidence.begin(), s.evidence.end(),
              [](const SiteLineEvidence& x, const SiteLineEvidence& y) {
                return x.distance < y.distance;
              });
  }

  void analyse(Site& s, SiteCache& cache) const {
    const int p = s.plane;
    // nearest input inconsistency on this plane
    for (std::size_t g = 0; g < m_disc.holders.size(); ++g) {
      if (!m_bad_input[g] || holder(int(g), p) < 0) continue;
      const double d = double(site_distance(s, m_disc.points.row(Eigen::Index(g)).transpose()));
      if (d < s.inconsistent_distance) {
        s.inconsistent_distance = d;
        s.nearest_inconsistent = int(g);
      }
    }
    line_evidence(s);
    const auto& B = m_before[std::size_t(p)];
    // do the repair's own line labels make the event (least-change labelling, no pins)?
    const bool by_lines = near_event(s, m_least[std::size_t(p)]);
    // pins: the reduced-set vertices of this plane within the radius whose label changed
    const auto& shared = m_disc.planes[std::size_t(p)].shared;
    std::vector<int> pins, pin_labels;
    for (std::size_t v = 0; by_lines && v < B.size(); ++v) {
      const int g = shared[v];
      if (g < 0 || m_spos[std::size_t(g)] < 0 || m_final[std::size_t(g)] == B[v]) continue;
      if (site_distance(s, m_pos[std::size_t(p)].row(Eigen::Index(v)).transpose()) > m_radius)
        continue;
      if (std::find(pins.begin(), pins.end(), g) != pins.end()) continue;
      pins.push_back(g);
      pin_labels.push_back(B[v]);
    }
    s.counterfactual = cached_counterfactual(pins, pin_labels, cache);
    const auto& cf = s.counterfactual;
    const bool keep = cf.feasible && !near_event(s, cf.labels[std::size_t(p)]);
    if (m_sp.price_keep) s.keep = cached_keep_cost(s, pins, pin_labels, cache);
    // keeping the site with a smooth g (keep_cost): consistent, nothing capped, and no plane's
    // topology changed, so consistency does not force the change whatever the counterfactual says
    auto witness = [&] {
      const KeepCost& k = s.keep;
      return k.computed && !k.capped && k.keeps && k.inconsistent == 0 && k.changed.empty();
    };
    std::string others;
    for (const auto& c : cf.new_changes)
      others += (others.empty() ? "" : ", ") + std::string("plane ") + std::to_string(c.first) +
                " label " + std::to_string(c.second);
    const std::string pinned = std::to_string(pins.size()) + " line vertices pinned";
    char buf[256];
    std::snprintf(buf, sizeof buf, "energy %.6g vs %.6g", cf.energy, cf.energy_repair);
    if (!by_lines) {
      s.verdict = SiteVerdict::NotForced;
      s.reason =
          "the repair's own line labels with the input labels off the lines do not make it: it "
          "comes from the smooth extension of g off the lines";
    } else if (pins.empty()) {
      s.verdict = SiteVerdict::Inconclusive;
      s.reason =
          "the repair's line labels make it, but no reduced-set vertex within the radius "
          "changed label: nothing to pin";
    } else if (!cf.feasible) {
      s.verdict = SiteVerdict::Forced;
      s.reason = "an input label of this plane is absent on a crossing plane (" + pinned + ")";
    } else if (!keep) {
      s.verdict = SiteVerdict::Inconclusive;
      s.reason = "with " + pinned + " the least-change labelling still has the event here";
    } else if (!cf.new_changes.empty()) {
      s.verdict = SiteVerdict::Forced;
      s.reason = "keeping it (" + pinned + ") changes " + others + " instead; " + buf;
    } else if (cf.inconsistent > 0) {
      s.verdict = SiteVerdict::Inconclusive;
      s.reason = "the least-change labelling (" + pinned + ") leaves " +
                 std::to_string(cf.inconsistent) + " shared vertices inconsistent";
    } else {
      s.verdict = SiteVerdict::NotForced;
      s.reason = "a consistent labelling keeps every topology (" + pinned + "); " + buf;
    }
    if (s.verdict != SiteVerdict::NotForced && by_lines && !pins.empty() && cf.feasible &&
        (m_sp.price_keep || m_sp.keep_witness)) {
      if (!m_sp.price_keep) s.keep = cached_keep_cost(s, pins, pin_labels, cache);
      if (witness()) {
        std::snprintf(buf, sizeof buf, "energy %.6g vs %.6g", s.keep.energy, s.keep.energy_repair);
        s.verdict = SiteVerdict::NotForced;
        s.reason = "keeping it with a smooth g (" + std::to_string(s.keep.constrained) +
                   " vertices off the lines fixed, " + pinned +
                   ") is consistent and changes no topology; " + buf +
                   " (the least-change counterfactual: " + s.reason + ")";
      }
    }
    std::snprintf(buf, sizeof buf, "plane %d label %d: %s of the %s at (%.4g, %.4g, %.4g)", p,
                  s.label, to_string(s.event),
                  s.side == TopologySide::Region ? "label's components" : "complement (holes)",
                  double(s.position(0)), double(s.position(1)), double(s.position(2)));
    s.summary = buf;
    if (s.nearest_inconsistent >= 0) {
      std::snprintf(buf, sizeof buf, "; nearest input inconsistency %.3g away",
                    s.inconsistent_distance);
      s.summary += buf;
    }
    if (s.evidence.empty()) {
      s.summary += "; no intersection line within the radius";
    } else {
      const SiteLineEvidence* e = &s.evidence.front();
      for (const auto& x : s.evidence)
        if (x.pattern) {
          e = &x;
          break;
        }
      const auto& ln = m_disc.lines[std::size_t(e->line)];
      std::snprintf(buf, sizeof buf, "; line (%d,%d) at %.3g: plane %d ", ln.plane_a, ln.plane_b,
                    e->distance, p);
      s.summary += buf + e->this_runs + ", plane " + std::to_string(e->other_plane) + " " +
                   e->other_runs + (e->pattern ? " (forcing pattern)" : "");
    }
    s.summary += std::string(": ") + to_string(s.verdict) + " (" + s.reason + ")";
    if (s.keep.computed) {
      std::string ch;
      for (const auto& c : s.keep.changed)
        ch += (ch.empty() ? "" : ", ") + std::to_string(c.first) + ":" + std::to_string(c.second);
      std::snprintf(buf, sizeof buf,
                    "; keeping it with a smooth g (%d vertices off the lines fixed): energy %.6g "
                    "vs %.6g, ",
                    s.keep.constrained, s.keep.energy, s.keep.energy_repair);
      s.summary += buf + std::string(s.keep.keeps ? "kept" : "not kept") +
                   (ch.empty() ? ", no topology change" : ", changes plane:label " + ch);
    }
  }

  // changes of all vertices of every plane from the solution x of the repair's reduced problem
  std::vector<Matrix> extend(const Vector& x, const LabelProblem<Scalar>& lp) const {
    std::vector<Matrix> G(m_disc.planes.size());
    for (std::size_t p = 0; p < G.size(); ++p) m_run.extend(reduced_planes(), x, lp, int(p), G[p]);
    return G;
  }

  // the data the reduced problems are built from (the repair's, recomputed or copied)
  detail::ReducedPlanes<Scalar> reduced_planes() const {
    return {m_disc, m_F, m_W, m_L, m_R, m_lambda, m_lp.epsilon};
  }
  // the greedy parameters of a counterfactual or keep cost
  GreedyParams greedy_params() const {
    return detail::reduced_greedy_params(m_sp.max_iterations, m_sp.threads, m_region_moves,
                                         m_qp_method);
  }
  int reduction_threads() const {
    return m_sp.threads <= 0 ? default_thread_count() : m_sp.threads;
  }
  // per shared vertex: do the labels `L` of the planes holding it differ?
  std::vector<char> disagreeing(const std::vector<std::vector<int>>& L) const {
    std::vector<char> bad(m_disc.holders.size(), 0);
    for (std::size_t g = 0; g < bad.size(); ++g) {
      const auto& hs = m_disc.holders[g];
      for (const auto& h : hs)
        bad[g] = bad[g] || L[std::size_t(h.first)][std::size_t(h.second)] !=
                               L[std::size_t(hs[0].first)][std::size_t(hs[0].second)];
    }
    return bad;
  }

  // is there an event of the site's label between the input labels and L near the site?
  bool near_event(const Site& s, const std::vector<int>& L) const {
    const int p = s.plane;
    for (TopologySide side : {TopologySide::Region, TopologySide::Complement})
      for (const auto& e : events(p, s.label, side, m_before[std::size_t(p)], L))
        for (int v : e.vertices)
          if (site_distance(s, m_pos[std::size_t(p)].row(v).transpose()) <= m_radius) return true;
    return false;
  }

  bool m_computed = false;  // set part-way through compute, whose last steps use the accessors
  Info m_info = Info::NotComputed;
  TopologySiteParams<Scalar> m_sp;
  Scalar m_radius = 0;
  int m_n = 0;
  Discretization<Scalar> m_disc;
  LabelProblem<Scalar> m_lp;
  std::vector<int> m_S, m_spos, m_final;
  std::vector<FixedLabel> m_fixed;  // the repair's fixed labels
  std::vector<Matrix> m_F, m_G;
  std::vector<std::vector<int>> m_R;
  std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, 3>> m_pos;
  std::vector<SimplicialComplex> m_cx;
  std::vector<std::vector<int>> m_adj_start, m_adj;
  std::vector<std::vector<int>> m_before, m_after, m_least;
  std::vector<LabelTopology> m_topo_before, m_topo_after, m_topo_least;
  std::vector<char> m_bad_input;
  detail::ReducedRun<Scalar> m_run;  // the repair's last reduced problem, reduced again
  std::vector<Eigen::SparseMatrix<Scalar>> m_W, m_L;
  Scalar m_lambda = 0;
  bool m_region_moves = false;
  LabelQpMethod m_qp_method = LabelQpMethod::Auto;  // the repair's RepairParams::qp_method
  double m_energy_repair = 0, m_reconstruction_error = 0;
  std::vector<Site> m_sites;
};

/// The outcome of `keep_unforced_topology`.
struct KeepTopologyResult {
  int rounds = 0;                 ///< repairs re-run with more fixed labels
  int kept_sites = 0;             ///< not-forced sites whose vertices were fixed, all rounds
  std::vector<FixedLabel> fixed;  ///< the fixed labels of the final repair
  /// (plane, label) pairs whose topology the final repair still changes.
  std::vector<std::pair<int, int>> changed;
  /// Not-forced sites of the final repair that were not fixed (the rounds ran out, or the site
  /// has no changed vertex off the lines), as (plane, label).
  std::vector<std::pair<int, int>> unforced;
};

/// Keeps the topology changes of a repair that consistency does not force. Each round analyses
/// the repair (`TopologySiteAnalysis`), fixes the labels of every not-forced site
/// (`keep_labels`: its changed vertices off the lines back to their input labels) and repairs
/// again with all fixed labels so far (`CurveNetworkRepair::compute(net, params, fixed)`), until
/// no not-forced site is left or `max_rounds` re-repairs ran. Forced and inconclusive changes
/// stay. The repair's result, stats and functions are those of the final repair. The re-repairs
/// reuse the first repair's preprocessing (`RepairStats::preprocessing_reused`). `loft-repair`
/// runs this after the repair by default (`--allow-topology-changes` skips it).
/// \param repair a repair after `compute(net, params)` (re-computed in place)
/// \param net the network it repaired
/// \param params the parameters it ran with
/// \param site_params parameters of the analysis
/// \param max_rounds re-repairs at most, >= 0
/// \throws as `TopologySiteAnalysis::compute` and `CurveNetworkRepair::compute`
template <class Scalar, class Triangulator, class Backend>
KeepTopologyResult keep_unforced_topology(CurveNetworkRepair<Scalar, Triangulator, Backend>& repair,
                                          const CurveNetwork<Scalar>& net,
                                          const RepairParams<Scalar>& params,
                                          const TopologySiteParams<Scalar>& site_params = {},
                                          int max_rounds = 3) {
  if (max_rounds < 0) throw InvalidInput("loft::keep_unforced_topology", "max_rounds must be >= 0");
  KeepTopologyResult r;
  r.fixed = repair.fixed_labels();
  TopologySiteParams<Scalar> sp = site_params;
  sp.price_keep = false;  // only the verdicts and keep_labels are used here
  for (;;) {
    TopologySiteAnalysis<Scalar, Backend> a;
    a.compute(repair, sp);
    r.changed = a.changed();
    r.unforced.clear();
    std::set<std::pair<int, int>> have;
    for (const auto& f : r.fixed) have.insert({f.plane, f.vertex});
    std::vector<FixedLabel> add;
    int sites = 0;
    for (const auto& s : a.sites()) {
      if (s.verdict != SiteVerdict::NotForced) continue;
      r.unforced.push_back({s.plane, s.label});
      bool any = false;
      for (const auto& f : a.keep_labels(s))
        if (have.insert({f.plane, f.vertex}).second) {
          add.push_back(f);
          any = true;
        }
      sites += any;
    }
    if (add.empty() || r.rounds >= max_rounds) break;
    r.fixed.insert(r.fixed.end(), add.begin(), add.end());
    r.kept_sites += sites;
    ++r.rounds;
    repair.compute(net, params, r.fixed);
  }
  return r;
}

}  // namespace loft

#endif  // LOFT_REPAIR_TOPOLOGY_SITES_HPP
