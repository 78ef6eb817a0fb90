// libFuzzer target: loft::read_cell_candidates (the candidate file of loft-sections).
#include "fuzz_common.hpp"
#include "loft/sections/candidates_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  loft_fuzz::run([&] {
    std::istringstream in(loft_fuzz::text(data, size));
    const auto cells = loft::read_cell_candidates(in, "fuzz.cand");
    // what was read writes back and reads again to the same counts
    std::stringstream ss;
    loft::write_cell_candidates(ss, cells);
    const auto again = loft::read_cell_candidates(ss, "again.cand");
    if (again.size() != cells.size()) std::abort();
  });
  return 0;
}
