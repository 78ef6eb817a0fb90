// libFuzzer target: loft::parse_topology_protocol (Multitopo protocol files) and
// loft::parse_label_constraint (the command-line form L=G0,G1,...).
#include "fuzz_common.hpp"
#include "loft/io/topology_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string s = loft_fuzz::text(data, size);
  for (int n : {-1, 3})
    loft_fuzz::run([&] {
      std::istringstream in(s);
      const auto tc = loft::parse_topology_protocol(in, "fuzz.txt", n);
      if (n >= 0 && tc.num_labels != n) std::abort();
    });
  loft_fuzz::run([&] { loft::parse_label_constraint(s.substr(0, s.find('\n'))); });
  return 0;
}
