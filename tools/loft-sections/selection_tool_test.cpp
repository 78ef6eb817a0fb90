// ctest tools.loft_sections_selection: loft-sections --until selection on two parallel squares
// (the middle cell holds a tube or two caps): constraints from the command line and from a
// protocol file, pins, the exit code 4 with STATS (constraints_met false, closest) when the
// constraints cannot be met, and one-line errors for malformed constraints, pins and files.
//
// usage: loft-sections-selection-test <path to loft-sections> <work folder>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/tool_test_support.hpp"
#include "loft/io/contour.hpp"

namespace {
using namespace loft_tool_test;  // check, failures, read_all, run

// runs the tool, returns the exit code; stderr in `err`
int tool_run(const std::string& tool, const std::string& dir, const std::string& args,
             std::string& err) {
  const Run r = run(tool, dir, args);
  err = r.err;
  return r.code;
}

nlohmann::json stats_of(const std::string& file) {
  try {
    return nlohmann::json::parse(read_all(file));
  } catch (const std::exception& e) {
    check(false, file + " parses: " + e.what());
  }
  return nlohmann::json::object();
}

// the unit square on the plane z = h, label 1 inside
loft::CurvePlane<double> square_at(double h) {
  loft::CurvePlane<double> p;
  p.normal = Eigen::Vector3d::UnitZ();
  p.offset = h;
  p.vertices.resize(4, 3);
  p.vertices << 0, 0, h, 1, 0, h, 1, 1, h, 0, 1, h;
  p.edges.resize(4, 2);
  p.labels.resize(4, 2);
  for (int i = 0; i < 4; ++i) {
    p.edges.row(i) << i, (i + 1) % 4;
    p.labels.row(i) << 1, 0;
  }
  return p;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: loft-sections-selection-test <loft-sections> <work folder>\n";
    return 2;
  }
  const std::string tool = argv[1], dir = argv[2];
  ::mkdir(dir.c_str(), 0755);
  loft::CurveNetwork<double> two;
  two.planes.push_back(square_at(0));
  two.planes.push_back(square_at(0.8));
  loft::write_contour(dir + "/two.contour", two);
  const std::string base = "\"" + dir + "/two.contour\" -o \"" + dir + "/o\" --resolution 10 " +
                           "--until selection --stats \"" + dir + "/s.json\" ";
  std::string err;
  // one sphere (the tube) and two spheres (caps): both reachable, each met
  for (const auto& c : {std::string("1=0"), std::string("1=0,0"), std::string("1=-1")}) {
    std::remove((dir + "/s.json").c_str());
    const int code = tool_run(tool, dir, base + "--constrain " + c, err);
    check(code == 0, "--constrain " + c + ": exit 0, got " + std::to_string(code) + " " + err);
    const auto j = stats_of(dir + "/s.json");
    check(j.value("constraints_met", false), c + ": constraints_met");
    check(j.contains("picked_per_cell") && j["picked_per_cell"].size() == 3, c + ": 3 picks");
    check(j.contains("dp_states_max") && j.contains("dp_front_max"), c + ": dp counters");
    check(j.contains("timings_s") && j["timings_s"].contains("selection"), c + ": timing");
    check(!j.contains("closest"), c + ": no closest when met");
    check(j.value("num_labels", -1) == 2, c + ": num_labels is the label count");
    check(!j["selection"].contains("num_labels"), c + ": one key per meaning");
    check(j.contains("labels") && j["labels"].is_object(),
          c + ": labels is the achieved topology (an object) in selection runs");
    if (j.contains("labels") && j["labels"].contains("1")) {
      const auto g = j["labels"]["1"];
      check(c == "1=0,0" ? g == nlohmann::json({0, 0}) : g == nlohmann::json({0}),
            c + ": achieved genera of label 1 " + g.dump());
    } else {
      check(false, c + ": labels.1 in STATS");
    }
    if (j.contains("picked_per_cell") && j["picked_per_cell"].size() == 3 && c != "1=-1") {
      // the middle cell decides: tube vs caps; the outer cells have one candidate
      check(j["picked_per_cell"][0] == 0 && j["picked_per_cell"][2] == 0, c + ": outer picks");
    }
  }
  // the two middle picks differ
  {
    tool_run(tool, dir, base + "--constrain 1=0", err);
    const auto a = stats_of(dir + "/s.json");
    tool_run(tool, dir, base + "--constrain 1=0,0", err);
    const auto b = stats_of(dir + "/s.json");
    check(a.contains("picked_per_cell") && b.contains("picked_per_cell") &&
              a["picked_per_cell"][1] != b["picked_per_cell"][1],
          "tube and caps are different picks of the middle cell");
    // pinning the caps' rank under the one-sphere constraint cannot be met: exit 4, STATS
    if (b.contains("picked_per_cell")) {
      const std::string pin = "--pin 1=" + b["picked_per_cell"][1].dump();
      std::remove((dir + "/s.json").c_str());
      const int code = tool_run(tool, dir, base + "--constrain 1=0 " + pin, err);
      check(code == 4, "pinned caps + one sphere: exit 4, got " + std::to_string(code));
      check(err.find("cannot be met") != std::string::npos, "message: " + err);
      const auto j = stats_of(dir + "/s.json");
      check(j.contains("constraints_met") && j["constraints_met"] == false, "met false");
      check(j.contains("closest") && !j["closest"].empty() &&
                j["closest"][0]["labels"]["1"] == nlohmann::json({0, 0}) &&
                j["closest"][0]["distance"] == 1,
            "closest: two spheres at distance 1");
    }
  }
  // genus 1 is not reachable: exit 4, closest reported
  {
    const int code = tool_run(tool, dir, base + "--constrain 1=1", err);
    check(code == 4, "1=1: exit 4, got " + std::to_string(code));
    const auto j = stats_of(dir + "/s.json");
    check(j.contains("closest") && !j["closest"].empty(), "1=1: closest");
  }
  // protocol files: the published form (labels 0 and 1), a wrong label count, --constrain wins
  {
    std::ofstream(dir + "/ok.txt") << "-1 2\n-1\n0 0\n#\n-1 1\n-1\n0\n";
    int code = tool_run(tool, dir, base + "--topology \"" + dir + "/ok.txt\"", err);
    check(code == 0, "protocol: exit 0, got " + std::to_string(code) + " " + err);
    auto j = stats_of(dir + "/s.json");
    check(j.contains("labels") && j["labels"]["1"] == nlohmann::json({0, 0}), "protocol: 2x g0");
    code = tool_run(tool, dir, base + "--topology \"" + dir + "/ok.txt\" --constrain 1=0", err);
    j = stats_of(dir + "/s.json");
    check(code == 0 && j["labels"]["1"] == nlohmann::json({0}), "--constrain overrides");
    std::ofstream(dir + "/bad.txt") << "-1 1 -1\n-1\n0\n-1\n";
    code = tool_run(tool, dir, base + "--topology \"" + dir + "/bad.txt\"", err);
    check(code == 1 && err.find("bad.txt:1") != std::string::npos &&
              err.find("3 entries") != std::string::npos,
          "label count mismatch names line 1: " + err);
  }
  // malformed options: exit 2 (a bad command line, checked before the input is read) with one
  // line naming the flag; options that do not fit the input (a label or cell it does not have,
  // a missing protocol file): exit 1 with one line
  struct Bad {
    std::string args;
    int code;
    std::string names;
  };
  for (const Bad& bad : {Bad{"--constrain 1=x", 2, "--constrain '1=x'"}, Bad{"--pin x", 2, "--pin"},
                         Bad{"--constrain 5=0", 1, "--constrain"}, Bad{"--pin 7=0", 1, ""},
                         Bad{"--pin 1=9", 1, ""}, Bad{"--topology /nonexistent/p.txt", 1, ""}}) {
    const int code = tool_run(tool, dir, base + bad.args, err);
    int lines = 0;
    for (char ch : err) lines += ch == '\n';
    check(code == bad.code && lines == 1 && err.rfind("loft-sections: ", 0) == 0 &&
              err.find(bad.names) != std::string::npos,
          bad.args + ": exit " + std::to_string(bad.code) + " with one line naming '" + bad.names +
              "', got " + std::to_string(code) + " [" + err + "]");
  }
  if (failures) std::cerr << failures << " failure(s)\n";
  return failures ? 1 : 0;
}
