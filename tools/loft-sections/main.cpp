// loft-sections: reconstruction of a multi-labelled domain from cross-sections (dissertation
// 2.4), growing stage by stage. Part 1 runs up to the tetrahedral mesh (--until mesh): it reads
// and checks the input, reports its consistency along plane-plane lines, builds the plane
// arrangement and the conforming tet mesh, labels the plane vertices and checks every plane.
//
// loft-sections INPUT -o OUTDIR [flags]. Exit codes: 0 done, 1 bad input or a failed run, 2 a
// bad command line (one line naming the flag), 3 the per-plane check failed, 4 the selection
// missed its topology constraints. Progress only on a terminal (docs/concepts.md §10).
#include <sys/stat.h>
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "candidates_stage.hpp"
#include "common/tool_support.hpp"
#include "loft/core/version.hpp"
#include "loft/io/contour.hpp"
#include "loft/sections.hpp"
#ifdef LOFT_HAVE_TETGEN
#include "loft/adapters/tetgen_mesher.hpp"  // AGPL, only when built with loft::tetgen
#endif
#include "selection_stage.hpp"

namespace {
using Clock = std::chrono::steady_clock;

std::string g_mesher = "native";  // --mesher
bool g_quiet = false;             // --quiet: no progress and no notes on stderr
// progress on stderr: one bar per stage, only when stderr is a terminal and not --quiet
loft_tool::Progress g_progress(false);
void progress(const char* stage, double fraction) {
  if (g_progress.enabled()) g_progress.callback()(stage, fraction);
}

// the mesh stage with the mesher of --mesher (tetgen: --resolution is the refinement base)
loft::SectionMeshing<double> mesh_stage(const loft::PlaneArrangement<double>& arr,
                                        const loft::SectionInput<double>& input,
                                        const loft::NativeMesherParams<double>& mp, int rounds,
                                        int threads) {
#ifdef LOFT_HAVE_TETGEN
  if (g_mesher == "tetgen") {
    loft::TetgenMesherParams<double> tp;
    tp.resolution = mp.resolution;
    return loft::mesh_and_check(arr, input, loft::TetgenMesher<double>(tp), rounds, threads);
  }
#endif
  return loft::mesh_and_check(arr, input, loft::NativeMesher<double>(mp), rounds, threads);
}
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

nlohmann::json topology_json(const loft::LabelTopology& t) {  // per label: holes per component
  nlohmann::json j = nlohmann::json::array();
  for (const auto& comps : t.labels) {
    nlohmann::json l = nlohmann::json::array();
    for (const auto& c : comps) l.push_back(c.holes);
    j.push_back(l);
  }
  return j;
}

// a colour per label (label 0 grey)
void label_colour(int l, int rgb[3]) {
  static const int pal[8][3] = {{180, 180, 180}, {228, 26, 28}, {55, 126, 184}, {77, 175, 74},
                                {152, 78, 163},  {255, 127, 0}, {166, 86, 40},  {247, 129, 191}};
  for (int c = 0; c < 3; ++c) rgb[c] = l < 0 ? 0 : pal[l % 8][c];
}

// the plane triangles, vertices coloured by label (ASCII PLY)
void write_planes_ply(const std::string& file, const loft::SectionMesh<double>& m) {
  std::ofstream f(file);
  if (!f) throw loft::IoError(file, 0, "cannot open the file for writing");
  f << "ply\nformat ascii 1.0\nelement vertex " << m.num_vertices()
    << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
       "property uchar green\nproperty uchar blue\nproperty int label\nelement face "
    << m.plane_triangles.rows() << "\nproperty list uchar int vertex_indices\nproperty int plane\n"
    << "end_header\n";
  char buf[160];
  for (int v = 0; v < m.num_vertices(); ++v) {
    int rgb[3];
    label_colour(m.vertex_label(v), rgb);
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %d %d %d %d\n", m.V(v, 0), m.V(v, 1), m.V(v, 2),
                  rgb[0], rgb[1], rgb[2], m.vertex_label(v));
    f << buf;
  }
  for (Eigen::Index t = 0; t < m.plane_triangles.rows(); ++t)
    f << "3 " << m.plane_triangles(t, 0) << " " << m.plane_triangles(t, 1) << " "
      << m.plane_triangles(t, 2) << " " << m.triangle_plane(t) << "\n";
  if (!f) throw loft::IoError(file, 0, "write failed");
}

// the tetrahedra as a legacy VTK unstructured grid, with the cell of each tet and the label of
// each vertex (-1: free)
void write_tets_vtk(const std::string& file, const loft::SectionMesh<double>& m) {
  std::ofstream f(file);
  if (!f) throw loft::IoError(file, 0, "cannot open the file for writing");
  f << "# vtk DataFile Version 3.0\nloft-sections tet mesh\nASCII\nDATASET UNSTRUCTURED_GRID\n"
    << "POINTS " << m.num_vertices() << " double\n";
  char buf[128];
  for (int v = 0; v < m.num_vertices(); ++v) {
    std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", m.V(v, 0), m.V(v, 1), m.V(v, 2));
    f << buf;
  }
  f << "CELLS " << m.num_tets() << " " << 5L * m.num_tets() << "\n";
  for (int t = 0; t < m.num_tets(); ++t)
    f << "4 " << m.T(t, 0) << " " << m.T(t, 1) << " " << m.T(t, 2) << " " << m.T(t, 3) << "\n";
  f << "CELL_TYPES " << m.num_tets() << "\n";
  for (int t = 0; t < m.num_tets(); ++t) f << "10\n";
  f << "CELL_DATA " << m.num_tets() << "\nSCALARS cell int 1\nLOOKUP_TABLE default\n";
  for (int t = 0; t < m.num_tets(); ++t) f << m.tet_cell(t) << "\n";
  f << "POINT_DATA " << m.num_vertices() << "\nSCALARS label int 1\nLOOKUP_TABLE default\n";
  for (int v = 0; v < m.num_vertices(); ++v) f << m.vertex_label(v) << "\n";
  if (!f) throw loft::IoError(file, 0, "write failed");
}

int run(const std::string& in, const std::string& outdir, const std::string& stats_file,
        const loft::NativeMesherParams<double>& mp, int rounds, const std::string& until,
        const candidates_stage::Options& co, const selection_stage::Options& so, int threads) {
  const auto t0 = Clock::now();
  progress("read", 0);
  const auto input = loft::validate_sections_input(loft::read_contour<double>(in), {}, in);
  const auto consistency = loft::section_consistency(input);
  loft::require_consistent(consistency, in);
  const auto t1 = Clock::now();
  progress("read", 1);
  progress("arrangement", 0);
  loft::PlaneArrangement<double> arr;
  arr.compute(input);
  const auto t2 = Clock::now();
  progress("arrangement", 1);
  // mesh, label, check, and refine where the check fails
  progress(g_mesher == "tetgen" ? "mesh (tetgen)" : "mesh", 0);
  const auto meshing = mesh_stage(arr, input, mp, rounds, threads);
  progress(g_mesher == "tetgen" ? "mesh (tetgen)" : "mesh", 1);
  const auto& fallback = meshing.mesh.crossing_fallback;
  if (fallback.active && !g_quiet) {  // a note, not an error: the mesh is valid without them
    g_progress.break_line();
    std::string planes;
    for (int k : fallback.planes) planes += (planes.empty() ? "" : ", ") + std::to_string(k);
    std::fprintf(stderr,
                 "loft-sections: note: TetGen could not embed the %d crossing points of planes "
                 "%s on the arrangement edges (%s); meshed without them\n",
                 fallback.points, planes.c_str(), fallback.reason.c_str());
  }
  progress("write", 0);
  const auto& mesh = meshing.mesh;
  const auto& checks = meshing.checks;
  const auto t4 = Clock::now();
  write_planes_ply(outdir + "/planes.ply", mesh);
  write_tets_vtk(outdir + "/tets.vtk", mesh);
  const auto t5 = Clock::now();
  progress("write", 1);
  g_progress.break_line();
  candidates_stage::Result cand;  // part 2: only on a mesh that passed the per-plane check
  const bool candidates = (until == "candidates" || until == "selection") && meshing.ok();
  if (candidates) cand = candidates_stage::run(arr, mesh, co, threads);
  selection_stage::Result sel;  // part 3
  const bool selected = until == "selection" && candidates;
  if (selected) sel = selection_stage::run(cand.net, cand.cells, so, input.num_labels);
  if (!stats_file.empty()) {
    nlohmann::json j;
    j["planes"] = input.num_planes();
    j["num_labels"] = input.num_labels;
    // `labels`: the label count until the selection runs, which replaces it by the achieved
    // topology (issue 12 vs. issue 16; docs/sections.md, "STATS schema")
    j["labels"] = input.num_labels;
    j["mesher"] = {{"name", g_mesher},
                   {"crossing_fallback",
                    {{"active", fallback.active},
                     {"planes", fallback.planes},
                     {"points", fallback.points},
                     {"reason", fallback.reason}}}};
    j["cells"] = arr.cells().size();
    j["tets"] = mesh.num_tets();
    j["vertices"] = mesh.num_vertices();
    j["resolution"] = mp.resolution;
    j["label_conflicts"] = mesh.label_conflicts;
    j["refinement"] = {{"rounds", meshing.rounds},
                       {"curve_resolution", meshing.curve_resolution},
                       {"planes", meshing.refined_planes}};
    // per cell, the labels on its boundary; counted per set
    std::vector<std::set<int>> cell_labels(arr.cells().size());
    for (int t = 0; t < mesh.num_tets(); ++t)
      for (int i = 0; i < 4; ++i) {
        const int l = mesh.vertex_label(mesh.T(t, i));
        if (l >= 0) cell_labels[std::size_t(mesh.tet_cell(t))].insert(l);
      }
    std::map<std::string, int> per_set;
    for (const auto& s : cell_labels) {
      std::string key;
      for (int l : s) key += (key.empty() ? "" : ",") + std::to_string(l);
      ++per_set[key];
    }
    j["cells_per_label_set"] = per_set;
    nlohmann::json pc = nlohmann::json::array();
    for (const auto& c : checks)
      pc.push_back({{"plane", c.plane},
                    {"ok", c.ok},
                    {"input", topology_json(c.input)},
                    {"mesh", topology_json(c.mesh)},
                    {"differing_labels", c.differing},
                    {"place", c.place}});
    j["plane_check"] = pc;
    nlohmann::json lines = nlohmann::json::array();
    for (const auto& l : consistency.lines)
      lines.push_back({{"planes", {l.plane_a, l.plane_b}},
                       {"crossings", {l.crossings_a, l.crossings_b}},
                       {"max_disagreement", l.max_length},
                       {"consistent", l.consistent()}});
    j["consistency"] = {{"consistent", consistency.consistent()},
                        {"tolerance", consistency.tolerance},
                        {"max_disagreement", consistency.max_length()},
                        {"lines", lines}};
    j["timings_s"] = {{"read", seconds(t0, t1)},   {"arrangement", seconds(t1, t2)},
                      {"mesh", meshing.time_mesh}, {"labelling", meshing.time_labelling},
                      {"write", seconds(t4, t5)},  {"total", seconds(t0, Clock::now())}};
    if (candidates) candidates_stage::add_stats(j, cand, co);
    if (selected) selection_stage::add_stats(j, sel);
    std::ofstream f(stats_file);
    if (!f) throw loft::IoError(stats_file, 0, "cannot open the file for writing");
    f << j.dump(2) << "\n";
    if (!f) throw loft::IoError(stats_file, 0, "write failed");
  }
  try {
    loft::require_plane_check(meshing, in);
  } catch (const loft::Error& e) {
    std::fprintf(stderr, "loft-sections: %s\n", e.what());
    return 3;
  }
  if (selected && !sel.sel.constraints_met) {  // STATS is written
    std::fprintf(stderr, "loft-sections: %s\n", selection_stage::unmet_message(sel).c_str());
    return 4;
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  const loft_tool::Tool tool = [] {
    loft_tool::Tool t("loft-sections");
    t.map_field("loft::NativeMesherParams::resolution", "--resolution");
    t.map_field("loft::CandidateParams::density", "--density");
    return t;
  }();
  CLI::App app{
      "loft-sections: multi-labelled reconstruction from cross-sections (Huang 2019, "
      "ch. 2.4); part 1, up to the tetrahedral mesh"};
  app.footer(
      "exit codes: 0 done, 1 bad input or a failed run, 2 a bad command line (one line naming "
      "the flag), 3 the per-plane check failed, 4 the selection missed its topology constraints "
      "(STATS is written)");
  std::string in, outdir, until = "mesh", mesher = "native", stats;
  loft::NativeMesherParams<double> mp;
  mp.curve_resolution = 0;  // refinement only where the per-plane check fails
  int threads = 0, rounds = 2;
  bool quiet = false;
  app.add_option("input,-i,--input", in, "input .contour file (INPUT; -i INPUT also works)")
      ->required();
  app.add_option("-o,--output", outdir, "output folder (created if missing)")->required();
  app.add_option("--until", until, "last stage to run: mesh (default), candidates or selection");
  app.add_option("--mesher", mesher,
                 "tetrahedral mesher: native (default) or tetgen (AGPL; only when built with it)");
  app.add_option("--resolution", mp.resolution, "lattice cubes along the longest box side");
  app.add_option("--refine-rounds", rounds,
                 "local refinement rounds where the per-plane check fails (default 2)");
  app.add_option("--stats", stats, "write counters and timings as JSON");
  app.add_option("--threads", threads,
                 "worker threads (0: all cores): labelling of the mesh, candidates");
  candidates_stage::Options co;
  candidates_stage::add_options(app, co);
  selection_stage::Options so;
  selection_stage::add_options(app, so);
  app.add_flag("-q,--quiet", quiet,
               "no progress on stderr (drawn only when stderr is a terminal; errors are printed)");
  tool.add_version_flag(app);
  if (const int rc = tool.parse_command_line(app, argc, argv); rc >= 0) return rc;
  g_mesher = mesher;
  g_quiet = quiet;
  g_progress = loft_tool::Progress(!quiet && loft_tool::stderr_is_terminal());
  try {
    // Every flag value is checked before the input is read: a bad one is a usage error (exit 2,
    // one line naming the flag). A --topology file that cannot be read is an input error (1).
    if (const int rc = tool.check_flags([&] {
          if (until != "mesh" && until != "candidates" && until != "selection")
            throw loft::InvalidInput(
                "--until",
                "stage '" + until + "' is not implemented yet (mesh, candidates, selection)");
          selection_stage::check(so);             // --topology, --constrain, --pin
          candidates_stage::params(co, threads);  // checks --rays and --density
#ifndef LOFT_HAVE_TETGEN
          if (mesher == "tetgen")
            throw loft::InvalidInput(
                "--mesher", "this build has no TetGen (configure with -DLOFT_WITH_TETGEN=ON)");
#endif
          if (mesher != "native" && mesher != "tetgen")
            throw loft::InvalidInput("--mesher",
                                     "unknown mesher '" + mesher + "' (native, tetgen)");
          if (threads < 0) throw loft::InvalidInput("--threads", "must be >= 0");
          if (rounds < 0) throw loft::InvalidInput("--refine-rounds", "must be >= 0");
          mp.check();
        });
        rc >= 0)
      return rc;
    ::mkdir(outdir.c_str(), 0755);
    struct stat st;
    if (::stat(outdir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      throw loft::IoError(outdir, 0, "cannot create the output folder");
    return run(in, outdir, stats, mp, rounds, until, co, so, threads);
  } catch (const std::exception& e) {
    return tool.report_error(e, &g_progress);
  }
}
