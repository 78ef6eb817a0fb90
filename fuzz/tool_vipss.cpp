// libFuzzer target: the whole input path of loft-vipss (tools/loft-vipss/main.cpp, compiled in
// under another name): the argument handling (the first input byte picks one of 256 command
// lines, good and bad), the .xyz / .ply reader, the parameter checks, VIPSS and the surfacing on
// a tiny grid. The contract is the tool's (fuzz/tool_harness.hpp): exit 0, 1 or 2, and on
// failure one line "loft-vipss: <message>".
//
// The tiny size limit: an input that reads as more than kMaxPoints points is read (so the
// reader's contract is still checked on it) but not run through VIPSS, whose dense solves and
// optimisation would take seconds under the sanitizers (a 25-point input took 3.3 CPU-s).
#include "common/tool_support.hpp"
#include "loft/io.hpp"
#include "loft/surface.hpp"
#include "loft/vipss.hpp"
#include "tool_harness.hpp"

#define main loft_vipss_main
#include "../tools/loft-vipss/main.cpp"
#undef main

namespace {

constexpr Eigen::Index kMaxPoints = 16;

// false when the file reads as more than kMaxPoints points; a loft::Error is the tool's to
// report, anything else escapes (a reader finding)
bool small_enough(const std::string& path) {
  try {
    const bool ply = path.size() >= 4 && path.compare(path.size() - 4, 4, ".ply") == 0;
    const loft::PointSet ps = ply ? loft::read_ply_points(path) : loft::read_xyz(path);
    return ps.points.rows() <= kMaxPoints;
  } catch (const loft::Error&) {
    return true;
  }
}

const loft_fuzz::ToolTarget& target() {
  static const loft_fuzz::ToolTarget t{
      "loft-vipss",
      {0, 1, 2},
      {"loft-vipss"},
      {
          {2,  // input: positional or -i, .xyz or .ply
           {{"in.xyz", "-q", "--threads", "1"},
            {"in.ply", "-q", "--threads", "1"},
            {"-i", "in.xyz", "--quiet", "--threads", "1"},
            {"-i", "in.ply", "--quiet", "--threads", "1"}}},
          {3,  // outputs and surfacing; the last three are usage errors
           {{"-o", "out.ply", "--grid", "6"},
            {"-o", "out.obj", "--grid", "6", "--stats", "s.json", "--normals", "n.ply"},
            {"-o", "out.svg", "--grid", "6"},
            {"--no-surface", "--stats", "s.json"},
            {"-o", "out.ply", "--grid", "4", "--full-grid", "--ascii"},
            {"-o", "out.ply", "--grid", "1"},
            {"-o", "out.txt"},
            {"--grid", "6", "--bogus"}}},
          {3,  // --lambda, --threads (bad: -1, nan, -3, a missing value)
           {{},
            {"--lambda", "0.01"},
            {"--lambda", "1e300"},
            {"--lambda", "-1"},
            {"--lambda", "nan"},
            {"--threads", "-3"},
            {"--lambda"}}},
      }};
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return loft_fuzz::fuzz_tool(target(), loft_vipss_main, data, size, small_enough);
}
