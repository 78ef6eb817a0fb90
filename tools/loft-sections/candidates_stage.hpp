// loft-sections, part 2: the per-cell candidates stage (--until candidates): the frontier
// network, the harmonic vector function of every cell (with scribbles), the enumeration of each
// cell's candidates, saving/loading them, and their STATS entries.
#ifndef LOFT_TOOLS_SECTIONS_CANDIDATES_STAGE_HPP
#define LOFT_TOOLS_SECTIONS_CANDIDATES_STAGE_HPP

#include <CLI/CLI.hpp>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "loft/sections/candidates.hpp"
#include "loft/sections/candidates_io.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/frontier.hpp"

namespace candidates_stage {

/// The options of the stage.
struct Options {
  std::string rays = "dissertation";  // dissertation | published
  int density = 0;                    // 0: b = 1 resp. d = 2
  std::string scribbles;              // file of "x y z label" lines
  std::string save;                   // --save-candidates
  std::string load;                   // --load-candidates
};

inline void add_options(CLI::App& app, Options& o) {
  app.add_option("--rays", o.rays,
                 "ray lattice of the enumeration: dissertation (root lattice, b = density, "
                 "default 1) or published (Multitopo's -d, d = density, default 2)");
  app.add_option("--density", o.density, "lattice density b or d (0: the lattice's default)");
  app.add_option("--scribbles", o.scribbles,
                 "labelled points 'x y z label', one per line, inside cells (Dirichlet "
                 "constraints of their cell's function)");
  app.add_option("--save-candidates", o.save, "write every cell's candidates to this file");
  app.add_option("--load-candidates", o.load,
                 "read the cells' candidates from this file instead of enumerating them");
}

/// \throws loft::InvalidInput naming the option
inline loft::CandidateParams params(const Options& o, int threads) {
  loft::CandidateParams p;
  if (o.rays == "dissertation")
    p.rays = loft::RayLattice::dissertation;
  else if (o.rays == "published")
    p.rays = loft::RayLattice::published;
  else
    throw loft::InvalidInput("--rays",
                             "unknown lattice '" + o.rays + "' (dissertation, published)");
  if (o.density < 0 || o.density > 64) throw loft::InvalidInput("--density", "must be in [0, 64]");
  if (!o.load.empty() && !o.scribbles.empty())
    throw loft::InvalidInput("--load-candidates", "cannot be combined with --scribbles");
  p.density = o.density;
  p.threads = threads;
  return p;
}

/// Reads a scribble file: one `x y z label` per line; blank lines and lines starting with '#'
/// are skipped. \throws loft::IoError naming the line
inline std::vector<loft::Scribble> read_scribbles(const std::string& file) {
  std::ifstream f(file);
  if (!f) throw loft::IoError(file, 0, "cannot open the file");
  std::vector<loft::Scribble> out;
  std::string line;
  long n = 0;
  while (std::getline(f, line)) {
    ++n;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    loft::Scribble s;
    std::string extra;
    if (!(ls >> s.point(0) >> s.point(1) >> s.point(2) >> s.label) || (ls >> extra))
      throw loft::IoError(file, n, "expected 'x y z label'");
    if (!s.point.allFinite()) throw loft::IoError(file, n, "the point is not finite");
    if (s.label < 0) throw loft::IoError(file, n, "the label must be >= 0");
    out.push_back(s);
  }
  return out;
}

/// What the stage produced.
struct Result {
  loft::FrontierNetwork net;
  std::vector<loft::CellField> fields;            // empty when loaded
  std::vector<loft::CellCandidates> cells;        // per cell
  std::vector<loft::CellEnumerationStats> stats;  // per cell (empty when loaded)
  int scribbles = 0;
  double time_fields = 0, time_enumeration = 0;
};

/// Runs the stage. \throws as the library, loft::InvalidInput if a loaded file does not fit
inline Result run(const loft::PlaneArrangement<double>& arr, const loft::SectionMesh<double>& mesh,
                  const Options& o, int threads) {
  using Clock = std::chrono::steady_clock;
  const loft::CandidateParams p = params(o, threads);
  Result r;
  const auto t0 = Clock::now();
  r.net = loft::frontier_network(arr, mesh);
  if (!o.load.empty()) {
    r.cells = loft::read_cell_candidates(o.load);
    if (r.cells.size() != arr.cells().size())
      throw loft::InvalidInput("--load-candidates",
                               o.load + " has " + std::to_string(r.cells.size()) +
                                   " cells, the arrangement " + std::to_string(arr.cells().size()));
    for (std::size_t c = 0; c < r.cells.size(); ++c) {
      if (r.cells[c].cell != int(c))
        throw loft::InvalidInput("--load-candidates",
                                 o.load + ": cell " + std::to_string(c) + " is out of order");
      for (const auto& l : r.cells[c].loops)
        for (int s : l.segments)
          if (s >= int(r.net.segments.size()))
            throw loft::InvalidInput("--load-candidates",
                                     o.load + ": cell " + std::to_string(c) +
                                         " refers to a frontier segment the mesh does not have "
                                         "(made with another mesh?)");
    }
    r.time_enumeration = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  }
  std::vector<loft::Scribble> scribbles;
  if (!o.scribbles.empty()) scribbles = read_scribbles(o.scribbles);
  r.scribbles = int(scribbles.size());
  for (std::size_t k = 0; k < scribbles.size(); ++k)
    if (arr.cell_of(scribbles[k].point) < 0)
      throw loft::InvalidInput(o.scribbles + ": scribble " + std::to_string(k + 1),
                               "lies outside the box");
  r.fields = loft::cell_fields(arr, mesh, r.net, scribbles, threads);
  const auto t1 = Clock::now();
  r.cells = loft::enumerate_cells(r.fields, r.net, p, &r.stats);
  const auto t2 = Clock::now();
  r.time_fields = std::chrono::duration<double>(t1 - t0).count();
  r.time_enumeration = std::chrono::duration<double>(t2 - t1).count();
  if (!o.save.empty()) loft::write_cell_candidates(o.save, r.cells);
  return r;
}

/// Adds `per_cell`, `frontier`, `rays` and the two timings to STATS.
inline void add_stats(nlohmann::json& j, const Result& r, const Options& o) {
  nlohmann::json cells = nlohmann::json::array();
  for (std::size_t c = 0; c < r.cells.size(); ++c) {
    const auto& cc = r.cells[c];
    bool fallback = false;
    for (const auto& k : cc.candidates) fallback = fallback || k.fallback;
    nlohmann::json e = {{"id", cc.cell},
                        {"labels", cc.labels},
                        {"loops", cc.loops.size()},
                        {"candidates", cc.candidates.size()},
                        {"fallback", fallback}};
    if (c < r.stats.size()) {
      e["rays"] = r.stats[c].rays;
      e["samples"] = r.stats[c].samples;
      e["dropped"] = r.stats[c].dropped;
      e["reanalyses"] = r.stats[c].reanalyses;
      e["seconds"] = r.stats[c].seconds;
    } else {
      e["rays"] = nullptr;
    }
    if (c < r.fields.size()) {
      e["tets"] = r.fields[c].T.rows();
      e["free_vertices"] = r.fields[c].num_free();
      e["scribble_vertices"] = r.fields[c].scribble_vertices.size();
    }
    cells.push_back(e);
  }
  j["per_cell"] = cells;
  j["frontier"] = {{"points", r.net.points.size()}, {"segments", r.net.segments.size()}};
  j["candidates"] = {{"rays", o.rays},
                     {"density", o.density},
                     {"loaded", !o.load.empty()},
                     {"scribbles", r.scribbles}};
  j["timings_s"]["fields"] = r.time_fields;
  j["timings_s"]["enumeration"] = r.time_enumeration;
}

}  // namespace candidates_stage

#endif  // LOFT_TOOLS_SECTIONS_CANDIDATES_STAGE_HPP
