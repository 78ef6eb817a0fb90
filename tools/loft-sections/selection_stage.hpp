// loft-sections, part 3: the selection stage (--until selection): topology constraints from a
// protocol file (--topology) and the command line (--constrain, which overrides the file per
// label), pins (--pin), the dynamic program of dissertation 2.4.2 and its STATS entries.
#ifndef LOFT_TOOLS_SECTIONS_SELECTION_STAGE_HPP
#define LOFT_TOOLS_SECTIONS_SELECTION_STAGE_HPP

#include <CLI/CLI.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "loft/io/topology_protocol.hpp"
#include "loft/sections/selection.hpp"

namespace selection_stage {

/// The options of the stage.
struct Options {
  std::string topology;                // --topology PROTOCOL.txt
  std::vector<std::string> constrain;  // --constrain L=G0,G1,... (repeatable)
  std::vector<std::string> pins;       // --pin CELL=RANK (repeatable)
};

inline void add_options(CLI::App& app, Options& o) {
  app.add_option("--topology", o.topology,
                 "topology constraints: a protocol file of the published program (first block)");
  app.add_option("--constrain", o.constrain,
                 "constrain a label: L=G0,G1,... (one genus per bounding surface, -1 = any), "
                 "L=free to drop a constraint of the file; repeatable");
  app.add_option("--pin", o.pins, "pin a cell to a candidate: CELL=RANK; repeatable");
}

/// Parses a pin `CELL=RANK`. \throws loft::InvalidInput naming the option
inline loft::CellPin parse_pin(const std::string& s) {
  const std::string where = "--pin '" + s + "'";
  const auto eq = s.find('=');
  int cell = 0, rank = 0;
  if (eq == std::string::npos || !loft::detail::protocol_int(s.substr(0, eq), cell) ||
      !loft::detail::protocol_int(s.substr(eq + 1), rank) || cell < 0 || rank < 0)
    throw loft::InvalidInput(where, "expected CELL=RANK with two non-negative integers");
  return {cell, rank};
}

/// The constraints: the protocol file (checked against `num_labels`, or not when -1), then every
/// --constrain in order. \throws loft::IoError naming the file line, loft::InvalidInput naming
/// the option
inline loft::TopologyConstraints constraints(const Options& o, int num_labels) {
  loft::TopologyConstraints tc;
  if (!o.topology.empty()) tc = loft::read_topology_protocol(o.topology, num_labels);
  for (const std::string& c : o.constrain) try {
      tc.set(loft::parse_label_constraint(c));
    } catch (const loft::InvalidInput& e) {  // name the flag: "--constrain '1=x'"
      throw loft::InvalidInput("--constrain '" + c + "'", e.message());
    }
  if (num_labels >= 0) {
    for (const auto& c : tc.labels)
      if (c.label >= num_labels)
        throw loft::InvalidInput("--constrain " + c.to_string(),
                                 "label " + std::to_string(c.label) + " is not in the input (" +
                                     std::to_string(num_labels) + " labels)");
    tc.num_labels = num_labels;
  }
  return tc;
}

/// Checks the option syntax before any work. \throws as `constraints` and `parse_pin`
inline void check(const Options& o) {
  constraints(o, -1);
  for (const auto& p : o.pins) parse_pin(p);
}

/// What the stage produced.
struct Result {
  loft::TopologyConstraints constraints;
  std::vector<loft::CellPin> pins;
  loft::SelectionResult sel;
  double time = 0;
};

/// Runs the selection on the candidates of every cell.
inline Result run(const loft::FrontierNetwork& net, const std::vector<loft::CellCandidates>& cells,
                  const Options& o, int num_labels) {
  Result r;
  r.constraints = constraints(o, num_labels);
  for (const auto& p : o.pins) r.pins.push_back(parse_pin(p));
  const auto t0 = std::chrono::steady_clock::now();
  loft::CandidateSelection sel(net, cells);
  r.sel = sel.solve(r.constraints, r.pins);
  r.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

inline nlohmann::json labels_json(const std::vector<loft::LabelSurfaces>& ls) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& l : ls) j[std::to_string(l.label)] = l.genera;
  return j;
}

/// Adds `picked_per_cell`, `labels` (achieved genera per label; it replaces the label count
/// that runs stopping earlier write there, which is also `num_labels` in every run),
/// `constraints_met`, `closest` (when not met), `dp_states_max`, `dp_front_max`, `selection`
/// (details) and `timings_s.selection`.
inline void add_stats(nlohmann::json& j, const Result& r) {
  const auto& s = r.sel;
  nlohmann::json constraints = nlohmann::json::object();
  for (const auto& c : r.constraints.labels) constraints[std::to_string(c.label)] = c.genera;
  nlohmann::json pins = nlohmann::json::array();
  for (const auto& p : r.pins) pins.push_back({p.cell, p.rank});
  j["picked_per_cell"] = s.picks;
  j["labels"] = labels_json(s.labels);
  j["constraints_met"] = s.constraints_met;
  if (!s.constraints_met) {
    nlohmann::json cl = nlohmann::json::array();
    for (const auto& c : s.closest)
      cl.push_back({{"distance", c.distance},
                    {"score", c.score},
                    {"labels", labels_json(c.labels)},
                    {"picks", c.picks}});
    j["closest"] = cl;
  }
  j["dp_states_max"] = s.dp_states_max;
  j["dp_front_max"] = s.dp_front_max;
  j["selection"] = {{"constraints", constraints},
                    {"pins", pins},
                    {"score", s.score},
                    {"distance", s.distance},
                    {"order", s.order},
                    {"fallback_cells", s.fallback_cells},
                    {"dp_states_total", s.dp_states_total},
                    {"dp_rounds", s.dp_rounds},
                    {"truncated", s.truncated}};
  j["timings_s"]["selection"] = r.time;
}

/// One line for stderr when the constraints are not met.
inline std::string unmet_message(const Result& r) {
  std::string m = "the constraints cannot be met by the candidates (";
  if (r.sel.closest.empty()) return m + "no topology found within the distance limit)";
  m += "closest distance " + std::to_string(r.sel.distance) + ":";
  for (const auto& l : r.sel.closest.front().labels) {
    m += " " + std::to_string(l.label) + "=";
    for (std::size_t i = 0; i < l.genera.size(); ++i)
      m += (i ? "," : "") + std::to_string(l.genera[i]);
    if (l.genera.empty()) m += "none";
  }
  return m + "; see closest in STATS; pins or scribbles may help)";
}

}  // namespace selection_stage

#endif  // LOFT_TOOLS_SECTIONS_SELECTION_STAGE_HPP
