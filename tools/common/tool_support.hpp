// tool_support.hpp: what every loft command-line tool shares (docs/concepts.md, "Tools").
//
// - `parse_command_line`: CLI11 parsing with one-line errors and exit code 2; `--help` and
//   `--version` (added by `add_version_flag`) print to stdout and exit 0.
// - `check_flags`: the tool's checks of its flag values, run after parsing and before any input
//   is read; a `loft::InvalidInput` they throw is one line naming the **flag** (the Params field
//   in `where()` mapped to it by `map_field`, or a `where()` that is a flag already) and exit 2.
// - `report_error`: an exception of the run (bad input file, numerical failure, ...) as one
//   line on stderr and exit code 1.
// - `Progress`: a progress callback that draws on stderr only when stderr is a terminal.
// - JSON helpers: `json_number` (NaN/Inf -> null) and `write_json` (throws loft::IoError).
//
// Header-only and not installed: tools include it as "common/tool_support.hpp" with tools/ on
// their include path, and link CLI11::CLI11 and nlohmann_json::nlohmann_json.
#ifndef LOFT_TOOLS_COMMON_TOOL_SUPPORT_HPP
#define LOFT_TOOLS_COMMON_TOOL_SUPPORT_HPP

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "loft/core/error.hpp"
#include "loft/core/progress.hpp"
#include "loft/core/version.hpp"

namespace loft_tool {

/// Exit codes shared by every tool (docs/concepts.md §10). Codes from 3 up are the tool's own
/// "ran, but the result misses a promise" (loft-repair 3, loft-sections 3 and 4).
enum ExitCode : int {
  kSuccess = 0,  ///< done
  kError = 1,    ///< a loft::Error (bad input file, numerical failure, ...) or another exception
  kUsage = 2,    ///< a bad command line: unknown flag, missing argument, bad flag value
};

/// True when stderr is a terminal (progress is drawn only then, so no `\r` reaches log files).
inline bool stderr_is_terminal() noexcept {
  return isatty(STDERR_FILENO) == 1;
}

/// A progress bar on stderr, redrawn in place, one line per stage. Inactive (it draws nothing
/// and `callback()` is empty) unless `enabled`; tools pass `!quiet && stderr_is_terminal()`.
class Progress {
 public:
  explicit Progress(bool enabled) : m_enabled(enabled) {}
  bool enabled() const noexcept { return m_enabled; }

  /// A callback for `Params::progress`, or an empty one when inactive. The callback refers to
  /// `*this`, which must outlive the computation.
  loft::ProgressCallback callback() {
    if (!m_enabled) return {};
    return [this](const std::string& stage, double fraction) {
      draw(stage, fraction);
      return true;
    };
  }

  /// Ends the current line (after the last stage, or before an error message).
  void break_line() {
    if (m_open) std::fprintf(stderr, "\n");
    m_open = false;
    m_stage.clear();
    m_pct = -1;
  }

 private:
  void draw(const std::string& stage, double fraction) {
    const int pct = static_cast<int>(std::lround(100 * std::clamp(fraction, 0.0, 1.0)));
    if (stage == m_stage && pct == m_pct) return;
    if (stage != m_stage && m_open) std::fprintf(stderr, "\n");
    m_stage = stage;
    m_pct = pct;
    const int width = 30, fill = pct * width / 100;
    std::fprintf(stderr, "\r%-20s [%.*s%*s] %3d%%", stage.c_str(), fill,
                 "##############################", width - fill, "", pct);
    std::fflush(stderr);
    m_open = true;
  }

  bool m_enabled;
  bool m_open = false;
  std::string m_stage;
  int m_pct = -1;
};

/// The tool's name, used as the prefix of every message (`"<name>: ..."`).
class Tool {
 public:
  explicit Tool(std::string name) : m_name(std::move(name)) {}
  const std::string& name() const noexcept { return m_name; }

  /// Declares that a `loft::InvalidInput` whose `where()` is `field` (for example
  /// `"loft::VipssParams::lambda"`) is about the value of command-line flag `flag` (`"--lambda"`).
  void map_field(const std::string& field, const std::string& flag) { m_flags[field] = flag; }

  /// The flag that `where` (of a `loft::InvalidInput`) is about: the flag mapped to the field
  /// `where` by `map_field`, else `where` itself (tools throw with the flag as `where()`).
  std::string flag_of(const std::string& where) const {
    const auto it = m_flags.find(where);
    return it != m_flags.end() ? it->second : where;
  }

  /// Adds `--version`, which prints `"<name> <loft version>"` on stdout and exits 0.
  void add_version_flag(CLI::App& app) const {
    app.set_version_flag("--version", m_name + " " + loft::version_string(),
                         "print the loft version and exit");
  }

  /// Parses the command line. Returns -1 when the tool should go on; otherwise the exit code:
  /// 0 after `--help` / `--version` (printed on stdout), 2 after a parse error (one line on
  /// stderr naming the flag, e.g. `"loft-vipss: --grid: Value 1 not in range 2 to 2000"`).
  int parse_command_line(CLI::App& app, int argc, char** argv) const {
    try {
      app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --version
      app.exit(e);
      return kSuccess;
    } catch (const CLI::ParseError& e) {
      usage_error(e.what());
      return kUsage;
    }
    return -1;
  }

  /// Prints `"<name>: <message> (see --help)"` on stderr (a usage error; return `kUsage`).
  void usage_error(const std::string& message) const {
    std::fprintf(stderr, "%s: %s (see --help)\n", m_name.c_str(), message.c_str());
  }

  /// Runs `checks`, the tool's checks of its flag values (the `check()` of the Params it fills
  /// from flags, and its own), after parsing and before any input is read. Returns -1 when they
  /// pass; on a `loft::InvalidInput` it prints one line naming the flag,
  /// `"<name>: <flag>: <message> (see --help)"`, and returns `kUsage`. Other exceptions (for
  /// example a `loft::IoError` of a file a flag names) pass through to the tool's handler.
  int check_flags(const std::function<void()>& checks) const {
    try {
      checks();
    } catch (const loft::InvalidInput& e) {
      usage_error(flag_of(e.where()) + ": " + e.message());
      return kUsage;
    }
    return -1;
  }

  /// Reports an exception of the run on one line of stderr, `"<name>: <what()>"`, and returns
  /// `kError`. `progress` (may be null) ends an open progress line first. Flag values are
  /// checked before the run (`check_flags`), so an error here is about the data, even when a
  /// `loft::InvalidInput` names a parameter (for example a step derived from the input's size).
  int report_error(const std::exception& e, Progress* progress = nullptr) const {
    if (progress) progress->break_line();
    std::fprintf(stderr, "%s: %s\n", m_name.c_str(), e.what());
    return kError;
  }

  /// Prints `"<name>: warning: <message>"` on stderr (after ending an open progress line).
  void warning(const std::string& message, Progress* progress = nullptr) const {
    if (progress) progress->break_line();
    std::fprintf(stderr, "%s: warning: %s\n", m_name.c_str(), message.c_str());
  }

 private:
  std::string m_name;
  std::map<std::string, std::string> m_flags;
};

/// `v` as a JSON number, or null when it is NaN or infinite (JSON has neither).
inline nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

/// Writes `j` (indented by 2, newline-terminated) to `path`.
/// \throws loft::IoError when the file cannot be opened or written
inline void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw loft::IoError(path, 0, "cannot open for writing");
  out << j.dump(2) << "\n";
  if (!out) throw loft::IoError(path, 0, "write error");
}

}  // namespace loft_tool

#endif  // LOFT_TOOLS_COMMON_TOOL_SUPPORT_HPP
