// tool_test_support.hpp: what the tests of the command-line tools share (not installed).
//
// - `check`: counts (`failures`) and prints a failed check; a tool test exits 1 after any.
// - `read_all`, `lines`: a file's contents, a text's line count.
// - `run`: runs a tool with stdout discarded and returns its exit code and stderr.
// - `run_capture`: runs a tool with stdout and stderr redirected to files (not a terminal) and
//   returns its exit code and both outputs.
// - `run_on_tty`: runs a tool with its stderr on a pseudo-terminal, to test that progress is
//   drawn there (and only there: tools draw it only when stderr is a terminal).
#ifndef LOFT_TOOLS_COMMON_TOOL_TEST_SUPPORT_HPP
#define LOFT_TOOLS_COMMON_TOOL_TEST_SUPPORT_HPP

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace loft_tool_test {

/// The number of failed checks so far.
inline int failures = 0;

/// A check of a tool test: when `ok` is false, counts a failure and prints `what`.
inline void check(bool ok, const std::string& what) {
  if (!ok) {
    ++failures;
    std::cerr << "FAILED: " << what << "\n";
  }
}

/// The contents of `file` ("" when it cannot be read).
inline std::string read_all(const std::string& file) {
  std::ifstream f(file, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The number of lines of `s` (its newlines).
inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// The result of `run`.
struct Run {
  int code = -1;    ///< the exit code (-1: killed by a signal)
  std::string err;  ///< what the tool wrote to stderr
};

/// Runs `"tool" args` through the shell (`args` quoted by the caller) with stdout discarded and
/// stderr redirected to a file in `dir`, and returns the exit code and stderr.
inline Run run(const std::string& tool, const std::string& dir, const std::string& args) {
  const std::string err = dir + "/stderr.txt";
  const std::string cmd = "\"" + tool + "\" " + args + " > /dev/null 2> \"" + err + "\"";
  const int st = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = read_all(err);
  return r;
}

/// The result of `run_capture`.
struct Captured {
  int code = -1;    ///< the exit code (-1: killed by a signal)
  std::string out;  ///< what the tool wrote to stdout
  std::string err;  ///< what the tool wrote to stderr
};

/// Runs `"tool" args` through the shell (`args` quoted by the caller) with stdout and stderr
/// redirected to files in `dir`, and returns the exit code and both outputs.
inline Captured run_capture(const std::string& tool, const std::string& dir,
                            const std::string& args) {
  const std::string out = dir + "/capture_stdout.txt", err = dir + "/capture_stderr.txt";
  const std::string cmd = "\"" + tool + "\" " + args + " > \"" + out + "\" 2> \"" + err + "\"";
  const int st = std::system(cmd.c_str());
  Captured r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = read_all(out);
  r.err = read_all(err);
  return r;
}

/// Runs `tool args...` with its stderr on a pseudo-terminal and stdout on /dev/null; returns
/// what it wrote to the terminal. `ok` is true when the tool exited with code 0; it is false,
/// with an empty result, when no pseudo-terminal is available (the caller then skips).
inline std::string run_on_tty(const std::string& tool, const std::vector<std::string>& args,
                              bool& ok) {
  ok = false;
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) return "";
  const char* slave_name = ::ptsname(master);
  if (!slave_name) return "";
  const std::string slave(slave_name);
  const pid_t pid = ::fork();
  if (pid < 0) return "";
  if (pid == 0) {
    ::setsid();
    const int s = ::open(slave.c_str(), O_RDWR);
    const int null = ::open("/dev/null", O_WRONLY);
    if (s < 0 || null < 0) ::_exit(126);
    ::dup2(s, STDERR_FILENO);
    ::dup2(null, STDOUT_FILENO);
    ::close(master);
    std::vector<char*> argv{const_cast<char*>(tool.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(tool.c_str(), argv.data());
    ::_exit(127);
  }
  std::string out;
  char buf[4096];
  for (;;) {  // until the child closes the terminal (read fails with EIO)
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, std::size_t(n));
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  ::close(master);
  ok = WIFEXITED(st) && WEXITSTATUS(st) == 0;
  return out;
}

}  // namespace loft_tool_test

#endif  // LOFT_TOOLS_COMMON_TOOL_TEST_SUPPORT_HPP
