// libFuzzer target: the whole input path of loft-repair (tools/loft-repair/main.cpp, compiled
// in under another name): the argument handling (the first input byte picks the command line),
// the .contour reader, the parameter checks, and the repair itself on a coarse discretisation
// (step 0.1 D, area 0.01 D^2, few flips). The contract is the tool's (fuzz/tool_harness.hpp):
// exit 0-3, and on failure one line "loft-repair: <message>" (warnings are lines with the same
// prefix).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "loft/adapters/cgal_triangulation.hpp"
#include "loft/io/contour.hpp"
#include "loft/repair.hpp"
#include "tool_harness.hpp"

#define main loft_repair_main
#include "../tools/loft-repair/main.cpp"
#undef main

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto in = loft_fuzz::split_tool_input(data, size);
  loft_fuzz::tool_write_input("in.contour", in.data, in.size);
  std::vector<std::string> args = {"loft-repair",     "-i",      "in.contour",      "-o",
                                   "out.contour",     "--quiet", "--threads",       "1",
                                   "--step-fraction", "0.1",     "--area-fraction", "0.01",
                                   "--max-iter",      "20"};
  switch (in.choice & 7) {
    case 1:
      args.insert(args.end(), {"--qp", "admm"});
      break;
    case 2:
      args.insert(args.end(), {"--obj", "out.obj", "--shape-bound", "0"});
      break;
    case 3:
      args.insert(args.end(), {"--lambda", "0.5", "--eta", "0.5"});
      break;
    case 4:
      args.insert(args.end(), {"--lambda", "-1"});
      break;  // bad values
    case 5:
      args.insert(args.end(), {"--eta", "nan"});
      break;
    case 6:
      args.insert(args.end(), {"--qp", "simplex"});
      break;
    default:
      break;
  }
  if ((in.choice >> 3) & 1) args.insert(args.end(), {"--stats", "s.json"});
  const auto r = loft_fuzz::run_tool(loft_repair_main, args);
  loft_fuzz::check_tool_run(r, "loft-repair", {0, 1, 2, 3}, args);
  return 0;
}
