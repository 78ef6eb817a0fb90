// Exact predicates (loft/repair/robust_predicates.hpp) against an independent exact evaluation:
// on integer coordinates (times a power of two) every determinant fits in __int128.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "loft/repair/robust_predicates.hpp"

namespace {
__extension__ typedef __int128 I128;
struct IPt {
  long long x, y;
};
int sgn128(I128 v) {
  return v > 0 ? 1 : (v < 0 ? -1 : 0);
}
I128 orient_exact_int(IPt a, IPt b, IPt c) {
  return I128(a.x - c.x) * I128(b.y - c.y) - I128(a.y - c.y) * I128(b.x - c.x);
}
// |coordinate differences| < 2^30: lifts < 2^61, minors < 2^61, each term < 2^122
I128 incircle_exact_int(IPt a, IPt b, IPt c, IPt d) {
  const I128 adx = a.x - d.x, ady = a.y - d.y, bdx = b.x - d.x, bdy = b.y - d.y, cdx = c.x - d.x,
             cdy = c.y - d.y;
  const I128 al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
  return al * (bdx * cdy - cdx * bdy) + bl * (cdx * ady - adx * cdy) + cl * (adx * bdy - bdx * ady);
}
std::array<double, 2> to_d(IPt p, double scale) {
  return {double(p.x) * scale, double(p.y) * scale};
}
double naive_orient(const double* a, const double* b, const double* c) {
  return (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
}
double naive_incircle(const double* a, const double* b, const double* c, const double* d) {
  const double adx = a[0] - d[0], ady = a[1] - d[1], bdx = b[0] - d[0], bdy = b[1] - d[1],
               cdx = c[0] - d[0], cdy = c[1] - d[1];
  return (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) +
         (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
         (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
}
int dsign(double v) {
  return v > 0 ? 1 : (v < 0 ? -1 : 0);
}
}  // namespace

TEST_CASE("predicates: orient2d is exact on near-collinear integer points",
          "[repair][predicates]") {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<long long> coord(-(1LL << 28), 1LL << 28);
  std::uniform_int_distribution<int> small(-3, 3), pw(-60, 60);
  int zeros = 0, checked = 0;
  for (int it = 0; it < 20000; ++it) {
    const IPt a{coord(rng), coord(rng)};
    const IPt d{coord(rng) >> 8, coord(rng) >> 8};
    const long long k = small(rng);
    // c = a + k * d (collinear), then perturbed by at most one unit
    IPt b{a.x + d.x, a.y + d.y}, c{a.x + k * d.x + small(rng) / 3, a.y + k * d.y + small(rng) / 3};
    const double s = std::ldexp(1.0, pw(rng));  // a power of two keeps the inputs exact
    const auto pa = to_d(a, s), pb = to_d(b, s), pc = to_d(c, s);
    const int want = sgn128(orient_exact_int(a, b, c));
    REQUIRE(loft::orient2d(pa.data(), pb.data(), pc.data()) == want);
    // the cyclic and swapped orders agree exactly
    REQUIRE(loft::orient2d(pb.data(), pc.data(), pa.data()) == want);
    REQUIRE(loft::orient2d(pb.data(), pa.data(), pc.data()) == -want);
    zeros += want == 0;
    ++checked;
  }
  CHECK(zeros > 1000);  // the degenerate case is exercised
  CHECK(checked == 20000);
}

TEST_CASE("predicates: orient2d where naive evaluation fails", "[repair][predicates]") {
  // p = (0.5 + i u, 0.5 + j u), u = 2^-53, against q = (12, 12), r = (24, 24): all three are
  // nearly collinear; times 2^53 the coordinates are integers and the sign is exact in __int128
  const double u = std::ldexp(1.0, -53);
  const double q[2] = {12, 12}, r[2] = {24, 24};
  const IPt qi{12LL << 53, 12LL << 53}, ri{24LL << 53, 24LL << 53};
  int naive_wrong = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const double p[2] = {0.5 + i * u, 0.5 + j * u};
      const IPt pi{(1LL << 52) + i, (1LL << 52) + j};
      const int want = sgn128(orient_exact_int(pi, qi, ri));
      REQUIRE(loft::orient2d(p, q, r) == want);
      naive_wrong += dsign(naive_orient(p, q, r)) != want;
    }
  CHECK(naive_wrong > 0);
}

TEST_CASE("predicates: incircle is exact on cocircular integer points", "[repair][predicates]") {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<long long> odd(1LL << 24, (1LL << 25) - 1),
      off(-(1LL << 26), 1LL << 26);
  std::uniform_int_distribution<int> pick(0, 11), pert(-1, 1), pw(-40, 40);
  // the 12 points of a circle of radius 5m with integer coordinates (3-4-5 triangles)
  const int base[12][2] = {{5, 0},  {4, 3},   {3, 4},   {0, 5},  {-3, 4}, {-4, 3},
                           {-5, 0}, {-4, -3}, {-3, -4}, {0, -5}, {3, -4}, {4, -3}};
  int naive_wrong = 0, zeros = 0;
  for (int it = 0; it < 5000; ++it) {
    const long long m = odd(rng) | 1, cx = off(rng), cy = off(rng);
    int k[4];
    for (int& x : k) x = pick(rng);
    std::sort(k, k + 3);  // a, b, c counter-clockwise around the circle (or degenerate)
    if (k[0] == k[1] || k[1] == k[2]) continue;
    IPt p[4];
    for (int t = 0; t < 4; ++t) p[t] = {cx + base[k[t]][0] * m, cy + base[k[t]][1] * m};
    if (it % 2) {  // perturb the fourth point by one unit
      p[3].x += pert(rng);
      p[3].y += pert(rng);
    }
    const double s = std::ldexp(1.0, pw(rng));
    const auto a = to_d(p[0], s), b = to_d(p[1], s), c = to_d(p[2], s), d = to_d(p[3], s);
    const int want = sgn128(incircle_exact_int(p[0], p[1], p[2], p[3]));
    REQUIRE(loft::incircle(a.data(), b.data(), c.data(), d.data()) == want);
    REQUIRE(loft::incircle(b.data(), c.data(), a.data(), d.data()) == want);
    REQUIRE(loft::incircle(b.data(), a.data(), c.data(), d.data()) == -want);
    zeros += want == 0;
    naive_wrong += dsign(naive_incircle(a.data(), b.data(), c.data(), d.data())) != want;
  }
  CHECK(zeros > 500);
  CHECK(naive_wrong > 0);  // rounding makes the naive determinant of cocircular points non-zero
}

TEST_CASE("predicates: random inputs agree with the integer evaluation", "[repair][predicates]") {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<long long> coord(-(1LL << 29) + 1, (1LL << 29) - 1);
  for (int it = 0; it < 20000; ++it) {
    IPt p[4];
    for (auto& x : p) x = {coord(rng), coord(rng)};
    const auto a = to_d(p[0], 1e0), b = to_d(p[1], 1), c = to_d(p[2], 1), d = to_d(p[3], 1);
    REQUIRE(loft::orient2d(a.data(), b.data(), c.data()) ==
            sgn128(orient_exact_int(p[0], p[1], p[2])));
    REQUIRE(loft::incircle(a.data(), b.data(), c.data(), d.data()) ==
            sgn128(incircle_exact_int(p[0], p[1], p[2], p[3])));
  }
}
