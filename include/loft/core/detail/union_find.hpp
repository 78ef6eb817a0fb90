/// \file
/// \brief `loft::detail::UnionFind`: disjoint sets with path halving, the one union-find of loft
/// (surface, topology, sections, repair, vipss). Not public API.
#ifndef LOFT_CORE_DETAIL_UNION_FIND_HPP
#define LOFT_CORE_DETAIL_UNION_FIND_HPP

#include <cstddef>
#include <vector>

namespace loft {
namespace detail {

/// Disjoint-set forest over `[0, n)` with index type `I`. Which element represents a set is
/// part of the contract (callers number components by their representatives): `unite(a, b)`
/// makes the representative of `b` the one of the union, `unite_to_smaller` the smaller of the
/// two representatives (so a set's representative is its smallest element).
template <class I>
struct BasicUnionFind {
  std::vector<I> p;  ///< parent of each element (a representative is its own parent)
  explicit BasicUnionFind(std::size_t n = 0) { reset(n); }
  /// `n` singletons `{0} … {n−1}` (keeps the storage).
  void reset(std::size_t n) {
    p.resize(n);
    for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<I>(i);
  }
  /// Adds the singleton `{size()}` and returns its element.
  I add() {
    p.push_back(static_cast<I>(p.size()));
    return p.back();
  }
  /// Number of elements.
  std::size_t size() const noexcept { return p.size(); }
  /// Representative of `x`'s set.
  I find(I x) {
    while (p[static_cast<std::size_t>(x)] != x) {
      p[static_cast<std::size_t>(x)] = p[static_cast<std::size_t>(p[static_cast<std::size_t>(x)])];
      x = p[static_cast<std::size_t>(x)];
    }
    return x;
  }
  /// Merges the sets of `a` and `b`; the representative of `b` represents the union.
  /// \return true if they were different sets
  bool unite(I a, I b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    p[static_cast<std::size_t>(a)] = b;
    return true;
  }
  /// Merges the sets of `a` and `b`; the smaller representative represents the union.
  /// \return true if they were different sets
  bool unite_to_smaller(I a, I b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a < b)
      p[static_cast<std::size_t>(b)] = a;
    else
      p[static_cast<std::size_t>(a)] = b;
    return true;
  }
};

/// The union-find over `int` elements.
using UnionFind = BasicUnionFind<int>;

}  // namespace detail
}  // namespace loft

#endif  // LOFT_CORE_DETAIL_UNION_FIND_HPP
