/// \file
/// \brief `loft::NativeTriangulator`: constrained Delaunay triangulation of a planar
/// straight-line graph with Delaunay refinement, in loft's own code (Eigen only, MIT): the
/// default model of the triangulator concept of `loft/repair/planar_triangulation.hpp`.
///
/// **Method.** Duplicate points are merged, the points are inserted incrementally in Hilbert
/// order (Lawson flips; the outside of the hull is covered by "ghost" triangles through a vertex
/// at infinity), then each segment is recovered by Sloan's flips: a segment that passes exactly
/// through a vertex is split there (so collinear overlapping segments share their edges), and a
/// segment that crosses an already constrained edge is split, with that edge, at their
/// intersection point. Delaunay refinement follows Ruppert's algorithm: encroached subsegments
/// (hull edges count as segments) are split first, at their midpoint or, next to an input
/// vertex, on concentric shells (power-of-two distances); then every triangle that is too large
/// (longest edge above the edge of the equilateral triangle of area `max_area`, as the CGAL
/// adapter's size criterion) or too skinny (`sin² θ_min < shape_bound`) gets its circumcentre,
/// unless that point encroaches a subsegment, which is split instead. All decisions use the
/// exact predicates of `loft/repair/robust_predicates.hpp`.
///
/// **Safeguards (documented exceptions to the bounds).** The angle bound is not enforced on a
/// triangle whose smallest angle lies between two constrained edges (a small input angle, which
/// no refinement can remove), on a triangle whose shortest edge is below `1e-9` of the domain
/// diagonal, nor on a triangle whose circumcentre lies behind a segment that it does not
/// encroach (this happens only at nearly collinear input points, e.g. sampled lines rounded
/// into a plane frame). Refinement also stops after `max_steiner` inserted points. So the
/// algorithm always terminates; the area bound is met everywhere unless `max_steiner` stops it.
#ifndef LOFT_REPAIR_NATIVE_TRIANGULATION_HPP
#define LOFT_REPAIR_NATIVE_TRIANGULATION_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/repair/planar_triangulation.hpp"
#include "loft/repair/robust_predicates.hpp"

namespace loft {

namespace detail {

/// Working state of `loft::NativeTriangulator` (a triangle-neighbour structure with ghosts).
class CdtMesh {
 public:
  static constexpr int kGhost = -1;
  static constexpr unsigned char kConstrained = 1;  // blocks flips; a segment for refinement
  static constexpr unsigned char kInput = 2;        // lies on an input segment

  std::vector<std::array<double, 2>> P;  // vertex positions
  std::vector<char> vinput;              // input vertex (or segment crossing)
  std::vector<std::array<int, 2>> par;   // refinement: ends of the segment a split point is on
  std::vector<int> vt;                   // a triangle incident to each vertex
  std::vector<std::array<int, 3>> tv;    // triangle vertices (CCW); kGhost allowed
  std::vector<std::array<int, 3>> tn;    // neighbour across the edge opposite tv[i]
  std::vector<std::array<unsigned char, 3>> tc;  // edge flags (both sides kept equal)
  std::vector<int> touched;                      // triangles changed since last cleared
  int last = 0;                                  // walk hint
  bool frozen_hull = false;                      // during refinement hull edges are never flipped
  double snap2 = 0;  // squared distance below which a vertex counts as lying on a segment
  std::uint32_t rng = 2463534242u;

  static int nx(int i) { return i == 2 ? 0 : i + 1; }
  static int pv(int i) { return i == 0 ? 2 : i - 1; }

  bool ghost(int t) const { return tv[t][0] < 0 || tv[t][1] < 0 || tv[t][2] < 0; }
  int orient(int a, int b, int c) const { return orient2d(P[a].data(), P[b].data(), P[c].data()); }
  int orient2d_x(int a, const std::array<double, 2>& x, int b) const {
    return orient2d(P[a].data(), x.data(), P[b].data());
  }
  int orient_p(int a, int b, const double* p) const {
    return orient2d(P[a].data(), P[b].data(), p);
  }
  // w lies on segment a-b up to rounding: strictly between a and b along it and within
  // sqrt(snap2) (a fraction of the domain diagonal) of its line. Rounded split points and
  // crossings, and points projected into a plane frame, miss a segment by a few ulps; such a
  // vertex is treated as on the segment (the segment is routed through it).
  bool near_segment(int a, int b, int w) const {
    const double ux = P[b][0] - P[a][0], uy = P[b][1] - P[a][1];
    const double wx = P[w][0] - P[a][0], wy = P[w][1] - P[a][1];
    const double L2 = ux * ux + uy * uy, d = ux * wx + uy * wy;
    if (!(d > 0 && d < L2)) return false;
    const double c = ux * wy - uy * wx;
    return c * c <= snap2 * L2;
  }
  std::uint32_t rand() {
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
  }

  int new_tri() {
    tv.push_back({kGhost, kGhost, kGhost});
    tn.push_back({-1, -1, -1});
    tc.push_back({0, 0, 0});
    return int(tv.size()) - 1;
  }
  void touch(int t) {
    touched.push_back(t);
    for (int k = 0; k < 3; ++k)
      if (tv[t][k] >= 0) vt[tv[t][k]] = t;
  }
  void replace_nbr(int t, int old_n, int new_n) {
    if (t < 0) return;
    for (int k = 0; k < 3; ++k)
      if (tn[t][k] == old_n) {
        tn[t][k] = new_n;
        return;
      }
  }
  int back(int t, int i) const {  // edge index in the neighbour across edge i of t
    const int u = tn[t][i];
    for (int k = 0; k < 3; ++k)
      if (tn[u][k] == t) return k;
    return -1;
  }
  void set_flag(int t, int i, unsigned char f) {
    tc[t][i] = f;
    const int u = tn[t][i];
    const int j = back(t, i);
    if (j >= 0) tc[u][j] = f;
  }

  // the first triangle: a, b, c counter-clockwise, with three ghosts
  void init(int a, int b, int c) {
    const int t = new_tri(), g0 = new_tri(), g1 = new_tri(), g2 = new_tri();
    tv[t] = {a, b, c};
    // ghost across edge opposite a (b,c): (c, b, G); opposite b (c,a): (a, c, G); opposite c
    // (a,b): (b, a, G)
    tv[g0] = {c, b, kGhost};
    tv[g1] = {a, c, kGhost};
    tv[g2] = {b, a, kGhost};
    tn[t] = {g0, g1, g2};
    // g0 = (c,b,G): opp c: (b,G) -> ghost sharing b: g2=(b,a,G) has (G,b)? edge (a,G) opp b,
    // (G,b) opp a. opp b: (G,c) -> g1 (a,c,G) edge (c,G) opp a. opp G: (c,b) -> t
    tn[g0] = {g2, g1, t};
    tn[g1] = {g0, g2, t};
    tn[g2] = {g1, g0, t};
    touch(t);
    last = t;
  }

  // flip the edge opposite tv[t][i]; returns the neighbour u (now the second new triangle)
  int flip(int t, int i) {
    const int u = tn[t][i], j = back(t, i);
    const int a = tv[t][i], b = tv[t][nx(i)], c = tv[t][pv(i)];
    const int d = tv[u][j];
    const int n_ca = tn[t][nx(i)], n_ab = tn[t][pv(i)];
    const unsigned char f_ca = tc[t][nx(i)], f_ab = tc[t][pv(i)];
    const int n_bd = tn[u][nx(j)], n_dc = tn[u][pv(j)];
    const unsigned char f_bd = tc[u][nx(j)], f_dc = tc[u][pv(j)];
    tv[t] = {a, b, d};
    tn[t] = {n_bd, u, n_ab};
    tc[t] = {f_bd, 0, f_ab};
    tv[u] = {a, d, c};
    tn[u] = {n_dc, n_ca, t};
    tc[u] = {f_dc, f_ca, 0};
    replace_nbr(n_bd, u, t);
    replace_nbr(n_ca, t, u);
    touch(t);
    touch(u);
    return u;
  }

  // p inside (or, for a ghost, outside the hull beyond) triangle t: 1 -> 3
  void split_tri(int t, int p, std::vector<std::pair<int, int>>& stack) {
    const int a = tv[t][0], b = tv[t][1], c = tv[t][2];
    const int na = tn[t][0], nb = tn[t][1], ncc = tn[t][2];
    const unsigned char fa = tc[t][0], fb = tc[t][1], fc = tc[t][2];
    const int t1 = new_tri(), t2 = new_tri();
    tv[t] = {a, b, p};
    tn[t] = {t1, t2, ncc};
    tc[t] = {0, 0, fc};
    tv[t1] = {b, c, p};
    tn[t1] = {t2, t, na};
    tc[t1] = {0, 0, fa};
    tv[t2] = {c, a, p};
    tn[t2] = {t, t1, nb};
    tc[t2] = {0, 0, fb};
    replace_nbr(na, t, t1);
    replace_nbr(nb, t, t2);
    touch(t);
    touch(t1);
    touch(t2);
    stack.push_back({t, 2});
    stack.push_back({t1, 2});
    stack.push_back({t2, 2});
  }

  // p on the edge opposite tv[t][i]: 2 -> 4 (sub-edges keep the edge's flags)
  void split_edge(int t, int i, int p, std::vector<std::pair<int, int>>& stack) {
    const int u = tn[t][i], j = back(t, i);
    const int a = tv[t][i], b = tv[t][nx(i)], c = tv[t][pv(i)];
    const int d = tv[u][j];
    const unsigned char f = tc[t][i];
    const int n_ca = tn[t][nx(i)], n_ab = tn[t][pv(i)];
    const unsigned char f_ca = tc[t][nx(i)], f_ab = tc[t][pv(i)];
    const int n_bd = tn[u][nx(j)], n_dc = tn[u][pv(j)];
    const unsigned char f_bd = tc[u][nx(j)], f_dc = tc[u][pv(j)];
    const int t1 = new_tri(), u1 = new_tri();
    tv[t] = {a, b, p};
    tn[t] = {u1, t1, n_ab};
    tc[t] = {f, 0, f_ab};
    tv[t1] = {a, p, c};
    tn[t1] = {u, n_ca, t};
    tc[t1] = {f, f_ca, 0};
    tv[u] = {d, c, p};
    tn[u] = {t1, u1, n_dc};
    tc[u] = {f, 0, f_dc};
    tv[u1] = {d, p, b};
    tn[u1] = {t, n_bd, u};
    tc[u1] = {f, f_bd, 0};
    replace_nbr(n_ca, t, t1);
    replace_nbr(n_bd, u, u1);
    touch(t);
    touch(t1);
    touch(u);
    touch(u1);
    stack.push_back({t, 2});
    stack.push_back({t1, 1});
    stack.push_back({u, 2});
    stack.push_back({u1, 1});
  }

  // d (apex across edge i of t) inside the circle of t (ghost-aware); the edge must not be
  // constrained
  bool violates(int t, int i) const {
    const int u = tn[t][i], j = back(t, i);
    const int a = tv[t][i], b = tv[t][nx(i)], c = tv[t][pv(i)], d = tv[u][j];
    if (a < 0 || d < 0) return false;  // hull edge
    if (frozen_hull && (b < 0 || c < 0)) return false;
    if (b < 0) return orient(c, a, d) > 0;
    if (c < 0) return orient(a, b, d) > 0;
    // a split point of a segment lies on it only up to rounding: never make a triangle of its
    // two halves (a sliver of area ~0 that exact arithmetic would not have)
    if ((!vinput[b] && (tc[t][pv(i)] & kConstrained) && (tc[u][nx(j)] & kConstrained)) ||
        (!vinput[c] && (tc[t][nx(i)] & kConstrained) && (tc[u][pv(j)] & kConstrained)))
      return false;
    // (the flip must also give two valid triangles, which holds for every non-Delaunay edge
    // of a constrained Delaunay triangulation; checked as a guard)
    return incircle(P[a].data(), P[b].data(), P[c].data(), P[d].data()) > 0 &&
           orient(a, b, d) > 0 && orient(a, d, c) > 0;
  }

  // Lawson flips from the given edges (each as (t, i) with tv[t][i] the new point)
  void legalize(std::vector<std::pair<int, int>>& stack) {
    while (!stack.empty()) {
      const auto [t, i] = stack.back();
      stack.pop_back();
      if (tc[t][i] & kConstrained) continue;
      if (!violates(t, i)) continue;
      const int u = flip(t, i);
      stack.push_back({t, 0});
      stack.push_back({u, 0});
    }
  }

  // general Lawson flips over edges given as (t, i) pairs (any apex)
  void make_delaunay(std::vector<std::pair<int, int>> stack) {
    std::size_t guard = 0;
    const std::size_t limit = 100 * tv.size() + 1000;
    while (!stack.empty() && guard++ < limit) {
      const auto [t, i] = stack.back();
      stack.pop_back();
      if (tc[t][i] & kConstrained) continue;
      const int u = tn[t][i];
      if (u < 0 || !violates(t, i)) continue;
      const int uu = flip(t, i);
      for (int k = 0; k < 3; ++k) {
        stack.push_back({t, k});
        stack.push_back({uu, k});
      }
    }
  }

  enum Where { kInside, kOnEdge, kOnVertex, kOutside };

  // triangle containing p (walk from `start`); `edge` is the edge index or vertex position
  Where locate(const double* p, int start, int& tri, int& edge) {
    int t = (start >= 0 && start < int(tv.size())) ? start : last;
    if (ghost(t)) {
      int k = 0;
      while (tv[t][k] >= 0) ++k;
      t = tn[t][k];
    }
    const std::size_t limit = 4 * tv.size() + 64;
    for (std::size_t step = 0; step < limit; ++step) {
      const int r = int(rand() % 3);
      int zeros = 0, zi = -1, zj = -1, moved = -1;
      for (int s = 0; s < 3; ++s) {
        const int i = (r + s) % 3;
        const int o = orient_p(tv[t][nx(i)], tv[t][pv(i)], p);
        if (o < 0) {
          moved = i;
          break;
        }
        if (o == 0) {
          (zeros == 0 ? zi : zj) = i;
          ++zeros;
        }
      }
      if (moved >= 0) {
        const int u = tn[t][moved];
        if (ghost(u)) {
          tri = u;
          edge = -1;
          return kOutside;
        }
        t = u;
        continue;
      }
      tri = t;
      if (zeros == 0) {
        edge = -1;
        return kInside;
      }
      if (zeros == 1) {
        edge = zi;
        return kOnEdge;
      }
      edge = 3 - zi - zj;
      return kOnVertex;
    }
    // fallback: scan (never needed with exact predicates, kept as a guard against cycling)
    for (int t2 = 0; t2 < int(tv.size()); ++t2) {
      if (ghost(t2)) continue;
      int o[3];
      for (int i = 0; i < 3; ++i) o[i] = orient_p(tv[t2][nx(i)], tv[t2][pv(i)], p);
      if (o[0] < 0 || o[1] < 0 || o[2] < 0) continue;
      tri = t2;
      const int zeros = (o[0] == 0) + (o[1] == 0) + (o[2] == 0);
      if (zeros == 0) {
        edge = -1;
        return kInside;
      }
      if (zeros == 1) {
        edge = o[0] == 0 ? 0 : (o[1] == 0 ? 1 : 2);
        return kOnEdge;
      }
      edge = o[0] != 0 ? 0 : (o[1] != 0 ? 1 : 2);
      return kOnVertex;
    }
    for (int t2 = 0; t2 < int(tv.size()); ++t2) {
      if (!ghost(t2)) continue;
      int k = 0;
      while (tv[t2][k] >= 0) ++k;
      const int a = tv[t2][nx(k)], b = tv[t2][pv(k)];
      if (orient_p(a, b, p) > 0) {
        tri = t2;
        edge = -1;
        return kOutside;
      }
    }
    throw NumericalError("loft::NativeTriangulator", "point location failed");
  }

  // inserts a point (or returns the vertex already at its position)
  int insert_point(const std::array<double, 2>& p, int start, bool is_input) {
    int t, e;
    const Where w = locate(p.data(), start, t, e);
    if (w == kOnVertex) return tv[t][e];
    const int id = int(P.size());
    P.push_back(p);
    vinput.push_back(is_input ? 1 : 0);
    par.push_back({-1, -1});
    vt.push_back(t);
    std::vector<std::pair<int, int>> stack;
    if (w == kOnEdge)
      split_edge(t, e, id, stack);
    else
      split_tri(t, id, stack);
    legalize(stack);
    last = vt[id];
    return id;
  }

  // the triangle t and index i with tv[t][nx(i)] == p and tv[t][pv(i)] == q, or false
  bool find_edge(int p, int q, int& t_out, int& i_out) const {
    int t = vt[p];
    const int t0 = t;
    for (int guard = 0; guard < 100000; ++guard) {
      int k = 0;
      while (tv[t][k] != p) ++k;
      if (tv[t][nx(k)] == q) {
        t_out = t;
        i_out = pv(k);
        return true;
      }
      t = tn[t][pv(k)];  // across the edge (p, tv[pv(k)])... next around p
      if (t == t0) break;
    }
    return false;
  }

  // clears the flags of edge i of t and restores the constrained Delaunay property around it
  void unconstrain(int t, int i) {
    set_flag(t, i, 0);
    make_delaunay({{t, i}});
  }

  // marks the constrained edge (p,q) with flags f
  void mark(int p, int q, unsigned char f) {
    int t, i;
    if (!find_edge(p, q, t, i)) throw NumericalError("loft::NativeTriangulator", "edge lost");
    set_flag(t, i, static_cast<unsigned char>(tc[t][i] | f));
  }

  double dist2(int a, int b) const {
    const double dx = P[a][0] - P[b][0], dy = P[a][1] - P[b][1];
    return dx * dx + dy * dy;
  }
  double dist2p(int a, const std::array<double, 2>& x) const {
    const double dx = P[a][0] - x[0], dy = P[a][1] - x[1];
    return dx * dx + dy * dy;
  }

  // intersection of segment a-b with segment c-d (they cross properly)
  std::array<double, 2> intersection(int a, int b, int c, int d) const {
    const double ux = P[b][0] - P[a][0], uy = P[b][1] - P[a][1];
    const double vx = P[d][0] - P[c][0], vy = P[d][1] - P[c][1];
    const double den = ux * vy - uy * vx;
    double s = den != 0 ? ((P[c][0] - P[a][0]) * vy - (P[c][1] - P[a][1]) * vx) / den : 0.5;
    s = std::clamp(s, 0.0, 1.0);
    return {P[a][0] + s * ux, P[a][1] + s * uy};
  }

  // recovers segment a-b as constrained edges with flags f
  void insert_segment(int a, int b, unsigned char f, int depth = 0) {
    if (depth > 200)
      throw NumericalError("loft::NativeTriangulator", "segment recovery did not converge");
    std::size_t guard = 0;
    while (a != b) {
      if (++guard > 10 * P.size() + 100)
        throw NumericalError("loft::NativeTriangulator", "segment recovery did not converge");
      // find the triangle at a that the direction a->b enters
      int t = vt[a];
      const int t0 = t;
      int found = -1, next_vertex = -1;
      for (int it = 0; it < 100000; ++it) {
        int k = 0;
        while (tv[t][k] != a) ++k;
        const int v1 = tv[t][nx(k)], v2 = tv[t][pv(k)];
        if (v1 == b || v2 == b) {
          next_vertex = b;
          break;
        }
        if (v1 >= 0 && v2 >= 0) {
          const int s1 = orient(a, v1, b), s2 = orient(a, v2, b);
          auto along = [&](int v) {
            return (P[v][0] - P[a][0]) * (P[b][0] - P[a][0]) +
                       (P[v][1] - P[a][1]) * (P[b][1] - P[a][1]) >
                   0;
          };
          if ((s1 == 0 && along(v1)) || near_segment(a, b, v1)) {
            next_vertex = v1;
            break;
          }
          if ((s2 == 0 && along(v2)) || near_segment(a, b, v2)) {
            next_vertex = v2;
            break;
          }
          if (s1 > 0 && s2 < 0) {
            found = t;
            break;
          }
        }
        t = tn[t][pv(k)];
        if (t == t0 && it > 0) break;
      }
      if (next_vertex >= 0) {
        mark(a, next_vertex, f);
        a = next_vertex;
        continue;
      }
      if (found < 0) throw NumericalError("loft::NativeTriangulator", "segment start lost");
      // walk across the triangles crossed by a-b
      std::vector<std::pair<int, int>> crossed;
      t = found;
      int k = 0;
      while (tv[t][k] != a) ++k;
      int v1 = tv[t][nx(k)], v2 = tv[t][pv(k)];  // v1 right of a->b, v2 left
      int ei = k;                                // edge (v1, v2) is opposite a
      int end = -1;
      bool split_done = false;
      for (std::size_t step = 0; step < 4 * tv.size() + 16; ++step) {
        if (tc[t][ei] & kConstrained) {
          // crossing a constrained edge: split both at the intersection point
          const unsigned char g = tc[t][ei];
          const auto x = intersection(a, b, v1, v2);
          // an intersection point within rounding of an end point is that end point (e.g. a
          // segment given twice, whose first copy was already split at a rounded crossing)
          const double tol2 = 1e-20 * std::max(dist2(a, b), dist2(v1, v2));
          int snap = -1;
          for (int c : {v1, v2, a, b})
            if (snap < 0 && dist2p(c, x) <= tol2) snap = c;
          // an end of one segment on the other up to rounding: the crossing is that end
          if (snap < 0 && near_segment(v1, v2, b)) snap = b;
          if (snap < 0 && near_segment(a, b, v1)) snap = v1;
          if (snap < 0 && near_segment(a, b, v2)) snap = v2;
          if (snap < 0 && frozen_hull) {
            // during refinement no point goes outside the hull: such a crossing (within
            // rounding of the hull) is its nearest end point
            int lt, le;
            if (locate(x.data(), t, lt, le) == kOutside) {
              snap = v1;
              for (int c : {v2, a, b})
                if (dist2p(c, x) < dist2p(snap, x)) snap = c;
            }
          }
          unconstrain(t, ei);
          const int xi = snap >= 0 ? snap : insert_point(x, vt[v1], true);
          vinput[xi] = 1;
          if (xi != v1) insert_segment(v1, xi, g, depth + 1);
          if (xi != v2) insert_segment(xi, v2, g, depth + 1);
          if (xi != a) insert_segment(a, xi, f, depth + 1);
          a = xi;
          split_done = true;
          break;
        }
        crossed.push_back({v1, v2});
        const int u = tn[t][ei];
        const int j = back(t, ei);
        const int w = tv[u][j];
        if (w < 0) throw NumericalError("loft::NativeTriangulator", "segment leaves the hull");
        if (w == b) {
          end = b;
          break;
        }
        const int o = orient(a, b, w);
        if (o == 0 || near_segment(a, b, w)) {
          end = w;
          break;
        }
        // u = (w, v2, v1) counter-clockwise
        t = u;
        if (o < 0) {
          v1 = w;
          ei = pv(j);  // edge (w, v2), opposite the old v1
        } else {
          v2 = w;
          ei = nx(j);  // edge (v1, w), opposite the old v2
        }
      }
      if (split_done) continue;
      if (end < 0) throw NumericalError("loft::NativeTriangulator", "segment walk lost");
      recover(a, end, crossed);
      mark(a, end, f);
      a = end;
    }
  }

  // Sloan's flips removing the edges crossed by a-e, then Lawson flips around the new edges
  void recover(int a, int e, std::vector<std::pair<int, int>>& queue) {
    std::vector<std::pair<int, int>> fresh;
    std::size_t head = 0, guard = 0;
    const std::size_t limit = 50 * (queue.size() + 10) * (queue.size() + 10);
    while (head < queue.size()) {
      if (++guard > limit)
        throw NumericalError("loft::NativeTriangulator", "segment recovery did not converge");
      const auto [p, q] = queue[head++];
      int t, i;
      if (!find_edge(p, q, t, i)) continue;  // already flipped away
      const int u = tn[t][i], j = back(t, i);
      const int r = tv[t][i], s = tv[u][j];
      if (orient(r, p, s) > 0 && orient(r, s, q) > 0) {
        flip(t, i);
        const int o1 = orient(a, e, r), o2 = orient(a, e, s);
        if ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0))
          queue.push_back({r, s});
        else
          fresh.push_back({r, s});
      } else {
        queue.push_back({p, q});
      }
      if (head > 4096 && head * 2 > queue.size()) {
        queue.erase(queue.begin(), queue.begin() + std::ptrdiff_t(head));
        head = 0;
      }
    }
    std::vector<std::pair<int, int>> stack;
    for (const auto& [p, q] : fresh) {
      if ((p == a && q == e) || (p == e && q == a)) continue;
      int t, i;
      if (find_edge(p, q, t, i)) stack.push_back({t, i});
    }
    // keep a-e out of the flips
    int t, i;
    if (find_edge(a, e, t, i)) set_flag(t, i, static_cast<unsigned char>(tc[t][i] | kConstrained));
    make_delaunay(stack);
  }
};

// position of (x, y) on the Hilbert curve of a 2^order grid
inline std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y, int order) {
  const std::uint32_t n = 1u << order;
  std::uint64_t d = 0;
  for (std::uint32_t s = n / 2; s > 0; s /= 2) {
    const std::uint32_t rx = (x & s) ? 1u : 0u, ry = (y & s) ? 1u : 0u;
    d += std::uint64_t(s) * s * ((3u * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

/// Delaunay refinement of a constrained triangulation (Ruppert's algorithm with the safeguards
/// of the file documentation): the state of one refinement run of `loft::NativeTriangulator`.
/// Subsegments (constrained edges, hull edges included) waiting to be checked for encroachment
/// are in `segq`, triangles waiting to be checked for size and shape in `triq`.
class CdtRefiner {
 public:
  /// Refinement of `mesh` to the area bound `area` (<= 0: none) and the shape bound `bound`
  /// (0: none), with at most `steiner` new points (<= 0: the default budget);
  /// `diag` is the diagonal of the input's bounding box.
  CdtRefiner(CdtMesh& mesh, double bound, long steiner, double area, double diag)
      : m(mesh),
        shape_bound(bound),
        max_area(area),
        max_steiner(steiner),
        size_on(area > 0),
        angle_on(bound > 0),
        tiny(1e-9 * diag),
        size2(area > 0 ? 4.0 * area / std::sqrt(3.0) : 0.0) {}

  /// Runs the refinement: encroached subsegments first, then bad triangles, until none is left
  /// or the budget of new points is spent.
  void run() {
    if (!size_on && !angle_on) return;
    const double hull_area = constrain_hull();
    budget = max_steiner;
    if (budget <= 0) {
      double b = 100.0 * double(m.P.size()) + 10000.0;
      if (size_on) b += 16.0 * hull_area / max_area;
      budget = long(std::min(b, 5e7));
    }
    inserted = 0;
    m.frozen_hull = true;
    for (int t = 0; t < int(m.tv.size()); ++t) m.touched.push_back(t);
    collect();
    mark_of.assign(m.tv.size(), 0);
    stamp = 0;
    process_segments();
    while (!triq.empty() && inserted < budget) {
      const int t = triq.back();
      triq.pop_back();
      if (m.ghost(t) || !bad(t)) continue;
      refine_triangle(t);
    }
  }

 private:
  using M = CdtMesh;
  CdtMesh& m;
  const double shape_bound, max_area;
  const long max_steiner;
  const bool size_on, angle_on;
  const double tiny;   // 1e-9 of the diagonal: shorter edges are left alone
  const double size2;  // squared edge bound of the size criterion
  long budget = 0, inserted = 0;
  std::vector<std::pair<int, int>> segq;  // subsegments to check, as vertex pairs
  std::vector<int> triq;                  // triangles to check
  std::vector<int> cavity, mark_of;       // the cavity of a circumcentre, marked with `stamp`
  int stamp = 0;

  /// Marks the hull edges as constrained (they are segments for refinement). \return the area
  /// of the triangulation
  double constrain_hull() {
    double hull_area = 0;
    for (int t = 0; t < int(m.tv.size()); ++t) {
      if (m.ghost(t)) continue;
      const auto& v = m.tv[std::size_t(t)];
      const auto &a = m.P[std::size_t(v[0])], &b = m.P[std::size_t(v[1])],
                 &c = m.P[std::size_t(v[2])];
      hull_area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
      for (int i = 0; i < 3; ++i)
        if (m.ghost(m.tn[std::size_t(t)][std::size_t(i)]))
          m.set_flag(
              t, i,
              static_cast<unsigned char>(m.tc[std::size_t(t)][std::size_t(i)] | M::kConstrained));
    }
    return hull_area;
  }

  /// Squared distance of vertices `a` and `b`.
  double len2(int a, int b) const {
    const double dx = m.P[std::size_t(a)][0] - m.P[std::size_t(b)][0];
    const double dy = m.P[std::size_t(a)][1] - m.P[std::size_t(b)][1];
    return dx * dx + dy * dy;
  }

  /// Point `c` strictly inside the diametral circle of vertices `a`, `b`.
  bool encroaches(const double* c, int a, int b) const {
    const auto &pa = m.P[std::size_t(a)], &pb = m.P[std::size_t(b)];
    return (pa[0] - c[0]) * (pb[0] - c[0]) + (pa[1] - c[1]) * (pb[1] - c[1]) < 0;
  }

  /// The subsegment on edge `i` of `t` (not shorter than `2 tiny`) is encroached by the apex
  /// of `t` or of its neighbour.
  bool seg_encroached(int t, int i) const {
    const int a = m.tv[std::size_t(t)][std::size_t(M::nx(i))];
    const int b = m.tv[std::size_t(t)][std::size_t(M::pv(i))];
    if (len2(a, b) < 4 * tiny * tiny) return false;
    const int r = m.tv[std::size_t(t)][std::size_t(i)];
    if (r >= 0 && encroaches(m.P[std::size_t(r)].data(), a, b)) return true;
    const int u = m.tn[std::size_t(t)][std::size_t(i)];
    const int s = m.tv[std::size_t(u)][std::size_t(m.back(t, i))];
    return s >= 0 && encroaches(m.P[std::size_t(s)].data(), a, b);
  }

  /// A subsegment (edge `i` of `t`) encroached by a vertex that lies on it up to rounding
  /// (nearly collinear input, or split points of two nearly overlapping segments) is split at
  /// that vertex: midpoint splits would only approach the vertex, down to the rounding level.
  /// \return whether it was split
  bool snap_split(int t, int i) {
    const int a = m.tv[std::size_t(t)][std::size_t(M::nx(i))];
    const int b = m.tv[std::size_t(t)][std::size_t(M::pv(i))];
    const int u = m.tn[std::size_t(t)][std::size_t(i)];
    const int r = m.tv[std::size_t(t)][std::size_t(i)];
    const int s = m.tv[std::size_t(u)][std::size_t(m.back(t, i))];
    const int w = (r >= 0 && m.near_segment(a, b, r))   ? r
                  : (s >= 0 && m.near_segment(a, b, s)) ? s
                                                        : -1;
    if (w < 0) return false;
    const unsigned char f = m.tc[std::size_t(t)][std::size_t(i)];
    m.set_flag(t, i, 0);
    m.mark(a, w, f);
    m.mark(w, b, f);
    m.vinput[std::size_t(w)] = 1;  // now on two segments (or an input point on one)
    int t2, i2;
    if (m.find_edge(a, b, t2, i2)) m.make_delaunay({{t2, i2}});
    for (int x : {a, w, b}) m.touch(m.vt[std::size_t(x)]);
    return true;
  }

  /// Queues the triangles changed since the last call and their constrained edges.
  void collect() {
    for (int t : m.touched) {
      if (m.ghost(t)) continue;
      triq.push_back(t);
      for (int i = 0; i < 3; ++i)
        if (m.tc[std::size_t(t)][std::size_t(i)] & M::kConstrained)
          segq.push_back({m.tv[std::size_t(t)][std::size_t(M::nx(i))],
                          m.tv[std::size_t(t)][std::size_t(M::pv(i))]});
    }
    m.touched.clear();
  }

  /// Where the subsegment `a`-`b` (length `L`) is split, at parameter `s` from `a`: its
  /// midpoint, or, next to an input vertex, on the concentric shell (a power-of-two distance)
  /// around it. For a hull edge (`z < 0`), the point is moved inside one ulp at a time when the
  /// rounded point lies outside. \return false if it cannot be split (the point is outside the
  /// hull or at an end)
  bool split_point(int a, int b, int z, double L, std::array<double, 2>& x) const {
    double s = 0.5;
    const bool ia = m.vinput[std::size_t(a)] != 0, ib = m.vinput[std::size_t(b)] != 0;
    if (ia != ib) {  // concentric shells around the input vertex
      const double d = std::exp2(std::round(std::log2(L / 2)));
      s = ia ? d / L : 1 - d / L;
    }
    const auto &pa = m.P[std::size_t(a)], &pb = m.P[std::size_t(b)];
    x = {pa[0] + s * (pb[0] - pa[0]), pa[1] + s * (pb[1] - pa[1])};
    if (z < 0) {
      // a hull edge: keep the hull convex by moving x inside (one ulp at a time) when the
      // rounded point lies outside
      const double inx = -(pb[1] - pa[1]), iny = pb[0] - pa[0];  // inward normal
      for (int k = 0; k < 64 && m.orient_p(a, b, x.data()) < 0; ++k) {
        x[0] = std::nextafter(x[0], inx > 0 ? HUGE_VAL : (inx < 0 ? -HUGE_VAL : x[0]));
        x[1] = std::nextafter(x[1], iny > 0 ? HUGE_VAL : (iny < 0 ? -HUGE_VAL : x[1]));
      }
      if (m.orient_p(a, b, x.data()) < 0) return false;
    }
    return !((x[0] == pa[0] && x[1] == pa[1]) || (x[0] == pb[0] && x[1] == pb[1]));
  }

  /// Inserts the split point `x` of the subsegment on edge `i` of `t` (ends `a`, `b`, flags
  /// `f`; `w` and `z` the apexes of `t` and of its neighbour): in place, splitting the edge, when
  /// the four new triangles are valid (x on `a`-`b` up to rounding, after moving it towards the
  /// valid side one ulp at a time); otherwise as a free point, recovering the two halves.
  /// \return false if it cannot be inserted (a hull edge not split in place, or `x` outside)
  bool insert_split_point(int t, int i, int a, int b, int w, int z, unsigned char f,
                          std::array<double, 2> x) {
    const auto &pa = m.P[std::size_t(a)], &pb = m.P[std::size_t(b)];
    auto w_side = [&] { return m.orient_p(w, a, x.data()) > 0 && m.orient2d_x(w, x, b) > 0; };
    auto z_side = [&] {
      return z < 0 || (m.orient_p(z, b, x.data()) > 0 && m.orient2d_x(z, x, a) > 0);
    };
    // when the triangle on one side is a sliver (a vertex within rounding of a-b, e.g. a line
    // sampled along the domain boundary), the rounded x can fall outside it: move x towards
    // the other side, one ulp at a time, until both pairs of new triangles are valid
    for (int k = 0; k < 64; ++k) {
      const bool ws = w_side(), zs = z_side();
      if (ws == zs) break;
      const double nx0 = ws ? -(pb[1] - pa[1]) : pb[1] - pa[1];  // towards the valid side
      const double ny0 = ws ? pb[0] - pa[0] : -(pb[0] - pa[0]);
      x[0] = std::nextafter(x[0], nx0 > 0 ? HUGE_VAL : (nx0 < 0 ? -HUGE_VAL : x[0]));
      x[1] = std::nextafter(x[1], ny0 > 0 ? HUGE_VAL : (ny0 < 0 ? -HUGE_VAL : x[1]));
    }
    const bool in_place = w_side() && z_side();
    if (in_place) {
      std::vector<std::pair<int, int>> stack;
      const int id = int(m.P.size());
      m.P.push_back(x);
      m.vinput.push_back(0);
      m.par.push_back({-1, -1});
      m.vt.push_back(t);
      m.split_edge(t, i, id, stack);
      // x may lie off a-b by rounding, so the edges at x are checked too (Lawson's flips
      // from any triangulation reach the constrained Delaunay one)
      std::vector<std::pair<int, int>> all;
      for (const auto& e : stack)
        for (int k = 0; k < 3; ++k) all.push_back({e.first, k});
      m.make_delaunay(std::move(all));
    } else {
      if (z < 0) return false;  // a hull edge is only split in place (the hull stays convex)
      int lt, le;               // nor is any point inserted outside the hull during refinement
      if (m.locate(x.data(), t, lt, le) == M::kOutside) return false;
      m.unconstrain(t, i);
      const int id = m.insert_point(x, m.vt[std::size_t(a)], false);
      if (id != a) m.insert_segment(a, id, f);
      if (id != b) m.insert_segment(id, b, f);
    }
    return true;
  }

  /// Splits the subsegment `a`-`b` (`split_point`, `insert_split_point`); a new vertex records
  /// the input segment it lies on (`par`). \return whether it was split
  bool split_segment(int a, int b) {
    int t, i;
    if (!m.find_edge(a, b, t, i)) return false;
    const unsigned char f = m.tc[std::size_t(t)][std::size_t(i)];
    if (!(f & M::kConstrained)) return false;
    const double L = std::sqrt(len2(a, b));
    if (L < 2 * tiny) return false;
    const bool ia = m.vinput[std::size_t(a)] != 0, ib = m.vinput[std::size_t(b)] != 0;
    const std::size_t before = m.P.size();
    const int w = m.tv[std::size_t(t)][std::size_t(i)];
    const int u = m.tn[std::size_t(t)][std::size_t(i)];
    const int z = m.tv[std::size_t(u)][std::size_t(m.back(t, i))];
    std::array<double, 2> x;
    if (!split_point(a, b, z, L, x)) return false;
    if (!insert_split_point(t, i, a, b, w, z, f, x)) return false;
    if (m.P.size() > before)
      m.par.back() = (ia && ib) ? std::array<int, 2>{a, b}
                                : (ia ? m.par[std::size_t(b)] : m.par[std::size_t(a)]);
    ++inserted;
    return true;
  }

  /// Splits the queued subsegments that are encroached, until none is left or the budget is
  /// spent.
  void process_segments() {
    while (!segq.empty() && inserted < budget) {
      const auto [a, b] = segq.back();
      segq.pop_back();
      int t, i;
      if (!m.find_edge(a, b, t, i)) continue;
      if (!(m.tc[std::size_t(t)][std::size_t(i)] & M::kConstrained)) continue;
      if (!seg_encroached(t, i)) continue;
      if (snap_split(t, i) || split_segment(a, b)) collect();
    }
  }

  /// Triangle `t` (vertices `v`) lies inside the wedge of a small input angle: every vertex is
  /// the apex o or a split point of one of two segments from o that meet at less than 60° (no
  /// refinement can help).
  bool in_small_input_wedge(const std::array<int, 3>& v) const {
    for (int c = 0; c < 3; ++c) {
      const auto& pc = m.par[std::size_t(v[c])];
      if (m.vinput[std::size_t(v[c])] || pc[0] < 0) continue;
      for (int o : {pc[0], pc[1]}) {
        std::array<int, 2> s1 = pc, s2 = {-1, -1};
        bool all = true;
        for (int d = 0; d < 3 && all; ++d) {
          const int x = v[d];
          if (x == o) continue;
          const auto& px2 = m.par[std::size_t(x)];
          if (m.vinput[std::size_t(x)] || px2[0] < 0 || (px2[0] != o && px2[1] != o)) {
            all = false;
            break;
          }
          if (px2 != s1) s2 = px2;
        }
        if (!all || s2[0] < 0) continue;
        const int e1 = s1[0] == o ? s1[1] : s1[0], e2 = s2[0] == o ? s2[1] : s2[0];
        const auto &po = m.P[std::size_t(o)], &p1 = m.P[std::size_t(e1)],
                   &p2 = m.P[std::size_t(e2)];
        const double ux = p1[0] - po[0], uy = p1[1] - po[1], wx = p2[0] - po[0], wy = p2[1] - po[1];
        const double dot = ux * wx + uy * wy;
        if (dot > 0 && dot * dot > 0.25 * (ux * ux + uy * uy) * (wx * wx + wy * wy)) return true;
      }
    }
    return false;
  }

  /// Triangle `t` is too large (longest squared edge above `size2`) or too skinny
  /// (`sin² θ_min < shape_bound`), except for the safeguards: a shortest edge below `tiny`, a
  /// smallest angle between two constrained edges, a triangle in a small input angle's wedge.
  bool bad(int t) const {
    const auto& v = m.tv[std::size_t(t)];
    const double l[3] = {len2(v[1], v[2]), len2(v[2], v[0]), len2(v[0], v[1])};
    const double lmax = std::max({l[0], l[1], l[2]});
    if (size_on && lmax > size2) return true;
    if (!angle_on) return false;
    int k = 0;  // smallest angle is opposite the shortest edge
    if (l[1] < l[k]) k = 1;
    if (l[2] < l[k]) k = 2;
    if (l[k] < tiny * tiny) return false;
    const auto &a = m.P[std::size_t(v[0])], &b = m.P[std::size_t(v[1])],
               &c = m.P[std::size_t(v[2])];
    const double A2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    // sin² θ_min = (2A)² / (product of the two longer squared edges)
    const double l1 = l[M::nx(k)], l2 = l[M::pv(k)];
    if (A2 * A2 >= shape_bound * l1 * l2) return false;
    // small input angle: the smallest angle, opposite the shortest edge k, is at vertex v[k];
    // both its edges (nx(k) and pv(k)) are constrained
    if ((m.tc[std::size_t(t)][std::size_t(M::nx(k))] & M::kConstrained) &&
        (m.tc[std::size_t(t)][std::size_t(M::pv(k))] & M::kConstrained))
      return false;
    return !in_small_input_wedge(v);
  }

  /// Walks from the centroid `g` of triangle `t` toward `cc`, stopping at constrained edges.
  /// \return the triangle containing `cc` (`reached`), or -1 with the constrained edge that
  /// blocks the walk in `blocked_t`, `blocked_i` (both -1 if the walk left the domain)
  int walk_to(int t, const double* g, const std::array<double, 2>& cc, int& blocked_t,
              int& blocked_i) const {
    int cur = t;
    blocked_t = blocked_i = -1;
    for (std::size_t step = 0; step < m.tv.size() + 16; ++step) {
      int exit_i = -1;
      for (int i = 0; i < 3; ++i) {
        const int p = m.tv[std::size_t(cur)][std::size_t(M::nx(i))];
        const int q = m.tv[std::size_t(cur)][std::size_t(M::pv(i))];
        if (m.orient_p(p, q, cc.data()) >= 0) continue;
        // the segment g->cc crosses the line of p-q; it leaves through p-q when p and q are
        // on different sides of it
        const int sp = orient2d(g, cc.data(), m.P[std::size_t(p)].data());
        const int sq = orient2d(g, cc.data(), m.P[std::size_t(q)].data());
        if (sp <= 0 && sq >= 0) {
          exit_i = i;
          break;
        }
        if (exit_i < 0) exit_i = i;
      }
      if (exit_i < 0) return cur;
      if (m.tc[std::size_t(cur)][std::size_t(exit_i)] & M::kConstrained) {
        blocked_t = cur;
        blocked_i = exit_i;
        return -1;
      }
      cur = m.tn[std::size_t(cur)][std::size_t(exit_i)];
      if (m.ghost(cur)) return -1;
    }
    return -1;
  }

  /// The subsegments on the boundary of the cavity of `cc` (the triangles from `cur` whose
  /// circumcircle contains it, across unconstrained edges) that `cc` encroaches.
  std::vector<std::pair<int, int>> cavity_encroached(int cur, const std::array<double, 2>& cc) {
    if (mark_of.size() < m.tv.size()) mark_of.resize(m.tv.size(), 0);
    ++stamp;
    cavity.assign(1, cur);
    mark_of[std::size_t(cur)] = stamp;
    std::vector<std::pair<int, int>> enc;
    for (std::size_t h = 0; h < cavity.size(); ++h) {
      const int x = cavity[h];
      for (int i = 0; i < 3; ++i) {
        const int y = m.tn[std::size_t(x)][std::size_t(i)];
        const int p = m.tv[std::size_t(x)][std::size_t(M::nx(i))];
        const int q = m.tv[std::size_t(x)][std::size_t(M::pv(i))];
        if (m.tc[std::size_t(x)][std::size_t(i)] & M::kConstrained) {
          if (encroaches(cc.data(), p, q)) enc.push_back({p, q});
          continue;
        }
        if (m.ghost(y) || mark_of[std::size_t(y)] == stamp) continue;
        const auto& w = m.tv[std::size_t(y)];
        if (incircle(m.P[std::size_t(w[0])].data(), m.P[std::size_t(w[1])].data(),
                     m.P[std::size_t(w[2])].data(), cc.data()) > 0) {
          mark_of[std::size_t(y)] = stamp;
          cavity.push_back(y);
        }
      }
    }
    return enc;
  }

  /// Refines the bad triangle `t`: inserts its circumcentre, unless the walk there is blocked
  /// by a subsegment that it encroaches or it encroaches subsegments of its cavity, which are
  /// split instead (and `t` is checked again).
  void refine_triangle(int t) {
    const auto v = m.tv[std::size_t(t)];
    const auto &a = m.P[std::size_t(v[0])], &b = m.P[std::size_t(v[1])],
               &c = m.P[std::size_t(v[2])];
    // circumcentre relative to a
    const double bx = b[0] - a[0], by = b[1] - a[1], cx = c[0] - a[0], cy = c[1] - a[1];
    const double den = 2 * (bx * cy - by * cx);
    if (!(den != 0)) return;
    const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    std::array<double, 2> cc = {a[0] + (cy * b2 - by * c2) / den, a[1] + (bx * c2 - cx * b2) / den};
    if (!std::isfinite(cc[0]) || !std::isfinite(cc[1])) return;
    const double g[2] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    int blocked_t, blocked_i;
    const int cur = walk_to(t, g, cc, blocked_t, blocked_i);
    if (blocked_t >= 0) {
      const int p = m.tv[std::size_t(blocked_t)][std::size_t(M::nx(blocked_i))];
      const int q = m.tv[std::size_t(blocked_t)][std::size_t(M::pv(blocked_i))];
      if (encroaches(cc.data(), p, q) && split_segment(p, q)) {
        collect();
        process_segments();
        triq.push_back(t);
      }
      return;
    }
    if (cur < 0) return;
    const auto enc = cavity_encroached(cur, cc);
    if (!enc.empty()) {
      bool any = false;
      for (const auto& [p, q] : enc)
        if (split_segment(p, q)) {
          any = true;
          collect();
        }
      process_segments();
      if (any) triq.push_back(t);
      return;
    }
    const std::size_t before = m.P.size();
    m.insert_point(cc, cur, false);
    if (m.P.size() == before) return;  // coincides with a vertex
    ++inserted;
    collect();
    process_segments();
  }
};

}  // namespace detail

/// Triangulator policy in loft's own code: constrained Delaunay triangulation of a planar
/// straight-line graph (crossing and overlapping segments split, duplicate points merged) and
/// Delaunay refinement to a size and an angle bound (see the file documentation for the method
/// and the safeguards). Eigen only, MIT; the default triangulator of the repair.
struct NativeTriangulator {
  /// Shape bound `sin² θ_min` (as the CGAL adapter's: 0.125 is about 20.7°); triangles with a
  /// smaller minimum angle are refined. 0 disables the angle criterion (and, with no area bound,
  /// refinement altogether); at most 0.25 (30°) is accepted.
  double shape_bound = 0.125;
  /// Largest number of points refinement may insert per call (<= 0: `100 × #points + 16 × hull
  /// area / max_area + 10000`); refinement stops there, which guarantees termination.
  long max_steiner = 0;

  /// \param points `#P × 2` input points
  /// \param segments `#S × 2` constrained segments (indices into `points`)
  /// \param max_area largest triangle area (<= 0: no size bound)
  /// \return the triangulation of the convex hull of the points (no triangles if all points
  ///         are collinear); `input_vertex` maps input points to vertices (coincident points share
  ///         one), `constrained_edges` are the edges on input segments
  /// \throws loft::InvalidInput on non-finite points or `max_area`, out-of-range indices, a
  ///         segment whose two ends are the same point (index or position), or a bad
  ///         `shape_bound`
  /// \throws loft::NumericalError if segment recovery fails (not expected with exact predicates)
  template <class Scalar>
  PlanarTriangulation<Scalar> operator()(const Eigen::Matrix<Scalar, Eigen::Dynamic, 2>& points,
                                         const Eigen::Matrix<int, Eigen::Dynamic, 2>& segments,
                                         Scalar max_area) const {
    const std::string who = "loft::NativeTriangulator";
    if (!(shape_bound >= 0) || shape_bound > 0.25)
      throw InvalidInput(who, "shape_bound must be in [0, 0.25]");
    if (!std::isfinite(double(max_area))) throw InvalidInput(who, "max_area must be finite");
    const Eigen::Index np = points.rows();
    for (Eigen::Index i = 0; i < np; ++i)
      if (!std::isfinite(double(points(i, 0))) || !std::isfinite(double(points(i, 1))))
        throw InvalidInput(who, "point " + std::to_string(i) + " is not finite");
    for (Eigen::Index s = 0; s < segments.rows(); ++s) {
      const int a = segments(s, 0), b = segments(s, 1);
      if (a < 0 || b < 0 || a >= np || b >= np)
        throw InvalidInput(who, "segment " + std::to_string(s) + " has an index out of range");
      if (a == b || (double(points(a, 0)) == double(points(b, 0)) &&
                     double(points(a, 1)) == double(points(b, 1))))
        throw InvalidInput(who, "segment " + std::to_string(s) + " has zero length");
    }
    PlanarTriangulation<Scalar> out;
    out.input_vertex.assign(std::size_t(np), -1);
    out.vertices.resize(0, 2);
    out.triangles.resize(0, 3);
    out.constrained_edges.resize(0, 2);
    if (np == 0) return out;

    detail::CdtMesh m;
    // merge duplicates
    std::vector<int> order(static_cast<std::size_t>(np));
    std::iota(order.begin(), order.end(), 0);
    auto px = [&](int i) { return double(points(i, 0)); };
    auto py = [&](int i) { return double(points(i, 1)); };
    std::sort(order.begin(), order.end(),
              [&](int i, int j) { return px(i) < px(j) || (px(i) == px(j) && py(i) < py(j)); });
    std::vector<int> uniq;  // one input index per distinct position
    for (int i : order) {
      if (!uniq.empty() && px(uniq.back()) == px(i) && py(uniq.back()) == py(i)) {
        out.input_vertex[std::size_t(i)] = int(uniq.size()) - 1;
        continue;
      }
      out.input_vertex[std::size_t(i)] = int(uniq.size());
      uniq.push_back(i);
    }
    const int nu = int(uniq.size());
    m.P.resize(std::size_t(nu));
    for (int k = 0; k < nu; ++k)
      m.P[std::size_t(k)] = {px(uniq[std::size_t(k)]), py(uniq[std::size_t(k)])};
    m.vinput.assign(std::size_t(nu), 1);
    m.par.assign(std::size_t(nu), {-1, -1});
    m.vt.assign(std::size_t(nu), -1);
    double lo[2] = {m.P[0][0], m.P[0][1]}, hi[2] = {lo[0], lo[1]};
    for (const auto& p : m.P)
      for (int c = 0; c < 2; ++c) {
        lo[c] = std::min(lo[c], p[std::size_t(c)]);
        hi[c] = std::max(hi[c], p[std::size_t(c)]);
      }
    const double diag = std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
    m.snap2 = 1e-26 * diag * diag;  // 1e-13 of the diagonal: a few hundred ulps of coordinates
    // first triangle: two distinct points and the first point off their line
    int third = -1;
    if (nu >= 3) {
      for (int k = 2; k < nu && third < 0; ++k)
        if (m.orient(0, 1, k) != 0) third = k;
    }
    std::vector<std::pair<int, int>> segs;  // in merged ids
    for (Eigen::Index s = 0; s < segments.rows(); ++s)
      segs.push_back({out.input_vertex[std::size_t(segments(s, 0))],
                      out.input_vertex[std::size_t(segments(s, 1))]});
    if (third < 0) {
      collinear_output(m, segs, out);
      return out;
    }
    if (m.orient(0, 1, third) > 0)
      m.init(0, 1, third);
    else
      m.init(1, 0, third);
    // insertion in Hilbert order
    std::vector<std::pair<std::uint64_t, int>> key;
    const double w = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    for (int k = 0; k < nu; ++k) {
      if (k == 0 || k == 1 || k == third) continue;
      const double sx = w > 0 ? (m.P[std::size_t(k)][0] - lo[0]) / w : 0;
      const double sy = w > 0 ? (m.P[std::size_t(k)][1] - lo[1]) / w : 0;
      const auto qx = std::uint32_t(std::min(65535.0, std::max(0.0, sx * 65535.0)));
      const auto qy = std::uint32_t(std::min(65535.0, std::max(0.0, sy * 65535.0)));
      key.push_back({detail::hilbert_index(qx, qy, 16), k});
    }
    std::sort(key.begin(), key.end());
    for (const auto& kk : key) {
      const int k = kk.second;
      int t, e;
      const auto where = m.locate(m.P[std::size_t(k)].data(), m.last, t, e);
      std::vector<std::pair<int, int>> stack;
      if (where == detail::CdtMesh::kOnVertex) continue;  // cannot happen (merged)
      m.vt[std::size_t(k)] = t;
      if (where == detail::CdtMesh::kOnEdge)
        m.split_edge(t, e, k, stack);
      else
        m.split_tri(t, k, stack);
      m.legalize(stack);
      m.last = m.vt[std::size_t(k)];
    }
    // segments
    for (const auto& s : segs)
      m.insert_segment(s.first, s.second, detail::CdtMesh::kConstrained | detail::CdtMesh::kInput);
    detail::CdtRefiner(m, shape_bound, max_steiner, double(max_area), diag).run();
    write_output(m, out);
    return out;
  }

 private:
  template <class Scalar>
  static void collinear_output(detail::CdtMesh& m, const std::vector<std::pair<int, int>>& segs,
                               PlanarTriangulation<Scalar>& out) {
    const int n = int(m.P.size());
    out.vertices.resize(n, 2);
    for (int k = 0; k < n; ++k) {
      out.vertices(k, 0) = Scalar(m.P[std::size_t(k)][0]);
      out.vertices(k, 1) = Scalar(m.P[std::size_t(k)][1]);
    }
    // the points are sorted lexicographically, which is their order along the line
    std::vector<std::pair<int, int>> ce;
    for (const auto& s : segs) {
      const int a = std::min(s.first, s.second), b = std::max(s.first, s.second);
      for (int k = a; k < b; ++k) ce.push_back({k, k + 1});
    }
    std::sort(ce.begin(), ce.end());
    ce.erase(std::unique(ce.begin(), ce.end()), ce.end());
    out.constrained_edges.resize(Eigen::Index(ce.size()), 2);
    for (std::size_t c = 0; c < ce.size(); ++c) {
      out.constrained_edges(Eigen::Index(c), 0) = ce[c].first;
      out.constrained_edges(Eigen::Index(c), 1) = ce[c].second;
    }
  }

  template <class Scalar>
  static void write_output(const detail::CdtMesh& m, PlanarTriangulation<Scalar>& out) {
    const int n = int(m.P.size());
    out.vertices.resize(n, 2);
    for (int k = 0; k < n; ++k) {
      out.vertices(k, 0) = Scalar(m.P[std::size_t(k)][0]);
      out.vertices(k, 1) = Scalar(m.P[std::size_t(k)][1]);
    }
    std::vector<int> tri;
    std::vector<int> ce;
    for (int t = 0; t < int(m.tv.size()); ++t) {
      if (m.ghost(t)) continue;
      for (int k = 0; k < 3; ++k) tri.push_back(m.tv[std::size_t(t)][std::size_t(k)]);
      for (int i = 0; i < 3; ++i) {
        if (!(m.tc[std::size_t(t)][std::size_t(i)] & detail::CdtMesh::kInput)) continue;
        const int u = m.tn[std::size_t(t)][std::size_t(i)];
        if (!m.ghost(u) && u < t) continue;  // listed from the other side
        ce.push_back(m.tv[std::size_t(t)][std::size_t(detail::CdtMesh::nx(i))]);
        ce.push_back(m.tv[std::size_t(t)][std::size_t(detail::CdtMesh::pv(i))]);
      }
    }
    out.triangles.resize(Eigen::Index(tri.size() / 3), 3);
    for (std::size_t t = 0; t < tri.size() / 3; ++t)
      for (int k = 0; k < 3; ++k) out.triangles(Eigen::Index(t), k) = tri[3 * t + std::size_t(k)];
    out.constrained_edges.resize(Eigen::Index(ce.size() / 2), 2);
    for (std::size_t c = 0; c < ce.size() / 2; ++c) {
      out.constrained_edges(Eigen::Index(c), 0) = ce[2 * c];
      out.constrained_edges(Eigen::Index(c), 1) = ce[2 * c + 1];
    }
  }
};

}  // namespace loft

#endif  // LOFT_REPAIR_NATIVE_TRIANGULATION_HPP
