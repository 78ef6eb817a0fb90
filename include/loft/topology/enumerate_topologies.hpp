/// \file
/// \brief `loft::enumerate_topologies`: topologically distinct interface sets sampled along rays
/// of the offset space, scored by eq. 2.4 and ranked (dissertation 2.4.1, "Enumeration").
#ifndef LOFT_TOPOLOGY_ENUMERATE_TOPOLOGIES_HPP
#define LOFT_TOPOLOGY_ENUMERATE_TOPOLOGIES_HPP

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "loft/core/error.hpp"
#include "loft/core/labels.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/core/progress.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/topology/detail/incremental_topology.hpp"
#include "loft/topology/detail/single_label_topology.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/ray_sampling.hpp"

namespace loft {

/// Per-vertex weights w(v) of eq. 2.4: the total volume (K = 3) or area (K = 2) of the simplices
/// incident on v, \f$|s| = \sqrt{\det(E^T E)}/K!\f$ with E the edge vectors of s.
/// \param interior_only give boundary vertices weight 0 (2.4.1 sums over interior vertices)
/// \return `#V` weights
template <class Mesh>
Eigen::VectorXd vertex_weights(const Mesh& mesh, bool interior_only = true) {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  constexpr int K = T::simplex_dimension;
  static_assert(K == 2 || K == 3, "loft::vertex_weights: simplex_dimension must be 2 or 3");
  const SimplicialComplex cx(mesh);
  const int dim = T::ambient_dimension(mesh);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(cx.num_vertices());
  for (int s = 0; s < cx.num_simplices(); ++s) {
    Eigen::Matrix<double, K, K> G;
    for (int a = 0; a < K; ++a)
      for (int b = 0; b < K; ++b) {
        double sum = 0;
        for (int d = 0; d < dim; ++d) {
          const double x0 = static_cast<double>(T::coordinate(mesh, cx.vertex(s, 0), d));
          sum += (static_cast<double>(T::coordinate(mesh, cx.vertex(s, a + 1), d)) - x0) *
                 (static_cast<double>(T::coordinate(mesh, cx.vertex(s, b + 1), d)) - x0);
        }
        G(a, b) = sum;
      }
    const double vol = std::sqrt(std::max(0.0, G.determinant())) / (K == 2 ? 2.0 : 6.0);
    for (int k = 0; k <= K; ++k) w(cx.vertex(s, k)) += vol;
  }
  if (interior_only)
    for (int v = 0; v < cx.num_vertices(); ++v)
      if (cx.is_boundary_vertex(v)) w(v) = 0;
  return w;
}

/// The score of a labelling (eq. 2.4): \f$h = \sum_v w(v) \log F(v, L(v))\f$, reading F as
/// per-label probabilities; values below `min_value` are clamped to it.
/// \param F `#V × n`, \param L `#V` labels, \param w `#V` weights
/// \throws loft::InvalidInput on mismatched sizes, labels out of range or `min_value <= 0`
template <class DerivedF>
double labelling_score(const Eigen::MatrixBase<DerivedF>& F, const Eigen::VectorXi& L,
                       const Eigen::VectorXd& w, double min_value = 1e-12) {
  const char* where = "loft::labelling_score";
  if (L.size() != F.rows() || w.size() != F.rows())
    throw InvalidInput(where, "F, labels and weights differ in length");
  if (!(min_value > 0)) throw InvalidInput(where, "min_value must be > 0");
  double h = 0;
  for (Eigen::Index v = 0; v < F.rows(); ++v) {
    if (L(v) < 0 || L(v) >= F.cols())
      throw InvalidInput(where, "label of vertex " + std::to_string(v) + " out of range");
    if (w(v) == 0) continue;
    h += w(v) * std::log(std::max(min_value, static_cast<double>(F(v, L(v)))));
  }
  return h;
}

/// What `loft::enumerate_topologies` did (its optional last argument).
struct EnumerationStats {
  long long rays = 0;            ///< rays swept
  long long events = 0;          ///< label changes swept (all rays)
  long long critical_sides = 0;  ///< (event, label) pairs whose link test was critical
  long long local_updates = 0;   ///< critical sides updated from the star alone (Euler delta)
  long long flood_updates = 0;   ///< critical sides updated by flooding the components at v
  long long reanalyses = 0;      ///< labels re-analysed from scratch (an update given up)
  long long over_budget = 0;     ///< updates given up: two growing components over the budget
  long long at_boundary = 0;     ///< updates given up: open component, v on the boundary
  long long ambiguous = 0;       ///< updates given up: open component not identified
  /// Adds the counters of `o`.
  void add(const EnumerationStats& o) {
    rays += o.rays;
    events += o.events;
    critical_sides += o.critical_sides;
    local_updates += o.local_updates;
    flood_updates += o.flood_updates;
    reanalyses += o.reanalyses;
    over_budget += o.over_budget;
    at_boundary += o.at_boundary;
    ambiguous += o.ambiguous;
  }
};

/// Parameters of `loft::enumerate_topologies`.
struct EnumerationParams {
  RaySamplingParams rays;    ///< rays (b, box, threads, progress)
  double min_value = 1e-12;  ///< clamp of F in the log of eq. 2.4, > 0
  /// Drop the first interval of each ray (the one whose closure holds the zero offset), as
  /// 2.4.1 does; the default keeps it so that the zero-offset topology is a candidate too.
  bool skip_zero_interval = false;
  /// How many of the best-ranked candidates get their `labels` filled (−1: all). The others
  /// keep an empty `labels`; `loft::labels(F, c.offset)` gives them on demand. Large fields can
  /// have 10^5 distinct topologies, whose labellings would take \#V ints each.
  int labelled = 256;
  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    rays.check();
    if (!(min_value > 0)) throw InvalidInput("loft::EnumerationParams::min_value", "must be > 0");
    if (labelled < -1) throw InvalidInput("loft::EnumerationParams::labelled", "must be >= -1");
  }
};
/// Old name of `EnumerationParams` (docs/concepts.md §2); its `stats` pointer is now the last
/// argument of `enumerate_topologies`.
using EnumerationOptions [[deprecated("use loft::EnumerationParams")]] = EnumerationParams;

/// One enumerated interface set: the best-scored sample of a distinct per-label topology.
struct TopologyCandidate {
  LabelTopology topology;  ///< per-label components and genus
  Eigen::VectorXd offset;  ///< the offset c (interval midpoint, in the box)
  /// `#V` labels at `offset` (empty for candidates ranked beyond `EnumerationParams::labelled`)
  Eigen::VectorXi labels;
  double score = 0;   ///< h(c), eq. 2.4
  int ray = -1;       ///< index of the ray (in `ray_directions` order) it came from
  int interval = -1;  ///< index of the interval on that ray
  int samples = 0;    ///< how many sampled intervals had this topology
};

namespace detail {
/// One sampled interval: its topology signature, score and position.
struct IntervalSample {
  LabelTopology topology;
  double score;
  int ray, interval;
};

/// A family of vertex lists (one per label) with O(1) insertion and removal.
struct LabelLists {
  std::vector<std::vector<int>> lists;
  std::vector<int> pos;  // -1: in no list
  LabelLists(int n, int nv)
      : lists(static_cast<std::size_t>(n)), pos(static_cast<std::size_t>(nv), -1) {}
  void insert(int l, int v) {
    auto& L = lists[static_cast<std::size_t>(l)];
    pos[static_cast<std::size_t>(v)] = static_cast<int>(L.size());
    L.push_back(v);
  }
  void erase(int l, int v) {
    auto& L = lists[static_cast<std::size_t>(l)];
    const int p = pos[static_cast<std::size_t>(v)];
    L[static_cast<std::size_t>(p)] = L.back();
    pos[static_cast<std::size_t>(L.back())] = p;
    L.pop_back();
    pos[static_cast<std::size_t>(v)] = -1;
  }
  bool contains(int v) const { return pos[static_cast<std::size_t>(v)] >= 0; }
};

/// The starting labelling shared by the rays (they all start at the zero offset) and its
/// tracked topology (K = 3), computed once.
struct SweepStart {
  std::vector<int> labels;                    ///< `#V` labels at t = 0
  IncrementalTopology::TrackedState tracked;  ///< their tracked components
};

/// The start of every ray with direction `d` (labels at t = 0, ties broken towards `d`) and,
/// for K = 3, its tracked topology.
template <class DerivedF>
SweepStart make_sweep_start(const SimplicialComplex& cx, const VertexNeighbours& nb,
                            const Eigen::MatrixBase<DerivedF>& F, const Eigen::VectorXd& d,
                            SingleLabelScratch& sc) {
  SweepStart st;
  const int nv = cx.num_vertices(), n = static_cast<int>(F.cols());
  st.labels.resize(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) st.labels[static_cast<std::size_t>(v)] = start_label(F, d, v);
  if (cx.simplex_dimension() != 3) return st;
  std::vector<std::vector<int>> border(static_cast<std::size_t>(n));
  for (int v = 0; v < nv; ++v)
    for (int k = nb.offsets[static_cast<std::size_t>(v)];
         k < nb.offsets[static_cast<std::size_t>(v) + 1]; ++k)
      if (st.labels[static_cast<std::size_t>(nb.list[static_cast<std::size_t>(k)])] !=
          st.labels[static_cast<std::size_t>(v)]) {
        border[static_cast<std::size_t>(st.labels[static_cast<std::size_t>(v)])].push_back(v);
        break;
      }
  IncrementalTopology inc(cx);
  inc.tracked.labels.assign(static_cast<std::size_t>(n), {});
  for (int i = 0; i < n; ++i)
    inc.track_rebuild(st.labels.data(), i, border[static_cast<std::size_t>(i)], sc);
  st.tracked = std::move(inc.tracked);
  return st;
}

/// Sweeps one ray, updating labels, per-label vertex lists (all members and those on the
/// label's boundary), the score and the topology of the labels touched by critical events, and
/// appends one sample per interval. For K = 3 the components are tracked by identity
/// (`IncrementalTopology::track_update`); if `start` is given and the ray starts from its
/// labelling, its tracked state is copied instead of analysing every label.
/// `sink(topology, score, interval)` receives every sampled interval.
template <class DerivedF, class Sink>
void sweep_ray_to(const SimplicialComplex& cx, const VertexNeighbours& nb,
                  const Eigen::MatrixBase<DerivedF>& F, const Eigen::VectorXd& w, const Ray& ray,
                  const EnumerationParams& opts, SingleLabelScratch& sc, IncrementalTopology& inc,
                  EnumerationStats& stats, Sink&& sink, const SweepStart* start) {
  const int nv = cx.num_vertices();
  const int n = static_cast<int>(F.cols());
  const bool k3 = cx.simplex_dimension() == 3;
  std::vector<int> L(static_cast<std::size_t>(nv)), foreign(static_cast<std::size_t>(nv), 0);
  LabelLists members(n, nv), border(n, nv);
  auto logf = [&](int v, int i) {
    return w(v) == 0 ? 0.0
                     : w(v) * std::log(std::max(opts.min_value, static_cast<double>(F(v, i))));
  };
  double score = 0;
  for (int v = 0; v < nv; ++v) {
    const int l = start_label(F, ray.direction, v);
    L[static_cast<std::size_t>(v)] = l;
    members.insert(l, v);
    score += logf(v, l);
  }
  for (int v = 0; v < nv; ++v) {
    int c = 0;
    for (int k = nb.offsets[static_cast<std::size_t>(v)];
         k < nb.offsets[static_cast<std::size_t>(v) + 1]; ++k)
      c += L[static_cast<std::size_t>(nb.list[static_cast<std::size_t>(k)])] !=
           L[static_cast<std::size_t>(v)];
    foreign[static_cast<std::size_t>(v)] = c;
    if (c > 0) border.insert(L[static_cast<std::size_t>(v)], v);
  }
  auto analyse = [&](int i) {
    return single_label_topology(cx, L.data(), i,
                                 (k3 ? border : members).lists[static_cast<std::size_t>(i)], sc);
  };
  LabelTopology topo;
  topo.labels.resize(static_cast<std::size_t>(n));
  std::vector<char> dirty(static_cast<std::size_t>(n), 0), changed(static_cast<std::size_t>(n), 0);
  if (k3) {
    if (start && start->labels == L) {
      inc.tracked = start->tracked;
    } else {
      inc.tracked.labels.assign(static_cast<std::size_t>(n), {});
      for (int i = 0; i < n; ++i)
        inc.track_rebuild(L.data(), i, border.lists[static_cast<std::size_t>(i)], sc);
    }
    for (int i = 0; i < n; ++i)
      inc.tracked.labels[static_cast<std::size_t>(i)].sorted(
          topo.labels[static_cast<std::size_t>(i)]);
  } else {
    for (int i = 0; i < n; ++i) topo.labels[static_cast<std::size_t>(i)] = analyse(i);
  }
  std::size_t ev = 0;
  for (std::size_t k = 0; k < ray.intervals.size(); ++k) {
    const auto& iv = ray.intervals[k];
    const double mid = 0.5 * (iv.begin + iv.end);
    bool any_dirty = false;
    for (; ev < ray.events.size() && ray.events[ev].t < mid; ++ev) {
      const RayEvent& e = ray.events[ev];
      const int v = e.vertex, a = e.from, b = e.to;
      ++stats.events;
      // Topology first, while v still carries a: only the components of a and b through the
      // star of v can change, and only on a critical side (the link test).
      for (int side = 0; side < 2; ++side) {
        const int i = side == 0 ? a : b;
        if (!(side == 0 ? e.critical_from : e.critical_to)) continue;
        ++stats.critical_sides;
        if (dirty[static_cast<std::size_t>(i)]) continue;
        // Flood budget (surface nodes). K = 3: 8 per border vertex of the label, about the size
        // of its whole surface, so a flood never costs much more than the rebuild it saves (with
        // half a node per border vertex, liver's six-label cells rebuilt a label ~3 times per
        // ray; docs/sections.md, part 2, "Measured").
        const std::size_t nb_i = (k3 ? border : members).lists[static_cast<std::size_t>(i)].size();
        const int budget = static_cast<int>(
            std::min<std::size_t>(std::numeric_limits<int>::max() / 2,
                                  std::max<std::size_t>(64, k3 ? 8 * nb_i : nb_i / 2)));
        const bool ok =
            k3 ? inc.track_update(L.data(), v, a, b, i, budget)
               : inc.update(L.data(), v, a, b, i, topo.labels[static_cast<std::size_t>(i)], budget);
        if (!ok) {
          dirty[static_cast<std::size_t>(i)] = 1;
          any_dirty = true;
        }
        changed[static_cast<std::size_t>(i)] = 1;
      }
      members.erase(a, v);
      members.insert(b, v);
      if (border.contains(v)) border.erase(a, v);
      L[static_cast<std::size_t>(v)] = b;
      int c = 0;
      for (int q = nb.offsets[static_cast<std::size_t>(v)];
           q < nb.offsets[static_cast<std::size_t>(v) + 1]; ++q) {
        const int u = nb.list[static_cast<std::size_t>(q)];
        const int lu = L[static_cast<std::size_t>(u)];
        c += lu != b;
        const int delta = (lu != b ? 1 : 0) - (lu != a ? 1 : 0);
        if (delta == 0) continue;
        int& fu = foreign[static_cast<std::size_t>(u)];
        const bool was = fu > 0;
        fu += delta;
        if (was && fu == 0) border.erase(lu, u);
        if (!was && fu > 0) border.insert(lu, u);
      }
      foreign[static_cast<std::size_t>(v)] = c;
      if (c > 0) border.insert(b, v);
      score += logf(v, b) - logf(v, a);
      // Non-critical sides keep the topology; name the new surface vertices at v.
      if (k3)
        for (int side = 0; side < 2; ++side) {
          const int i = side == 0 ? a : b;
          if ((side == 0 ? e.critical_from : e.critical_to) || dirty[static_cast<std::size_t>(i)])
            continue;
          if (!inc.track_assign(L.data(), v, i)) {
            dirty[static_cast<std::size_t>(i)] = 1;
            any_dirty = true;
          }
        }
    }
    if (any_dirty)
      for (int i = 0; i < n; ++i)
        if (dirty[static_cast<std::size_t>(i)]) {
          ++stats.reanalyses;
          if (k3)
            inc.track_rebuild(L.data(), i, border.lists[static_cast<std::size_t>(i)], sc);
          else
            topo.labels[static_cast<std::size_t>(i)] = analyse(i);
          dirty[static_cast<std::size_t>(i)] = 0;
          changed[static_cast<std::size_t>(i)] = 1;
        }
    if (k3)
      for (int i = 0; i < n; ++i)
        if (changed[static_cast<std::size_t>(i)]) {
          inc.tracked.labels[static_cast<std::size_t>(i)].sorted(
              topo.labels[static_cast<std::size_t>(i)]);
          changed[static_cast<std::size_t>(i)] = 0;
        }
    if (k == 0 && opts.skip_zero_interval) continue;
    sink(topo, score, static_cast<int>(k));
  }
}

/// As `sweep_ray_to`, appending the samples to `out`.
template <class DerivedF>
void sweep_ray(const SimplicialComplex& cx, const VertexNeighbours& nb,
               const Eigen::MatrixBase<DerivedF>& F, const Eigen::VectorXd& w, const Ray& ray,
               int ray_index, const EnumerationParams& opts, SingleLabelScratch& sc,
               IncrementalTopology& inc, EnumerationStats& stats, std::vector<IntervalSample>& out,
               const SweepStart* start = nullptr) {
  sweep_ray_to(
      cx, nb, F, w, ray, opts, sc, inc, stats,
      [&](const LabelTopology& t, double score, int k) {
        out.push_back({t, score, ray_index, k});
      },
      start);
}

/// The best sample of one distinct topology seen so far.
struct BestSample {
  LabelTopology topology;
  double score;
  int ray, interval, samples;
  /// Higher score wins; ties go to the earlier (ray, interval), so the result does not depend
  /// on how the rays were split between threads.
  bool beaten_by(double s, int r, int k) const {
    return s > score || (s == score && (r < ray || (r == ray && k < interval)));
  }
  /// Adds `count` samples of this topology, the best at score `s`, ray `r`, interval `k`.
  void absorb(double s, int r, int k, int count) {
    samples += count;
    if (beaten_by(s, r, k)) {
      score = s;
      ray = r;
      interval = k;
    }
  }
};

/// Hash of a flattened signature.
struct SignatureHash {
  std::size_t operator()(const std::vector<int>& sig) const noexcept {
    std::uint64_t h = 1469598103934665603ull;
    for (int x : sig) h = (h ^ static_cast<std::uint32_t>(x)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

/// The signature of `t` flattened (per label: its component count, then (genus, boundary loops,
/// holes) per component): equal iff the topologies compare equal.
inline void flat_signature(const LabelTopology& t, std::vector<int>& out) {
  out.clear();
  for (const auto& l : t.labels) {
    out.push_back(static_cast<int>(l.size()));
    for (const auto& c : l) out.insert(out.end(), {c.genus, c.boundary_loops, c.holes});
  }
}

/// Distinct topologies by flattened signature.
using BestMap = std::unordered_map<std::vector<int>, BestSample, SignatureHash>;

/// Records one sample of topology `t` (`key` is scratch).
inline void record_sample(BestMap& best, std::vector<int>& key, const LabelTopology& t,
                          double score, int ray, int interval) {
  flat_signature(t, key);
  auto it = best.find(key);
  if (it == best.end())
    best.emplace(key, BestSample{t, score, ray, interval, 1});
  else
    it->second.absorb(score, ray, interval, 1);
}

/// Samples and sweeps the rays `dirs` in parallel (batches of rays between progress reports;
/// inside a batch every thread takes the next unswept ray, so rays of unequal cost balance).
/// Each thread owns a copy of `local`; `on_sample(local, inc, topology, score, ray, interval)`
/// receives every sampled interval (`inc.tracked` is the tracked state of that labelling for
/// K = 3), and `merge(local)` is called once per thread under a lock. `rays` receives the rays
/// without their events. `given`: the start of the rays if already computed
/// (`make_sweep_start` with `dirs[0]`). \return the counters
template <class DerivedF, class Local, class OnSample, class Merge>
EnumerationStats sweep_rays(const SimplicialComplex& cx, const Eigen::MatrixBase<DerivedF>& F,
                            const Eigen::VectorXd& w, const std::vector<Eigen::VectorXd>& dirs,
                            const EnumerationParams& opts, std::vector<Ray>& rays,
                            const Local& local, OnSample on_sample, Merge merge,
                            const SweepStart* given = nullptr) {
  const int threads = opts.rays.threads > 0 ? opts.rays.threads : default_thread_count();
  const VertexNeighbours nb(cx);
  EnumerationStats total;
  std::mutex mutex;
  rays.assign(dirs.size(), Ray());
  // A vertex whose largest value leads the others by at least the box width never changes
  // label in the box (the one-hot rows of Dirichlet vertices): no link needed for it.
  std::vector<char> steady(static_cast<std::size_t>(cx.num_vertices()), 0);
  const double width = opts.rays.box_max - opts.rays.box_min;
  for (int v = 0; v < cx.num_vertices(); ++v) {
    double a = -std::numeric_limits<double>::infinity(), b = a;
    for (Eigen::Index k = 0; k < F.cols(); ++k) {
      const double x = static_cast<double>(F(v, k));
      if (x > a)
        b = a, a = x;
      else if (x > b)
        b = x;
    }
    steady[static_cast<std::size_t>(v)] = a - b >= width;
  }
  const LinkTable links(cx, &steady);
  SweepStart own;
  if (!dirs.empty() && !given) {
    SingleLabelScratch sc;
    sc.init(cx);
    own = make_sweep_start(cx, nb, F, dirs[0], sc);
  }
  const SweepStart& start = given ? *given : own;
  const std::ptrdiff_t batch = std::max(1, 16 * threads);
  for (std::ptrdiff_t b0 = 0; b0 < static_cast<std::ptrdiff_t>(dirs.size()); b0 += batch) {
    report_progress(opts.rays.progress, "topology.enumerate", double(b0) / double(dirs.size()));
    const std::ptrdiff_t b1 = std::min<std::ptrdiff_t>(b0 + batch, dirs.size());
    std::atomic<std::ptrdiff_t> next(b0);
    parallel_for(
        0, std::min<std::ptrdiff_t>(threads, b1 - b0),
        [&](std::ptrdiff_t, std::ptrdiff_t) {
          LinkScratch ls;
          SingleLabelScratch sc;
          sc.init(cx);
          IncrementalTopology inc(cx);
          EnumerationStats st;
          std::vector<int> L;
          Local mine = local;
          for (std::ptrdiff_t r = next++; r < b1; r = next++) {
            auto& ray = rays[static_cast<std::size_t>(r)];
            ray =
                sample_ray_impl(cx, F, dirs[static_cast<std::size_t>(r)], opts.rays, ls, L, &links);
            sweep_ray_to(
                cx, nb, F, w, ray, opts, sc, inc, st,
                [&](const LabelTopology& t, double score, int k) {
                  on_sample(mine, inc, t, score, static_cast<int>(r), k);
                },
                &start);
            ++st.rays;
            ray.events.clear();
            ray.events.shrink_to_fit();
          }
          st.local_updates = inc.stats.local;
          st.flood_updates = inc.stats.flooded;
          st.over_budget = inc.stats.over_budget;
          st.at_boundary = inc.stats.at_boundary;
          st.ambiguous = inc.stats.ambiguous;
          std::lock_guard<std::mutex> lock(mutex);
          total.add(st);
          merge(mine);
        },
        threads, 1);
  }
  report_progress(opts.rays.progress, "topology.enumerate", 1.0);
  return total;
}
}  // namespace detail

/// Enumerates topologically distinct interface sets of `F` (dissertation 2.4.1): samples the
/// rays of `opts.rays` (the lattice `ray_directions(n, b)` or `opts.rays.directions`), takes the
/// labelling at the midpoint of every interval, its per-label topology (as `loft::label_topology`)
/// and its score h (eq. 2.4, weights `w`), and keeps each distinct topology once with its best
/// score. Returned ranked by decreasing score.
///
/// Along a ray the labelling, the score and the per-label vertex sets are updated event by
/// event; only the labels touched by a critical event are re-analysed, in time proportional to
/// their region, so the cost per ray is O(V n² + H log H + H L + Σ critical region sizes).
///
/// \param cx the complex (K = 2 or 3)
/// \param F `#V × n` vector function, n ≥ 2 (F read as probabilities in the score)
/// \param w `#V` vertex weights (for example `loft::vertex_weights(mesh)`)
/// \param opts the parameters
/// \param stats optional: receives the counters of the run (overwritten, not accumulated)
/// \throws loft::InvalidInput on bad sizes/options; loft::Cancelled if the callback asks
template <class DerivedF>
std::vector<TopologyCandidate> enumerate_topologies(const SimplicialComplex& cx,
                                                    const Eigen::MatrixBase<DerivedF>& F,
                                                    const Eigen::VectorXd& w,
                                                    const EnumerationParams& opts = {},
                                                    EnumerationStats* stats = nullptr) {
  opts.check();
  if (w.size() != cx.num_vertices())
    throw InvalidInput("loft::enumerate_topologies", "weights have " + std::to_string(w.size()) +
                                                         " entries, the complex " +
                                                         std::to_string(cx.num_vertices()));
  detail::check_ray_input(cx, F, "loft::enumerate_topologies");
  const auto dirs = detail::sweep_directions(static_cast<int>(F.cols()), opts.rays);
  detail::BestMap best;
  std::vector<Ray> rays;
  struct Local {
    std::vector<int> key;
    detail::BestMap mine;
  };
  const EnumerationStats total = detail::sweep_rays(
      cx, F, w, dirs, opts, rays, Local{},
      [](Local& loc, detail::IncrementalTopology&, const LabelTopology& t, double score, int r,
         int k) { detail::record_sample(loc.mine, loc.key, t, score, r, k); },
      [&](Local& loc) {
        for (auto& kv : loc.mine) {
          const detail::BestSample& b = kv.second;
          auto it = best.find(kv.first);
          if (it == best.end())
            best.emplace(kv.first, std::move(kv.second));
          else
            it->second.absorb(b.score, b.ray, b.interval, b.samples);
        }
      });
  if (stats) *stats = total;
  const int threads = opts.rays.threads > 0 ? opts.rays.threads : default_thread_count();
  std::vector<TopologyCandidate> out;
  out.reserve(best.size());
  for (auto& kv : best) {
    TopologyCandidate c;
    c.topology = std::move(kv.second.topology);
    c.score = kv.second.score;
    c.ray = kv.second.ray;
    c.interval = kv.second.interval;
    c.samples = kv.second.samples;
    c.offset = rays[static_cast<std::size_t>(c.ray)]
                   .intervals[static_cast<std::size_t>(c.interval)]
                   .offset;
    out.push_back(std::move(c));
  }
  best.clear();
  // Ranked by score; equal scores by (ray, interval), so the order is deterministic.
  std::sort(out.begin(), out.end(), [](const TopologyCandidate& a, const TopologyCandidate& b) {
    if (a.score != b.score) return a.score > b.score;
    return a.ray != b.ray ? a.ray < b.ray : a.interval < b.interval;
  });
  const std::ptrdiff_t labelled =
      opts.labelled < 0
          ? static_cast<std::ptrdiff_t>(out.size())
          : std::min<std::ptrdiff_t>(opts.labelled, static_cast<std::ptrdiff_t>(out.size()));
  parallel_for(
      0, labelled,
      [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
        for (std::ptrdiff_t k = lo; k < hi; ++k) {
          auto& c = out[static_cast<std::size_t>(k)];
          c.labels.resize(cx.num_vertices());
          for (int v = 0; v < cx.num_vertices(); ++v)
            c.labels(v) = detail::label_of(F, c.offset, v);
        }
      },
      threads, 1);
  return out;
}

}  // namespace loft

#endif  // LOFT_TOPOLOGY_ENUMERATE_TOPOLOGIES_HPP
