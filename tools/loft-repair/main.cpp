// loft-repair: repairs an inconsistent curve network on non-parallel planes (dissertation ch. 3).
//
// loft-repair INPUT -o OUTPUT [flags] (`-i INPUT` is an alias). Exit codes: 0 consistent, 1 bad
// input or a failed run, 2 a bad command line (one line naming the flag), 3 inconsistent
// vertices left. Progress is drawn on stderr only when it is a terminal (docs/concepts.md §10).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#ifdef LOFT_REPAIR_WITH_CGAL
#include "loft/adapters/cgal_triangulation.hpp"
#endif
#include "common/tool_support.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair.hpp"
#include "loft/repair/native_triangulation.hpp"
#include "loft/repair/qp/admm_qp.hpp"
#include "loft/repair/repair_report.hpp"
#include "loft/repair/topology_sites.hpp"

namespace {
// The triangulator chosen by --triangulator, dispatched at run time so that the pipeline is
// instantiated once per QP backend: loft's own (default, MIT) or, in a build with CGAL, the
// CGAL adapter (GPL-3) as a cross-check.
struct ToolTriangulator {
  bool cgal = false;
  double shape_bound = 0.125;
  loft::PlanarTriangulation<double> operator()(const Eigen::Matrix<double, Eigen::Dynamic, 2>& p,
                                               const Eigen::Matrix<int, Eigen::Dynamic, 2>& s,
                                               double max_area) const {
#ifdef LOFT_REPAIR_WITH_CGAL
    if (cgal) return loft::CgalTriangulator{shape_bound}(p, s, max_area);
#endif
    return loft::NativeTriangulator{shape_bound}(p, s, max_area);
  }
};

// per label, the hole counts of its components (sorted)
nlohmann::json topology_json(const loft::LabelTopology& t) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& comps : t.labels) {
    nlohmann::json l = nlohmann::json::array();
    for (const auto& c : comps) l.push_back(c.holes);
    j.push_back(l);
  }
  return j;
}

nlohmann::json pairs_json(const std::vector<std::pair<int, int>>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : v) j.push_back({{"plane", p.first}, {"label", p.second}});
  return j;
}

// What the report (--stats) compares with the input: the repaired network, or, for the test of
// the report's fallback only (tool_test.cpp), a copy in which plane LOFT_REPAIR_TEST_OPEN_CURVE
// lost its first curve edge (an open curve, the defect of issue 14 part 2). The written files
// are never affected.
loft::CurveNetwork<double> report_output(const loft::CurveNetwork<double>& result) {
  const char* v = std::getenv("LOFT_REPAIR_TEST_OPEN_CURVE");
  if (!v || !*v) return result;
  const long k = std::strtol(v, nullptr, 10);
  if (k < 0 || k >= long(result.planes.size())) return result;
  auto out = result;
  auto& p = out.planes[std::size_t(k)];
  if (p.edges.rows() < 2) return out;
  const Eigen::Index n = p.edges.rows() - 1;
  p.edges = Eigen::MatrixX2i(p.edges.bottomRows(n));
  p.labels = Eigen::MatrixX2i(p.labels.bottomRows(n));
  return out;
}

// the topology sites of a repair (loft::TopologySiteAnalysis)
template <class Backend, class Repair>
nlohmann::json sites_json(const Repair& repair, const loft::RepairParams<double>& params) {
  loft::TopologySiteParams<double> sp;
  sp.threads = params.threads;
  loft::TopologySiteAnalysis<double, Backend> a;
  a.compute(repair, sp);
  nlohmann::json j;
  j["changed"] = pairs_json(a.changed());
  j["energy_repair"] = a.energy_repair();
  j["reconstruction_error"] = a.reconstruction_error();
  nlohmann::json sites = nlohmann::json::array();
  for (const auto& s : a.sites()) {
    nlohmann::json ev = nlohmann::json::array();
    for (const auto& e : s.evidence)
      ev.push_back({{"line", e.line},
                    {"planes",
                     {repair.discretization().lines[std::size_t(e.line)].plane_a,
                      repair.discretization().lines[std::size_t(e.line)].plane_b}},
                    {"other_plane", e.other_plane},
                    {"distance", e.distance},
                    {"this_input", e.this_runs},
                    {"other_input", e.other_runs},
                    {"output", e.output_runs},
                    {"disagreements", e.disagreements},
                    {"pattern", e.pattern}});
    const auto& cf = s.counterfactual;
    nlohmann::json cfj = {{"pinned", cf.pinned},
                          {"pin_labels", cf.pin_labels},
                          {"feasible", cf.feasible},
                          {"energy_repair", cf.energy_repair},
                          {"flips", cf.flips},
                          {"inconsistent", cf.inconsistent},
                          {"changed", pairs_json(cf.changed)},
                          {"new_changes", pairs_json(cf.new_changes)},
                          {"extended_changed", pairs_json(cf.extended_changed)}};
    cfj["energy"] = std::isfinite(cf.energy) ? nlohmann::json(cf.energy) : nlohmann::json();
    const auto& k = s.keep;
    nlohmann::json kj = {{"computed", k.computed},
                         {"constrained", k.constrained},
                         {"flips", k.flips},
                         {"runs", k.runs},
                         {"keeps", k.keeps},
                         {"inconsistent", k.inconsistent},
                         {"changed", pairs_json(k.changed)}};
    kj["energy"] = std::isfinite(k.energy) ? nlohmann::json(k.energy) : nlohmann::json();
    sites.push_back(
        {{"plane", s.plane},
         {"label", s.label},
         {"side", loft::to_string(s.side)},
         {"event", loft::to_string(s.event)},
         {"vertices", s.vertices.size()},
         {"position", {s.position(0), s.position(1), s.position(2)}},
         {"nearest_inconsistent", s.nearest_inconsistent},
         {"inconsistent_distance",
          s.nearest_inconsistent >= 0 ? nlohmann::json(s.inconsistent_distance) : nlohmann::json()},
         {"evidence", ev},
         {"counterfactual", cfj},
         {"keep", kj},
         {"verdict", loft::to_string(s.verdict)},
         {"reason", s.reason},
         {"summary", s.summary}});
  }
  j["sites"] = sites;
  return j;
}

// What the command line asks of a run besides the parameters.
struct RunOptions {
  std::string out, obj, stats;  // -o, --obj, --stats
  std::string backend;          // --qp
  bool keep_topology = true;    // not --allow-topology-changes
  bool site_analysis = false;   // --site-analysis (into STATS.json)
};

template <class Backend>
int run(const loft::CurveNetwork<double>& net, const loft::RepairParams<double>& params,
        const RunOptions& ro, const ToolTriangulator& triangulator, const loft_tool::Tool& tool,
        loft_tool::Progress& progress) {
  const std::string& out = ro.out;
  const std::string& obj = ro.obj;
  const std::string& stats_file = ro.stats;
  const bool keep_topology = ro.keep_topology;
  loft::CurveNetworkRepair<double, ToolTriangulator, Backend> repair(triangulator);
  repair.compute(net, params);
  const double energy_plain = repair.stats().energy_final;
  loft::KeepTopologyResult kept;
  double time_keep = 0;
  if (keep_topology) {
    const auto k0 = std::chrono::steady_clock::now();
    loft::TopologySiteParams<double> sp;
    sp.threads = params.threads;
    kept = loft::keep_unforced_topology(repair, net, params, sp);
    time_keep = std::chrono::duration<double>(std::chrono::steady_clock::now() - k0).count();
  }
  const auto& s = repair.stats();
  loft::write_contour(out, repair.result());
  if (!obj.empty()) loft::write_contour_obj(obj, repair.result());
  progress.break_line();
  if (!stats_file.empty()) {
    // The report and the site analysis (--site-analysis) are optional: if either fails, the
    // repaired network is already written, so the run keeps the repair's exit code; the failure
    // is one warning line on stderr and a `report_error` / `topology_sites_error` field in
    // STATS.json.
    auto warn = [&](const char* what, const std::exception& e) {
      tool.warning(std::string(what) + " failed, the repair is written: " + e.what(), &progress);
    };
    nlohmann::json j;
    j["planes"] = s.planes;
    j["labels"] = s.labels;
    j["vertices"] = s.vertices;
    j["intersection_vertices"] = s.intersection_vertices;
    j["reduced_set"] = s.reduced_set;
    j["inconsistent_before"] = s.inconsistent_before;
    j["inconsistent_after"] = s.inconsistent_after;
    j["energy_initial"] = s.energy_initial;
    j["energy_final"] = s.energy_final;
    j["iterations"] = s.iterations;
    j["qp_solves"] = s.qp_solves;
    j["runs"] = s.runs;
    j["unshared_line_points"] = s.unshared_line_points;
    j["line_crossings"] = s.line_crossings;
    j["line_edges_skipped"] = s.line_edges_skipped;
    j["boundary_labels_kept"] = s.boundary_labels_kept;
    j["qp_backend"] = ro.backend;
    j["triangulator"] = triangulator.cgal ? "cgal" : "native";
    j["diagonal"] = loft::curve_network_diagonal(net);
    j["step"] = params.step;
    j["max_area"] = params.max_area;
    j["lambda"] = params.lambda;
    const auto r0 = std::chrono::steady_clock::now();
    try {
      const auto report = loft::repair_report(net, report_output(repair.result()), s.labels);
      nlohmann::json planes = nlohmann::json::array();
      std::string partial;
      for (std::size_t k = 0; k < report.planes.size(); ++k) {
        const auto& pr = report.planes[k];
        nlohmann::json pj = {{"plane", k},
                             {"hausdorff", pr.hausdorff},
                             {"topology_before", topology_json(pr.before)},
                             {"topology_after", topology_json(pr.after)},
                             {"changed", pr.changed()},
                             {"changed_labels", pr.changed_labels}};
        if (!pr.topology_known()) {
          pj["topology_error"] = pr.topology_error;
          partial += (partial.empty() ? "" : "; ") + std::string("plane ") + std::to_string(k) +
                     ": " + pr.topology_error;
        }
        planes.push_back(std::move(pj));
      }
      j["topology_changes"] = report.topology_changes;
      j["max_hausdorff"] = report.max_hausdorff;
      j["planes_report"] = planes;
      j["report_complete"] = report.complete();
      if (!report.complete()) {
        // the topology of some planes is unknown: the rest of the report stands
        j["report_partial"] = "topology unknown on " + std::to_string(report.topology_unknown) +
                              " plane(s): " + partial;
        tool.warning("the report (--stats planes_report) is partial, the repair is written: " +
                         j["report_partial"].get<std::string>(),
                     &progress);
      }
    } catch (const std::exception& e) {
      warn("the report (--stats planes_report)", e);
      j["report_error"] = e.what();
    }
    const double time_report =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    j["energy_plain"] = energy_plain;  // of the repair before keep_unforced_topology
    if (keep_topology)
      j["keep_topology"] = {{"rounds", kept.rounds},
                            {"kept_sites", kept.kept_sites},
                            {"fixed_labels", kept.fixed.size()},
                            {"changed", pairs_json(kept.changed)},
                            {"unforced", pairs_json(kept.unforced)}};
    j["timings_s"] = {{"preprocess", s.time_preprocess},
                      {"initial", s.time_initial},
                      {"update", s.time_update},
                      {"output", s.time_output},
                      {"total", s.time_total},
                      {"keep_topology", time_keep},
                      {"report", time_report}};
    if (ro.site_analysis) {  // only on request: it re-solves the repair per site
      const auto t0 = std::chrono::steady_clock::now();
      try {
        j["topology_sites"] = sites_json<Backend>(repair, params);
      } catch (const std::exception& e) {
        warn("the topology site analysis (--site-analysis topology_sites)", e);
        j["topology_sites_error"] = e.what();
      }
      j["timings_s"]["sites"] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    loft_tool::write_json(stats_file, j);
  }
  return s.inconsistent_after == 0 ? 0 : 3;
}
}  // namespace

int main(int argc, char** argv) {
  const loft_tool::Tool tool = [] {
    loft_tool::Tool t("loft-repair");
    t.map_field("loft::RepairParams::lambda", "--lambda");
    t.map_field("loft::RepairParams::step", "--step");
    t.map_field("loft::RepairParams::max_area", "--max-area");
    t.map_field("loft::RepairParams::eta", "--eta");
    t.map_field("loft::RepairParams::max_iterations", "--max-iter");
    t.map_field("loft::RepairParams::max_vertices", "--max-vertices");
    t.map_field("loft::RelativeSizes::step", "--step-fraction");
    t.map_field("loft::RelativeSizes::max_area", "--area-fraction");
    return t;
  }();
  CLI::App app{
      "loft-repair: make curve networks on non-parallel planes consistent (Huang 2019, ch. 3)"};
  std::string in, tri = "native";
  RunOptions ro;
  ro.backend = "active-set";
  loft::RepairParams<double> params;
  bool quiet = false;
  double shape_bound = 0.125;
  loft::RelativeSizes<double> rel;
  double step = 0, max_area = 0;
  app.footer(
      "D is the bounding-box diagonal of all curve vertices of the input: without --step and "
      "--max-area the discretisation follows the input's size (step 0.01 D, area 1e-4 D^2), "
      "whatever its unit. The published parameters of the shipped inputs are Bermano: --step "
      "0.5 --max-area 1 --lambda 0.005 --shape-bound 0, newliver: --step 0.03 --max-area 0.001 "
      "--lambda 0.005. By default the repair is followed by keep_unforced_topology (the "
      "topology changes that consistency does not force are undone by a re-repair); "
      "--allow-topology-changes skips it.\n"
      "exit codes: 0 consistent, 1 bad input or a failed run, 2 a bad command line (one line "
      "naming the flag), 3 the output still has inconsistent vertices");
  app.add_option("input,-i,--input", in, "input .contour file (INPUT; -i INPUT also works)")
      ->required();
  app.add_option("-o,--output", ro.out, "output .contour file")->required();
  app.add_option("--lambda", params.lambda,
                 "weight lambda > 0 of the magnitude term (eq. 3.2; absolute, not scaled with D)")
      ->capture_default_str();
  auto* step_opt = app.add_option(
      "--step", step,
      "sampling step along intersection lines, in input units (default: see --step-fraction)");
  auto* step_rel =
      app.add_option("--step-fraction", rel.step, "without --step: the step as a fraction of D")
          ->capture_default_str();
  auto* area_opt =
      app.add_option("--max-area", max_area,
                     "largest triangle area, in squared input units, <= 0: none (default: see "
                     "--area-fraction)");
  auto* area_rel = app.add_option("--area-fraction", rel.max_area,
                                  "without --max-area: the largest area as a fraction of D^2, <= "
                                  "0: none")
                       ->capture_default_str();
  step_opt->excludes(step_rel);
  area_opt->excludes(area_rel);
  app.add_option("--eta", params.eta, "fraction of line vertices added to the reduced set")
      ->capture_default_str();
  app.add_option("--max-iter", params.max_iterations, "greedy label flips at most per run")
      ->capture_default_str();
  app.add_option("--threads", params.threads, "worker threads (0: all cores)")
      ->capture_default_str();
  app.add_option("--max-vertices", params.max_vertices,
                 "stop with an error (exit 1) when the plane meshes get more vertices than "
                 "this, all planes together (0: no limit; a resource limit for untrusted input)")
      ->capture_default_str();
  app.add_option("--qp", ro.backend, "QP backend")
      ->check(CLI::IsMember({"active-set", "admm"}))
      ->capture_default_str();
  app.add_option("--obj", ro.obj, "write the repaired curves as OBJ polylines");
  auto* stats_opt = app.add_option(
      "--stats", ro.stats,
      "write the run's counters and timings, and the comparison of input and output per plane "
      "(Hausdorff distance, topology), as JSON");
  app.add_flag("--site-analysis", ro.site_analysis,
               "also analyse every topology change (loft::TopologySiteAnalysis: forced or not, "
               "re-solving the repair per site) into the --stats file (topology_sites)")
      ->needs(stats_opt);
#ifdef LOFT_REPAIR_WITH_CGAL
  app.add_option("--triangulator", tri,
                 "plane triangulator: native (loft's own, MIT) or cgal (the GPL-3 CGAL adapter, "
                 "a cross-check)")
      ->check(CLI::IsMember({"native", "cgal"}))
      ->capture_default_str();
#else
  app.add_option("--triangulator", tri,
                 "plane triangulator: native (loft's own, MIT; this build has no CGAL)")
      ->check(CLI::IsMember({"native"}))
      ->capture_default_str();
#endif
  app.add_option("--shape-bound", shape_bound,
                 "mesh shape bound sin^2 of the smallest angle (0.125 ~ 20.7 degrees; 0: no "
                 "quality refinement; native: at most 0.25)")
      ->capture_default_str();
  bool keep_topology = false, allow_changes = false;
  app.add_flag("--region-moves", params.region_moves,
               "greedy: also grow/shrink labels over whole planes (stronger, slower search)");
  auto* keep_opt = app.add_flag(
      "--keep-topology", keep_topology,
      "the default: repair again keeping the topology changes that consistency does not force");
  auto* allow_opt = app.add_flag(
      "--allow-topology-changes", allow_changes,
      "the dissertation's plain repair (3.4.2) without the re-repair: faster, but it keeps the "
      "topology changes of the greedy's local minimum (see docs/repair.md)");
  keep_opt->excludes(allow_opt);
  app.add_flag("-q,--quiet", quiet,
               "no progress on stderr (drawn only when stderr is a terminal; errors and warnings "
               "are printed)");
  tool.add_version_flag(app);
  if (const int rc = tool.parse_command_line(app, argc, argv); rc >= 0) return rc;
  loft_tool::Progress progress(!quiet && loft_tool::stderr_is_terminal());
  try {
    // Every flag value is checked before the input is read: a bad one is a usage error (exit 2,
    // one line naming the flag). Without --step / --max-area the sizes follow the input; the
    // check then stands in a valid value for them.
    if (const int rc = tool.check_flags([&] {
          rel.check();
          loft::RepairParams<double> given = params;
          given.step = *step_opt ? step : 1.0;
          given.max_area = *area_opt ? max_area : 0.0;
          given.check();
          if (!(shape_bound >= 0) || !std::isfinite(shape_bound))
            throw loft::InvalidInput("--shape-bound", "must be >= 0 and finite");
          if (tri == "native" && shape_bound > 0.25)
            throw loft::InvalidInput("--shape-bound",
                                     "must be at most 0.25 with --triangulator native");
          if (params.threads < 0) throw loft::InvalidInput("--threads", "must be >= 0");
        });
        rc >= 0)
      return rc;
    params.progress = progress.callback();
    const auto net = loft::read_contour<double>(in);
    // sizes relative to the input unless given in input units
    params = loft::with_relative_sizes(params, net, rel);
    if (*step_opt) params.step = step;
    if (*area_opt) params.max_area = max_area;
    params.check();
    const ToolTriangulator triangulator{tri == "cgal", shape_bound};
    ro.keep_topology = !allow_changes;
    const int rc =
        ro.backend == "admm"
            ? run<loft::AdmmQp<double>>(net, params, ro, triangulator, tool, progress)
            : run<loft::ActiveSetQp<double>>(net, params, ro, triangulator, tool, progress);
    progress.break_line();
    if (rc != 0) std::fprintf(stderr, "loft-repair: some vertices are still inconsistent\n");
    return rc;
  } catch (const std::exception& e) {
    return tool.report_error(e, &progress);
  }
}
