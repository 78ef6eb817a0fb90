/// \file
/// \brief `loft::TopologyConstraints`: the topology a user asks of some labels of a
/// reconstruction from cross-sections (dissertation 2.4) — per constrained label, the number of
/// connected surfaces that bound it and the genus of each. Plain data; the readers of the
/// published program's protocol file and of the command-line form are in
/// `loft/io/topology_protocol.hpp`, the selection that meets them in
/// `loft/sections/selection.hpp`.
#ifndef LOFT_CURVES_TOPOLOGY_CONSTRAINTS_HPP
#define LOFT_CURVES_TOPOLOGY_CONSTRAINTS_HPP

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "loft/core/error.hpp"

namespace loft {

/// The genus entry that accepts any genus.
inline constexpr int kAnyGenus = -1;

/// The constraint on one label: one entry per connected surface bounding the label's region
/// (a region with a cavity has two), each the genus that surface must have or `kAnyGenus`.
/// The entries form a multiset (their order does not matter). Empty `genera` means the label
/// is free: neither the number of its surfaces nor their genera are constrained.
struct LabelConstraint {
  int label = 0;            ///< the global label, >= 0
  std::vector<int> genera;  ///< one entry per bounding surface, >= 0 or `kAnyGenus`; empty = free

  /// Whether the label is free (no constraint at all).
  bool free() const { return genera.empty(); }
  /// The number of bounding surfaces asked for (0 when free).
  int components() const { return static_cast<int>(genera.size()); }
  /// The constraint as text in the command-line form, e.g. `"2=0,0"`, `"4=-1"`, `"3=free"`.
  std::string to_string() const {
    std::string s = std::to_string(label) + "=";
    if (genera.empty()) return s + "free";
    for (std::size_t i = 0; i < genera.size(); ++i) s += (i ? "," : "") + std::to_string(genera[i]);
    return s;
  }
};

/// The constraints on a set of labels; labels not listed are free.
struct TopologyConstraints {
  /// The label count of the data they were written for (the length of a protocol file's first
  /// line), or -1 when unknown (constraints from the command line).
  int num_labels = -1;
  /// The constrained labels, ascending and unique, none of them free.
  std::vector<LabelConstraint> labels;

  /// Whether no label is constrained.
  bool empty() const { return labels.empty(); }
  /// The constraint of `label`, or nullptr when it is free.
  const LabelConstraint* find(int label) const {
    for (const LabelConstraint& c : labels)
      if (c.label == label) return &c;
    return nullptr;
  }
  /// Sets the constraint of `c.label`, replacing any earlier one; a free `c` removes it. Genus
  /// entries are kept sorted ascending (`kAnyGenus` first).
  /// \throws loft::InvalidInput if the label is negative or an entry is below -1
  void set(LabelConstraint c) {
    if (c.label < 0)
      throw InvalidInput("TopologyConstraints::set",
                         "label " + std::to_string(c.label) + " is negative");
    for (int g : c.genera)
      if (g < kAnyGenus)
        throw InvalidInput("TopologyConstraints::set", "label " + std::to_string(c.label) +
                                                           ": genus " + std::to_string(g) +
                                                           " is below -1 (-1 = any genus)");
    std::sort(c.genera.begin(), c.genera.end());
    auto it = std::lower_bound(labels.begin(), labels.end(), c.label,
                               [](const LabelConstraint& a, int l) { return a.label < l; });
    const bool present = it != labels.end() && it->label == c.label;
    if (c.free()) {
      if (present) labels.erase(it);
    } else if (present) {
      *it = std::move(c);
    } else {
      labels.insert(it, std::move(c));
    }
  }
};

}  // namespace loft

#endif  // LOFT_CURVES_TOPOLOGY_CONSTRAINTS_HPP
