// Replays tests/fuzz_regressions/<reader>/*: every input the fuzzers (fuzz/) found must now read
// or be refused with a loft:: exception that says what is wrong, quickly and without a large
// allocation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "loft/io/contour.hpp"
#include "loft/io/obj.hpp"
#include "loft/io/ply.hpp"
#include "loft/io/topology_protocol.hpp"
#include "loft/io/xyz.hpp"
#include "loft/sections/candidates_io.hpp"

namespace {

std::vector<std::string> fuzz_regression_files(const std::string& reader) {
  const std::filesystem::path dir =
      std::filesystem::path(LOFT_TEST_DATA_DIR) / ".." / "tests" / "fuzz_regressions" / reader;
  std::vector<std::string> out;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string fuzz_file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The reader returns, or throws a loft::Error with a message; returns that message ("" = read).
std::string fuzz_replay(const std::function<void()>& read) {
  try {
    read();
  } catch (const loft::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("fuzz regressions: contour", "[io][fuzz]") {
  const auto files = fuzz_regression_files("contour");
  CHECK(files.size() >= 3);
  for (const auto& f : files) {
    INFO(f);
    const std::string msg = fuzz_replay([&] { loft::read_contour<double>(f); });
    CHECK_FALSE(msg.empty());  // every file found so far is hostile
    CHECK(msg.find(f) != std::string::npos);
  }
  // from a string stream too (the size bound needs only a seekable stream)
  for (const auto& f : files) {
    INFO(f);
    std::istringstream in(fuzz_file_text(f));
    CHECK_FALSE(fuzz_replay([&] { loft::read_contour<double>(in, "s.contour"); }).empty());
  }
}

TEST_CASE("fuzz regressions: hostile .contour counts fail before allocating", "[io][fuzz]") {
  std::istringstream in("1\n0 0 1 0\n100000000 100000000\n0 0 0\n");
  const std::string msg = fuzz_replay([&] { loft::read_contour<double>(in, "h.contour"); });
  CHECK(msg.find("h.contour:3") != std::string::npos);
  CHECK(msg.find("100000000 vertices") != std::string::npos);
}

TEST_CASE("fuzz regressions: ply", "[io][fuzz]") {
  const auto files = fuzz_regression_files("ply");
  CHECK(files.size() >= 4);
  for (const auto& f : files) {
    INFO(f);
    const std::string msg = fuzz_replay([&] { loft::read_ply(f); });
    if (f.find("empty_element") != std::string::npos) {
      CHECK(msg.empty());  // a valid file: the empty element has no bytes
      CHECK(loft::read_ply(f).vertices.rows() == 3);
    } else {
      CHECK(msg.find(f) != std::string::npos);
    }
    fuzz_replay([&] { loft::read_ply_points(f); });
  }
  const std::string binary = fuzz_replay([&] {
    for (const auto& f : files)
      if (f.find("hostile_vertex_count_binary") != std::string::npos) loft::read_ply(f);
  });
  CHECK(binary.find("2000000000 vertices") != std::string::npos);
}

TEST_CASE("fuzz regressions: subnormal and underflowing coordinates are numbers", "[io][fuzz]") {
  // strtod reports ERANGE for them; only overflow (infinite) is an error
  for (const auto& f : fuzz_regression_files("xyz"))
    if (f.find("subnormal") != std::string::npos) {
      const auto ps = loft::read_xyz(f);
      REQUIRE(ps.points.rows() == 3);
      CHECK(ps.points(0, 0) > 0);
      CHECK(ps.points(0, 0) < 1e-300);
      CHECK(ps.points(1, 1) >= 0);
    }
  CHECK(fuzz_regression_files("xyz").size() >= 1);
}

TEST_CASE("fuzz regressions: xyz, obj, protocol, candidates", "[io][fuzz]") {
  for (const auto& f : fuzz_regression_files("xyz")) fuzz_replay([&] { loft::read_xyz(f); });
  for (const auto& f : fuzz_regression_files("obj")) fuzz_replay([&] { loft::read_obj(f); });
  for (const auto& f : fuzz_regression_files("protocol"))
    fuzz_replay([&] { loft::read_topology_protocol(f); });
  for (const auto& f : fuzz_regression_files("candidates"))
    fuzz_replay([&] { loft::read_cell_candidates(f); });
  SUCCEED("replayed");
}
