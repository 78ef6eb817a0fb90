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

namespace {

const loft_fuzz::ToolTarget& target() {
  static const loft_fuzz::ToolTarget t{
      "loft-sections",
      {0, 1, 2, 3, 4},
      {"loft-sections", "in.contour", "-o", "out", "--threads", "1"},
      {
          {3,  // stages, on a tiny lattice; the last three are bad values
           {{"--resolution", "3"},
            {"--resolution", "4", "--stats", "s.json"},
            {"--resolution", "3", "--refine-rounds", "0"},
            {"--resolution", "3", "--until", "candidates", "--stats", "s.json"},
            {"--resolution", "3", "--until", "selection"},
            {"--resolution", "0"},
            {"--resolution", "3", "--until", "surface"},
            {"--resolution", "3", "--mesher", "tetgen"}}},
          {3,  // more bad flag values, and a missing value
           {{},
            {"--density", "100"},
            {"--rays", "hexagonal"},
            {"--refine-rounds", "-1"},
            {"--threads", "-2"},
            {"--resolution"}}},
      }};
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return loft_fuzz::fuzz_tool(target(), loft_sections_main, data, size);
}
