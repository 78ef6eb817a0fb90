// Shared by the fuzz targets: the input as a stream or as a temporary file, and the contract
// (a reader returns, or throws a loft:: exception; anything else is a bug and aborts).
#ifndef LOFT_FUZZ_COMMON_HPP
#define LOFT_FUZZ_COMMON_HPP

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "loft/core/error.hpp"

namespace loft_fuzz {

/// The input as a string (may hold NUL bytes).
inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Writes the input to a per-process temporary file with extension `ext` and returns its path
/// (for the readers that take a path).
inline std::string file(const std::uint8_t* data, std::size_t size, const char* ext) {
  const char* dir = std::getenv("LOFT_FUZZ_TMP");
  const std::string p = std::string(dir ? dir : "/tmp") + "/loft-fuzz-" +
                        std::to_string(static_cast<long>(::getpid())) + ext;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the harness, not the reader, failed
  return p;
}

/// Runs `f`; a loft::Error is the expected way to reject an input, any other exception
/// propagates (libFuzzer reports it as a crash: "deadly signal" after std::terminate).
template <class F>
void run(F&& f) {
  try {
    f();
  } catch (const loft::Error& e) {
    if (std::string(e.what()).empty()) std::abort();  // an error must say something
  }
}

}  // namespace loft_fuzz

#endif
