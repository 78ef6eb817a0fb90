/// \file
/// \brief `loft::orient2d` and `loft::incircle`: planar orientation and in-circle tests that are
/// exact in sign for all finite double inputs (adaptive floating-point expansions in the manner of
/// J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
/// Predicates", 1997; written for loft).
///
/// Each predicate first evaluates the determinant in plain double arithmetic together with a
/// forward error bound; only when the bound does not certify the sign is the determinant
/// recomputed exactly as a sum of non-overlapping floating-point components (an "expansion").
/// The error-free transformations use a fused multiply-add when the target has one (`__FMA__`)
/// and Dekker's splitting otherwise, so the result does not depend on floating-point
/// contraction. Inputs whose products underflow (coordinates below about 1e-150) are outside the
/// guarantee.
#ifndef LOFT_REPAIR_ROBUST_PREDICATES_HPP
#define LOFT_REPAIR_ROBUST_PREDICATES_HPP

#include <cmath>

namespace loft {

namespace detail {
namespace expansion {

constexpr double kEps = 1.1102230246251565e-16;  // 2^-53, half an ulp of 1
constexpr double kOrientBound = (3.0 + 16.0 * kEps) * kEps;
constexpr double kInCircleBound = (10.0 + 96.0 * kEps) * kEps;

// x + y == a + b exactly, x = fl(a + b)
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

// x + y == a - b exactly, x = fl(a - b)
inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  y = (a - av) + (bv - b);
}

// x + y == a * b exactly, x = fl(a * b)
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
#ifdef __FMA__
  y = std::fma(a, b, -x);
#else
  constexpr double splitter = 134217729.0;  // 2^27 + 1
  double c = splitter * a;
  const double ahi = c - (c - a), alo = a - ahi;
  c = splitter * b;
  const double bhi = c - (c - b), blo = b - bhi;
  y = alo * blo - (((x - ahi * bhi) - alo * bhi) - ahi * blo);
#endif
}

// h = e + f for non-overlapping expansions in increasing magnitude (zero components removed);
// returns the length of h (>= 1). h may hold elen + flen components; h must not alias e or f.
inline int sum(int elen, const double* e, int flen, const double* f, double* h) {
  int ei = 0, fi = 0, hi = 0;
  double q;
  auto next = [&]() {
    if (fi >= flen || (ei < elen && std::abs(e[ei]) < std::abs(f[fi]))) return e[ei++];
    return f[fi++];
  };
  q = next();
  while (ei < elen || fi < flen) {
    double qn, hh;
    two_sum(q, next(), qn, hh);
    q = qn;
    if (hh != 0.0) h[hi++] = hh;
  }
  if (q != 0.0 || hi == 0) h[hi++] = q;
  return hi;
}

// h = b * e (zero components removed); h may hold 2 * elen components; returns its length.
inline int scale(int elen, const double* e, double b, double* h) {
  int hi = 0;
  double q, hh;
  two_product(e[0], b, q, hh);
  if (hh != 0.0) h[hi++] = hh;
  for (int i = 1; i < elen; ++i) {
    double p1, p0, s;
    two_product(e[i], b, p1, p0);
    two_sum(q, p0, s, hh);
    if (hh != 0.0) h[hi++] = hh;
    two_sum(p1, s, q, hh);
    if (hh != 0.0) h[hi++] = hh;
  }
  if (q != 0.0 || hi == 0) h[hi++] = q;
  return hi;
}

// h = e * f; h may hold 2 * elen * flen components, work needs 2 * elen * flen + 2 * elen
// (both distinct from e, f, h); returns the length of h.
inline int product(int elen, const double* e, int flen, const double* f, double* h, double* work) {
  int hlen = scale(elen, e, f[0], h);
  double* part = work;
  double* acc = work + 2 * elen;
  for (int j = 1; j < flen; ++j) {
    const int plen = scale(elen, e, f[j], part);
    const int alen = sum(hlen, h, plen, part, acc);
    for (int k = 0; k < alen; ++k) h[k] = acc[k];
    hlen = alen;
  }
  return hlen;
}

inline int sign_of(double x) {
  return x > 0 ? 1 : (x < 0 ? -1 : 0);
}

inline int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  // det = ax*by - ax*cy - cx*by - ay*bx + ay*cx + cy*bx, every product exact
  double p[6][2];
  two_product(ax, by, p[0][1], p[0][0]);
  two_product(-ax, cy, p[1][1], p[1][0]);
  two_product(-cx, by, p[2][1], p[2][0]);
  two_product(-ay, bx, p[3][1], p[3][0]);
  two_product(ay, cx, p[4][1], p[4][0]);
  two_product(cy, bx, p[5][1], p[5][0]);
  double s1[4], s2[4], s3[4], t[8], u[12];
  const int n1 = sum(2, p[0], 2, p[1], s1);
  const int n2 = sum(2, p[2], 2, p[3], s2);
  const int n3 = sum(2, p[4], 2, p[5], s3);
  const int nt = sum(n1, s1, n2, s2, t);
  const int nu = sum(nt, t, n3, s3, u);
  return sign_of(u[nu - 1]);
}

inline int incircle_exact(double ax, double ay, double bx, double by, double cx, double cy,
                          double dx, double dy) {
  double adx[2], ady[2], bdx[2], bdy[2], cdx[2], cdy[2];
  two_diff(ax, dx, adx[1], adx[0]);
  two_diff(ay, dy, ady[1], ady[0]);
  two_diff(bx, dx, bdx[1], bdx[0]);
  two_diff(by, dy, bdy[1], bdy[0]);
  two_diff(cx, dx, cdx[1], cdx[0]);
  two_diff(cy, dy, cdy[1], cdy[0]);
  // zero-eliminated 2-component differences
  auto compact = [](double* e) {
    if (e[0] == 0.0) {
      e[0] = e[1];
      return 1;
    }
    return 2;
  };
  const int lax = compact(adx), lay = compact(ady), lbx = compact(bdx), lby = compact(bdy),
            lcx = compact(cdx), lcy = compact(cdy);
  double work[64];
  // lift_i = dx_i^2 + dy_i^2 (<= 16 components); cross_i = the 2x2 minor (<= 16)
  auto lift = [&](const double* x, int lx, const double* y, int ly, double* out) {
    double xx[8], yy[8];
    const int nx = product(lx, x, lx, x, xx, work);
    const int ny = product(ly, y, ly, y, yy, work);
    return sum(nx, xx, ny, yy, out);
  };
  auto minor = [&](const double* x1, int l1, const double* y2, int l2, const double* x2, int l3,
                   const double* y1, int l4, double* out) {
    // x1*y2 - x2*y1
    double p[8], q[8];
    const int np = product(l1, x1, l2, y2, p, work);
    const int nq = product(l3, x2, l4, y1, q, work);
    for (int k = 0; k < nq; ++k) q[k] = -q[k];
    return sum(np, p, nq, q, out);
  };
  double la[16], lb[16], lc[16], ma[16], mb[16], mc[16];
  const int nla = lift(adx, lax, ady, lay, la);
  const int nlb = lift(bdx, lbx, bdy, lby, lb);
  const int nlc = lift(cdx, lcx, cdy, lcy, lc);
  const int nma = minor(bdx, lbx, cdy, lcy, cdx, lcx, bdy, lby, ma);  // bdx*cdy - cdx*bdy
  const int nmb = minor(cdx, lcx, ady, lay, adx, lax, cdy, lcy, mb);  // cdx*ady - adx*cdy
  const int nmc = minor(adx, lax, bdy, lby, bdx, lbx, ady, lay, mc);  // adx*bdy - bdx*ady
  double ta[512], tb[512], tc[512], big_work[2 * 16 * 16 + 2 * 16];
  const int na = product(nla, la, nma, ma, ta, big_work);
  const int nb = product(nlb, lb, nmb, mb, tb, big_work);
  const int nc = product(nlc, lc, nmc, mc, tc, big_work);
  double ab[1024], abc[1536];
  const int nab = sum(na, ta, nb, tb, ab);
  const int n = sum(nab, ab, nc, tc, abc);
  return sign_of(abc[n - 1]);
}

}  // namespace expansion
}  // namespace detail

/// Orientation of the points a, b, c: +1 if they are counter-clockwise (c lies to the left of
/// the directed line a→b), -1 if clockwise, 0 if collinear; exact for finite double inputs.
/// \param a, b, c points as `{x, y}` arrays
inline int orient2d(const double* a, const double* b, const double* c) {
  using namespace detail::expansion;
  const double detleft = (a[0] - c[0]) * (b[1] - c[1]);
  const double detright = (a[1] - c[1]) * (b[0] - c[0]);
  const double det = detleft - detright;
  double detsum;
  if (detleft > 0) {
    if (detright <= 0) return sign_of(det);
    detsum = detleft + detright;
  } else if (detleft < 0) {
    if (detright >= 0) return sign_of(det);
    detsum = -detleft - detright;
  } else {
    return sign_of(det);
  }
  const double bound = kOrientBound * detsum;
  if (det >= bound || -det >= bound) return sign_of(det);
  return orient2d_exact(a[0], a[1], b[0], b[1], c[0], c[1]);
}

/// In-circle test: +1 if d lies strictly inside the circle through a, b, c, -1 if strictly
/// outside, 0 if the four points are cocircular, for counter-clockwise a, b, c (the sign is
/// reversed for clockwise ones); exact for finite double inputs.
/// \param a, b, c, d points as `{x, y}` arrays
inline int incircle(const double* a, const double* b, const double* c, const double* d) {
  using namespace detail::expansion;
  const double adx = a[0] - d[0], ady = a[1] - d[1];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1];
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  const double det =
      alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * alift +
                           (std::abs(cdxady) + std::abs(adxcdy)) * blift +
                           (std::abs(adxbdy) + std::abs(bdxady)) * clift;
  const double bound = kInCircleBound * permanent;
  if (det > bound || -det > bound) return sign_of(det);
  return incircle_exact(a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]);
}

}  // namespace loft

#endif  // LOFT_REPAIR_ROBUST_PREDICATES_HPP
