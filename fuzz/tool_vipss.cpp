// libFuzzer target: the whole input path of loft-vipss (tools/loft-vipss/main.cpp, compiled in
// under another name): the argument handling (the first input byte picks one of 64 command lines,
// good and bad), the .xyz / .ply reader, the parameter checks, VIPSS and the surfacing on a tiny
// grid. The contract is the tool's (fuzz/tool_harness.hpp): exit 0, 1 or 2, and on failure one
// line "loft-vipss: <message>".
#include "common/tool_support.hpp"
#include "loft/io.hpp"
#include "loft/surface.hpp"
#include "loft/vipss.hpp"
#include "tool_harness.hpp"

#define main loft_vipss_main
#include "../tools/loft-vipss/main.cpp"
#undef main

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto in = loft_fuzz::split_tool_input(data, size);
  const bool ply = in.choice & 1;
  const std::string file = ply ? "in.ply" : "in.xyz";
  loft_fuzz::tool_write_input(file, in.data, in.size);
  std::vector<std::string> args = {"loft-vipss", file, "-q", "--threads", "1"};
  if (in.choice & 2) args = {"loft-vipss", "-i", file, "--quiet", "--threads", "1"};
  switch ((in.choice >> 2) & 7) {  // outputs and surfacing
    case 0:
      args.insert(args.end(), {"-o", "out.ply", "--grid", "6"});
      break;
    case 1:
      args.insert(args.end(),
                  {"-o", "out.obj", "--grid", "6", "--stats", "s.json", "--normals", "n.ply"});
      break;
    case 2:
      args.insert(args.end(), {"-o", "out.svg", "--grid", "6"});
      break;
    case 3:
      args.insert(args.end(), {"--no-surface", "--stats", "s.json"});
      break;
    case 4:
      args.insert(args.end(), {"-o", "out.ply", "--grid", "4", "--full-grid", "--ascii"});
      break;
    case 5:
      args.insert(args.end(), {"-o", "out.ply", "--grid", "1"});
      break;  // usage error
    case 6:
      args.insert(args.end(), {"-o", "out.txt"});
      break;  // usage error
    default:
      args.insert(args.end(), {"--grid", "6", "--bogus"});
      break;  // usage error
  }
  switch ((in.choice >> 5) & 7) {  // --lambda, --threads
    case 1:
      args.insert(args.end(), {"--lambda", "0.01"});
      break;
    case 2:
      args.insert(args.end(), {"--lambda", "1e300"});
      break;
    case 3:
      args.insert(args.end(), {"--lambda", "-1"});
      break;  // exit 2 naming --lambda
    case 4:
      args.insert(args.end(), {"--lambda", "nan"});
      break;
    case 5:
      args.insert(args.end(), {"--threads", "-3"});
      break;
    case 6:
      args.insert(args.end(), {"--lambda"});
      break;  // missing value
    default:
      break;
  }
  const auto r = loft_fuzz::run_tool(loft_vipss_main, args);
  loft_fuzz::check_tool_run(r, "loft-vipss", {0, 1, 2}, args);
  return 0;
}
