// Every module's umbrella header <loft/<module>.hpp> includes every public header of the module
// (all of include/loft/<module>/ except detail/ folders), and <loft/loft.hpp> includes every
// umbrella (docs/concepts.md, section 8). Reads the source tree, so a header added without its
// umbrella line fails here.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path umbrella_include_root() {
  return fs::path(LOFT_TEST_DATA_DIR) / ".." / "include" / "loft";
}

std::string umbrella_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool umbrella_includes(const std::string& text, const std::string& header) {
  return text.find("#include \"loft/" + header + "\"") != std::string::npos;
}

}  // namespace

TEST_CASE("umbrella headers list every public header of their module", "[core][headers]") {
  const fs::path root = umbrella_include_root();
  REQUIRE(fs::is_directory(root));
  int modules = 0;
  for (const auto& dir : fs::directory_iterator(root)) {
    if (!dir.is_directory()) continue;
    const std::string module = dir.path().filename().string();
    if (module == "adapters") continue;  // third-party models: never in an umbrella
    const fs::path umbrella = root / (module + ".hpp");
    INFO("module " << module);
    REQUIRE(fs::is_regular_file(umbrella));
    const std::string text = umbrella_text(umbrella);
    ++modules;
    for (auto it = fs::recursive_directory_iterator(dir.path());
         it != fs::recursive_directory_iterator(); ++it) {
      if (it->is_directory() && it->path().filename() == "detail") {
        it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file() || it->path().extension() != ".hpp") continue;
      const std::string header = fs::relative(it->path(), root).generic_string();
      INFO("header " << header);
      CHECK(umbrella_includes(text, header));
    }
  }
  CHECK(modules >= 9);
  // loft.hpp: every umbrella
  const std::string all = umbrella_text(root / "loft.hpp");
  for (const auto& f : fs::directory_iterator(root)) {
    if (!f.is_regular_file() || f.path().extension() != ".hpp") continue;
    const std::string name = f.path().filename().string();
    if (name == "loft.hpp") continue;
    INFO("umbrella " << name);
    CHECK(umbrella_includes(all, name));
  }
}
