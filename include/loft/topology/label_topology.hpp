/// \file
/// \brief `loft::label_topology`: per-label connected components and genus of a labelling
/// (dissertation 2.3.2 and 2.4: "the number of connected surface components that bound that
/// label as well as the genus for each component").
#ifndef LOFT_TOPOLOGY_LABEL_TOPOLOGY_HPP
#define LOFT_TOPOLOGY_LABEL_TOPOLOGY_HPP

#include <algorithm>
#include <array>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/simplicial_complex.hpp"
#include "loft/topology/detail/single_label_topology.hpp"
#include "loft/topology/topology_component.hpp"

namespace loft {

/// The topology of every label of a labelling: per label, its components sorted by
/// (genus, boundary loops, holes). Two labellings have the same topology (2.4.1: "number of
/// connected components and genus for each label") iff their `LabelTopology` compare equal.
struct LabelTopology {
  /// `n` lists, one per label: the components of that label.
  std::vector<std::vector<TopologyComponent>> labels;

  /// Number of components of `label`.
  int num_components(int label) const {
    return static_cast<int>(labels.at(static_cast<std::size_t>(label)).size());
  }
  /// The canonical signature: per label, the sorted (genus, boundary_loops, holes) triples.
  std::vector<std::vector<std::array<int, 3>>> signature() const {
    std::vector<std::vector<std::array<int, 3>>> s(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i)
      for (const auto& c : labels[i]) s[i].push_back({c.genus, c.boundary_loops, c.holes});
    return s;
  }
  /// Equal signatures.
  bool operator==(const LabelTopology& o) const { return signature() == o.signature(); }
  /// Not equal signatures.
  bool operator!=(const LabelTopology& o) const { return !(*this == o); }
  /// Lexicographic order of signatures (for maps and sorting).
  bool operator<(const LabelTopology& o) const { return signature() < o.signature(); }
  /// A short text such as `"0:[g0 g1] 1:[g0]"` (K = 3) or `"0:[h0] 1:[h2]"` (K = 2).
  std::string to_string(int K = 3) const {
    std::string out;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (i) out += ' ';
      out += std::to_string(i) + ":[";
      for (std::size_t k = 0; k < labels[i].size(); ++k) {
        if (k) out += ' ';
        const auto& c = labels[i][k];
        if (K == 3) {
          out += "g" + std::to_string(c.genus);
          if (c.boundary_loops) out += "b" + std::to_string(c.boundary_loops);
        } else {
          out += "h" + std::to_string(c.holes);
        }
      }
      out += ']';
    }
    return out;
  }
};

namespace detail {

/// The topology of every label of `L`: `single_label_topology` of each label, its members all
/// its vertices (every cell of the complex is visited at most once per label it carries).
inline LabelTopology label_topology_all(const SimplicialComplex& cx, const int* L, int n) {
  std::vector<std::vector<int>> members(static_cast<std::size_t>(n));
  for (int v = 0; v < cx.num_vertices(); ++v) members[static_cast<std::size_t>(L[v])].push_back(v);
  SingleLabelScratch sc;
  sc.init(cx);
  LabelTopology t;
  t.labels.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    t.labels[static_cast<std::size_t>(i)] =
        single_label_topology(cx, L, i, members[static_cast<std::size_t>(i)], sc);
  return t;
}

inline void check_topology_args(const SimplicialComplex& cx, const Eigen::VectorXi& L, int n,
                                const char* where) {
  if (L.size() != cx.num_vertices())
    throw InvalidInput(where, "labels have " + std::to_string(L.size()) + " entries, the complex " +
                                  std::to_string(cx.num_vertices()) + " vertices");
  if (n < 1) throw InvalidInput(where, "num_labels must be >= 1");
  for (Eigen::Index v = 0; v < L.size(); ++v)
    if (L(v) < 0 || L(v) >= n)
      throw InvalidInput(where, "label of vertex " + std::to_string(v) + " is " +
                                    std::to_string(L(v)) + ", outside [0, " + std::to_string(n) +
                                    ")");
}
}  // namespace detail

/// Per-label topology of the labelling `L` of the complex `cx` (see `TopologyComponent` for
/// what is counted for K = 2 and K = 3). Genus is computed per component, never from one global
/// Euler characteristic. A label with no vertex has no component. Runs in O(\#S) time.
///
/// \param cx the complex (K = 2 or 3)
/// \param L `#V` labels in `[0, num_labels)`
/// \param num_labels n
/// \throws loft::InvalidInput if `L` has the wrong size or a label out of range
inline LabelTopology label_topology(const SimplicialComplex& cx, const Eigen::VectorXi& L,
                                    int num_labels) {
  detail::check_topology_args(cx, L, num_labels, "loft::label_topology");
  return detail::label_topology_all(cx, L.data(), num_labels);
}

}  // namespace loft

#endif  // LOFT_TOPOLOGY_LABEL_TOPOLOGY_HPP
