/// \file
/// \brief Wavefront OBJ: `loft::write_obj` (triangle meshes), `loft::write_obj_lines` (polylines
/// as `l` records) and `loft::read_obj` (vertices, faces and lines). See docs/formats.md.
#ifndef LOFT_IO_OBJ_HPP
#define LOFT_IO_OBJ_HPP

#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/io/xyz.hpp"

namespace loft {

/// What `read_obj` found.
struct ObjData {
  Eigen::MatrixXd vertices;             ///< `#V × 3` (`v x y z`; a 4th `w` is ignored)
  Eigen::MatrixXi faces;                ///< `#F × 3` 0-based triangles (polygons split into fans)
  std::vector<std::vector<int>> lines;  ///< `l` records, 0-based vertex indices
};

namespace detail {
/// Parses an OBJ vertex reference (`7`, `7/1`, `7//3`, `-1`) into a 0-based index.
inline int obj_index(const std::string& tok, long nv, const std::string& file, long line) {
  const std::string head = tok.substr(0, tok.find('/'));
  const char* b = head.c_str();
  char* e = nullptr;
  const long v = std::strtol(b, &e, 10);
  if (e == b || *e != '\0') throw IoError(file, line, "bad vertex reference '" + tok + "'");
  const long idx = v > 0 ? v - 1 : nv + v;
  if (v == 0 || idx < 0 || idx >= nv)
    throw IoError(
        file, line,
        "vertex reference " + tok + " out of range (" + std::to_string(nv) + " vertices so far)");
  return static_cast<int>(idx);
}
}  // namespace detail

/// Reads the `v`, `f` and `l` records of an OBJ file; other records are skipped.
/// \param file path of the file
/// \return positions `#V × 3`, triangles `#F × 3`, polylines
/// \throws loft::IoError naming `file:line` for a bad or non-finite number, a vertex with fewer
///   than 3 coordinates, a face with fewer than 3 or a line with fewer than 2 references, or a
///   reference out of range
inline ObjData read_obj(const std::string& file) {
  std::ifstream in = detail::open_input(file, false);
  std::vector<double> v;
  std::vector<int> tris;
  ObjData data;
  std::vector<std::string> f;
  std::string line;
  long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    detail::split_fields(line, f);
    if (f.empty()) continue;
    const long nv = static_cast<long>(v.size() / 3);
    if (f[0] == "v") {
      if (f.size() != 4 && f.size() != 5)
        throw IoError(file, lineno,
                      "expected 'v x y z', found " + std::to_string(f.size() - 1) + " numbers");
      for (int d = 1; d <= 3; ++d)
        v.push_back(detail::parse_double(f[static_cast<std::size_t>(d)], file, lineno,
                                         "coordinate " + std::to_string(d)));
    } else if (f[0] == "f") {
      if (f.size() < 4) throw IoError(file, lineno, "face with fewer than 3 vertices");
      std::vector<int> idx;
      for (std::size_t k = 1; k < f.size(); ++k)
        idx.push_back(detail::obj_index(f[k], nv, file, lineno));
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) {
        tris.push_back(idx[0]);
        tris.push_back(idx[k]);
        tris.push_back(idx[k + 1]);
      }
    } else if (f[0] == "l") {
      if (f.size() < 3) throw IoError(file, lineno, "line with fewer than 2 vertices");
      std::vector<int> idx;
      for (std::size_t k = 1; k < f.size(); ++k)
        idx.push_back(detail::obj_index(f[k], nv, file, lineno));
      data.lines.push_back(std::move(idx));
    }
  }
  if (in.bad()) throw IoError(file, lineno, "read error");
  data.vertices.resize(static_cast<Eigen::Index>(v.size() / 3), 3);
  for (Eigen::Index i = 0; i < data.vertices.rows(); ++i)
    for (int d = 0; d < 3; ++d) data.vertices(i, d) = v[static_cast<std::size_t>(3 * i + d)];
  data.faces.resize(static_cast<Eigen::Index>(tris.size() / 3), 3);
  for (Eigen::Index t = 0; t < data.faces.rows(); ++t)
    for (int k = 0; k < 3; ++k) data.faces(t, k) = tris[static_cast<std::size_t>(3 * t + k)];
  return data;
}

namespace detail {
/// Writes `v x y z` records (17 significant digits; 2D positions with z = 0).
template <class DerivedV>
void write_obj_vertices(std::ostream& out, const Eigen::MatrixBase<DerivedV>& V) {
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    out << 'v';
    for (int d = 0; d < 3; ++d)
      out << ' ' << format_double(d < V.cols() ? static_cast<double>(V(i, d)) : 0.0);
    out << '\n';
  }
}
}  // namespace detail

/// Writes a triangle mesh as OBJ (`v` with 17 significant digits, 1-based `f`).
/// \param file path to write
/// \param V `#V × 3` (or `#V × 2`, written with z = 0) positions
/// \param F `#F × 3` 0-based triangles
/// \throws loft::InvalidInput for wrong shapes or out-of-range indices
/// \throws loft::IoError if the file cannot be written
template <class DerivedV, class DerivedF>
void write_obj(const std::string& file, const Eigen::MatrixBase<DerivedV>& V,
               const Eigen::MatrixBase<DerivedF>& F) {
  if (V.cols() != 2 && V.cols() != 3)
    throw InvalidInput("loft::write_obj", "vertices must have 2 or 3 columns");
  if (F.size() != 0 && F.cols() != 3) throw InvalidInput("loft::write_obj", "faces need 3 columns");
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (Eigen::Index k = 0; k < F.cols(); ++k)
      if (F(t, k) < 0 || F(t, k) >= V.rows())
        throw InvalidInput("loft::write_obj",
                           "face " + std::to_string(t) + " has an out-of-range vertex index");
  std::ofstream out = detail::open_output(file, false);
  detail::write_obj_vertices(out, V);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    out << "f " << F(t, 0) + 1 << ' ' << F(t, 1) + 1 << ' ' << F(t, 2) + 1 << '\n';
  if (!out) throw IoError(file, 0, "write error");
}

/// Writes polylines as OBJ `l` records. A closed polyline is given with its first index repeated
/// at the end (as `loft::marching_squares` returns them) and written that way.
/// \param file path to write
/// \param V `#V × 2` or `#V × 3` positions (2D written with z = 0)
/// \param lines polylines as 0-based vertex index lists, each with at least 2 entries
/// \throws loft::InvalidInput for wrong shapes, short lines or out-of-range indices
/// \throws loft::IoError if the file cannot be written
template <class DerivedV>
void write_obj_lines(const std::string& file, const Eigen::MatrixBase<DerivedV>& V,
                     const std::vector<std::vector<int>>& lines) {
  if (V.cols() != 2 && V.cols() != 3)
    throw InvalidInput("loft::write_obj_lines", "vertices must have 2 or 3 columns");
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (lines[l].size() < 2)
      throw InvalidInput("loft::write_obj_lines",
                         "line " + std::to_string(l) + " has < 2 vertices");
    for (int i : lines[l])
      if (i < 0 || i >= V.rows())
        throw InvalidInput("loft::write_obj_lines",
                           "line " + std::to_string(l) + " has an out-of-range vertex index");
  }
  std::ofstream out = detail::open_output(file, false);
  detail::write_obj_vertices(out, V);
  for (const auto& l : lines) {
    out << 'l';
    for (int i : l) out << ' ' << i + 1;
    out << '\n';
  }
  if (!out) throw IoError(file, 0, "write error");
}

}  // namespace loft

#endif  // LOFT_IO_OBJ_HPP
