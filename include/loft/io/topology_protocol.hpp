/// \file
/// \brief Readers of topology constraints (`loft::TopologyConstraints`): the published
/// program's protocol file (Multitopo `protocal/*.txt`, docs/formats.md) and the command-line
/// form `L=G0,G1,...`.
#ifndef LOFT_IO_TOPOLOGY_PROTOCOL_HPP
#define LOFT_IO_TOPOLOGY_PROTOCOL_HPP

#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

#include "loft/core/error.hpp"
#include "loft/curves/topology_constraints.hpp"

namespace loft {

namespace detail {
// Parses a whole token as an int; false if it is not one.
inline bool protocol_int(const std::string& tok, int& out) {
  if (tok.empty()) return false;
  const char* b = tok.c_str();
  char* e = nullptr;
  errno = 0;
  const long v = std::strtol(b, &e, 10);
  if (e != b + tok.size() || errno == ERANGE || v < INT_MIN || v > INT_MAX) return false;
  out = static_cast<int>(v);
  return true;
}

// The whitespace-separated tokens of a line.
inline std::vector<std::string> protocol_tokens(const std::string& line) {
  std::vector<std::string> t;
  std::istringstream ss(line);
  std::string s;
  while (ss >> s) t.push_back(s);
  return t;
}
}  // namespace detail

/// Parses a protocol file from a stream.
///
/// Only the first block is read (up to the first line that starts with `#`, or the end of the
/// stream); later blocks are alternatives kept for hand editing and are ignored. Blank lines
/// are skipped. The block is:
/// - line 1: one integer per label of the data, label 0 first: the number of surfaces bounding
///   that label, or -1 = free;
/// - then one line per label, in label order: a single `-1` for a free label, else as many
///   integers as its count, each the genus of one surface or -1 = any genus.
///
/// \param in the stream
/// \param name the file name used in error messages
/// \param num_labels the label count of the data, or -1 not to check it
/// \return the constraints, `num_labels` = the length of line 1
/// \throws loft::IoError `"name:line"` for a malformed entry, a label count different from
/// `num_labels` (on line 1), a count of 0 or below -1, a genus line of the wrong length, a
/// missing label line or an extra line before the end of the block
inline TopologyConstraints parse_topology_protocol(std::istream& in, const std::string& name,
                                                   int num_labels = -1) {
  std::vector<std::pair<long, std::vector<std::string>>> lines;  // (line number, tokens)
  std::string line;
  long no = 0;
  while (std::getline(in, line)) {
    ++no;
    std::size_t i = 0;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i < line.size() && line[i] == '#') break;
    auto toks = detail::protocol_tokens(line);
    if (!toks.empty()) lines.emplace_back(no, std::move(toks));
  }
  if (lines.empty()) throw IoError(name, no > 0 ? no : 1, "empty protocol: no label counts");
  const auto ints = [&](std::size_t k, const char* what) {
    std::vector<int> v;
    for (std::size_t j = 0; j < lines[k].second.size(); ++j) {
      int x = 0;
      if (!detail::protocol_int(lines[k].second[j], x))
        throw IoError(name, lines[k].first,
                      std::string("expected an integer ") + what + " (entry " +
                          std::to_string(j + 1) + "), found '" + lines[k].second[j] + "'");
      v.push_back(x);
    }
    return v;
  };
  const std::vector<int> counts = ints(0, "component count");
  const int n = static_cast<int>(counts.size());
  if (num_labels >= 0 && n != num_labels)
    throw IoError(name, lines[0].first,
                  "the label counts line has " + std::to_string(n) + " entries but the data has " +
                      std::to_string(num_labels) + " labels (one entry per label, label 0 first)");
  TopologyConstraints tc;
  tc.num_labels = n;
  for (int l = 0; l < n; ++l) {
    if (counts[std::size_t(l)] == 0 || counts[std::size_t(l)] < -1)
      throw IoError(name, lines[0].first,
                    "label " + std::to_string(l) + ": component count " +
                        std::to_string(counts[std::size_t(l)]) + " (>= 1, or -1 = free)");
    const std::size_t k = std::size_t(l) + 1;
    if (k >= lines.size())
      throw IoError(name, no > 0 ? no : 1,
                    "the block ends before the genus line of label " + std::to_string(l) +
                        " (one line per label after the counts line)");
    const std::vector<int> g = ints(k, "genus");
    const int c = counts[std::size_t(l)];
    const std::string lab = "label " + std::to_string(l) + ": ";
    if (c == -1) {
      if (g.size() != 1 || g[0] != -1)
        throw IoError(name, lines[k].first,
                      lab + "free (count -1 on line " + std::to_string(lines[0].first) +
                          "), so its line must be a single -1");
      continue;
    }
    if (static_cast<int>(g.size()) != c)
      throw IoError(
          name, lines[k].first,
          lab + std::to_string(g.size()) + " genus entries for a count of " + std::to_string(c));
    for (std::size_t j = 0; j < g.size(); ++j)
      if (g[j] < -1)
        throw IoError(name, lines[k].first,
                      lab + "genus " + std::to_string(g[j]) + " (entry " + std::to_string(j + 1) +
                          ") is below -1 (-1 = any genus)");
    LabelConstraint lc;
    lc.label = l;
    lc.genera = g;
    tc.set(lc);
  }
  if (lines.size() > std::size_t(n) + 1)
    throw IoError(
        name, lines[std::size_t(n) + 1].first,
        "extra line after the " + std::to_string(n) + " label lines (a new block starts with '#')");
  return tc;
}

/// Reads a protocol file (see `parse_topology_protocol`).
/// \param path the file
/// \param num_labels the label count of the data, or -1 not to check it
/// \throws loft::IoError if the file cannot be opened or is malformed (naming the line)
inline TopologyConstraints read_topology_protocol(const std::string& path, int num_labels = -1) {
  std::ifstream in(path);
  if (!in) throw IoError(path, 0, "cannot open the protocol file");
  return parse_topology_protocol(in, path, num_labels);
}

/// Parses the command-line form of one label's constraint: `L=G0,G1,...` (one genus per
/// bounding surface, -1 = any genus; e.g. `2=0,0` = two surfaces of genus 0, `4=-1` = one
/// surface of any genus) or `L=free` (removes a constraint, e.g. one read from a file).
/// \throws loft::InvalidInput whose `where()` is `constraint 'TEXT'` and whose message names the
/// bad field
inline LabelConstraint parse_label_constraint(const std::string& text) {
  const std::string where = "constraint '" + text + "'";
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw InvalidInput(where, "expected LABEL=G0,G1,... (e.g. 2=0,0 or 4=-1) or LABEL=free");
  LabelConstraint c;
  if (!detail::protocol_int(text.substr(0, eq), c.label) || c.label < 0)
    throw InvalidInput(where,
                       "the label '" + text.substr(0, eq) + "' is not a non-negative integer");
  const std::string rest = text.substr(eq + 1);
  if (rest == "free") return c;
  if (rest.empty()) throw InvalidInput(where, "no genus after '='");
  std::size_t pos = 0;
  int entry = 1;
  while (true) {
    const std::size_t comma = rest.find(',', pos);
    const std::string tok =
        rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    int g = 0;
    if (!detail::protocol_int(tok, g))
      throw InvalidInput(
          where, "genus entry " + std::to_string(entry) + " '" + tok + "' is not an integer");
    if (g < -1)
      throw InvalidInput(where, "genus entry " + std::to_string(entry) + " is " +
                                    std::to_string(g) + " (>= 0, or -1 = any genus)");
    c.genera.push_back(g);
    if (comma == std::string::npos) break;
    pos = comma + 1;
    ++entry;
  }
  return c;
}

}  // namespace loft

#endif  // LOFT_IO_TOPOLOGY_PROTOCOL_HPP
