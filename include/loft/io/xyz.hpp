/// \file
/// \brief `loft::read_xyz` / `loft::write_xyz`: whitespace- or comma-separated point files, and
/// the `loft::PointSet` they produce (shared with the PLY point reader).
#ifndef LOFT_IO_XYZ_HPP
#define LOFT_IO_XYZ_HPP

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"

namespace loft {

/// Points read from a file.
///
/// `points` is `#P × Dim` with the dimension taken from the file; `normals` is either empty or
/// `#P × Dim` (normal columns found in the file); `notes` holds human-readable remarks about the
/// reading (for example that normal columns were found and will be ignored by VIPSS). The library
/// never prints them: a tool may.
struct PointSet {
  Eigen::MatrixXd points;          ///< `#P × Dim` coordinates
  Eigen::MatrixXd normals;         ///< `#P × Dim` normals, or `0 × 0` when the file had none
  std::vector<std::string> notes;  ///< remarks about the file, one line each
  int dimension() const { return static_cast<int>(points.cols()); }  ///< `Dim`
};

/// Parameters of `read_xyz`.
struct XyzReadParams {
  /// The point dimension. `0` (default): from the column count, 2 or 3 columns are coordinates,
  /// 4 columns are `x y nx ny`, 6 columns are `x y z nx ny nz`, any other count `c >= 1` is a
  /// `c`-dimensional point. `d > 0`: lines must hold `d` (coordinates) or `2d` (coordinates and
  /// normals) numbers.
  int dimension = 0;
  /// \throws loft::InvalidInput (`where()` = `loft::XyzReadParams::dimension`) if `dimension < 0`
  void check() const {
    if (dimension < 0) throw InvalidInput("loft::XyzReadParams::dimension", "must be >= 0");
  }
};

/// The old name of `XyzReadParams` (docs/concepts.md, section 2), kept for one release.
using XyzReadOptions [[deprecated("renamed loft::XyzReadParams")]] = XyzReadParams;

namespace detail {

/// Splits `line` (comment already removed) into fields separated by blanks, tabs or commas.
inline void split_fields(const std::string& line, std::vector<std::string>& out) {
  out.clear();
  std::string cur;
  for (char ch : line) {
    if (ch == ' ' || ch == '\t' || ch == ',' || ch == '\r' || ch == '\v' || ch == '\f') {
      if (!cur.empty()) out.push_back(cur), cur.clear();
    } else {
      cur.push_back(ch);
    }
  }
  if (!cur.empty()) out.push_back(cur);
}

/// Parses a finite double or throws `IoError(file, line, ...)` naming the field.
inline double parse_double(const std::string& s, const std::string& file, long line,
                           const std::string& what) {
  const char* b = s.c_str();
  char* e = nullptr;
  errno = 0;
  const double v = std::strtod(b, &e);
  if (e == b || *e != '\0') throw IoError(file, line, what + " '" + s + "' is not a number");
  // overflow gives +-HUGE_VAL (infinite); underflow (ERANGE with a subnormal or zero result, e.g.
  // 1e-310) is a valid tiny number
  if (!std::isfinite(v)) throw IoError(file, line, what + " '" + s + "' is not a finite number");
  return v;
}

/// Parses a non-negative integer that fits in `long` or throws `IoError(file, line, ...)`.
inline long parse_count(const std::string& s, const std::string& file, long line,
                        const std::string& what) {
  const char* b = s.c_str();
  char* e = nullptr;
  errno = 0;
  const long v = std::strtol(b, &e, 10);
  if (e == b || *e != '\0' || errno == ERANGE || v < 0)
    throw IoError(file, line, what + " '" + s + "' is not a non-negative integer");
  return v;
}

inline std::ifstream open_input(const std::string& file, bool binary) {
  std::ifstream in(file, binary ? std::ios::in | std::ios::binary : std::ios::in);
  if (!in) throw IoError(file, 0, "cannot open for reading");
  return in;
}

inline std::ofstream open_output(const std::string& file, bool binary) {
  std::ofstream out(file, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                                 : std::ios::out | std::ios::trunc);
  if (!out) throw IoError(file, 0, "cannot open for writing");
  return out;
}

/// Formats `v` with 17 significant digits (round-trips doubles exactly).
inline std::string format_double(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace detail

/// Reads a point file with one point per line.
///
/// Columns are separated by blanks, tabs or commas; `#` starts a comment that runs to the end of
/// the line; blank lines are skipped. Every data line must hold the same number of columns. The
/// dimension comes from the column count (see `XyzReadOptions::dimension`); normal columns are
/// stored in `PointSet::normals` and reported in `PointSet::notes`.
///
/// \param file path of the file
/// \param opts how to interpret the columns
/// \return the points (`#P × Dim`) and normals (`#P × Dim` or empty)
/// \throws loft::IoError naming `file:line` for a file that cannot be opened, a field that is not
///   a finite number (NaN and Inf are rejected), a line whose column count differs from the first
///   data line, a column count that does not fit `opts.dimension`, or a file without points
inline PointSet read_xyz(const std::string& file, const XyzReadParams& opts = {}) {
  opts.check();
  std::ifstream in = detail::open_input(file, false);
  std::vector<double> data;
  std::vector<std::string> fields;
  std::string line;
  long lineno = 0, columns = -1, rows = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    detail::split_fields(line, fields);
    if (fields.empty()) continue;
    const long c = static_cast<long>(fields.size());
    if (columns < 0) {
      columns = c;
      const int d = opts.dimension;
      if (d > 0 && c != d && c != 2 * d)
        throw IoError(file, lineno,
                      "expected " + std::to_string(d) + " or " + std::to_string(2 * d) +
                          " columns for dimension " + std::to_string(d) + ", found " +
                          std::to_string(c));
    } else if (c != columns) {
      throw IoError(file, lineno,
                    "expected " + std::to_string(columns) +
                        " columns as on the first data line, "
                        "found " +
                        std::to_string(c));
    }
    for (long j = 0; j < c; ++j)
      data.push_back(detail::parse_double(fields[static_cast<std::size_t>(j)], file, lineno,
                                          "column " + std::to_string(j + 1)));
    ++rows;
  }
  if (in.bad()) throw IoError(file, lineno, "read error");
  if (rows == 0) throw IoError(file, 0, "no points found");
  int dim = opts.dimension;
  if (dim == 0)
    dim =
        (columns == 4 || columns == 6) ? static_cast<int>(columns / 2) : static_cast<int>(columns);
  PointSet ps;
  ps.points.resize(rows, dim);
  const bool has_normals = columns == 2 * dim;
  if (has_normals) ps.normals.resize(rows, dim);
  for (long i = 0; i < rows; ++i) {
    for (int d = 0; d < dim; ++d) ps.points(i, d) = data[static_cast<std::size_t>(i * columns + d)];
    if (has_normals)
      for (int d = 0; d < dim; ++d)
        ps.normals(i, d) = data[static_cast<std::size_t>(i * columns + dim + d)];
  }
  if (has_normals)
    ps.notes.push_back(file + ": columns " + std::to_string(dim + 1) + "-" +
                       std::to_string(columns) + " read as normals (VIPSS ignores them)");
  return ps;
}

/// Writes `#P × Dim` points (and optionally `#P × Dim` normals after them) one per line,
/// blank-separated, with 17 significant digits.
///
/// \param file path to write
/// \param P `#P × Dim` points
/// \param N `#P × Dim` normals, or an empty matrix for none
/// \throws loft::InvalidInput if `N` is neither empty nor of `P`'s shape
/// \throws loft::IoError if the file cannot be written
template <class DerivedP, class DerivedN = Eigen::MatrixXd>
void write_xyz(const std::string& file, const Eigen::MatrixBase<DerivedP>& P,
               const Eigen::MatrixBase<DerivedN>& N = Eigen::MatrixXd()) {
  if (N.size() != 0 && (N.rows() != P.rows() || N.cols() != P.cols()))
    throw InvalidInput("loft::write_xyz", "normals must be empty or have the shape of the points");
  std::ofstream out = detail::open_output(file, false);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    for (Eigen::Index d = 0; d < P.cols(); ++d)
      out << (d ? " " : "") << detail::format_double(static_cast<double>(P(i, d)));
    for (Eigen::Index d = 0; d < N.cols() && N.size(); ++d)
      out << ' ' << detail::format_double(static_cast<double>(N(i, d)));
    out << '\n';
  }
  if (!out) throw IoError(file, 0, "write error");
}

}  // namespace loft

#endif  // LOFT_IO_XYZ_HPP
