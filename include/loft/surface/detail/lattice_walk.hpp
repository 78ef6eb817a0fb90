/// \file
/// \brief Internals of marching cubes / squares (driven by marching_grid.hpp): the lattice, the
/// cached batched sampler, the seeded walk over crossed cells, the Freudenthal (Kuhn) split of
/// cells into simplices and the refinement of edge vertices. Not public API.
#ifndef LOFT_SURFACE_DETAIL_LATTICE_WALK_HPP
#define LOFT_SURFACE_DETAIL_LATTICE_WALK_HPP

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/parallel.hpp"
#include "loft/core/progress.hpp"
#include "loft/surface/implicit_function.hpp"
#include "loft/surface/surface_params.hpp"

namespace loft {
namespace detail {

/// Lattice coordinates are packed in 20 bits per axis (offset 2^19) into one 64-bit key.
inline constexpr int kLatticeBits = 20;
inline constexpr int kLatticeOffset = 1 << 19;

template <int Dim>
using LatticePoint = std::array<int, Dim>;

template <int Dim>
std::uint64_t lattice_key(const LatticePoint<Dim>& p) {
  std::uint64_t k = 0;
  for (int d = 0; d < Dim; ++d)
    k |= static_cast<std::uint64_t>(p[static_cast<std::size_t>(d)] + kLatticeOffset)
         << (kLatticeBits * d);
  return k;
}

template <int Dim>
LatticePoint<Dim> lattice_unkey(std::uint64_t k) {
  LatticePoint<Dim> p{};
  for (int d = 0; d < Dim; ++d)
    p[static_cast<std::size_t>(d)] =
        static_cast<int>((k >> (kLatticeBits * d)) & ((1u << kLatticeBits) - 1)) - kLatticeOffset;
  return p;
}

/// Fast hash for lattice keys (splitmix64 finaliser).
struct KeyHash {
  std::size_t operator()(std::uint64_t x) const noexcept {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return static_cast<std::size_t>(x ^ (x >> 31));
  }
};

/// The grid: lattice point `p` sits at `origin + h * p`; the base box holds cells
/// `[0, cells[d])`; the walk may use cells `[-margin, cells[d] + margin)`.
template <int Dim, class Scalar>
struct LatticeGrid {
  Eigen::Matrix<Scalar, Dim, 1> origin;
  Scalar h = 1;
  LatticePoint<Dim> cells{};
  int margin = 0;

  Eigen::Matrix<Scalar, Dim, 1> position(const LatticePoint<Dim>& p) const {
    Eigen::Matrix<Scalar, Dim, 1> x;
    for (int d = 0; d < Dim; ++d)
      x(d) = origin(d) + h * static_cast<Scalar>(p[static_cast<std::size_t>(d)]);
    return x;
  }
  bool cell_allowed(const LatticePoint<Dim>& c) const {
    for (int d = 0; d < Dim; ++d) {
      const auto i = static_cast<std::size_t>(d);
      if (c[i] < -margin || c[i] >= cells[i] + margin) return false;
    }
    return true;
  }
};

/// Builds the grid from seeds or an explicit box, `resolution` cells along the longest side.
template <int Dim, class Scalar, class DerivedS>
LatticeGrid<Dim, Scalar> make_grid(const Eigen::MatrixBase<DerivedS>& seeds,
                                   const SurfaceParams<Scalar>& p, const std::string& where) {
  Eigen::Matrix<Scalar, Dim, 1> lo, hi;
  if (p.box_min.size() != 0) {
    if (p.box_min.size() != Dim)
      throw InvalidInput(where, "box_min / box_max must have " + std::to_string(Dim) + " entries");
    lo = p.box_min;
    hi = p.box_max;
  } else {
    if (seeds.rows() == 0)
      throw InvalidInput(where, "no seed points and no explicit box: nothing to surface");
    for (Eigen::Index i = 0; i < seeds.rows(); ++i)
      for (int d = 0; d < Dim; ++d) {
        const Scalar x = seeds(i, d);
        lo(d) = i == 0 ? x : std::min(lo(d), x);
        hi(d) = i == 0 ? x : std::max(hi(d), x);
      }
    Scalar longest = 0;
    for (int d = 0; d < Dim; ++d) longest = std::max(longest, hi(d) - lo(d));
    if (!(longest > 0)) longest = Scalar(1);  // a single seed: a unit box around it
    const Scalar pad = p.padding * longest;
    for (int d = 0; d < Dim; ++d) {
      const Scalar mid = (lo(d) + hi(d)) / 2;
      const Scalar half = std::max((hi(d) - lo(d)) / 2, longest * Scalar(1e-3)) + pad;
      lo(d) = mid - half;
      hi(d) = mid + half;
    }
  }
  Scalar longest = 0;
  for (int d = 0; d < Dim; ++d) longest = std::max(longest, hi(d) - lo(d));
  LatticeGrid<Dim, Scalar> g;
  g.h = longest / static_cast<Scalar>(p.resolution);
  g.origin = lo;
  for (int d = 0; d < Dim; ++d) {
    const auto i = static_cast<std::size_t>(d);
    g.cells[i] = std::max(1, static_cast<int>(std::ceil((hi(d) - lo(d)) / g.h - Scalar(1e-9))));
  }
  const double m = std::ceil(static_cast<double>(p.walk_margin) * p.resolution);
  int maxc = 0;
  for (int d = 0; d < Dim; ++d) maxc = std::max(maxc, g.cells[static_cast<std::size_t>(d)]);
  if (m + maxc >= kLatticeOffset - 2)
    throw InvalidInput(where, "resolution * (1 + 2 walk_margin) is too large for the lattice");
  g.margin = p.mode == SurfaceMode::FollowSeeds ? static_cast<int>(m) : 0;
  return g;
}

/// Evaluates `f` on batches of points, on `threads` threads; throws loft::NumericalError naming
/// `where` if a value is not finite.
template <int Dim, class Scalar, class Function>
void evaluate_batch(const Function& f, const Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>& Q,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& values, int threads,
                    const std::string& where) {
  values.resize(Q.rows());
  if (Q.rows() == 0) return;
  if constexpr (has_threaded_evaluate_v<Function, Scalar, Dim>) {
    f.evaluate(Q, values, threads);
  } else {
    parallel_for(
        0, Q.rows(),
        [&](std::ptrdiff_t b, std::ptrdiff_t e) {
          f.evaluate(Q.middleRows(b, e - b), values.segment(b, e - b));
        },
        threads, 64);
  }
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (!std::isfinite(static_cast<double>(values(i))))
      throw NumericalError(where,
                           "the implicit function returned a non-finite value at a grid point");
}

/// Function values at lattice points, computed on demand in batches and cached.
template <int Dim, class Scalar, class Function>
class LatticeSampler {
 public:
  /// `where` names the caller in errors.
  LatticeSampler(const Function& f, const LatticeGrid<Dim, Scalar>& g, int threads,
                 std::string where)
      : m_f(f), m_g(g), m_threads(threads), m_where(std::move(where)) {}

  /// Makes sure the values at `keys` are known (one batch for the missing ones).
  void ensure(std::vector<std::uint64_t>& keys) {
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    m_missing.clear();
    for (auto k : keys)
      if (m_values.find(k) == m_values.end()) m_missing.push_back(k);
    if (m_missing.empty()) return;
    m_Q.resize(static_cast<Eigen::Index>(m_missing.size()), Dim);
    for (std::size_t i = 0; i < m_missing.size(); ++i)
      m_Q.row(static_cast<Eigen::Index>(i)) =
          m_g.position(lattice_unkey<Dim>(m_missing[i])).transpose();
    evaluate_batch<Dim, Scalar>(m_f, m_Q, m_vals, m_threads, m_where);
    m_values.reserve(m_values.size() + m_missing.size());
    for (std::size_t i = 0; i < m_missing.size(); ++i)
      m_values.emplace(m_missing[i], m_vals(static_cast<Eigen::Index>(i)));
    m_count += m_missing.size();
    ++m_batches;
  }
  Scalar value(std::uint64_t k) const { return m_values.at(k); }
  Scalar value(const LatticePoint<Dim>& p) const { return value(lattice_key<Dim>(p)); }
  std::size_t evaluations() const { return m_count; }
  std::size_t batches() const { return m_batches; }
  const Function& function() const { return m_f; }
  int threads() const { return m_threads; }

 private:
  const Function& m_f;
  const LatticeGrid<Dim, Scalar>& m_g;
  int m_threads;
  std::string m_where;
  std::unordered_map<std::uint64_t, Scalar, KeyHash> m_values;
  std::vector<std::uint64_t> m_missing;
  Eigen::Matrix<Scalar, Eigen::Dynamic, Dim> m_Q;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> m_vals;
  std::size_t m_count = 0, m_batches = 0;
};

template <int Dim>
LatticePoint<Dim> corner(const LatticePoint<Dim>& c, int bits) {
  LatticePoint<Dim> p = c;
  for (int d = 0; d < Dim; ++d) p[static_cast<std::size_t>(d)] += (bits >> d) & 1;
  return p;
}

template <int Dim>
void push_corners(const LatticePoint<Dim>& c, std::vector<std::uint64_t>& keys) {
  for (int b = 0; b < (1 << Dim); ++b) keys.push_back(lattice_key<Dim>(corner<Dim>(c, b)));
}

/// Bit `b` of the result is set when corner `b` of cell `c` is inside (f < 0).
template <int Dim, class Sampler>
unsigned inside_mask(const Sampler& s, const LatticePoint<Dim>& c) {
  unsigned m = 0;
  for (int b = 0; b < (1 << Dim); ++b)
    if (s.value(corner<Dim>(c, b)) < 0) m |= 1u << b;
  return m;
}

/// The `t`-th cell of the `(2r+1)^Dim` block centred on `centre`, written to `c`; true when it
/// lies on the block's shell (every cell for r = 0), i.e. at Chebyshev distance exactly r.
template <int Dim>
bool shell_cell(const LatticePoint<Dim>& centre, int r, int t, LatticePoint<Dim>& c) {
  const int side = 2 * r + 1;
  c = centre;
  bool shell = r == 0;
  for (int d = 0; d < Dim; ++d) {
    const int o = t % side - r;
    t /= side;
    c[static_cast<std::size_t>(d)] += o;
    if (o == r || o == -r) shell = true;
  }
  return shell;
}

/// Checks the seed matrix of marching squares / cubes: `#S × Dim`, finite, and non-empty in
/// FollowSeeds mode; throws loft::InvalidInput naming `where` otherwise.
template <int Dim, class DerivedS, class Params>
void check_seeds(const Eigen::MatrixBase<DerivedS>& seeds, const Params& params,
                 const std::string& where) {
  if (seeds.rows() > 0 && seeds.cols() != Dim)
    throw InvalidInput(where, "seeds must be #S x " + std::to_string(Dim) + ", got " +
                                  std::to_string(seeds.cols()) + " columns");
  for (Eigen::Index i = 0; i < seeds.rows(); ++i)
    for (Eigen::Index d = 0; d < seeds.cols(); ++d)
      if (!std::isfinite(static_cast<double>(seeds(i, d))))
        throw InvalidInput(where, "seed " + std::to_string(i) + " is not finite");
  if (params.mode == SurfaceMode::FollowSeeds && seeds.rows() == 0)
    throw InvalidInput(where, "FollowSeeds mode needs at least one seed point");
}

/// Finds the cells the surface crosses: by walking from the seeds (FollowSeeds) or by scanning
/// the box (FullGrid). Returns the crossed cells (keys of their lowest corner); `where` names
/// the caller in errors.
template <int Dim, class Scalar, class Function, class DerivedS>
std::vector<std::uint64_t> find_crossed_cells(LatticeSampler<Dim, Scalar, Function>& S,
                                              const LatticeGrid<Dim, Scalar>& g,
                                              const Eigen::MatrixBase<DerivedS>& seeds,
                                              const SurfaceParams<Scalar>& p, SurfaceStats& stats,
                                              const std::string& where) {
  constexpr unsigned full = (1u << (1 << Dim)) - 1;
  std::vector<std::uint64_t> crossed, keys;
  if (p.mode == SurfaceMode::FullGrid) {
    // Lattice layers along the last axis, one batch per layer of cells.
    const int nz = g.cells[Dim - 1];
    for (int z = 0; z < nz; ++z) {
      report_progress(p.progress, "surface.grid", static_cast<double>(z) / nz);
      keys.clear();
      std::vector<LatticePoint<Dim>> layer;
      LatticePoint<Dim> c{};
      c[Dim - 1] = z;
      // Enumerate all cells of this layer.
      std::function<void(int)> rec = [&](int d) {
        if (d == Dim - 1) {
          layer.push_back(c);
          return;
        }
        for (int i = 0; i < g.cells[static_cast<std::size_t>(d)]; ++i) {
          c[static_cast<std::size_t>(d)] = i;
          rec(d + 1);
        }
      };
      rec(0);
      for (const auto& cell : layer) push_corners<Dim>(cell, keys);
      S.ensure(keys);
      for (const auto& cell : layer) {
        const unsigned m = inside_mask<Dim>(S, cell);
        if (m != 0 && m != full) crossed.push_back(lattice_key<Dim>(cell));
      }
    }
    report_progress(p.progress, "surface.grid", 1.0);
    return crossed;
  }

  // FollowSeeds. Seed cells, then growing neighbourhoods for seeds not yet resolved.
  std::unordered_set<std::uint64_t, KeyHash> visited;
  std::vector<LatticePoint<Dim>> seed_cells;
  for (Eigen::Index i = 0; i < seeds.rows(); ++i) {
    LatticePoint<Dim> c{};
    bool ok = true;
    for (int d = 0; d < Dim; ++d) {
      const double x = static_cast<double>((seeds(i, d) - g.origin(d)) / g.h);
      if (!std::isfinite(x)) throw InvalidInput(where, "seed is not finite");
      const double fl = std::floor(x);
      if (fl < -g.margin || fl >= g.cells[static_cast<std::size_t>(d)] + g.margin) ok = false;
      c[static_cast<std::size_t>(d)] = ok ? static_cast<int>(fl) : 0;
    }
    if (ok) seed_cells.push_back(c);
  }
  std::sort(seed_cells.begin(), seed_cells.end());
  seed_cells.erase(std::unique(seed_cells.begin(), seed_cells.end()), seed_cells.end());
  const std::size_t outside_seeds = static_cast<std::size_t>(seeds.rows()) - seed_cells.size();
  std::vector<std::uint64_t> frontier;
  std::vector<LatticePoint<Dim>> unresolved = seed_cells;
  for (int r = 0; r <= p.seed_search_radius && !unresolved.empty(); ++r) {
    keys.clear();
    std::vector<LatticePoint<Dim>> cand;
    const int side = 2 * r + 1;
    int total = 1;
    for (int d = 0; d < Dim; ++d) total *= side;
    for (const auto& sc : unresolved)
      for (int t = 0; t < total; ++t) {
        LatticePoint<Dim> c;
        if (shell_cell<Dim>(sc, r, t, c) && g.cell_allowed(c)) cand.push_back(c);
      }
    for (const auto& c : cand) push_corners<Dim>(c, keys);
    S.ensure(keys);
    std::vector<LatticePoint<Dim>> still;
    for (const auto& sc : unresolved) {
      bool found = false;
      for (int t = 0; t < total; ++t) {
        LatticePoint<Dim> c;
        if (!shell_cell<Dim>(sc, r, t, c) || !g.cell_allowed(c)) continue;
        const unsigned m = inside_mask<Dim>(S, c);
        if (m != 0 && m != full) {
          found = true;
          const auto k = lattice_key<Dim>(c);
          if (visited.insert(k).second) frontier.push_back(k);
        }
      }
      if (!found) still.push_back(sc);
    }
    unresolved.swap(still);
  }
  stats.unresolved_seeds = unresolved.size() + outside_seeds;

  // Breadth-first walk: each layer of cells is evaluated in one batch.
  std::size_t done = 0;
  while (!frontier.empty()) {
    report_progress(p.progress, "surface.walk",
                    static_cast<double>(done) / static_cast<double>(done + frontier.size()));
    keys.clear();
    for (auto k : frontier) push_corners<Dim>(lattice_unkey<Dim>(k), keys);
    S.ensure(keys);
    std::vector<std::uint64_t> next;
    for (auto k : frontier) {
      const LatticePoint<Dim> c = lattice_unkey<Dim>(k);
      const unsigned m = inside_mask<Dim>(S, c);
      if (m == 0 || m == full) continue;
      crossed.push_back(k);
      for (int d = 0; d < Dim; ++d)
        for (int side = 0; side < 2; ++side) {
          // Corners on the face x_d = side: mixed signs there mean the surface passes through.
          bool any_in = false, any_out = false;
          for (int b = 0; b < (1 << Dim); ++b)
            if (((b >> d) & 1) == side) ((m >> b) & 1u ? any_in : any_out) = true;
          if (!(any_in && any_out)) continue;
          LatticePoint<Dim> n = c;
          n[static_cast<std::size_t>(d)] += side ? 1 : -1;
          if (!g.cell_allowed(n)) {
            stats.hit_limit = true;
            continue;
          }
          const auto nk = lattice_key<Dim>(n);
          if (visited.insert(nk).second) next.push_back(nk);
        }
    }
    done += frontier.size();
    frontier.swap(next);
  }
  report_progress(p.progress, "surface.walk", 1.0);
  return crossed;
}

/// The Freudenthal (Kuhn) simplices of the unit cell: for each permutation `perm` of the axes,
/// vertices `0, e_perm0, e_perm0 + e_perm1, ..., (1,...,1)` as corner bit masks. Neighbouring
/// cells induce the same triangulation on their common face, so the result is conforming and
/// the sign pattern of every simplex is unambiguous.
template <int Dim>
std::vector<std::array<int, Dim + 1>> freudenthal_simplices() {
  std::array<int, Dim> perm{};
  for (int d = 0; d < Dim; ++d) perm[static_cast<std::size_t>(d)] = d;
  std::vector<std::array<int, Dim + 1>> out;
  do {
    std::array<int, Dim + 1> s{};
    int bits = 0;
    s[0] = 0;
    for (int d = 0; d < Dim; ++d) {
      bits |= 1 << perm[static_cast<std::size_t>(d)];
      s[static_cast<std::size_t>(d + 1)] = bits;
    }
    out.push_back(s);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return out;
}

/// Vertices on lattice edges, one per edge, with refinement along the edge.
template <int Dim, class Scalar>
class EdgeVertices {
 public:
  /// Index of the vertex on the edge between lattice points `a` and `b` (values `fa`, `fb` of
  /// opposite signs), created on first use.
  int get(const LatticePoint<Dim>& a, const LatticePoint<Dim>& b, Scalar fa, Scalar fb) {
    int sa = 0, sb = 0;
    for (int d = 0; d < Dim; ++d)
      sa += a[static_cast<std::size_t>(d)], sb += b[static_cast<std::size_t>(d)];
    const bool swap = sb < sa;
    const LatticePoint<Dim>& lo = swap ? b : a;
    const LatticePoint<Dim>& hi = swap ? a : b;
    int dir = 0;
    for (int d = 0; d < Dim; ++d)
      if (hi[static_cast<std::size_t>(d)] != lo[static_cast<std::size_t>(d)]) dir |= 1 << d;
    const std::uint64_t key = lattice_key<Dim>(lo) * 8u + static_cast<std::uint64_t>(dir);
    auto it = m_index.find(key);
    if (it != m_index.end()) return it->second;
    const int id = static_cast<int>(m_lo.size());
    m_index.emplace(key, id);
    m_lo.push_back(lo);
    m_hi.push_back(hi);
    m_flo.push_back(swap ? fb : fa);
    m_fhi.push_back(swap ? fa : fb);
    return id;
  }
  std::size_t size() const { return m_lo.size(); }
  /// Linear-interpolation parameter of vertex `i` (clamped away from the lattice points).
  Scalar linear_t(std::size_t i) const { return clamp_t(m_flo[i] / (m_flo[i] - m_fhi[i])); }

  /// Positions after `iterations` Illinois steps (each one batched evaluation); `where` names
  /// the caller in errors.
  template <class Function>
  Eigen::Matrix<Scalar, Eigen::Dynamic, Dim> positions(const LatticeGrid<Dim, Scalar>& g,
                                                       const Function& f, int iterations,
                                                       int threads, const ProgressCallback& cb,
                                                       std::size_t& evaluations,
                                                       const std::string& where) const {
    const std::size_t n = m_lo.size();
    // Bracket [ta, tb] with values (ya, yb) of opposite signs, plus the previous end (tc, yc):
    // each step is inverse quadratic interpolation through the three points when it lands
    // inside the bracket, else the secant (regula falsi) of the bracket (Brent-style).
    std::vector<Scalar> ta(n, 0), tb(n, 1), ya(m_flo), yb(m_fhi), tc(n, -1), yc(n, 0);
    std::vector<int> kept(n, 0);  // -1 / +1: the lower / upper end was kept by the last step
    Eigen::Matrix<Scalar, Eigen::Dynamic, Dim> A(static_cast<Eigen::Index>(n), Dim),
        B(static_cast<Eigen::Index>(n), Dim), X(static_cast<Eigen::Index>(n), Dim);
    for (std::size_t i = 0; i < n; ++i) {
      A.row(static_cast<Eigen::Index>(i)) = g.position(m_lo[i]).transpose();
      B.row(static_cast<Eigen::Index>(i)) = g.position(m_hi[i]).transpose();
    }
    auto step = [&](std::size_t i, bool quadratic) {
      const Scalar t0 = ta[i], t1 = tb[i], f0 = ya[i], f1 = yb[i];
      if (t0 == t1) return t0;
      // Illinois: an end kept twice in a row gets half its weight in the secant.
      const Scalar w0 = quadratic && kept[i] == -1 ? f0 / 2 : f0;
      const Scalar w1 = quadratic && kept[i] == 1 ? f1 / 2 : f1;
      Scalar t = w0 != w1 ? t0 + (t1 - t0) * w0 / (w0 - w1) : (t0 + t1) / 2;
      const Scalar t2 = tc[i], f2 = yc[i];
      if (quadratic && t2 >= 0 && f2 != f0 && f2 != f1 && f0 != f1) {
        const Scalar q = t0 * f1 * f2 / ((f0 - f1) * (f0 - f2)) +
                         t1 * f0 * f2 / ((f1 - f0) * (f1 - f2)) +
                         t2 * f0 * f1 / ((f2 - f0) * (f2 - f1));
        if (q > t0 && q < t1) t = q;
      }
      if (!(t >= t0 && t <= t1)) t = (t0 + t1) / 2;
      return t;
    };
    std::vector<Scalar> t(n);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> v;
    for (int it = 0; it < iterations && n > 0; ++it) {
      report_progress(cb, "surface.refine", static_cast<double>(it) / iterations);
      for (std::size_t i = 0; i < n; ++i) {
        t[i] = step(i, true);
        const auto r = static_cast<Eigen::Index>(i);
        X.row(r) = A.row(r) + t[i] * (B.row(r) - A.row(r));
      }
      evaluate_batch<Dim, Scalar>(f, X, v, threads, where);
      evaluations += n;
      for (std::size_t i = 0; i < n; ++i) {
        if (ta[i] == tb[i]) continue;
        const Scalar fv = v(static_cast<Eigen::Index>(i));
        if (fv == 0) {  // exact root: collapse the bracket
          ta[i] = tb[i] = t[i];
          ya[i] = yb[i] = 0;
        } else if ((fv < 0) == (ya[i] < 0)) {  // replaces the lower end
          tc[i] = ta[i];
          yc[i] = ya[i];
          ta[i] = t[i];
          ya[i] = fv;
          kept[i] = kept[i] == 1 || kept[i] == 2 ? 1 : 2;
        } else {
          tc[i] = tb[i];
          yc[i] = yb[i];
          tb[i] = t[i];
          yb[i] = fv;
          kept[i] = kept[i] == -1 || kept[i] == -2 ? -1 : -2;
        }
      }
    }
    if (iterations > 0) report_progress(cb, "surface.refine", 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      const Scalar ti = step(i, false);  // the unverified last step: secant inside the bracket
      const auto r = static_cast<Eigen::Index>(i);
      X.row(r) = A.row(r) + clamp_t(ti) * (B.row(r) - A.row(r));
    }
    return X;
  }

 private:
  static Scalar clamp_t(Scalar t) {
    const Scalar eps = Scalar(1e-4);
    if (!(t >= eps)) return eps;
    if (!(t <= 1 - eps)) return 1 - eps;
    return t;
  }
  std::unordered_map<std::uint64_t, int, KeyHash> m_index;
  std::vector<LatticePoint<Dim>> m_lo, m_hi;
  std::vector<Scalar> m_flo, m_fhi;
};

}  // namespace detail
}  // namespace loft

#endif  // LOFT_SURFACE_DETAIL_LATTICE_WALK_HPP
