// Helpers shared by the io tests: temporary files.
#ifndef LOFT_TESTS_IO_TEST_UTIL_HPP
#define LOFT_TESTS_IO_TEST_UTIL_HPP

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

inline std::string tmp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("loft_test_io_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

inline std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = tmp_path(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

#endif
