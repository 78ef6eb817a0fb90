/// \file
/// \brief `loft::detail::UnionFind`: disjoint sets with path halving, shared by the modules that
/// count components (surface, topology). Not public API.
#ifndef LOFT_CORE_DETAIL_UNION_FIND_HPP
#define LOFT_CORE_DETAIL_UNION_FIND_HPP

#include <cstddef>
#include <vector>

namespace loft {
namespace detail {

/// Disjoint-set forest over `[0, n)`.
struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(std::size_t n = 0) : p(n) {
    for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<int>(i);
  }
  /// Representative of `x`'s set.
  int find(int x) {
    while (p[static_cast<std::size_t>(x)] != x) {
      p[static_cast<std::size_t>(x)] = p[static_cast<std::size_t>(p[static_cast<std::size_t>(x)])];
      x = p[static_cast<std::size_t>(x)];
    }
    return x;
  }
  /// Merges the sets of `a` and `b`.
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) p[static_cast<std::size_t>(a)] = b;
  }
};

}  // namespace detail
}  // namespace loft

#endif  // LOFT_CORE_DETAIL_UNION_FIND_HPP
