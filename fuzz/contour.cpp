// libFuzzer target: loft::read_contour (.contour networks) from a stream.
#include "loft/io/contour.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  loft_fuzz::run([&] {
    std::istringstream in(loft_fuzz::text(data, size));
    std::vector<bool> flipped;
    const auto net = loft::read_contour<double>(in, "fuzz.contour", &flipped);
    if (flipped.size() != net.planes.size()) std::abort();
  });
  return 0;
}
