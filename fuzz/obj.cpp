// libFuzzer target: loft::read_obj (v, f and l records).
#include "loft/io/obj.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string p = loft_fuzz::file(data, size, ".obj");
  loft_fuzz::run([&] {
    const auto d = loft::read_obj(p);
    for (Eigen::Index t = 0; t < d.faces.rows(); ++t)
      for (int k = 0; k < 3; ++k)
        if (d.faces(t, k) < 0 || d.faces(t, k) >= d.vertices.rows()) std::abort();
    for (const auto& l : d.lines)
      for (int i : l)
        if (i < 0 || i >= d.vertices.rows()) std::abort();
  });
  return 0;
}
