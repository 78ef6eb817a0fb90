// ctest tools.loft_sections: runs the loft-sections executable on small networks it writes
// itself, checks the exit codes, the one-line errors on bad input and options, the output files
// and the fields of STATS.json.
//
// usage: loft-sections-tool-test <path to loft-sections> <work folder>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/tool_test_support.hpp"
#include "loft/core/version.hpp"
#include "loft/io/contour.hpp"

namespace {
using namespace loft_tool_test;  // check, failures, read_all, lines, run, run_on_tty

void expect_error(const std::string& tool, const std::string& dir, const std::string& args,
                  int expect, const std::string& what, const std::string& contains = "") {
  const Run r = run(tool, dir, args);
  check(r.code == expect, what + ": exit code " + std::to_string(r.code) + " (expected " +
                              std::to_string(expect) + ")");
  check(lines(r.err) == 1 && r.err.rfind("loft-sections: ", 0) == 0,
        what + ": stderr should be one 'loft-sections: ...' line, got [" + r.err + "]");
  if (!contains.empty())
    check(r.err.find(contains) != std::string::npos,
          what + ": stderr should mention '" + contains + "', got [" + r.err + "]");
}

// a square polygon plane: the square of side 1 at (u0, v0) in the plane of `axis` at `w`
loft::CurvePlane<double> square(int axis, double w, double u0, double v0, double side = 1) {
  loft::CurvePlane<double> p;
  p.normal = Eigen::Vector3d::Unit(axis);
  p.offset = w;
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  p.vertices.resize(4, 3);
  const double uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    p.vertices(i, axis) = w;
    p.vertices(i, a) = u0 + side * uv[i][0];
    p.vertices(i, b) = v0 + side * uv[i][1];
  }
  p.edges.resize(4, 2);
  p.labels.resize(4, 2);
  for (int i = 0; i < 4; ++i) {
    p.edges.row(i) << i, (i + 1) % 4;
    p.labels.row(i) << 1, 0;
  }
  return p;
}

// What a STATS.json file holds (a failed check and an empty object when it does not parse).
nlohmann::json parse_stats(const std::string& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_all(file));
  } catch (const std::exception& e) {
    check(false, file + " parses: " + e.what());
  }
  return j;
}

// The good input (good.contour, written by main) meshed: exit 0, no stderr, the output files and
// the fields of STATS.json.
void check_good_run(const std::string& tool, const std::string& dir) {
  const std::string out = dir + "/out";
  const Run r = run(tool, dir,
                    "\"" + dir + "/good.contour\" -o \"" + out + "\" --until mesh --resolution 8 " +
                        "--stats \"" + dir + "/stats.json\" --quiet");
  check(r.code == 0, "good input: exit code " + std::to_string(r.code) + " [" + r.err + "]");
  check(r.err.empty(), "good input: no stderr, got [" + r.err + "]");
  check(read_all(out + "/planes.ply").rfind("ply\n", 0) == 0, "planes.ply written");
  check(read_all(out + "/tets.vtk").find("UNSTRUCTURED_GRID") != std::string::npos,
        "tets.vtk written");
  nlohmann::json j = parse_stats(dir + "/stats.json");
  for (const char* key : {"planes", "num_labels", "cells", "tets", "vertices", "refinement",
                          "cells_per_label_set", "plane_check", "consistency", "timings_s"})
    check(j.contains(key), std::string("stats has ") + key);
  if (j.contains("cells")) {
    check(j["planes"] == 2, "2 planes");
    check(j["num_labels"] == 2, "2 labels");
    // before the selection `labels` is the label count too (issue 12); selection runs
    // replace it by the achieved topology (selection_tool_test.cpp)
    check(j.contains("labels") && j["labels"].is_number_integer() && j["labels"] == 2,
          "--until mesh: labels = the label count (2)");
    check(j.contains("mesher") && j["mesher"]["name"] == "native" &&
              j["mesher"]["crossing_fallback"]["active"] == false &&
              j["mesher"]["crossing_fallback"]["points"] == 0,
          "mesher: native, no crossing fallback");
    check(j["cells"] == 4, "4 cells (two orthogonal planes)");
    check(j["tets"].get<int>() > 6 * 8 * 8, "tets counted");
    check(j["consistency"]["consistent"] == true, "consistent");
    check(j["plane_check"].size() == 2 && j["plane_check"][0]["ok"] == true &&
              j["plane_check"][1]["ok"] == true,
          "plane check ok");
    // every cell touches both squares' curves: all four cells see labels 0 and 1
    check(j["cells_per_label_set"]["0,1"] == 4, "cells_per_label_set {0,1}: 4");
    for (const char* t : {"read", "arrangement", "mesh", "labelling", "total"})
      check(j["timings_s"].contains(t), std::string("timing ") + t);
  }
}

// Bad input: one line, exit 1 (`good`: the two squares, changed one way each).
void check_bad_input(const std::string& tool, const std::string& dir,
                     const loft::CurveNetwork<double>& good) {
  expect_error(tool, dir, "\"" + dir + "/missing.contour\" -o \"" + dir + "/o\"", 1, "missing file",
               "cannot open");
  {
    std::ofstream(dir + "/malformed.contour") << "2\n0 0 1 0\n4 4\n0 0 0\n1 0\n";
    expect_error(tool, dir, "\"" + dir + "/malformed.contour\" -o \"" + dir + "/o\"", 1,
                 "malformed file");
  }
  {
    auto bad = good;
    bad.planes[1] = square(0, 0.5, 0.2, -0.5);  // shifted along the line by 0.2
    loft::write_contour(dir + "/inconsistent.contour", bad);
    expect_error(tool, dir, "\"" + dir + "/inconsistent.contour\" -o \"" + dir + "/o\"", 1,
                 "inconsistent curves", "loft-repair");
  }
  {
    auto bad = good;
    bad.planes[0].vertices(2, 2) = 0.3;  // off its plane
    loft::write_contour(dir + "/offplane.contour", bad);
    expect_error(tool, dir, "\"" + dir + "/offplane.contour\" -o \"" + dir + "/o\"", 1,
                 "curve off its plane", "away from the plane");
  }
  {
    auto bad = good;
    bad.planes[0].edges.conservativeResize(3, 2);
    bad.planes[0].labels.conservativeResize(3, 2);
    loft::write_contour(dir + "/open.contour", bad);
    expect_error(tool, dir, "\"" + dir + "/open.contour\" -o \"" + dir + "/o\"", 1, "open curve",
                 "open curve");
  }
  {
    // label 1 outside a label-2 square and a label-0 square on one plane
    loft::CurveNetwork<double> bad;
    auto p = square(2, 0, 0, 0);
    p.labels.col(0).setConstant(2);
    p.labels.col(1).setConstant(1);
    auto q = square(2, 0, 2, 0);
    q.labels.col(0).setConstant(0);
    q.labels.col(1).setConstant(1);
    p.vertices.conservativeResize(8, 3);
    p.vertices.bottomRows(4) = q.vertices;
    p.edges.conservativeResize(8, 2);
    p.edges.bottomRows(4) = q.edges.array() + 4;
    p.labels.conservativeResize(8, 2);
    p.labels.bottomRows(4) = q.labels;
    bad.planes.push_back(p);
    loft::write_contour(dir + "/boxlabel.contour", bad);
    expect_error(tool, dir, "\"" + dir + "/boxlabel.contour\" -o \"" + dir + "/o\"", 1,
                 "non-zero label on the box", "plane 0");
  }
}

// A region thinner than the lattice: the per-plane check fails, exit 3.
void check_thin_region(const std::string& tool, const std::string& dir) {
  loft::CurveNetwork<double> thin;
  thin.planes.push_back(square(2, 0.3, 0, 0.53, 1));
  thin.planes[0].vertices(2, 1) = thin.planes[0].vertices(3, 1) = 0.5301;
  thin.planes.push_back(square(2, 0.6, 0, 0));
  loft::write_contour(dir + "/thin.contour", thin);
  expect_error(tool, dir, "\"" + dir + "/thin.contour\" -o \"" + dir + "/o\" --resolution 8", 3,
               "per-plane check fails", "plane 0");
}

// Progress: drawn on a terminal without --quiet, nothing with it; none into a file (the runs
// above).
void check_progress(const std::string& tool, const std::string& dir) {
  bool ok = false;
  const std::string shown =
      run_on_tty(tool, {dir + "/good.contour", "-o", dir + "/tty", "--resolution", "8"}, ok);
  if (!ok && shown.empty()) {
    std::cerr << "SKIPPED: progress on a terminal (no pseudo-terminal)\n";
  } else {
    check(ok, "progress run: exit code 0 [" + shown + "]");
    for (const char* stage : {"read", "arrangement", "mesh", "write", "100%"})
      check(shown.find(stage) != std::string::npos,
            std::string("progress shows '") + stage + "', got [" + shown + "]");
    const std::string quiet = run_on_tty(
        tool, {dir + "/good.contour", "-o", dir + "/tty", "--resolution", "8", "--quiet"}, ok);
    check(ok, "--quiet run: exit code 0");
    check(quiet.empty(), "--quiet: nothing on the terminal, got [" + quiet + "]");
    const std::string q = run_on_tty(
        tool, {dir + "/good.contour", "-o", dir + "/tty", "--resolution", "8", "-q"}, ok);
    check(ok && q.empty(), "-q: nothing on the terminal, got [" + q + "]");
  }
}

#ifdef LOFT_SECTIONS_WITH_TETGEN
// Built with the TetGen adapter: the two squares mesh and pass the check.
void check_tetgen_two_squares(const std::string& tool, const std::string& dir) {
  const Run r = run(tool, dir,
                    "\"" + dir + "/good.contour\" -o \"" + dir + "/tg\" --mesher tetgen " +
                        "--stats \"" + dir + "/tg.json\"");
  check(r.code == 0, "--mesher tetgen: exit code " + std::to_string(r.code) + " [" + r.err + "]");
  nlohmann::json j = parse_stats(dir + "/tg.json");
  check(j.value("cells", 0) == 4, "--mesher tetgen: 4 cells");
  check(j.value("tets", 0) > 0, "--mesher tetgen: tets");
  for (const auto& c : j["plane_check"]) check(c.value("ok", false), "--mesher tetgen: check ok");
  // the squares' crossing points (their curves on the planes' common line) embed: no fallback
  // and no note on stderr (liver's fallback is tested in tests/sections/tetgen.cpp)
  check(j.contains("mesher") && j["mesher"]["name"] == "tetgen" &&
            j["mesher"]["crossing_fallback"]["active"] == false,
        "--mesher tetgen: mesher.name, no crossing fallback");
  check(r.err.find("note:") == std::string::npos, "--mesher tetgen: no note [" + r.err + "]");
}

#ifdef LOFT_SECTIONS_SHARED_DIR
// liver: where TetGen 1.5.0 aborts on its crossing points, the fallback is in STATS and a note.
void check_tetgen_liver(const std::string& tool, const std::string& dir) {
  const std::string liver =
      std::string(LOFT_SECTIONS_SHARED_DIR) + "/data/anchor-xsec/Multitopo/data/liver.contour";
  if (!std::ifstream(liver)) {
    std::printf("skipped: %s not found (the crossing-point fallback)\n", liver.c_str());
  } else {
    const Run r = run(tool, dir,
                      "\"" + liver + "\" -o \"" + dir + "/tgl\" --mesher tetgen --stats \"" + dir +
                          "/tgl.json\"");
    check(r.code == 0, "liver tetgen: exit code " + std::to_string(r.code) + " [" + r.err + "]");
    nlohmann::json j = parse_stats(dir + "/tgl.json");
    // TetGen aborts on liver's crossing points in the Release -march=native build (not in
    // every build: the arrangement's last bits decide); STATS and stderr agree either way
    const nlohmann::json fb = j.contains("mesher") && j["mesher"].is_object()
                                  ? j["mesher"].value("crossing_fallback", nlohmann::json::object())
                                  : nlohmann::json::object();
    if (fb.value("active", false)) {
      check(fb["points"].get<int>() > 0 && !fb["planes"].empty(),
            "liver tetgen: crossing_fallback with planes and points, got " + fb.dump());
      check(r.err.rfind("loft-sections: note: TetGen could not embed the ", 0) == 0 &&
                r.err.find('\n') == r.err.size() - 1 && r.err.find("signal 6") != std::string::npos,
            "liver tetgen: one note line naming the abort, got [" + r.err + "]");
    } else {
      std::printf("note: TetGen embedded liver's crossing points in this build\n");
      check(fb.contains("active") && fb["points"] == 0 && r.err.empty(),
            "liver tetgen: no fallback, no note, got " + fb.dump() + " [" + r.err + "]");
    }
    check(j["labels"] == 6 && j["num_labels"] == 6, "liver: labels = num_labels = 6");
  }
}
#endif
#endif

// Bad options: exit 2 (a bad --stats file: exit 1), one line naming the option.
void check_options(const std::string& tool, const std::string& dir) {
  const std::string g = "\"" + dir + "/good.contour\" -o \"" + dir + "/o\" ";
  expect_error(tool, dir, g + "--until surface", 2, "--until surface", "--until");
  expect_error(tool, dir, g + "--until candidates --rays foo", 2, "--rays foo", "--rays");
  expect_error(tool, dir, g + "--until candidates --density -1", 2, "--density -1", "--density");
#ifdef LOFT_SECTIONS_WITH_TETGEN
  check_tetgen_two_squares(tool, dir);
#ifdef LOFT_SECTIONS_SHARED_DIR
  check_tetgen_liver(tool, dir);
#endif
#else
  expect_error(tool, dir, g + "--mesher tetgen", 2, "--mesher tetgen", "--mesher");
#endif
  expect_error(tool, dir, g + "--mesher foo", 2, "--mesher foo", "--mesher");
  expect_error(tool, dir, g + "--resolution 0", 2, "--resolution 0", "--resolution");
  expect_error(tool, dir, g + "--resolution x", 2, "--resolution x", "--resolution");
  expect_error(tool, dir, g + "--threads -1", 2, "--threads -1", "--threads");
  expect_error(tool, dir, g + "--bogus", 2, "unknown option", "--bogus");
  expect_error(tool, dir, g + "--stats /nonexistent/dir/s.json --resolution 2", 1,
               "unwritable stats", "cannot open");
}

// The command-line style of every tool (docs/concepts.md §10).
void check_command_line_style(const std::string& tool, const std::string& dir) {
  using loft_tool_test::run_capture;
  // a bad value names the flag, not the Params field, and is found before the input is read
  const auto r =
      run_capture(tool, dir, "\"" + dir + "/missing.contour\" -o \"" + dir + "/o\" --resolution 0");
  check(r.code == 2 && lines(r.err) == 1 && r.err.find("--resolution") != std::string::npos &&
            r.err.find("Params") == std::string::npos,
        "--resolution 0 with a missing input: exit 2, one line naming --resolution, got " +
            std::to_string(r.code) + " [" + r.err + "]");
  // -i INPUT is an alias of the positional INPUT; without --quiet and without a terminal
  // there is no progress: stderr stays empty (no carriage return in a log file)
  const auto i = run_capture(
      tool, dir, "-i \"" + dir + "/good.contour\" -o \"" + dir + "/alias\" --resolution 8");
  check(i.code == 0 && read_all(dir + "/alias/planes.ply").rfind("ply\n", 0) == 0,
        "-i INPUT: exit 0 and planes.ply, got " + std::to_string(i.code) + " [" + i.err + "]");
  check(i.err.empty() && i.err.find('\r') == std::string::npos,
        "no progress into a redirected stderr, got [" + i.err + "]");
  const auto v = run_capture(tool, dir, "--version");
  check(v.code == 0 && v.out.rfind(std::string("loft-sections ") + loft::version_string(), 0) == 0,
        "--version: exit 0, 'loft-sections <version>' on stdout, got [" + v.out + "]");
  const auto h = run_capture(tool, dir, "--help");
  for (const char* t : {"INPUT", "--output", "--quiet", "--version", "exit codes", "2 a bad"})
    check(h.code == 0 && h.out.find(t) != std::string::npos,
          std::string("--help: exit 0 and names ") + t);
}

// Part 2: candidates of two parallel squares (the middle cell: a tube or two caps), saved,
// loaded and with the published rays; writes two.contour for check_scribbles.
void check_candidates(const std::string& tool, const std::string& dir) {
  loft::CurveNetwork<double> two;
  two.planes.push_back(square(2, 0, 0, 0));
  two.planes.push_back(square(2, 0.8, 0, 0));
  loft::write_contour(dir + "/two.contour", two);
  const std::string t = "\"" + dir + "/two.contour\" -o \"" + dir + "/o2\" --resolution 10 ";
  Run r = run(tool, dir,
              t + "--until candidates --stats \"" + dir + "/c.json\" --save-candidates \"" + dir +
                  "/c.cand\"");
  check(r.code == 0, "candidates: exit code " + std::to_string(r.code) + " [" + r.err + "]");
  nlohmann::json j = parse_stats(dir + "/c.json");
  check(j.contains("per_cell") && j["per_cell"].size() == 3, "per_cell: 3 cells");
  check(j.contains("labels") && j["labels"].is_number_integer() && j["labels"] == 2,
        "--until candidates: labels = the label count (2)");
  if (j.contains("per_cell") && j["per_cell"].size() == 3) {
    const auto& mid = j["per_cell"][1];
    check(mid["id"] == 1 && mid["labels"] == nlohmann::json({0, 1}), "middle cell labels");
    check(mid["loops"] == 4, "middle cell: 4 loops (2 per label)");
    check(mid["rays"] == 2, "K = 2: 2 rays");
    check(mid["candidates"] == 2, "middle cell: tube and two caps");
    check(mid["fallback"] == false, "no fallback");
    check(j["per_cell"][0]["candidates"] == 1, "outer cell: one cap");
    check(j["timings_s"].contains("fields") && j["timings_s"].contains("enumeration"),
          "timings fields, enumeration");
  }
  check(read_all(dir + "/c.cand").rfind("loft-cell-candidates 1\n", 0) == 0,
        "candidate file written");
  r = run(tool, dir,
          t + "--until candidates --stats \"" + dir + "/l.json\" --load-candidates \"" + dir +
              "/c.cand\"");
  check(r.code == 0, "load candidates: exit code " + std::to_string(r.code) + " [" + r.err + "]");
  const nlohmann::json l = parse_stats(dir + "/l.json");
  if (l.contains("per_cell") && j.contains("per_cell"))
    for (std::size_t c = 0; c < 3; ++c)
      check(l["per_cell"][c]["candidates"] == j["per_cell"][c]["candidates"],
            "loaded candidates per cell");
  r = run(tool, dir, t + "--until candidates --rays published --stats \"" + dir + "/p.json\"");
  check(r.code == 0, "published rays: exit code " + std::to_string(r.code));
  const nlohmann::json pj = parse_stats(dir + "/p.json");
  check(pj.contains("per_cell") && pj["per_cell"][1]["rays"] == 2, "published: K = 2, 2 rays");
}

// Scribbles on the two parallel squares (two.contour of check_candidates), the rows of the
// scribbles table, and a malformed candidate file.
void check_scribbles(const std::string& tool, const std::string& dir) {
  const std::string t = "\"" + dir + "/two.contour\" -o \"" + dir + "/o2\" --resolution 10 ";
  Run r;
  {
    std::ofstream f(dir + "/scrib.txt");
    f << "# x y z label\n0.5 0.5 0.4 1\n";
  }
  r = run(tool, dir,
          t + "--until candidates --scribbles \"" + dir + "/scrib.txt\" --stats \"" + dir +
              "/s.json\"");
  check(r.code == 0, "scribbles: exit code " + std::to_string(r.code) + " [" + r.err + "]");
  const nlohmann::json sj = parse_stats(dir + "/s.json");
  check(sj.contains("per_cell") && sj["per_cell"][1]["scribble_vertices"] == 1,
        "scribble snapped in the middle cell");
  {
    std::ofstream f(dir + "/badscrib.txt");
    f << "0.5 0.5 0.4 1\n0.5 0.5 x 1\n";
  }
  expect_error(tool, dir, t + "--until candidates --scribbles \"" + dir + "/badscrib.txt\"", 1,
               "malformed scribbles", "badscrib.txt:2");
  // docs/formats.md, the scribbles file: comments, blank lines, CRLF, extra blanks accepted
  // (above and here); each rejected line with its message
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"0.5 0.5 x 1\n", "badscrib.txt:1: expected 'x y z label'"},
           {"0.5 0.5 0.4\n", "badscrib.txt:1: expected 'x y z label'"},
           {"0.5 0.5 0.4 1 7\n", "badscrib.txt:1: expected 'x y z label'"},
           {"0.5 0.5 0.4 1.5\n", "badscrib.txt:1: expected 'x y z label'"},
           {"\r\n# c\n0.5 0.5 1e999 1\n", "badscrib.txt:3: expected 'x y z label'"},
           {"0.5 0.5 0.4 -1\n", "badscrib.txt:1: the label must be >= 0"},
           {"0.5 0.5 0.4 1\n9 9 9 0\n", "badscrib.txt: scribble 2: lies outside the box"}}) {
    {
      std::ofstream f(dir + "/badscrib.txt");
      f << text;
    }
    expect_error(tool, dir, t + "--until candidates --scribbles \"" + dir + "/badscrib.txt\"", 1,
                 "malformed scribbles", message);
  }
  {
    std::ofstream f(dir + "/scrib.txt");
    f << "\r\n  # x y z label\r\n\t0.5  0.5\t4e-1 1 \r\n\n";
  }
  r = run(tool, dir, t + "--until candidates --scribbles \"" + dir + "/scrib.txt\"");
  check(r.code == 0,
        "scribbles with CRLF: exit code " + std::to_string(r.code) + " [" + r.err + "]");
  {
    std::ofstream f(dir + "/bad.cand");
    f << "loft-cell-candidates 1\ncells 3\ncell 0 labels 2 0 1 loops x\n";
  }
  expect_error(tool, dir, t + "--until candidates --load-candidates \"" + dir + "/bad.cand\"", 1,
               "malformed candidate file", "bad.cand:3");
}

// --version into a file: exit 0 and the version.
void check_version(const std::string& tool, const std::string& dir) {
  const std::string vf = dir + "/version.txt";
  const int st = std::system(("\"" + tool + "\" --version > \"" + vf + "\" 2>&1").c_str());
  check(WIFEXITED(st) && WEXITSTATUS(st) == 0, "--version exits 0");
  check(read_all(vf).rfind("loft-sections ", 0) == 0, "--version prints the version");
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: loft-sections-tool-test <loft-sections> <work folder>\n";
    return 2;
  }
  const std::string tool = argv[1], dir = argv[2];
  ::mkdir(dir.c_str(), 0755);
  // two orthogonal squares that agree on their line (z = 0: x, y in [0, 1]; x = 0.5: y in
  // [0, 1], z in [-0.5, 0.5])
  loft::CurveNetwork<double> good;
  good.planes.push_back(square(2, 0, 0, 0));
  good.planes.push_back(square(0, 0.5, 0, -0.5));
  loft::write_contour(dir + "/good.contour", good);
  check_good_run(tool, dir);
  check_bad_input(tool, dir, good);
  check_thin_region(tool, dir);
  check_progress(tool, dir);
  check_options(tool, dir);
  check_command_line_style(tool, dir);
  check_candidates(tool, dir);
  check_scribbles(tool, dir);
  check_version(tool, dir);
  if (failures == 0) std::cout << "loft-sections tool test: all checks passed\n";
  return failures == 0 ? 0 : 1;
}
