// ctest tools.loft_repair: runs the loft-repair executable on a synthetic inconsistent network it
// writes itself (loft::synthetic_sphere_network), checks the exit codes, the one-line errors on
// bad input and options, the output file and the fields of STATS.json.
//
// usage: loft-repair-tool-test <path to loft-repair> <work folder>
//        loft-repair-tool-test <path to loft-repair> <work folder> <shared folder>
// The second form (ctest tools.loft_repair_shipped) runs the tool on every shipped network in
// <shared folder>/data/anchor-xsec with no parameter but input and output instead.
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../../tests/repair/line_agreement.hpp"
#include "common/tool_test_support.hpp"
#include "loft/core/version.hpp"
#include "loft/curves/curve_distance.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair/repair_report.hpp"
#include "loft/repair/synthetic_network.hpp"

namespace {
using namespace loft_tool_test;  // check, failures, read_all, lines, run, run_capture, run_on_tty

// A failing run: non-zero exit code `expect` (or any non-zero if expect < 0), one stderr line
// naming the tool and, if `names` is given, containing it (a usage error names the flag, never
// the Params field behind it).
void expect_error(const std::string& tool, const std::string& dir, const std::string& args,
                  int expect, const std::string& what, const std::string& names = "") {
  const Run r = run(tool, dir, args);
  check(expect < 0 ? r.code > 0 : r.code == expect,
        what + ": exit code " + std::to_string(r.code) + " (expected " +
            (expect < 0 ? std::string("non-zero") : std::to_string(expect)) + ")");
  check(lines(r.err) == 1 && r.err.rfind("loft-repair: ", 0) == 0,
        what + ": stderr should be one 'loft-repair: ...' line, got [" + r.err + "]");
  if (!names.empty())
    check(r.err.find(names) != std::string::npos && r.err.find("Params") == std::string::npos &&
              r.err.find("RelativeSizes") == std::string::npos,
          what + ": the line should name " + names + " (not a Params field), got [" + r.err + "]");
}
// What the STATS.json file `file` holds; a failed check ("`what` does not parse") and an empty
// value when it does not parse.
nlohmann::json parse_stats(const std::string& file, const std::string& what) {
  try {
    return nlohmann::json::parse(read_all(file));
  } catch (const std::exception& e) {
    check(false, what + " does not parse: " + e.what());
  }
  return nlohmann::json();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// issue 14: loft-repair on every shipped network with no parameter but input and output exits 0
// (consistent), writes a network that reads back with every plane, whose planes agree exactly
// on their lines (the test-side measurement of tests/repair/line_agreement.hpp, from the written
// curves alone) and, for the inputs with published parameters, takes at most 10 times as long
// as the run with them (same binary, one after the other).
int shipped(const std::string& tool, const std::string& dir, const std::string& shared) {
  struct Input {
    const char* name;
    const char* path;       // below <shared>/data/anchor-xsec
    const char* published;  // the published parameters (formats note), or null
  };
  const Input inputs[] = {{"Bermano", "EG2018/data/Bermano/Bermano.contour",
                           "--step 0.5 --max-area 1 --lambda 0.005 --shape-bound 0"},
                          {"newliver", "EG2018/data/newliver/newliver.contour",
                           "--step 0.03 --max-area 0.001 --lambda 0.005"},
                          {"mug", "Multitopo/data/mug.contour", nullptr},
                          {"ringc", "Multitopo/data/ringc.contour", nullptr},
                          {"liver", "Multitopo/data/liver.contour", nullptr}};
  int found = 0;
  for (const auto& in : inputs) {
    const std::string file = shared + "/data/anchor-xsec/" + in.path;
    if (!std::ifstream(file)) {
      std::cout << "WARNING: " << file << " absent, skipped\n";
      continue;
    }
    ++found;
    const std::string name = in.name, out = dir + "/" + name + "_default.contour";
    std::remove(out.c_str());
    auto t0 = std::chrono::steady_clock::now();
    const Run r = run(tool, dir, "-i \"" + file + "\" -o \"" + out + "\"");
    const double t_default = seconds_since(t0);
    check(r.code == 0, name + " with only -i and -o: exit code " + std::to_string(r.code) +
                           " (0: consistent), stderr [" + r.err + "]");
    try {
      const auto input = loft::read_contour<double>(file);
      const auto output = loft::read_contour<double>(out);
      check(output.planes.size() == input.planes.size(), name + ": the output has every plane");
      const auto agree = loft_test::line_disagreement(output);
      check(agree.differ == 0, name + ": the output planes disagree on " +
                                   std::to_string(agree.differ) + " of " +
                                   std::to_string(agree.labelled) + " labelled line length");
      const auto cross = loft_test::line_crossings(output);
      check(cross.unmatched == 0 && cross.edge_crossings == 0,
            name + ": every crossing of a line is a vertex of both planes");
      std::cout << name << ": default run " << t_default << " s, input disagreement "
                << 100 * loft_test::line_disagreement(input).fraction() << " %, output "
                << 100 * agree.fraction() << " %, " << cross.on_line << " common crossings";
    } catch (const std::exception& e) {
      check(false, name + ": the output does not read back: " + e.what());
    }
    if (in.published) {
      const std::string pout = dir + "/" + name + "_published.contour";
      t0 = std::chrono::steady_clock::now();
      const Run pr = run(tool, dir, "-i \"" + file + "\" -o \"" + pout + "\" " + in.published);
      const double t_published = seconds_since(t0);
      check(pr.code == 0,
            name + " at the published parameters: exit code " + std::to_string(pr.code));
      std::cout << ", published-parameter run " << t_published << " s";
      check(t_default <= 10 * t_published,
            name + ": the default run takes " + std::to_string(t_default) + " s, more than 10x " +
                "the published-parameter run's " + std::to_string(t_published) + " s");
    }
    std::cout << "\n";
  }
  if (found == 0) std::cout << "WARNING: no shipped network in " << shared << ", nothing run\n";
  if (failures == 0) std::cout << "tools.loft_repair_shipped: all checks passed\n";
  return failures == 0 ? 0 : 1;
}

// The files and options every check of the synthetic network shares.
struct Setup {
  std::string tool, dir;
  std::string in, out, stats, obj;  // the synthetic input, its output, STATS.json and OBJ
  std::string params;               // the sizes, lambda and one thread
};

// The good run's STATS.json against the files: its counts, the per-plane report (Hausdorff
// distances recomputed from the input and output files, the input topology) and the sum of the
// changed labels (`j` a copy: a key it lacks reads as null and fails its check).
void check_good_report(const Setup& setup, nlohmann::json j) {
  const std::string &in = setup.in, &out = setup.out;
  check(j["planes"] == 3 && j["labels"] == 3, "planes = 3 and labels = 3");
  check(j.value("triangulator", std::string()) == "native",
        "the default triangulator is the native one (MIT)");
  check(j["inconsistent_before"].get<int>() > 0, "the synthetic input is inconsistent");
  check(j["inconsistent_after"] == 0, "the output is consistent");
  check(j["vertices"].get<long>() > j["intersection_vertices"].get<long>(),
        "more vertices than intersection vertices");
  check(j["reduced_set"].get<int>() <= j["intersection_vertices"].get<int>(),
        "the reduced set is a subset of I");
  check(j["planes_report"].size() == 3, "planes_report has one entry per plane");
  check(j.value("report_complete", false) && !j.contains("report_partial"),
        "the report is complete");
  // the default keeps the topology changes that consistency does not force (issue 14)
  check(j.contains("keep_topology") && j.contains("energy_plain"),
        "the default run keeps topology (keep_topology, energy_plain in STATS.json)");
  // the output file parses, is a valid network, and matches the per-plane report
  const auto input = loft::read_contour<double>(in);
  const auto output = loft::read_contour<double>(out);
  check(output.planes.size() == 3, "the output has 3 planes");
  int changes = 0;
  for (std::size_t k = 0; k < 3 && k < j["planes_report"].size(); ++k) {
    const auto& pr = j["planes_report"][k];
    const double h = pr["hausdorff"].get<double>();
    const double hk = loft::curve_hausdorff(input.planes[k], output.planes[k]);
    check(std::isfinite(h) && h > 0 && h < 0.3,
          "plane " + std::to_string(k) + ": Hausdorff " + std::to_string(h));
    // the file stores 17 digits: the distance of the files equals the reported one
    check(std::abs(h - hk) <= 1e-5, "plane " + std::to_string(k) + ": reported Hausdorff " +
                                        std::to_string(h) + ", from the files " +
                                        std::to_string(hk));
    // the input topology of every plane: the shell is an annulus around the core
    check(pr["topology_before"] == nlohmann::json::parse("[[1],[1],[0]]"),
          "plane " + std::to_string(k) + ": topology before " + pr["topology_before"].dump());
    const bool changed = pr["topology_before"] != pr["topology_after"];
    check(pr["changed"].get<bool>() == changed, "plane " + std::to_string(k) + ": changed flag");
    changes += int(pr["changed_labels"].size());
  }
  check(j["topology_changes"] == changes, "topology_changes = sum of changed labels");
}

// The good run's site analysis: its changed (plane, label) pairs are those of planes_report, and
// every site is complete (`j` a copy, as for check_good_report).
void check_site_analysis(nlohmann::json j) {
  const auto& ts = j["topology_sites"];
  check(ts.contains("changed") && ts.contains("sites") && ts.contains("energy_repair") &&
            ts.contains("reconstruction_error"),
        "topology_sites has changed, sites, energy_repair, reconstruction_error");
  if (ts.contains("changed") && ts.contains("sites")) {
    nlohmann::json expect = nlohmann::json::array();
    for (std::size_t k = 0; k < j["planes_report"].size(); ++k)
      for (const auto& l : j["planes_report"][k]["changed_labels"])
        expect.push_back({{"plane", k}, {"label", l}});
    check(ts["changed"] == expect, "topology_sites.changed " + ts["changed"].dump() +
                                       " = the changed labels of planes_report " + expect.dump());
    check(ts["reconstruction_error"].get<double>() < 1e-8, "the analysis re-extends the repair");
    const double er = ts["energy_repair"].get<double>(), ef = j["energy_final"].get<double>();
    check(std::abs(er - ef) <= 1e-9 * std::max(1.0, std::abs(ef)),
          "energy_repair " + std::to_string(er) + " = energy_final " + std::to_string(ef));
    for (const auto& s : ts["sites"]) {
      for (const char* key : {"plane", "label", "side", "event", "position", "evidence",
                              "counterfactual", "verdict", "reason", "summary"})
        check(s.contains(key), std::string("a site lacks ") + key);
      const std::string v = s.value("verdict", "");
      check(v == "forced" || v == "not forced" || v == "inconclusive", "verdict " + v);
    }
    if (!ts["sites"].empty() || !ts["changed"].empty())
      check(!ts["sites"].empty() && !ts["changed"].empty(), "sites iff changes");
  }
}

// a good run, INPUT positional, with the site analysis; returns its STATS.json.
nlohmann::json check_good_run(const Setup& setup) {
  const std::string &tool = setup.tool, &dir = setup.dir, &in = setup.in, &out = setup.out,
                    &stats = setup.stats, &obj = setup.obj, &params = setup.params;
  std::remove(stats.c_str());
  const Run ok = run(tool, dir,
                     "\"" + in + "\" -o \"" + out + "\" --stats \"" + stats + "\" --obj \"" + obj +
                         "\" --quiet --site-analysis" + params);
  check(ok.code == 0,
        "good run: exit code " + std::to_string(ok.code) + ", stderr [" + ok.err + "]");
  check(ok.err.empty(), "good run with --quiet: stderr should be empty, got [" + ok.err + "]");
  nlohmann::json j = parse_stats(stats, "STATS.json");
  for (const char* key :
       {"planes", "labels", "vertices", "intersection_vertices", "reduced_set",
        "inconsistent_before", "inconsistent_after", "energy_initial", "energy_final", "iterations",
        "timings_s", "planes_report", "topology_changes", "max_hausdorff", "topology_sites"})
    check(j.contains(key), std::string("STATS.json lacks ") + key);
  if (j.contains("timings_s"))
    for (const char* key : {"preprocess", "initial", "update", "total", "report", "sites"})
      check(j["timings_s"].contains(key) && j["timings_s"][key].get<double>() >= 0,
            std::string("timings_s lacks ") + key);
  if (failures == 0) {
    check_good_report(setup, j);
    check_site_analysis(j);
    check(read_all(obj).find("\nl ") != std::string::npos || read_all(obj).rfind("l ", 0) == 0,
          "the OBJ has polylines");
  }
  return j;
}

// --keep-topology (with --region-moves): consistent, and the changes left are those of the
// final repair's planes_report, none of them not-forced unless the rounds ran out
void check_keep_topology(const Setup& setup) {
  const std::string &tool = setup.tool, &dir = setup.dir, &in = setup.in, &out = setup.out,
                    &params = setup.params;
  const std::string st2 = dir + "/stats_keep.json";
  const Run kr = run(tool, dir,
                     "-i \"" + in + "\" -o \"" + out + "\" --stats \"" + st2 +
                         "\" --quiet --keep-topology --region-moves" + params);
  check(kr.code == 0,
        "--keep-topology run: exit code " + std::to_string(kr.code) + ", stderr [" + kr.err + "]");
  nlohmann::json k = parse_stats(st2, "STATS.json of --keep-topology");
  check(k.contains("keep_topology") && k["keep_topology"].contains("rounds"),
        "STATS.json has keep_topology.rounds");
  // --stats alone writes what the run computed: no site analysis without --site-analysis
  check(!k.contains("topology_sites") && !k.contains("topology_sites_error") &&
            k.contains("timings_s") && !k["timings_s"].contains("sites"),
        "--stats without --site-analysis: no topology_sites, no timings_s.sites");
  if (k.contains("keep_topology") && k.contains("planes_report")) {
    check(k["inconsistent_after"] == 0, "--keep-topology: consistent");
    nlohmann::json expect = nlohmann::json::array();
    for (std::size_t q = 0; q < k["planes_report"].size(); ++q)
      for (const auto& l : k["planes_report"][q]["changed_labels"])
        expect.push_back({{"plane", q}, {"label", l}});
    check(k["keep_topology"]["changed"] == expect,
          "keep_topology.changed " + k["keep_topology"]["changed"].dump() + " = " + expect.dump());
    if (k["keep_topology"]["rounds"].get<int>() < 3)
      check(k["keep_topology"]["unforced"].empty(), "no not-forced change left");
    check(k["timings_s"].contains("keep_topology"), "timings_s has keep_topology");
  }
}

// issue 14, part 2: a network whose repair grows a label up to a plane's domain boundary (the
// PL interface used to end there as an open curve, and --stats then failed after the output
// was written): the run with --stats succeeds, its report is complete, the output reads back.
// The plain repair (--allow-topology-changes): the default undoes that growth (not forced).
void check_boundary_network(const Setup& setup) {
  const std::string &tool = setup.tool, &dir = setup.dir;
  const std::string bin = dir + "/boundary.contour", bout = dir + "/boundary_out.contour",
                    bst = dir + "/boundary_stats.json";
  {
    std::ofstream f(bin);
    f << "3\n0 0 1 0\n8 8\n-0.9 -0.9 0\n0 -0.9 0\n0 0 0\n-0.9 0 0\n0 0 0\n0.9 0 0\n"
         "0.9 0.9 0\n0 0.9 0\n0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n4 5 1 0\n5 6 1 0\n"
         "6 7 1 0\n7 4 1 0\n"
         "1 0 0 -0.1\n4 4\n0.1 -0.8 -0.8\n0.1 0.8 -0.8\n0.1 0.8 0.8\n0.1 -0.8 0.8\n"
         "0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n"
         "0 1 0 -0.05\n4 4\n-0.7 0.05 -0.7\n-0.7 0.05 0.7\n0.7 0.05 0.7\n0.7 0.05 -0.7\n"
         "0 1 1 0\n1 2 1 0\n2 3 1 0\n3 0 1 0\n";
  }
  std::remove(bst.c_str());
  const Run br = run(tool, dir,
                     "-i \"" + bin + "\" -o \"" + bout + "\" --stats \"" + bst +
                         "\" --quiet --step 0.05 --max-area 0.005 --lambda 0.001 --threads 1 "
                         "--allow-topology-changes");
  check(br.code == 0, "boundary network with --stats: exit code " + std::to_string(br.code) +
                          ", stderr [" + br.err + "]");
  check(br.err.empty(), "boundary network: no warning, got [" + br.err + "]");
  nlohmann::json b = parse_stats(bst, "boundary STATS.json");
  check(b.contains("planes_report") && b["planes_report"].size() == 3 &&
            !b.contains("report_error") && !b.contains("topology_sites_error"),
        "boundary network: the report is complete");
  check(b.value("boundary_labels_kept", 0) > 0, "boundary network: a label reached the boundary");
  check(b.value("inconsistent_after", -1) == 0, "boundary network: consistent");
  try {
    const auto back = loft::read_contour<double>(bout);
    check(back.planes.size() == 3, "boundary network: the output has 3 planes");
  } catch (const std::exception& e) {
    check(false, std::string("boundary network: the output does not read back: ") + e.what());
  }
}

// issue 14, part 2: a failure of the optional report never fails the run. The test hook
// LOFT_REPAIR_TEST_OPEN_CURVE=1 makes the report see plane 1 of the output without its first
// curve edge (an open curve: the defect of the issue, whose boundary cycle changes label), the
// written file stays the repair: exit 0, the same output file as without the hook, one warning
// line, and STATS.json says which plane's topology is missing and why; the rest is complete.
void check_report_fallback(const Setup& setup) {
  const std::string &tool = setup.tool, &dir = setup.dir, &in = setup.in, &params = setup.params;
  const std::string ref = dir + "/hook_ref.contour", fout = dir + "/hook_out.contour",
                    fst = dir + "/hook_stats.json";
  // (the reference run takes -i INPUT, the hooked one the positional INPUT: the same file)
  const Run rr = run(tool, dir, "-i \"" + in + "\" -o \"" + ref + "\" --quiet" + params);
  std::remove(fout.c_str());
  std::remove(fst.c_str());
  setenv("LOFT_REPAIR_TEST_OPEN_CURVE", "1", 1);
  const Run fr =
      run(tool, dir, "\"" + in + "\" -o \"" + fout + "\" --stats \"" + fst + "\" --quiet" + params);
  unsetenv("LOFT_REPAIR_TEST_OPEN_CURVE");
  check(rr.code == 0 && fr.code == 0,
        "report fallback: exit code " + std::to_string(fr.code) + ", stderr [" + fr.err + "]");
  check(lines(fr.err) == 1 && fr.err.find("loft-repair: warning: the report") == 0 &&
            fr.err.find("partial") != std::string::npos &&
            fr.err.find("plane 1") != std::string::npos,
        "report fallback: one warning line naming plane 1, got [" + fr.err + "]");
  check(!read_all(fout).empty() && read_all(fout) == read_all(ref),
        "report fallback: the repaired file is written, as without the hook");
  nlohmann::json f = parse_stats(fst, "report fallback: STATS.json");
  check(f.value("report_complete", true) == false, "report fallback: report_complete false");
  const std::string why = f.value("report_partial", std::string());
  check(why.find("plane 1") != std::string::npos && why.find("boundary cycle") != std::string::npos,
        "report fallback: report_partial says why: [" + why + "]");
  check(!f.contains("report_error"), "report fallback: the report itself did not fail");
  check(f.value("inconsistent_after", -1) == 0, "report fallback: consistent");
  if (f.contains("planes_report") && f["planes_report"].size() == 3) {
    for (int k = 0; k < 3; ++k) {
      const auto& pr = f["planes_report"][std::size_t(k)];
      check(pr.contains("hausdorff") && pr["hausdorff"].get<double>() >= 0,
            "report fallback: plane " + std::to_string(k) + " has its Hausdorff distance");
      check(pr.contains("topology_error") == (k == 1),
            "report fallback: only plane 1 has a topology_error");
    }
  } else {
    check(false, "report fallback: planes_report has 3 planes");
  }
}

// issue 14, part 3: without --step and --max-area the sizes follow the input (step 0.01 D,
// area 1e-4 D^2, D the bounding-box diagonal of the curve vertices, computed here from the
// file); the effective values are in STATS.json; --step overrides, --step with
// --step-fraction is a command-line error (`j`: the good run's STATS.json,
// at absolute sizes).
void check_relative_sizes(const Setup& setup, const nlohmann::json& j) {
  const std::string &tool = setup.tool, &dir = setup.dir, &in = setup.in, &out = setup.out;
  const auto input = loft::read_contour<double>(in);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : input.planes)
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      lo = lo.cwiseMin(p.vertices.row(i).transpose());
      hi = hi.cwiseMax(p.vertices.row(i).transpose());
    }
  const double D = (hi - lo).norm();
  const std::string st3 = dir + "/stats_relative.json";
  std::remove(st3.c_str());
  const Run rr = run(tool, dir,
                     "-i \"" + in + "\" -o \"" + out + "\" --stats \"" + st3 +
                         "\" --quiet --lambda 0.005 --threads 1");
  check(rr.code == 0,
        "relative sizes: exit code " + std::to_string(rr.code) + ", stderr [" + rr.err + "]");
  nlohmann::json r = parse_stats(st3, "relative sizes: STATS.json");
  check(std::abs(r.value("step", 0.0) - 0.01 * D) <= 1e-12 * D,
        "relative sizes: step " + std::to_string(r.value("step", 0.0)) +
            " = 0.01 D = " + std::to_string(0.01 * D));
  check(std::abs(r.value("max_area", 0.0) - 1e-4 * D * D) <= 1e-12 * D * D,
        "relative sizes: max_area " + std::to_string(r.value("max_area", 0.0)) + " = 1e-4 D^2");
  check(r.value("inconsistent_after", -1) == 0, "relative sizes: consistent");
  check(j.value("step", 0.0) == 0.15 && j.value("max_area", 0.0) == 0.02,
        "absolute --step 0.15 --max-area 0.02 are used as given");
  const Run half = run(tool, dir,
                       "-i \"" + in + "\" -o \"" + out + "\" --stats \"" + st3 +
                           "\" --quiet --lambda 0.005 --threads 1 --step-fraction 0.02 "
                           "--area-fraction 0");
  const nlohmann::json h = parse_stats(st3, "--step-fraction: STATS.json");
  check(half.code == 0 && std::abs(h.value("step", 0.0) - 0.02 * D) <= 1e-12 * D &&
            h.value("max_area", -1.0) == 0.0,
        "--step-fraction 0.02 --area-fraction 0: step 0.02 D, no area bound");
  expect_error(tool, dir, "-i \"" + in + "\" -o \"" + out + "\" --step 0.1 --step-fraction 0.02", 2,
               "--step with --step-fraction", "--step");
  expect_error(tool, dir, "-i \"" + in + "\" -o \"" + out + "\" --step-fraction 0", 2,
               "--step-fraction 0", "--step-fraction");
  expect_error(tool, dir, "-i \"" + in + "\" -o \"" + out + "\" --area-fraction nan", 2,
               "--area-fraction nan", "--area-fraction");
  // --max-vertices: a plane-mesh size above it stops the run after the discretisation (exit 1,
  // one line with the count); exactly the run's own vertex count passes
  const long nv = h.value("vertices", 0L);
  check(nv > 10, "--step-fraction 0.02: STATS.json vertices");
  const std::string cut = "-i \"" + in + "\" -o \"" + out +
                          "\" --quiet --lambda 0.005 --threads 1 --step-fraction 0.02 "
                          "--area-fraction 0 --max-vertices ";
  expect_error(tool, dir, cut + std::to_string(nv - 1), 1, "--max-vertices below the mesh",
               "more than max_vertices = " + std::to_string(nv - 1));
  check(run(tool, dir, cut + std::to_string(nv)).code == 0,
        "--max-vertices equal to the mesh's vertex count runs");
}

// --allow-topology-changes: the plain repair, not with --keep-topology; --help names the
// defaults and the exit codes.
void check_plain_run_and_help(const Setup& setup) {
  const std::string &tool = setup.tool, &dir = setup.dir, &in = setup.in, &out = setup.out,
                    &params = setup.params;
  const std::string help = dir + "/help.txt";
  std::system(("\"" + tool + "\" --help > \"" + help + "\" 2>&1").c_str());
  const std::string ht = read_all(help);
  const std::string st4 = dir + "/stats_plain.json";
  std::remove(st4.c_str());
  const Run plain = run(tool, dir,
                        "-i \"" + in + "\" -o \"" + out + "\" --stats \"" + st4 +
                            "\" --quiet --allow-topology-changes" + params);
  const nlohmann::json pj = parse_stats(st4, "--allow-topology-changes: STATS.json");
  check(plain.code == 0 && pj.contains("energy_final") && !pj.contains("keep_topology") &&
            pj.value("energy_plain", -1.0) == pj.value("energy_final", -2.0),
        "--allow-topology-changes: the plain repair, no keep_topology");
  expect_error(tool, dir,
               "-i \"" + in + "\" -o \"" + out + "\" --keep-topology --allow-topology-changes", 2,
               "--keep-topology with --allow-topology-changes");
  for (const char* s :
       {"--allow-topology-changes", "--step-fraction FLOAT=0.01", "--area-fraction FLOAT=0.0001",
        "--lambda FLOAT=0.001", "--eta FLOAT=0.1", "--max-iter INT=30", "--shape-bound FLOAT=0.125",
        "--triangulator", "=native", "bounding-box diagonal", "INPUT", "--site-analysis",
        "--version", "--quiet", "exit codes", "2 a bad command line",
        "3 the output still has inconsistent vertices"})
    check(ht.find(s) != std::string::npos, std::string("--help names ") + s);
}

// progress only on a terminal: without --quiet and with stderr redirected to a file there is
// none (no carriage return in a log file); on a pseudo-terminal it is drawn, unless --quiet
void check_progress(const Setup& setup) {
  const std::string &tool = setup.tool, &dir = setup.dir, &in = setup.in, &out = setup.out,
                    &params = setup.params;
  const Run loud = run(tool, dir, "-i \"" + in + "\" -o \"" + out + "\"" + params);
  check(loud.code == 0 && loud.err.empty() && loud.err.find('\r') == std::string::npos,
        "without --quiet, stderr not a terminal: exit 0 and no progress, got [" + loud.err + "]");
  const std::vector<std::string> args = {in,      "-o",         out,    "--step",
                                         "0.15",  "--max-area", "0.02", "--lambda",
                                         "0.005", "--threads",  "1",    "--allow-topology-changes"};
  bool tty_ok = false;
  const std::string shown = loft_tool_test::run_on_tty(tool, args, tty_ok);
  if (!tty_ok && shown.empty()) {
    std::cout << "SKIPPED: progress on a terminal (no pseudo-terminal)\n";
  } else {
    check(tty_ok, "progress run on a terminal: exit code 0 [" + shown + "]");
    check(shown.find("repair.") != std::string::npos && shown.find("100%") != std::string::npos &&
              shown.find('\r') != std::string::npos,
          "on a terminal the repair stages are drawn, got [" + shown + "]");
    for (const char* q : {"--quiet", "-q"}) {
      auto qargs = args;
      qargs.push_back(q);
      const std::string quiet = loft_tool_test::run_on_tty(tool, qargs, tty_ok);
      check(tty_ok && quiet.empty(),
            std::string(q) + " on a terminal: exit 0 and nothing drawn, got [" + quiet + "]");
    }
  }
}

// --version on stdout; --site-analysis needs --stats.
void check_version(const Setup& setup) {
  const std::string &tool = setup.tool, &dir = setup.dir, &in = setup.in, &out = setup.out;
  const auto v = loft_tool_test::run_capture(tool, dir, "--version");
  check(v.code == 0 && v.out.rfind(std::string("loft-repair ") + loft::version_string(), 0) == 0,
        "--version: exit 0, 'loft-repair <version>' on stdout, got [" + v.out + "]");
  expect_error(tool, dir, "\"" + in + "\" -o \"" + out + "\" --site-analysis", 2,
               "--site-analysis without --stats", "--site-analysis");
}

// bad input and options: one line, non-zero exit code
void check_bad_input(const Setup& setup) {
  const std::string &tool = setup.tool, &dir = setup.dir, &in = setup.in, &out = setup.out,
                    &params = setup.params;
  expect_error(tool, dir, "-i \"" + dir + "/missing.contour\" -o \"" + out + "\"", 1,
               "missing input file");
  {
    std::ofstream f(dir + "/malformed.contour");
    f << "2\n0 0 1 0\n4 4\n0 0 0\n1 0 0\n1 x 0\n";
  }
  expect_error(tool, dir, "-i \"" + dir + "/malformed.contour\" -o \"" + out + "\"", 1,
               "malformed input file");
  {
    std::ofstream f(dir + "/open.contour");  // an open curve: two edges of a triangle
    f << "1\n0 0 1 0\n3 2\n0 0 0\n1 0 0\n0 1 0\n0 1 1 0\n1 2 1 0\n";
  }
  expect_error(tool, dir, "-i \"" + dir + "/open.contour\" -o \"" + out + "\"", 1, "open curve");
  // a bad flag value: exit 2, one line naming the flag (issue 13: not "loft::RepairParams:
  // lambda must be > 0"), found before the input is read (here: also with a missing input)
  const std::string missing = dir + "/missing.contour";
  for (const std::string& input : {in, missing}) {
    const std::string io = "\"" + input + "\" -o \"" + out + "\" ";
    const std::string w = input == in ? "" : " (missing input)";
    expect_error(tool, dir, io + "--lambda abc", 2, "non-numeric --lambda" + w, "--lambda");
    expect_error(tool, dir, io + "--lambda -1", 2, "negative --lambda" + w, "--lambda");
    expect_error(tool, dir, io + "--lambda 0", 2, "--lambda 0" + w, "--lambda");
    expect_error(tool, dir, io + "--eta 2", 2, "--eta 2" + w, "--eta");
    expect_error(tool, dir, io + "--eta nan", 2, "--eta nan" + w, "--eta");
    expect_error(tool, dir, io + "--step 0", 2, "--step 0" + w, "--step");
    expect_error(tool, dir, io + "--max-area inf", 2, "--max-area inf" + w, "--max-area");
    expect_error(tool, dir, io + "--max-iter -1", 2, "--max-iter -1" + w, "--max-iter");
    expect_error(tool, dir, io + "--threads -1", 2, "--threads -1" + w, "--threads");
    expect_error(tool, dir, io + "--max-vertices -1", 2, "--max-vertices -1" + w, "--max-vertices");
    expect_error(tool, dir, io + "--shape-bound -1", 2, "--shape-bound -1" + w, "--shape-bound");
    expect_error(tool, dir, io + "--shape-bound 0.3", 2,
                 "--shape-bound 0.3 with the native triangulator" + w, "--shape-bound");
    expect_error(tool, dir, io + "--qp simplex", 2, "--qp simplex" + w, "--qp");
    expect_error(tool, dir, io + "--triangulator triangle", 2, "--triangulator triangle" + w,
                 "--triangulator");
    expect_error(tool, dir, io + "--bogus", 2, "unknown option" + w, "--bogus");
  }
  expect_error(tool, dir, "-o \"" + out + "\"", 2, "no input", "input");
  expect_error(tool, dir,
               "-i \"" + in + "\" -o \"" + dir + "/no/such/dir/out.contour\" --quiet" + params, 1,
               "unwritable output");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::cerr << "usage: " << argv[0] << " <loft-repair> <work folder> [<shared folder>]\n";
    return 2;
  }
  const std::string tool = argv[1], dir = argv[2];
  std::system(("mkdir -p \"" + dir + "\"").c_str());
  if (argc == 4) return shipped(tool, dir, argv[3]);
  // the input: nested spheres (shell label 1, core label 2) cut by three planes, each plane's
  // circles perturbed independently
  const std::vector<loft::SyntheticSphere> shape = {{Eigen::Vector3d(0, 0, 0), 1.0, 1, 0},
                                                    {Eigen::Vector3d(0.1, 0, 0), 0.5, 2, 1}};
  const std::vector<loft::SyntheticPlane> planes = {{Eigen::Vector3d(0, 0, 1), 0.1},
                                                    {Eigen::Vector3d(1, 0, 0.1), -0.05},
                                                    {Eigen::Vector3d(0, 1, 1), 0.05}};
  const auto net = loft::synthetic_sphere_network(shape, planes, 0.06, 1);
  const std::string in = dir + "/synthetic.contour", out = dir + "/repaired.contour",
                    stats = dir + "/stats.json", obj = dir + "/repaired.obj";
  loft::write_contour(in, net);
  const std::string params = " --step 0.15 --max-area 0.02 --lambda 0.005 --threads 1";
  const Setup setup{tool, dir, in, out, stats, obj, params};

  const nlohmann::json j = check_good_run(setup);
  check_keep_topology(setup);
  check_boundary_network(setup);
  check_report_fallback(setup);
  check_relative_sizes(setup, j);
  check_plain_run_and_help(setup);
  check_progress(setup);
  check_version(setup);
  check_bad_input(setup);
  if (failures == 0) std::cout << "tools.loft_repair: all checks passed\n";
  return failures == 0 ? 0 : 1;
}
