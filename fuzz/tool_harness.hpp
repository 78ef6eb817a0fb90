// Shared by the tool fuzz targets (tool_vipss.cpp, tool_repair.cpp, tool_sections.cpp): runs a
// tool's `main` (compiled into the target under another name) on the fuzzed input file with a
// command line picked from the first byte, and checks the tool's contract (docs/concepts.md,
// "Tools"): a documented exit code, and on failure one clear line `<tool>: <message>` on stderr
// that is not the text of a standard-library exception escaping the library.
#ifndef LOFT_FUZZ_TOOL_HARNESS_HPP
#define LOFT_FUZZ_TOOL_HARNESS_HPP

#include <fcntl.h>
#include <sanitizer/common_interface_defs.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace loft_fuzz {

/// The tool's stderr and exit code.
struct ToolRun {
  int rc = 0;
  std::string err;
};

/// The per-process work folder (under $LOFT_FUZZ_TMP, default /tmp); the tools run with it as
/// the current directory, so every file they write is relative to it.
inline const std::string& tool_workdir() {
  static const std::string dir = [] {
    const char* base = std::getenv("LOFT_FUZZ_TMP");
    std::string d = std::string(base ? base : "/tmp") + "/loft-fuzz-tool-" +
                    std::to_string(static_cast<long>(::getpid()));
    std::filesystem::create_directories(d);
    // sanitizer reports keep going to the real stderr while the tool's stderr is captured
    static const int real_stderr = ::dup(2);
    __sanitizer_set_report_fd(reinterpret_cast<void*>(static_cast<std::intptr_t>(real_stderr)));
    return d;
  }();
  return dir;
}

/// Writes `size` bytes to `name` in the work folder.
inline void tool_write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(tool_workdir() + "/" + name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the harness, not the tool, failed
}

/// Runs `tool_main(args)` in the work folder with stdout discarded and stderr captured, then
/// removes everything the tool wrote.
template <class Main>
ToolRun run_tool(Main tool_main, std::vector<std::string> args) {
  const std::string dir = tool_workdir();
  const std::string errfile = dir + "/.stderr";
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const int saved_out = ::dup(1), saved_err = ::dup(2);
  const int devnull = ::open("/dev/null", O_WRONLY);
  const int errfd = ::open(errfile.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600);
  if (saved_out < 0 || saved_err < 0 || devnull < 0 || errfd < 0) std::abort();
  ::dup2(devnull, 1);
  ::dup2(errfd, 2);
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  ToolRun r;
  r.rc = tool_main(static_cast<int>(args.size()), argv.data());
  std::filesystem::current_path(cwd);
  std::fflush(stdout);
  std::fflush(stderr);
  ::dup2(saved_out, 1);
  ::dup2(saved_err, 2);
  ::close(saved_out);
  ::close(saved_err);
  ::close(devnull);
  ::close(errfd);
  std::ifstream in(errfile, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  for (const auto& e : std::filesystem::directory_iterator(dir)) std::filesystem::remove_all(e);
  return r;
}

/// Aborts (a finding) unless the run kept the contract: `rc` in `codes`; when `rc != 0`, stderr
/// is non-empty, every line of it starts with `"<tool>: "`, and none is the `what()` of a
/// standard-library exception (`std::bad_alloc`, `vector::_M_range_check`, `stoi`, a JSON
/// library error), which would mean a bad input escaped the library's checks. Text the message
/// quotes from the input (between single quotes) is not searched, and neither is a marker that
/// the input itself contains (`input`, the file's bytes): a quote inside a quoted token would
/// otherwise end the quoted text early (the input `1'basic_string` is quoted as
/// `'1'basic_string'`). A quote separates words, so that pieces of the input between quotes
/// do not join into a marker (`'ba''d_alloc'` is not `bad_alloc`).
inline void check_tool_run(const ToolRun& r, const std::string& tool, std::vector<int> codes,
                           const std::vector<std::string>& args, const std::string& input = "") {
  const auto in_input = [&](const char* marker) { return input.find(marker) != std::string::npos; };
  auto fail = [&](const char* why) {
    std::string cmd;
    for (const auto& a : args) cmd += a + " ";
    std::fprintf(stderr, "tool contract broken (%s): rc=%d\n  command: %s\n  stderr: %s\n", why,
                 r.rc, cmd.c_str(), r.err.c_str());
    std::abort();
  };
  bool known = false;
  for (int c : codes) known = known || c == r.rc;
  if (!known) fail("undocumented exit code");
  if (r.rc == 0) return;
  if (r.err.empty()) fail("non-zero exit without a message");
  std::istringstream lines(r.err);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    if (line.rfind(tool + ": ", 0) != 0) fail("a line not prefixed with the tool's name");
    // the message without the input text it quotes ('...'), which may hold anything
    std::string own;
    bool quoted = false;
    for (char c : line.substr(tool.size() + 2)) {
      if (c == '\'') {
        quoted = !quoted;
        own += ' ';  // text on both sides of a quote is not one word
      } else if (!quoted) {
        own += c;
      }
    }
    for (const char* bad :
         {"std::", "bad_alloc", "_M_", "json.exception", "basic_string", "unknown exception"})
      if (own.find(bad) != std::string::npos && !in_input(bad))
        fail("a standard-library exception escaped");
    for (const char* bare : {"stoi", "stol", "stod", "stof", "vector", "map::at"})
      if (own == bare && !in_input(bare)) fail("a standard-library exception escaped");
  }
}

/// A command line.
using Args = std::vector<std::string>;

/// One column of a tool target's command-line table: `bits` bits of the choice byte (the first
/// input byte) pick one of `alternatives`; an index past the end adds nothing.
struct Field {
  int bits = 0;
  std::vector<Args> alternatives;
};

/// A tool fuzz target: the tool's name (the prefix of its stderr lines), its documented exit
/// codes, and its command-line table: `base`, then one alternative per field, the fields taking
/// the choice byte's bits from the lowest up. The fuzzed file is written under the name of the
/// first argument that starts with `in.` (e.g. `in.contour`).
struct ToolTarget {
  std::string tool;
  std::vector<int> exit_codes;
  Args base;
  std::vector<Field> fields;

  /// The command line the choice byte `choice` picks.
  Args command_line(std::uint8_t choice) const {
    Args args = base;
    int shift = 0;
    for (const Field& f : fields) {
      const unsigned index = (static_cast<unsigned>(choice) >> shift) & ((1u << f.bits) - 1u);
      shift += f.bits;
      if (index < f.alternatives.size())
        args.insert(args.end(), f.alternatives[index].begin(), f.alternatives[index].end());
    }
    if (shift > 8) std::abort();  // the table uses more than the choice byte
    return args;
  }

  /// The input file's name in `args` (the first argument starting with `in.`).
  static std::string input_name(const Args& args) {
    for (const auto& a : args)
      if (a.rfind("in.", 0) == 0) return a;
    std::abort();  // a table without an input file
  }
};

/// The body of a tool target's LLVMFuzzerTestOneInput: the first input byte picks the command
/// line of `target`, the rest is written to the input file; `accept(path)` (optional) may skip
/// the run of an input too large for the target's size limit (it must exercise the reader the
/// tool would use, so that no reader finding is hidden); then the tool runs and its contract is
/// checked (a finding aborts).
template <class Main, class Accept>
int fuzz_tool(const ToolTarget& target, Main tool_main, const std::uint8_t* data, std::size_t size,
              Accept accept) {
  const Args args = target.command_line(size ? data[0] : 0);
  const std::string input = ToolTarget::input_name(args);
  tool_write_input(input, size ? data + 1 : data, size ? size - 1 : 0);
  const std::string path = tool_workdir() + "/" + input;
  if (!accept(path)) {
    std::filesystem::remove(path);
    return 0;
  }
  const ToolRun r = run_tool(tool_main, args);
  const std::string text(reinterpret_cast<const char*>(size ? data + 1 : data),
                         size ? size - 1 : 0);
  check_tool_run(r, target.tool, target.exit_codes, args, text);
  return 0;
}

/// fuzz_tool without a size filter.
template <class Main>
int fuzz_tool(const ToolTarget& target, Main tool_main, const std::uint8_t* data,
              std::size_t size) {
  return fuzz_tool(target, tool_main, data, size, [](const std::string&) { return true; });
}

}  // namespace loft_fuzz

#endif
