/// \file
/// \brief `loft::enumerate_cell` / `loft::enumerate_cells`: the per-cell topology candidates of
/// the reconstruction from cross-sections (dissertation 2.4.1 with the identity and the first
/// pruning of 2.4.2), filling `CellCandidates` from a solved `CellField`.
#ifndef LOFT_SECTIONS_CANDIDATES_HPP
#define LOFT_SECTIONS_CANDIDATES_HPP

#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/labels.hpp"
#include "loft/sections/cell_candidates.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/topology/loop_topologies.hpp"
#include "loft/topology/ray_sampling.hpp"

namespace loft {

/// Which lattice of ray directions the enumeration shoots (both are label-symmetric).
enum class RayLattice {
  /// 2.3.2 / 2.4.1, made independent of the label numbering: the root lattice points with
  /// entries in {−b..b} summing to 0 (`symmetric_ray_directions(K, b)`), b = `density` (default 1).
  dissertation,
  /// The published program's `-d`: primitive vectors of {0..d}^K with minimum 0
  /// (`orthant_ray_directions(K, d)`), d = `density` (default 2).
  published
};

/// Parameters of the enumeration of cell candidates.
struct CandidateParams {
  RayLattice rays = RayLattice::dissertation;  ///< the ray lattice
  int density = 0;                             ///< b (dissertation) or d (published); 0: 1 resp. 2
  int threads = 0;                             ///< worker threads (0: all cores)
  double min_value = 1e-12;                    ///< clamp of f in the log of eq. 2.4
  /// The density to use for `rays` (the default when `density` is 0).
  int effective_density() const {
    return density > 0 ? density : rays == RayLattice::dissertation ? 1 : 2;
  }
  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (density < 0 || density > 64)
      throw InvalidInput("loft::CandidateParams::density", "must be in [0, 64]");
    if (!(min_value > 0)) throw InvalidInput("loft::CandidateParams::min_value", "must be > 0");
  }
};

/// What the enumeration of one cell did.
struct CellEnumerationStats {
  int cell = -1;          ///< the cell
  int rays = 0;           ///< rays shot (0 for a one-label cell)
  long long samples = 0;  ///< sampled labellings (the intervals, plus the zero offset)
  long long dropped = 0;  ///< samples dropped by the first pruning
  bool fallback = false;  ///< all dropped: the zero-offset sample was kept
  double seconds = 0;     ///< wall time
};

/// The ray directions of `params` for K labels.
inline std::vector<Eigen::VectorXd> candidate_directions(int K, const CandidateParams& params) {
  return params.rays == RayLattice::dissertation
             ? symmetric_ray_directions(K, params.effective_density())
             : orthant_ray_directions(K, params.effective_density());
}

namespace detail {
// the edge of the complex between local vertices a and b, or -1
inline int complex_edge(const SimplicialComplex& cx, int a, int b) {
  const auto st = cx.star(a);
  for (const int* p = st.first; p != st.second; ++p) {
    int la = -1, lb = -1;
    for (int k = 0; k < 4; ++k) {
      if (cx.vertex(*p, k) == a) la = k;
      if (cx.vertex(*p, k) == b) lb = k;
    }
    if (lb >= 0) return cx.simplex_edge(*p, SimplicialComplex::local_edge_index3(la, lb));
  }
  return -1;
}
}  // namespace detail

/// The candidates of one cell (2.4.1): the sampled interface sets of its field along the rays
/// of `params` in the offset box [0, 1) — interval midpoints, without the first interval of
/// each ray, plus the zero offset once — scored by eq. 2.4, identified per label by the
/// grouping of the cell's loops into patches with their χ, admissible only (no patch of genus
/// > 0, no component touching no loop; if none is, the zero-offset sample with `fallback`),
/// one per identity (best score), ranked. A one-label cell has no candidates.
///
/// \param field a solved cell field with its loops
/// \param net the frontier network the loops refer to
/// \param params the parameters (`params.threads` are used over the rays)
/// \param stats optional counters
/// \throws loft::InvalidInput on bad parameters; loft::LogicError if the field is not solved or
///         a loop's edge is not in the cell
inline CellCandidates enumerate_cell(const CellField& field, const FrontierNetwork& net,
                                     const CandidateParams& params,
                                     CellEnumerationStats* stats = nullptr) {
  params.check();
  const auto t0 = std::chrono::steady_clock::now();
  CellCandidates out;
  out.cell = field.cell;
  out.labels = field.labels;
  out.loops = field.loops;
  CellEnumerationStats st;
  st.cell = field.cell;
  const int K = field.num_labels();
  if (K >= 2) {
    if (field.F.rows() != field.V.rows() || field.F.cols() != K)
      throw LogicError("loft::enumerate_cell",
                       "the field of cell " + std::to_string(field.cell) + " is not solved");
    const SimplicialComplex& cx = field.complex;
    if (cx.num_vertices() != int(field.V.rows()))
      throw LogicError("loft::enumerate_cell", "the complex of cell " + std::to_string(field.cell) +
                                                   " does not match its mesh");
    std::unordered_map<int, int> local;
    local.reserve(field.vertices.size());
    for (std::size_t v = 0; v < field.vertices.size(); ++v) local[field.vertices[v]] = int(v);
    std::vector<BoundaryLoop> loops;
    for (std::size_t l = 0; l < field.loops.size(); ++l) {
      const auto& seg = net.segments.at(std::size_t(field.loops[l].segments.at(0)));
      const auto& me = seg.mesh_edges.at(0);
      const auto a = local.find(me[0]), b = local.find(me[1]);
      const int e = a == local.end() || b == local.end()
                        ? -1
                        : detail::complex_edge(cx, a->second, b->second);
      if (e < 0)
        throw LogicError("loft::enumerate_cell", "loop " + std::to_string(l) + " of cell " +
                                                     std::to_string(field.cell) +
                                                     " crosses no edge of the cell");
      loops.push_back({field.loops[l].label, e});
    }
    LoopEnumerationParams lo;
    lo.enumeration.rays.directions = candidate_directions(K, params);
    lo.enumeration.rays.threads = params.threads;
    lo.enumeration.min_value = params.min_value;
    st.rays = int(lo.enumeration.rays.directions.size());
    LoopEnumerationStats ls;
    const auto cands = enumerate_loop_topologies(cx, field.F, field.weights, loops, lo, &ls);
    st.samples = ls.samples;
    st.dropped = ls.dropped;
    for (std::size_t r = 0; r < cands.size(); ++r) {
      CellCandidate c;
      c.score = cands[r].score;
      c.offset = cands[r].offset;
      c.rank = int(r);
      c.fallback = !cands[r].admissible;
      st.fallback = st.fallback || c.fallback;
      c.patches.resize(std::size_t(K));
      for (int i = 0; i < K && std::size_t(i) < cands[r].patches.size(); ++i)
        for (const auto& p : cands[r].patches[std::size_t(i)])
          c.patches[std::size_t(i)].push_back({p.loops, p.euler});
      out.candidates.push_back(std::move(c));
    }
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return out;
}

/// The candidates of every cell (`enumerate_cell`), cells in parallel: largest estimated cost
/// (free vertices × rays) first, each cell on one thread; a cell that costs more than half of
/// all is enumerated alone first with all threads over its rays. The result does not depend on
/// the thread count.
/// \param stats optional: per cell counters
inline std::vector<CellCandidates> enumerate_cells(
    const std::vector<CellField>& fields, const FrontierNetwork& net, const CandidateParams& params,
    std::vector<CellEnumerationStats>* stats = nullptr) {
  params.check();
  const std::size_t nc = fields.size();
  std::vector<CellCandidates> out(nc);
  std::vector<CellEnumerationStats> st(nc);
  std::vector<double> cost(nc, 0);
  double total = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    const int K = fields[c].num_labels();
    if (K >= 2)
      cost[c] = double(fields[c].num_free() + 1) * double(candidate_directions(K, params).size());
    total += cost[c];
  }
  std::vector<int> order(nc);
  for (std::size_t i = 0; i < nc; ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return cost[std::size_t(a)] > cost[std::size_t(b)]; });
  const int threads = params.threads > 0 ? params.threads : default_thread_count();
  std::size_t first = 0;
  if (nc > 0 && threads > 1 && cost[std::size_t(order[0])] > total / 2) {
    const int c = order[0];
    out[std::size_t(c)] = enumerate_cell(fields[std::size_t(c)], net, params, &st[std::size_t(c)]);
    first = 1;
  }
  CandidateParams one = params;
  one.threads = 1;
  std::atomic<std::size_t> next(first);
  parallel_for(
      0, std::min<std::ptrdiff_t>(threads, std::ptrdiff_t(nc - first)),
      [&](std::ptrdiff_t, std::ptrdiff_t) {
        for (std::size_t k = next++; k < nc; k = next++) {
          const int c = order[k];
          out[std::size_t(c)] =
              enumerate_cell(fields[std::size_t(c)], net, one, &st[std::size_t(c)]);
        }
      },
      threads, 1);
  if (stats) *stats = std::move(st);
  return out;
}

/// Applies scribbles (2.5): every cell that contains one of `scribbles` gets its field rebuilt
/// with them as Dirichlet constraints (`make_cell_field`: snapped to the nearest free vertex; a
/// label not yet in the cell adds a column), re-solved and re-enumerated; the other cells are
/// left as they are. The loops of a cell do not change (its boundary does not). A scribble
/// outside the box is an error.
/// \param fields all cells' fields (updated in place)
/// \param cells all cells' candidates (updated in place)
/// \return the cells that were recomputed, ascending
/// \throws loft::InvalidInput on a scribble outside the box or as `make_cell_field`
template <class Scalar>
std::vector<int> apply_scribbles(const PlaneArrangement<Scalar>& arr, const SectionMesh<Scalar>& m,
                                 const FrontierNetwork& net, const std::vector<Scribble>& scribbles,
                                 const CandidateParams& params, std::vector<CellField>& fields,
                                 std::vector<CellCandidates>& cells) {
  std::vector<int> touched;
  for (std::size_t k = 0; k < scribbles.size(); ++k) {
    const int c = arr.cell_of(scribbles[k].point.template cast<Scalar>());
    if (c < 0)
      throw InvalidInput("loft::apply_scribbles: scribble " + std::to_string(k),
                         "lies outside the box");
    touched.push_back(c);
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (int c : touched) {
    CellField f = make_cell_field(arr, m, c, &net, scribbles);
    solve_cell_field(f);
    cells.at(std::size_t(c)) = enumerate_cell(f, net, params);
    fields.at(std::size_t(c)) = std::move(f);
  }
  return touched;
}

/// The labelling of a candidate on demand: the global label of every vertex of the cell's mesh
/// (`field.vertices` order) at the candidate's offset (ties to the lowest local label, as the
/// zero-offset sample).
inline Eigen::VectorXi candidate_labels(const CellField& field, const CellCandidate& c) {
  Eigen::VectorXi L;
  if (field.num_labels() < 2) {
    L = Eigen::VectorXi::Constant(field.V.rows(), field.labels.empty() ? 0 : field.labels[0]);
    return L;
  }
  L = labels(field.F, c.offset);
  for (Eigen::Index v = 0; v < L.size(); ++v) L(v) = field.labels[std::size_t(L(v))];
  return L;
}

}  // namespace loft

#endif  // LOFT_SECTIONS_CANDIDATES_HPP
