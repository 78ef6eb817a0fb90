// loft-vipss: VIPSS (dissertation ch. 4) from the command line. Reads unoriented points (.xyz or
// .ply), computes the VIPSS normals and implicit function, and writes a closed, oriented mesh
// (3D: .ply or .obj) or closed polylines (2D: .obj or .svg), optional oriented points
// (*_normal.ply) and a JSON record of the run. See docs/vipss.md ("Usage").
//
// Exit codes: 0 done, 1 bad input (one-line message on stderr), 2 usage error (one line naming
// the flag). Progress is drawn on stderr only when it is a terminal.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "common/tool_support.hpp"
#include "loft/io.hpp"
#include "loft/surface.hpp"
#include "loft/vipss.hpp"

namespace {

struct Options {
  std::string input, output, normals, stats;
  double lambda = 0;
  int grid = 100, threads = 0;
  bool no_surface = false, quiet = false, ascii = false, full_grid = false;
};

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

struct SurfaceSummary {
  bool computed = false;
  long vertices = 0, faces = 0, polylines = 0;
  int components = 0;
  std::vector<int> genus;
  std::vector<long> component_faces;
  bool closed = false, manifold = false, oriented = false, hit_limit = false;
  std::size_t evaluations = 0;
  double seconds = 0;
};

template <int Dim>
int run(const Options& o, const loft::PointSet& ps, loft::VipssParams<double> vp,
        loft_tool::Progress& progress) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const loft::ProgressCallback cb = progress.callback();

  Eigen::Matrix<double, Eigen::Dynamic, Dim> P = ps.points;
  vp.progress = cb;
  loft::Vipss<Dim, double> vipss;
  vipss.compute(P, vp);

  if (!o.normals.empty())
    loft::write_ply_points(o.normals, P, vipss.normals(),
                           o.ascii ? loft::PlyFormat::Ascii : loft::PlyFormat::BinaryLittleEndian);

  SurfaceSummary sum;
  if (!o.no_surface) {
    loft::SurfaceParams<double> sp;
    sp.resolution = o.grid;
    sp.threads = o.threads;
    sp.progress = cb;
    if (o.full_grid) sp.mode = loft::SurfaceMode::FullGrid;
    loft::SurfaceStats st;
    const std::string ext = lower_extension(o.output);
    if constexpr (Dim == 3) {
      const auto mesh = loft::marching_cubes(vipss.function(), P, sp, &st);
      const auto T = loft::mesh_topology(mesh.vertices, mesh.faces);
      if (ext == ".obj")
        loft::write_obj(o.output, mesh.vertices, mesh.faces);
      else
        loft::write_ply(o.output, mesh.vertices, mesh.faces,
                        o.ascii ? loft::PlyFormat::Ascii : loft::PlyFormat::BinaryLittleEndian);
      sum.vertices = static_cast<long>(mesh.vertices.rows());
      sum.faces = static_cast<long>(mesh.faces.rows());
      sum.components = T.components;
      sum.genus = T.genus;
      sum.component_faces = T.component_faces;
      sum.closed = T.closed;
      sum.manifold = T.manifold;
      sum.oriented = T.oriented;
    } else {
      const auto curves = loft::marching_squares(vipss.function(), P, sp, &st);
      if (ext == ".svg")
        loft::write_svg(o.output, curves.vertices, curves.lines);
      else
        loft::write_obj_lines(o.output, curves.vertices, curves.lines);
      sum.vertices = static_cast<long>(curves.vertices.rows());
      sum.polylines = static_cast<long>(curves.lines.size());
      sum.components = static_cast<int>(curves.lines.size());
      sum.closed = curves.closed();
      sum.manifold = true;  // each vertex has one incoming and one outgoing segment
      sum.oriented = true;
    }
    sum.computed = true;
    sum.hit_limit = st.hit_limit;
    sum.evaluations = st.evaluations;
    sum.seconds = st.seconds;
  }
  progress.break_line();
  const double total = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto& tm = vipss.timings();

  if (!o.stats.empty()) {
    using loft_tool::json_number;
    nlohmann::json j;
    j["input"] = o.input;
    j["points"] = P.rows();
    j["dimension"] = Dim;
    j["lambda"] = json_number(o.lambda);
    j["energy"] = json_number(vipss.energy());
    j["iterations"] = vipss.iterations();
    j["info"] = loft::to_string(vipss.info());
    j["grid"] = o.grid;
    j["threads"] = o.threads;
    j["timings_s"] = {
        {"build_h", json_number(tm.build_h)},   {"init", json_number(tm.init)},
        {"optimize", json_number(tm.optimize)}, {"build_function", json_number(tm.build_function)},
        {"vipss", json_number(tm.total)},       {"surface", json_number(sum.seconds)},
        {"total", json_number(total)}};
    if (!sum.computed) {
      j["surface"] = nullptr;
    } else {
      nlohmann::json sj;
      sj["output"] = o.output;
      sj["vertices"] = sum.vertices;
      if (Dim == 3)
        sj["faces"] = sum.faces;
      else
        sj["polylines"] = sum.polylines;
      sj["components"] = sum.components;
      sj["genus"] = sum.genus;
      if (Dim == 3) sj["component_faces"] = sum.component_faces;
      sj["closed"] = sum.closed;
      sj["manifold"] = sum.manifold;
      sj["oriented"] = sum.oriented;
      sj["walk_hit_limit"] = sum.hit_limit;
      sj["evaluations"] = sum.evaluations;
      j["surface"] = sj;
    }
    loft_tool::write_json(o.stats, j);
  }
  if (!o.quiet) {
    std::fprintf(stderr, "loft-vipss: %ld points (%dD), energy %.10g, %d iterations, vipss %.3f s",
                 static_cast<long>(P.rows()), Dim, static_cast<double>(vipss.energy()),
                 vipss.iterations(), tm.total);
    if (vipss.info() != loft::Info::Success)
      std::fprintf(stderr, " (%s: an iteration cap was hit)", loft::to_string(vipss.info()));
    if (sum.computed) {
      std::fprintf(stderr, ", surface %.3f s: %ld vertices, %s %d component(s)", sum.seconds,
                   sum.vertices, sum.closed ? "closed," : "OPEN,", sum.components);
      if (Dim == 3) {
        std::fprintf(stderr, " genus");
        for (int g : sum.genus) std::fprintf(stderr, " %d", g);
      }
    }
    std::fprintf(stderr, "\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const loft_tool::Tool tool = [] {
    loft_tool::Tool t("loft-vipss");
    t.map_field("loft::VipssParams::lambda", "--lambda");
    t.map_field("loft::VipssParams::threads", "--threads");
    t.map_field("loft::SurfaceParams::resolution", "--grid");
    return t;
  }();
  CLI::App app{
      "loft-vipss: VIPSS normals and implicit function of unoriented points (Huang 2019, ch. 4), "
      "then its zero level set: a closed, oriented triangle mesh (3D, OUTPUT .ply or .obj) or "
      "closed polylines (2D, OUTPUT .obj or .svg)."};
  app.footer(
      "exit codes: 0 done, 1 bad input or a failed run, 2 a bad command line (one line naming "
      "the flag)");
  Options o;
  app.add_option("input,-i,--input", o.input, "unoriented points, .xyz or .ply (INPUT)")
      ->required();
  app.add_option("-o,--output", o.output,
                 "mesh (3D: .ply or .obj) or polylines (2D: .obj or .svg) to write; required "
                 "unless --no-surface");
  app.add_option("--lambda", o.lambda,
                 "smoothing parameter lambda >= 0 in input units (0: interpolation)")
      ->capture_default_str();
  app.add_option("--grid", o.grid, "grid cells along the longest side of the padded box")
      ->check(CLI::Range(2, 2000))
      ->capture_default_str();
  app.add_option("--normals", o.normals, "write the oriented points x y z nx ny nz (.ply)");
  app.add_option("--stats", o.stats, "write counts, energy, timings and mesh topology as JSON");
  app.add_flag("--no-surface", o.no_surface, "skip surfacing (normals / stats only)");
  app.add_flag("--full-grid", o.full_grid,
               "scan the whole grid instead of following the surface from the points");
  app.add_flag("--ascii", o.ascii, "write ASCII PLY instead of binary little-endian");
  app.add_option("--threads", o.threads, "threads (0: all cores)")->capture_default_str();
  app.add_flag("-q,--quiet", o.quiet, "no progress and no summary");
  tool.add_version_flag(app);
  if (const int rc = tool.parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (o.output.empty() && !o.no_surface) {
    tool.usage_error("missing -o OUTPUT (or --no-surface)");
    return loft_tool::kUsage;
  }
  if (!o.output.empty()) {
    const std::string e = lower_extension(o.output);
    if (e != ".ply" && e != ".obj" && e != ".svg") {
      tool.usage_error("-o: OUTPUT must end in .ply or .obj (3D), .obj or .svg (2D)");
      return loft_tool::kUsage;
    }
  }
  loft_tool::Progress progress(!o.quiet && loft_tool::stderr_is_terminal());
  try {
    // Parameters are checked before any input is read, so that a bad flag value is a usage error
    // (exit 2, one line naming the flag).
    loft::VipssParams<double> vp;
    vp.lambda = o.lambda;
    vp.threads = o.threads;
    if (const int rc = tool.check_flags([&] {
          vp.check();
          loft::SurfaceParams<double> sp;
          sp.resolution = o.grid;
          sp.check();
        });
        rc >= 0)
      return rc;

    const std::string ext = lower_extension(o.input);
    loft::PointSet ps;
    if (ext == ".ply")
      ps = loft::read_ply_points(o.input);
    else if (ext == ".xyz" || ext == ".txt" || ext == ".csv")
      ps = loft::read_xyz(o.input);
    else
      throw loft::IoError(o.input, 0, "unknown input format (expected .xyz or .ply)");
    if (!o.quiet)
      for (const auto& n : ps.notes) std::fprintf(stderr, "loft-vipss: note: %s\n", n.c_str());
    const std::string oext = lower_extension(o.output);
    if (ps.dimension() == 3) {
      if (!o.no_surface && oext == ".svg")
        throw loft::InvalidInput(o.output, "3D input: write the mesh as .ply or .obj, not .svg");
      return run<3>(o, ps, vp, progress);
    }
    if (ps.dimension() == 2) {
      if (!o.no_surface && oext == ".ply")
        throw loft::InvalidInput(o.output, "2D input: write the curves as .obj or .svg, not .ply");
      return run<2>(o, ps, vp, progress);
    }
    throw loft::InvalidInput(o.input, "points have dimension " + std::to_string(ps.dimension()) +
                                          "; loft-vipss handles 2D and 3D input");
  } catch (const std::exception& e) {  // one line, exit 1
    return tool.report_error(e, &progress);
  }
}
