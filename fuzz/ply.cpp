// libFuzzer target: loft::read_ply and loft::read_ply_points (ASCII, binary little- and
// big-endian).
#include "loft/io/ply.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string p = loft_fuzz::file(data, size, ".ply");
  loft_fuzz::run([&] {
    const auto d = loft::read_ply(p);
    for (Eigen::Index t = 0; t < d.faces.rows(); ++t)
      for (int k = 0; k < 3; ++k)
        if (d.faces(t, k) < 0 || d.faces(t, k) >= d.vertices.rows()) std::abort();
    if (!d.vertices.allFinite()) std::abort();
  });
  loft_fuzz::run([&] { loft::read_ply_points(p); });
  return 0;
}
