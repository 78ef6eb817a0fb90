// Helpers shared by the io tests: temporary files and the row checks of the reader tables.
#ifndef LOFT_TESTS_IO_TEST_UTIL_HPP
#define LOFT_TESTS_IO_TEST_UTIL_HPP

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "loft/core/error.hpp"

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

// what() of the loft::IoError that `run()` throws, or "" when it throws none.
template <class Run>
std::string io_error_of(const Run& run) {
  try {
    run();
  } catch (const loft::IoError& e) {
    return e.what();
  }
  return "";
}

// One row of a reader's table in docs/formats.md: `read(text)` throws a loft::IoError whose
// message contains `message`.
template <class Read>
void expect_read_error(const Read& read, const std::string& text, const std::string& message) {
  INFO("input: " << text);
  CHECK_THAT(io_error_of([&] { read(text); }), Catch::Matchers::Contains(message));
}

// The same for a reader of files: `text` written to the temporary file `name`, read by
// `read(path)`.
template <class Read>
void expect_read_error(const Read& read, const std::string& name, const std::string& text,
                       const std::string& message) {
  INFO("file " << name);
  expect_read_error([&](const std::string& t) { read(write_text(name, t)); }, text, message);
}

#endif
