// libFuzzer target: loft::read_xyz (point files), with the dimension from the columns and
// with dimension 3.
#include "loft/io/xyz.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string p = loft_fuzz::file(data, size, ".xyz");
  for (int dim : {0, 3})
    loft_fuzz::run([&] {
      loft::XyzReadParams o;
      o.dimension = dim;
      const auto ps = loft::read_xyz(p, o);
      if (ps.points.rows() == 0) std::abort();  // documented: "no points found" is an error
      if (ps.normals.size() != 0 && ps.normals.rows() != ps.points.rows()) std::abort();
    });
  return 0;
}
