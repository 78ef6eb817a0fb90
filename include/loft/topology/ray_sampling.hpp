/// \file
/// \brief Active and critical offsets along rays of the offset space, and the intervals of
/// constant per-label topology between critical events (dissertation eq. 2.3, 2.3.2 "Topology
/// sampling").
#ifndef LOFT_TOPOLOGY_RAY_SAMPLING_HPP
#define LOFT_TOPOLOGY_RAY_SAMPLING_HPP

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/labels.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/progress.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/topology/link.hpp"

namespace loft {

/// Parameters of the ray sampling of the offset space.
struct RaySamplingParams {
  /// Lattice half-width b: rays through the \f$(2b+1)^{n-1}\f$ lattice points of the hyperplane
  /// orthogonal to \f$(1,\dots,1)\f$ (the centre, which gives no ray, excluded). >= 1.
  int b = 1;
  /// The box of offsets \f$[\mathrm{box\_min}, \mathrm{box\_max})^n\f$ that the rays are
  /// restricted to (2.4.1 uses [0, 1)). Offsets are taken modulo the (1,…,1) direction, so a ray
  /// point c lies in the box iff \f$\max_i c_i - \min_i c_i < \mathrm{box\_max} -
  /// \mathrm{box\_min}\f$.
  double box_min = 0.0;
  double box_max = 1.0;       ///< upper end of the box, > box_min
  int threads = 0;            ///< threads over rays (0: all cores)
  ProgressCallback progress;  ///< stage "topology.rays"; may cancel
  /// Explicit ray directions (n entries each) instead of `ray_directions(n, b)`; empty: the
  /// lattice. They are used as `unique_directions` returns them (centred, a direction parallel
  /// to an earlier one dropped), and ray indices refer to that list.
  std::vector<Eigen::VectorXd> directions;
  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    if (b < 1) throw InvalidInput("loft::RaySamplingParams::b", "must be >= 1");
    if (!(box_max > box_min) || !std::isfinite(box_min) || !std::isfinite(box_max))
      throw InvalidInput("loft::RaySamplingParams::box_max", "need finite box_min < box_max");
  }
};
/// Old name of `RaySamplingParams` (docs/concepts.md §2).
using RaySamplingOptions [[deprecated("use loft::RaySamplingParams")]] = RaySamplingParams;

/// A vertex label change along a ray: an active offset (eq. 2.3) at parameter `t`.
struct RayEvent {
  double t = 0;                ///< ray parameter: the offset is `t * direction`
  int vertex = -1;             ///< the vertex that changes label
  int from = -1;               ///< its label just before `t`
  int to = -1;                 ///< its label just after `t`
  bool critical = false;       ///< the `from`- or `to`-link of the vertex is not contractible
  bool critical_from = false;  ///< the change can alter the topology of label `from`
  bool critical_to = false;    ///< the change can alter the topology of label `to`
};

/// An open interval of the ray between consecutive critical events (or the ray's ends) in which
/// every labelling has the same per-label topology.
struct RayInterval {
  double begin = 0;        ///< start parameter
  double end = 0;          ///< end parameter
  Eigen::VectorXd offset;  ///< the offset at the midpoint, shifted along (1,…,1) into the box
};

/// The result of sampling one ray.
struct Ray {
  Eigen::VectorXd direction;           ///< n-vector orthogonal to (1,…,1)
  double t_end = 0;                    ///< the ray leaves the box at `t_end`
  std::vector<RayEvent> events;        ///< all active offsets in [0, t_end), sorted by t
  std::vector<RayInterval> intervals;  ///< intervals of constant topology, in order
  /// Number of critical events.
  int num_critical() const {
    int c = 0;
    for (const auto& e : events) c += e.critical ? 1 : 0;
    return c;
  }
};

/// The directions of the sampling rays for `n` labels: \f$\sum_k m_k u_k\f$ over
/// \f$m \in \{-b..b\}^{n-1} \setminus \{0\}\f$, with \f$u_k\f$ the orthonormal Helmert basis
/// \f$u_k = (1,\dots,1,-k,0,\dots,0)/\sqrt{k(k+1)}\f$ (k ones) of the hyperplane orthogonal to
/// (1,…,1). There are \f$(2b+1)^{n-1} - 1\f$ directions.
/// \throws loft::InvalidInput if `n < 2` or `b < 1`
inline std::vector<Eigen::VectorXd> ray_directions(int n, int b = 1) {
  if (n < 2) throw InvalidInput("loft::ray_directions", "need at least 2 labels");
  if (b < 1) throw InvalidInput("loft::ray_directions", "b must be >= 1");
  double total = 1;
  for (int k = 1; k < n; ++k) total *= 2 * b + 1;
  if (total > 5e7) throw InvalidInput("loft::ray_directions", "(2b+1)^(n-1) is too large");
  std::vector<Eigen::VectorXd> out;
  std::vector<int> m(static_cast<std::size_t>(n - 1), -b);
  for (;;) {
    bool zero = true;
    for (int x : m) zero = zero && x == 0;
    if (!zero) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
      for (int k = 1; k < n; ++k) {
        const double s = m[static_cast<std::size_t>(k - 1)] / std::sqrt(double(k) * (k + 1));
        for (int j = 0; j < k; ++j) d(j) += s;
        d(k) -= k * s;
      }
      out.push_back(d);
    }
    int k = 0;
    while (k < n - 1 && m[static_cast<std::size_t>(k)] == b) m[static_cast<std::size_t>(k++)] = -b;
    if (k == n - 1) break;
    ++m[static_cast<std::size_t>(k)];
  }
  return out;
}

/// The label-symmetric lattice of the hyperplane orthogonal to (1,…,1): the points of the root
/// lattice \f$A_{n-1} = \{m \in \mathbb{Z}^n : \sum_i m_i = 0\}\f$ with \f$|m_i| \le b\f$,
/// without the origin, each direction once (only primitive \f$m\f$, gcd 1). Permuting the labels
/// permutes the directions among themselves, so an enumeration with them does not depend on
/// the numbering of the labels. n = 2: 2 directions; b = 1: the vectors with k entries +1 and k
/// entries −1 (n = 3: 6, n = 4: 18, n = 6: 140, n = 8: 1106).
/// \throws loft::InvalidInput if `n < 2`, `b < 1` or there would be more than 5·10^7 candidates
inline std::vector<Eigen::VectorXd> symmetric_ray_directions(int n, int b = 1) {
  if (n < 2) throw InvalidInput("loft::symmetric_ray_directions", "need at least 2 labels");
  if (b < 1) throw InvalidInput("loft::symmetric_ray_directions", "b must be >= 1");
  double total = 1;
  for (int k = 0; k < n; ++k) total *= 2 * b + 1;
  if (total > 5e7) throw InvalidInput("loft::symmetric_ray_directions", "(2b+1)^n is too large");
  std::vector<Eigen::VectorXd> out;
  std::vector<int> m(static_cast<std::size_t>(n), -b);
  auto gcd = [](int a, int c) {
    a = a < 0 ? -a : a;
    c = c < 0 ? -c : c;
    while (c) {
      const int r = a % c;
      a = c;
      c = r;
    }
    return a;
  };
  for (;;) {
    int sum = 0, g = 0;
    for (int x : m) sum += x, g = gcd(g, x);
    if (sum == 0 && g == 1) {
      Eigen::VectorXd d(n);
      for (int k = 0; k < n; ++k) d(k) = m[static_cast<std::size_t>(k)];
      out.push_back(d);
    }
    int k = 0;
    while (k < n && m[static_cast<std::size_t>(k)] == b) m[static_cast<std::size_t>(k++)] = -b;
    if (k == n) break;
    ++m[static_cast<std::size_t>(k)];
  }
  return out;
}

/// The lattice of the published program (Multitopo's `-d`): the primitive integer vectors of
/// \f$\{0..d\}^n\f$ with minimum 0 (not all zero), scaled to maximum 1. No two are parallel
/// after centring. Label-symmetric too. d = 2: n = 3 gives 12 directions, n = 6 gives 602.
/// \throws loft::InvalidInput if `n < 2`, `d < 1` or there would be more than 5·10^7 candidates
inline std::vector<Eigen::VectorXd> orthant_ray_directions(int n, int d = 2) {
  if (n < 2) throw InvalidInput("loft::orthant_ray_directions", "need at least 2 labels");
  if (d < 1) throw InvalidInput("loft::orthant_ray_directions", "d must be >= 1");
  double total = 1;
  for (int k = 0; k < n; ++k) total *= d + 1;
  if (total > 5e7) throw InvalidInput("loft::orthant_ray_directions", "(d+1)^n is too large");
  std::vector<Eigen::VectorXd> out;
  std::vector<int> m(static_cast<std::size_t>(n), 0);
  for (;;) {
    int lo = d, hi = 0, g = 0;
    for (int x : m) {
      lo = x < lo ? x : lo;
      hi = x > hi ? x : hi;
      int a = g, c = x;
      while (c) {
        const int r = a % c;
        a = c;
        c = r;
      }
      g = a;
    }
    if (lo == 0 && hi > 0 && g == 1) {
      Eigen::VectorXd v(n);
      for (int k = 0; k < n; ++k) v(k) = double(m[static_cast<std::size_t>(k)]) / hi;
      out.push_back(v);
    }
    int k = 0;
    while (k < n && m[static_cast<std::size_t>(k)] == d) m[static_cast<std::size_t>(k++)] = 0;
    if (k == n) break;
    ++m[static_cast<std::size_t>(k)];
  }
  return out;
}

/// Directions made ready for sweeping: each centred (its mean subtracted: only the part
/// orthogonal to (1,…,1) matters), and a direction that is a positive multiple of an earlier
/// one (within 1e-12 relative) dropped, so that parallel directions are shot once.
/// \throws loft::InvalidInput if a direction has not `n` entries, is not finite or is parallel
///         to (1,…,1)
inline std::vector<Eigen::VectorXd> unique_directions(const std::vector<Eigen::VectorXd>& dirs,
                                                      int n) {
  std::vector<Eigen::VectorXd> out, unit;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const std::string where = "loft::unique_directions: direction " + std::to_string(k);
    if (dirs[k].size() != n)
      throw InvalidInput(
          where, "has " + std::to_string(dirs[k].size()) + " entries, need " + std::to_string(n));
    Eigen::VectorXd d = dirs[k];
    double mean = 0;
    for (Eigen::Index i = 0; i < d.size(); ++i) mean += d(i) / double(n);
    double lo = 0, hi = 0, norm2 = 0;
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      d(i) -= mean;
      if (!std::isfinite(d(i))) throw InvalidInput(where, "is not finite");
      lo = i == 0 ? d(i) : std::min(lo, d(i));
      hi = i == 0 ? d(i) : std::max(hi, d(i));
      norm2 += d(i) * d(i);
    }
    if (!(hi - lo > 0)) throw InvalidInput(where, "is zero or parallel to (1,...,1)");
    const Eigen::VectorXd u = d / std::sqrt(norm2);
    bool dup = false;
    for (const auto& w : unit) {
      double diff = 0;
      for (Eigen::Index i = 0; i < u.size(); ++i) diff = std::max(diff, std::abs(u(i) - w(i)));
      dup = dup || diff <= 1e-12;
    }
    if (dup) continue;
    unit.push_back(u);
    out.push_back(d);
  }
  return out;
}

namespace detail {
/// The directions of `opts` for n labels: `unique_directions(opts.directions)` or the lattice.
inline std::vector<Eigen::VectorXd> sweep_directions(int n, const RaySamplingParams& opts) {
  return opts.directions.empty() ? ray_directions(n, opts.b)
                                 : unique_directions(opts.directions, n);
}

// Plain loops instead of Eigen reductions on dynamic vectors: GCC 12 with AVX-512 reports false
// maybe-uninitialized warnings inside Eigen's vectorised reductions.
inline double vmin(const Eigen::VectorXd& d) {
  double m = d(0);
  for (Eigen::Index i = 1; i < d.size(); ++i) m = std::min(m, d(i));
  return m;
}
inline double vmax(const Eigen::VectorXd& d) {
  double m = d(0);
  for (Eigen::Index i = 1; i < d.size(); ++i) m = std::max(m, d(i));
  return m;
}

/// Label just after parameter t = 0 along direction d: argmax of F(v,k), ties by larger slope,
/// then lowest index.
template <class DerivedF>
int start_label(const Eigen::MatrixBase<DerivedF>& F, const Eigen::VectorXd& d, int v) {
  int best = 0;
  for (int k = 1; k < F.cols(); ++k) {
    const double a = static_cast<double>(F(v, k)), b = static_cast<double>(F(v, best));
    if (a > b || (a == b && d(k) > d(best))) best = k;
  }
  return best;
}

/// Appends the label changes of vertex v along the ray (the breakpoints of the upper envelope of
/// the lines F(v,k) + t d_k) for t in (0, t_end).
template <class DerivedF>
void vertex_events(const Eigen::MatrixBase<DerivedF>& F, const Eigen::VectorXd& d, double t_end,
                   int v, std::vector<RayEvent>& out) {
  const int n = static_cast<int>(F.cols());
  int a = start_label(F, d, v);
  double t0 = 0;
  for (;;) {
    int next = -1;
    double tn = t_end;
    const double fa = static_cast<double>(F(v, a));
    for (int k = 0; k < n; ++k) {
      if (d(k) <= d(a)) continue;
      double t = (fa - static_cast<double>(F(v, k))) / (d(k) - d(a));
      if (t < t0) t = t0;  // rounding: it is already at most level
      if (t < tn || (t == tn && next >= 0 && d(k) > d(next))) {
        tn = t;
        next = k;
      }
    }
    if (next < 0 || !(tn < t_end)) return;
    RayEvent e;
    e.t = tn;
    e.vertex = v;
    e.from = a;
    e.to = next;
    out.push_back(e);
    a = next;
    t0 = tn;
  }
}

/// Shifts t*d along (1,…,1) so that it lies centred in the box.
inline Eigen::VectorXd offset_in_box(const Eigen::VectorXd& d, double t, double box_min,
                                     double box_max) {
  Eigen::VectorXd c(d.size());
  for (Eigen::Index i = 0; i < d.size(); ++i) c(i) = t * d(i);
  const double lo = vmin(c), hi = vmax(c);
  const double shift = box_min - lo + 0.5 * ((box_max - box_min) - (hi - lo));
  for (Eigen::Index i = 0; i < d.size(); ++i) c(i) += shift;
  return c;
}

template <class DerivedF>
Ray sample_ray_impl(const SimplicialComplex& cx, const Eigen::MatrixBase<DerivedF>& F,
                    const Eigen::VectorXd& d, const RaySamplingParams& opts, LinkScratch& sc,
                    std::vector<int>& L, const LinkTable* links = nullptr) {
  Ray r;
  r.direction = d;
  const double spread = vmax(d) - vmin(d);
  r.t_end = (opts.box_max - opts.box_min) / spread;
  const int nv = cx.num_vertices();
  L.resize(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) {
    L[static_cast<std::size_t>(v)] = start_label(F, d, v);
    vertex_events(F, d, r.t_end, v, r.events);
  }
  std::sort(r.events.begin(), r.events.end(), [](const RayEvent& a, const RayEvent& b) {
    return a.t < b.t || (a.t == b.t && a.vertex < b.vertex);
  });
  std::vector<double> cuts;
  for (auto& e : r.events) {
    if (links) {
      e.critical_from = links->is_event(e.vertex, L.data(), e.from);
      e.critical_to = links->is_event(e.vertex, L.data(), e.to);
    } else {
      e.critical_from = is_event(cx, e.vertex, L.data(), e.from, sc);
      e.critical_to = is_event(cx, e.vertex, L.data(), e.to, sc);
    }
    e.critical = e.critical_from || e.critical_to;
    L[static_cast<std::size_t>(e.vertex)] = e.to;
    if (e.critical && (cuts.empty() || cuts.back() != e.t)) cuts.push_back(e.t);
  }
  double begin = 0;
  cuts.push_back(r.t_end);
  for (double c : cuts) {
    if (c > begin) {
      RayInterval iv;
      iv.begin = begin;
      iv.end = c;
      iv.offset = offset_in_box(d, 0.5 * (begin + c), opts.box_min, opts.box_max);
      r.intervals.push_back(iv);
    }
    begin = c;
  }
  return r;
}

template <class DerivedF>
void check_ray_input(const SimplicialComplex& cx, const Eigen::MatrixBase<DerivedF>& F,
                     const char* where) {
  if (F.rows() != cx.num_vertices())
    throw InvalidInput(where, "F has " + std::to_string(F.rows()) + " rows, the complex " +
                                  std::to_string(cx.num_vertices()) + " vertices");
  if (F.cols() < 2) throw InvalidInput(where, "need at least 2 labels (columns of F)");
  detail::check_labels_input(F, Eigen::VectorXd::Zero(F.cols()), where);
}
}  // namespace detail

/// Samples one ray \f$t \mapsto t\,d\f$, \f$t \in [0, t_{end})\f$, of the offset space of `F`:
/// every active offset (eq. 2.3: a vertex switches between two labels that tie for the maximum),
/// its criticality by the link test (`loft::is_topological_event` for the old and the new label),
/// and the intervals between critical events. Per ray O(V n² + H log H + H L) for H events and
/// links of at most L cells (the dissertation's O(H log H + L n H)).
///
/// \param cx the complex (K = 2 or 3)
/// \param F `#V × n` vector function (n ≥ 2, fixed or dynamic)
/// \param direction n-vector; only its component orthogonal to (1,…,1) matters, and it must be
///   non-zero
/// \throws loft::InvalidInput on bad sizes, non-finite values, a zero direction or bad options
template <class DerivedF>
Ray sample_ray(const SimplicialComplex& cx, const Eigen::MatrixBase<DerivedF>& F,
               const Eigen::VectorXd& direction, const RaySamplingParams& opts = {}) {
  const char* where = "loft::sample_ray";
  opts.check();
  detail::check_ray_input(cx, F, where);
  if (direction.size() != F.cols())
    throw InvalidInput(where, "direction has " + std::to_string(direction.size()) +
                                  " entries, F has " + std::to_string(F.cols()) + " columns");
  Eigen::VectorXd d = direction;
  double mean = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i) mean += d(i) / static_cast<double>(d.size());
  bool finite = std::isfinite(mean);
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    d(i) -= mean;
    finite = finite && std::isfinite(d(i));
  }
  if (!finite || !(detail::vmax(d) - detail::vmin(d) > 0))
    throw InvalidInput(where, "direction is zero (or parallel to (1,...,1)) or not finite");
  detail::LinkScratch sc;
  std::vector<int> L;
  return detail::sample_ray_impl(cx, F, d, opts, sc, L);
}

/// Samples all rays of `ray_directions(n, opts.b)` (or of `opts.directions`, see
/// `RaySamplingParams::directions`), in that order, in parallel.
/// \throws loft::InvalidInput as `sample_ray`; loft::Cancelled if the progress callback asks
template <class DerivedF>
std::vector<Ray> sample_rays(const SimplicialComplex& cx, const Eigen::MatrixBase<DerivedF>& F,
                             const RaySamplingParams& opts = {}) {
  opts.check();
  detail::check_ray_input(cx, F, "loft::sample_rays");
  const auto dirs = detail::sweep_directions(static_cast<int>(F.cols()), opts);
  std::vector<Ray> rays(dirs.size());
  const int threads = opts.threads > 0 ? opts.threads : default_thread_count();
  const detail::LinkTable links(cx);
  const std::ptrdiff_t batch = std::max(1, 4 * threads);
  for (std::ptrdiff_t b0 = 0; b0 < static_cast<std::ptrdiff_t>(dirs.size()); b0 += batch) {
    report_progress(opts.progress, "topology.rays", double(b0) / double(dirs.size()));
    const std::ptrdiff_t b1 = std::min<std::ptrdiff_t>(b0 + batch, dirs.size());
    parallel_for(
        b0, b1,
        [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
          detail::LinkScratch sc;
          std::vector<int> L;
          for (std::ptrdiff_t r = lo; r < hi; ++r)
            rays[static_cast<std::size_t>(r)] = detail::sample_ray_impl(
                cx, F, dirs[static_cast<std::size_t>(r)], opts, sc, L, &links);
        },
        threads, 1);
  }
  report_progress(opts.progress, "topology.rays", 1.0);
  return rays;
}

}  // namespace loft

#endif  // LOFT_TOPOLOGY_RAY_SAMPLING_HPP
