// libFuzzer target: the whole input path of loft-repair (tools/loft-repair/main.cpp, compiled
// in under another name, without CGAL: the default native triangulator): the argument handling
// (the first input byte picks the command line), the .contour reader, the parameter checks, and
// the repair itself on a coarse discretisation (step 0.1 D, area 0.01 D^2, few flips). The
// contract is the tool's (fuzz/tool_harness.hpp): exit 0-3, and on failure one line
// "loft-repair: <message>" (warnings are lines with the same prefix).
//
// The tiny size limit: --max-vertices 1000. Sizes relative to D do not bound the plane meshes:
// refinement around a feature much smaller than D (a unit square beside a 50-unit plane) made
// 4780 vertices from 161 bytes, whose repair and site analysis took 3.3 s in a release build and
// minutes under the sanitizers (tests/fuzz_regressions/tool_repair/). Above the limit the tool
// stops with one line (exit 1) right after the discretisation.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "loft/io/contour.hpp"
#include "loft/repair.hpp"
#include "tool_harness.hpp"

#define main loft_repair_main
#include "../tools/loft-repair/main.cpp"
#undef main

namespace {

const loft_fuzz::ToolTarget& target() {
  static const loft_fuzz::ToolTarget t{
      "loft-repair",
      {0, 1, 2, 3},
      {"loft-repair", "-i", "in.contour", "-o", "out.contour", "--quiet", "--threads", "1",
       "--step-fraction", "0.1", "--area-fraction", "0.01", "--max-iter", "20", "--max-vertices",
       "1000"},
      {
          {3,  // options; the last three are bad values
           {{},
            {"--qp", "admm"},
            {"--obj", "out.obj", "--shape-bound", "0"},
            {"--lambda", "0.5", "--eta", "0.5"},
            {"--lambda", "-1"},
            {"--eta", "nan"},
            {"--qp", "simplex"}}},
          {1, {{}, {"--stats", "s.json"}}},
      }};
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return loft_fuzz::fuzz_tool(target(), loft_repair_main, data, size);
}
