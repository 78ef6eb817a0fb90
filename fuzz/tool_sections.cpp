// libFuzzer target: the whole input path of loft-sections (tools/loft-sections/main.cpp,
// compiled in under another name): the argument handling (the first input byte picks the
// command line), the .contour reader, the input validation, the consistency check, the plane
// arrangement and the tet mesh on a tiny lattice, and (for some command lines) the candidates and
// the selection. The contract is the tool's (fuzz/tool_harness.hpp): exit 0-4, and on failure
// one line "loft-sections: <message>".
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "loft/io/contour.hpp"
#include "loft/sections.hpp"
#include "tool_harness.hpp"

#define main loft_sections_main
#include "../tools/loft-sections/main.cpp"
#undef main

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto in = loft_fuzz::split_tool_input(data, size);
  loft_fuzz::tool_write_input("in.contour", in.data, in.size);
  std::vector<std::string> args = {"loft-sections", "in.contour", "-o", "out", "--threads", "1"};
  switch (in.choice & 7) {  // stages, on a tiny lattice
    case 0:
      args.insert(args.end(), {"--resolution", "3"});
      break;
    case 1:
      args.insert(args.end(), {"--resolution", "4", "--stats", "s.json"});
      break;
    case 2:
      args.insert(args.end(), {"--resolution", "3", "--refine-rounds", "0"});
      break;
    case 3:
      args.insert(args.end(), {"--resolution", "3", "--until", "candidates", "--stats", "s.json"});
      break;
    case 4:
      args.insert(args.end(), {"--resolution", "3", "--until", "selection"});
      break;
    case 5:
      args.insert(args.end(), {"--resolution", "0"});
      break;  // bad value
    case 6:
      args.insert(args.end(), {"--resolution", "3", "--until", "surface"});
      break;
    default:
      args.insert(args.end(), {"--resolution", "3", "--mesher", "tetgen"});
      break;
  }
  switch ((in.choice >> 3) & 7) {  // more bad flag values
    case 1:
      args.insert(args.end(), {"--density", "100"});
      break;
    case 2:
      args.insert(args.end(), {"--rays", "hexagonal"});
      break;
    case 3:
      args.insert(args.end(), {"--refine-rounds", "-1"});
      break;
    case 4:
      args.insert(args.end(), {"--threads", "-2"});
      break;
    case 5:
      args.insert(args.end(), {"--resolution"});
      break;  // missing value
    default:
      break;
  }
  const auto r = loft_fuzz::run_tool(loft_sections_main, args);
  loft_fuzz::check_tool_run(r, "loft-sections", {0, 1, 2, 3, 4}, args);
  return 0;
}
