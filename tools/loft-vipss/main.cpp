// loft-vipss: VIPSS (dissertation ch. 4) from the command line. Reads unoriented points (.xyz or
// .ply), computes the VIPSS normals and implicit function, and writes a closed, oriented mesh
// (3D: .ply or .obj) or closed polylines (2D: .obj or .svg), optional oriented points
// (*_normal.ply) and a JSON record of the run. See docs/vipss.md ("Usage").
//
// Exit codes: 0 done, 1 bad input (one-line message on stderr), 2 usage error.

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "loft/io.hpp"
#include "loft/surface.hpp"
#include "loft/vipss.hpp"

namespace {

bool g_bar_drawn = false;  // a progress line is on stderr without its newline yet

const char* kUsage =
    "usage: loft-vipss INPUT(.xyz|.ply) -o OUTPUT [options]\n"
    "\n"
    "Computes VIPSS normals and the implicit function of unoriented points, then the zero\n"
    "level set: a closed, oriented triangle mesh (3D, OUTPUT .ply or .obj) or closed polylines\n"
    "(2D, OUTPUT .obj or .svg).\n"
    "\n"
    "options:\n"
    "  -o, --output FILE     mesh / polylines to write (required unless --no-surface)\n"
    "  --lambda L            smoothing parameter lambda >= 0 (default 0: interpolation)\n"
    "  --grid N              grid cells along the longest side of the padded box (default 100)\n"
    "  --normals FILE.ply    write the oriented points x y z nx ny nz\n"
    "  --stats FILE.json     write counts, energy, timings and mesh topology as JSON\n"
    "  --no-surface          skip surfacing (normals / stats only)\n"
    "  --full-grid           scan the whole grid instead of following the surface from the points\n"
    "  --ascii               write ASCII PLY instead of binary little-endian\n"
    "  --threads T           threads (default 0: all cores)\n"
    "  --quiet               no progress bar and no summary\n"
    "  -h, --help            show this help\n"
    "\n"
    "exit codes: 0 done, 1 bad input, 2 usage error\n";

struct UsageError {
  std::string message;
};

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

double parse_number(const std::string& opt, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    throw UsageError{opt + " expects a number, got '" + s + "'"};
  return v;
}

int parse_int(const std::string& opt, const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < -1000000000L || v > 1000000000L)
    throw UsageError{opt + " expects an integer, got '" + s + "'"};
  return static_cast<int>(v);
}

Options parse(int argc, char** argv, bool& help) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError{a + " needs a value"};
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      help = true;
      return o;
    } else if (a == "-o" || a == "--output") {
      o.output = value();
    } else if (a == "--lambda") {
      o.lambda = parse_number(a, value());
      if (o.lambda < 0) throw UsageError{"--lambda must be >= 0"};
    } else if (a == "--grid") {
      o.grid = parse_int(a, value());
      if (o.grid < 2 || o.grid > 2000) throw UsageError{"--grid must be in [2, 2000]"};
    } else if (a == "--normals") {
      o.normals = value();
    } else if (a == "--stats") {
      o.stats = value();
    } else if (a == "--threads") {
      o.threads = parse_int(a, value());
      if (o.threads < 0) throw UsageError{"--threads must be >= 0"};
    } else if (a == "--no-surface") {
      o.no_surface = true;
    } else if (a == "--full-grid") {
      o.full_grid = true;
    } else if (a == "--ascii") {
      o.ascii = true;
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (a.size() > 1 && a[0] == '-') {
      throw UsageError{"unknown option " + a};
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 1)
    throw UsageError{positional.empty() ? "missing INPUT" : "more than one INPUT given"};
  o.input = positional[0];
  if (o.output.empty() && !o.no_surface) throw UsageError{"missing -o OUTPUT (or --no-surface)"};
  return o;
}

/// Progress bar on stderr, redrawn in place; only used when stderr is a terminal.
class ProgressBar {
 public:
  bool operator()(const std::string& stage, double fraction) {
    const int pct = static_cast<int>(std::lround(100 * std::clamp(fraction, 0.0, 1.0)));
    if (stage == m_stage && pct == m_pct) return true;
    if (stage != m_stage && !m_stage.empty()) std::fprintf(stderr, "\n");
    m_stage = stage;
    m_pct = pct;
    const int width = 30, fill = pct * width / 100;
    std::fprintf(stderr, "\r%-16s [%.*s%*s] %3d%%", stage.c_str(), fill,
                 "##############################", width - fill, "", pct);
    std::fflush(stderr);
    g_bar_drawn = true;
    return true;
  }
  void finish() {
    if (!m_stage.empty()) std::fprintf(stderr, "\n");
    m_stage.clear();
    g_bar_drawn = false;
  }

 private:
  std::string m_stage;
  int m_pct = -1;
};

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else
      out += c;
  }
  return out + "\"";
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
int run(const Options& o, const loft::PointSet& ps, bool show_bar) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  ProgressBar bar;
  loft::ProgressCallback cb;
  if (show_bar) cb = [&bar](const std::string& s, double f) { return bar(s, f); };

  Eigen::Matrix<double, Eigen::Dynamic, Dim> P = ps.points;
  loft::VipssParams<double> vp;
  vp.lambda = o.lambda;
  vp.threads = o.threads;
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
  if (show_bar) bar.finish();
  const double total = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto& tm = vipss.timings();

  if (!o.stats.empty()) {
    std::ostringstream j;
    j << "{\n  \"input\": " << json_string(o.input) << ",\n  \"points\": " << P.rows()
      << ",\n  \"dimension\": " << Dim << ",\n  \"lambda\": " << json_number(o.lambda)
      << ",\n  \"energy\": " << json_number(vipss.energy())
      << ",\n  \"iterations\": " << vipss.iterations() << ",\n  \"grid\": " << o.grid
      << ",\n  \"threads\": " << o.threads
      << ",\n  \"timings_s\": {\"build_h\": " << json_number(tm.build_h)
      << ", \"init\": " << json_number(tm.init) << ", \"optimize\": " << json_number(tm.optimize)
      << ", \"build_function\": " << json_number(tm.build_function)
      << ", \"vipss\": " << json_number(tm.total) << ", \"surface\": " << json_number(sum.seconds)
      << ", \"total\": " << json_number(total) << "},\n  \"surface\": ";
    if (!sum.computed) {
      j << "null";
    } else {
      j << "{\"output\": " << json_string(o.output) << ", \"vertices\": " << sum.vertices;
      if (Dim == 3)
        j << ", \"faces\": " << sum.faces;
      else
        j << ", \"polylines\": " << sum.polylines;
      j << ", \"components\": " << sum.components << ", \"genus\": [";
      for (std::size_t c = 0; c < sum.genus.size(); ++c) j << (c ? ", " : "") << sum.genus[c];
      j << "]";
      if (Dim == 3) {
        j << ", \"component_faces\": [";
        for (std::size_t c = 0; c < sum.component_faces.size(); ++c)
          j << (c ? ", " : "") << sum.component_faces[c];
        j << "]";
      }
      j << ", \"closed\": " << (sum.closed ? "true" : "false")
        << ", \"manifold\": " << (sum.manifold ? "true" : "false")
        << ", \"oriented\": " << (sum.oriented ? "true" : "false")
        << ", \"walk_hit_limit\": " << (sum.hit_limit ? "true" : "false")
        << ", \"evaluations\": " << sum.evaluations << "}";
    }
    j << "\n}\n";
    std::ofstream out(o.stats);
    if (!out) throw loft::IoError(o.stats, 0, "cannot open for writing");
    out << j.str();
    if (!out) throw loft::IoError(o.stats, 0, "write error");
  }
  if (!o.quiet) {
    std::fprintf(stderr, "loft-vipss: %ld points (%dD), energy %.10g, %d iterations, vipss %.3f s",
                 static_cast<long>(P.rows()), Dim, static_cast<double>(vipss.energy()),
                 vipss.iterations(), tm.total);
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
  Options o;
  try {
    bool help = false;
    o = parse(argc, argv, help);
    if (help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (!o.output.empty()) {
      const std::string e = lower_extension(o.output);
      if (e != ".ply" && e != ".obj" && e != ".svg")
        throw UsageError{"OUTPUT must end in .ply or .obj (3D), .obj or .svg (2D)"};
    }
  } catch (const UsageError& e) {
    std::fprintf(stderr, "loft-vipss: %s\n%s", e.message.c_str(),
                 "usage: loft-vipss INPUT(.xyz|.ply) -o OUTPUT [options]; see --help\n");
    return 2;
  }
  try {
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
    const bool bar = !o.quiet && isatty(STDERR_FILENO);
    const std::string oext = lower_extension(o.output);
    if (ps.dimension() == 3) {
      if (!o.no_surface && oext == ".svg")
        throw loft::InvalidInput(o.output, "3D input: write the mesh as .ply or .obj, not .svg");
      return run<3>(o, ps, bar);
    }
    if (ps.dimension() == 2) {
      if (!o.no_surface && oext == ".ply")
        throw loft::InvalidInput(o.output, "2D input: write the curves as .obj or .svg, not .ply");
      return run<2>(o, ps, bar);
    }
    throw loft::InvalidInput(o.input, "points have dimension " + std::to_string(ps.dimension()) +
                                          "; loft-vipss handles 2D and 3D input");
  } catch (const std::exception& e) {  // loft::Error and the rest: one line, exit code 1
    std::fprintf(stderr, "%sloft-vipss: %s\n", g_bar_drawn ? "\n" : "", e.what());
    return 1;
  }
}
