/// \file
/// \brief PLY files: `loft::read_ply` (ascii, binary little- and big-endian), `loft::write_ply`
/// (triangle meshes) and `loft::write_ply_points` (oriented points, the `*_normal.ply` of the
/// published VIPSS program). See docs/formats.md.
#ifndef LOFT_IO_PLY_HPP
#define LOFT_IO_PLY_HPP

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/io/xyz.hpp"

namespace loft {

/// Encoding of a PLY file.
enum class PlyFormat {
  Ascii,               ///< `format ascii 1.0`
  BinaryLittleEndian,  ///< `format binary_little_endian 1.0` (what loft writes by default)
  BinaryBigEndian      ///< `format binary_big_endian 1.0` (read only)
};

/// What `read_ply` found: vertex positions, optional vertex normals and triangles.
struct PlyData {
  Eigen::MatrixXd vertices;  ///< `#V × 3` from the `x y z` vertex properties
  Eigen::MatrixXd normals;   ///< `#V × 3` from `nx ny nz`, or `0 × 0` when absent
  Eigen::MatrixXi faces;     ///< `#F × 3`, 0-based; polygons are split into fans; `0 × 3` if none
  PlyFormat format = PlyFormat::Ascii;  ///< the encoding of the file
};

namespace detail {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64, Invalid };

inline PlyType ply_type(const std::string& s) {
  if (s == "char" || s == "int8") return PlyType::Int8;
  if (s == "uchar" || s == "uint8") return PlyType::UInt8;
  if (s == "short" || s == "int16") return PlyType::Int16;
  if (s == "ushort" || s == "uint16") return PlyType::UInt16;
  if (s == "int" || s == "int32") return PlyType::Int32;
  if (s == "uint" || s == "uint32") return PlyType::UInt32;
  if (s == "float" || s == "float32") return PlyType::Float32;
  if (s == "double" || s == "float64") return PlyType::Float64;
  return PlyType::Invalid;
}

inline int ply_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
    default:
      return 0;
  }
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Invalid;        // value type
  PlyType count_type = PlyType::Invalid;  // list count type; Invalid for scalar properties
  bool is_list() const { return count_type != PlyType::Invalid; }
};

struct PlyElement {
  std::string name;
  long count = 0;
  std::vector<PlyProperty> properties;
};

inline bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char b = 0;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

/// Reads one binary value of type `t` and converts it to double; returns false at end of file.
inline bool ply_read_binary(std::istream& in, PlyType t, bool swap, double& v) {
  unsigned char buf[8];
  const int n = ply_size(t);
  if (!in.read(reinterpret_cast<char*>(buf), n)) return false;
  if (swap)
    for (int i = 0; i < n / 2; ++i) std::swap(buf[i], buf[n - 1 - i]);
  switch (t) {
    case PlyType::Int8: {
      std::int8_t x;
      std::memcpy(&x, buf, 1);
      v = x;
      break;
    }
    case PlyType::UInt8:
      v = buf[0];
      break;
    case PlyType::Int16: {
      std::int16_t x;
      std::memcpy(&x, buf, 2);
      v = x;
      break;
    }
    case PlyType::UInt16: {
      std::uint16_t x;
      std::memcpy(&x, buf, 2);
      v = x;
      break;
    }
    case PlyType::Int32: {
      std::int32_t x;
      std::memcpy(&x, buf, 4);
      v = x;
      break;
    }
    case PlyType::UInt32: {
      std::uint32_t x;
      std::memcpy(&x, buf, 4);
      v = x;
      break;
    }
    case PlyType::Float32: {
      float x;
      std::memcpy(&x, buf, 4);
      v = x;
      break;
    }
    case PlyType::Float64: {
      std::memcpy(&v, buf, 8);
      break;
    }
    default:
      return false;
  }
  return true;
}

template <class T>
void ply_put(std::ostream& out, T v) {
  char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));
  if (!host_is_little_endian())
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(buf[i], buf[sizeof(T) - 1 - i]);
  out.write(buf, sizeof(T));
}

inline std::string ply_format_line(PlyFormat f) {
  return f == PlyFormat::Ascii
             ? "format ascii 1.0"
             : (f == PlyFormat::BinaryLittleEndian ? "format binary_little_endian 1.0"
                                                   : "format binary_big_endian 1.0");
}

/// Reads the lines of a PLY header or ASCII body: strips a trailing `\r` and counts the lines.
struct PlyLines {
  std::ifstream& in;
  std::string line;
  long lineno = 0;
  bool next() {
    if (!std::getline(in, line)) return false;
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
};

/// What the header of a PLY file declares, plus the columns of the vertex properties.
struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  const PlyElement* vertex = nullptr;  // into `elements`
  int ix[3] = {-1, -1, -1};            // properties x y z of the vertex element
  int in[3] = {-1, -1, -1};            // properties nx ny nz, or -1
  bool has_normals() const { return in[0] >= 0 && in[1] >= 0 && in[2] >= 0; }
};

/// Parses a header line `property <type> <name>` or `property list <count> <type> <name>`.
inline PlyProperty ply_parse_property(const std::vector<std::string>& f, const std::string& file,
                                      long lineno) {
  PlyProperty p;
  if (f.size() == 5 && f[1] == "list") {
    p.count_type = ply_type(f[2]);
    p.type = ply_type(f[3]);
    p.name = f[4];
    if (p.count_type == PlyType::Invalid || p.count_type == PlyType::Float32 ||
        p.count_type == PlyType::Float64)
      throw IoError(file, lineno, "invalid list count type '" + f[2] + "'");
  } else if (f.size() == 3) {
    p.type = ply_type(f[1]);
    p.name = f[2];
  } else {
    throw IoError(file, lineno, "malformed property line");
  }
  if (p.type == PlyType::Invalid) throw IoError(file, lineno, "unknown property type");
  return p;
}

/// Finds the vertex element and its `x y z` / `nx ny nz` properties.
inline void ply_find_vertex(PlyHeader& h, const std::string& file, long lineno) {
  for (const auto& e : h.elements)
    if (e.name == "vertex") h.vertex = &e;
  if (!h.vertex) throw IoError(file, lineno, "no 'vertex' element");
  for (std::size_t k = 0; k < h.vertex->properties.size(); ++k) {
    const auto& n = h.vertex->properties[k].name;
    const char* names[3] = {"x", "y", "z"};
    const char* nnames[3] = {"nx", "ny", "nz"};
    for (int d = 0; d < 3; ++d) {
      if (n == names[d]) h.ix[d] = static_cast<int>(k);
      if (n == nnames[d]) h.in[d] = static_cast<int>(k);
    }
  }
  if (h.ix[0] < 0 || h.ix[1] < 0 || h.ix[2] < 0)
    throw IoError(file, lineno, "the vertex element lacks x, y or z");
}

/// Reads the header, from the `ply` magic to `end_header`.
inline PlyHeader ply_read_header(PlyLines& r, const std::string& file) {
  if (!r.next() || r.line != "ply") throw IoError(file, 1, "not a PLY file (missing 'ply')");
  PlyHeader h;
  bool have_format = false, done = false;
  std::vector<std::string> f;
  while (r.next()) {
    split_fields(r.line, f);
    if (f.empty()) continue;
    if (f[0] == "comment" || f[0] == "obj_info") continue;
    if (f[0] == "format") {
      if (f.size() < 2) throw IoError(file, r.lineno, "incomplete format line");
      if (f[1] == "ascii")
        h.format = PlyFormat::Ascii;
      else if (f[1] == "binary_little_endian")
        h.format = PlyFormat::BinaryLittleEndian;
      else if (f[1] == "binary_big_endian")
        h.format = PlyFormat::BinaryBigEndian;
      else
        throw IoError(file, r.lineno, "unknown PLY format '" + f[1] + "'");
      have_format = true;
    } else if (f[0] == "element") {
      if (f.size() != 3) throw IoError(file, r.lineno, "expected 'element <name> <count>'");
      const long count = parse_count(f[2], file, r.lineno, "element count");
      if (count > 2000000000L) throw IoError(file, r.lineno, "element count too large");
      h.elements.push_back({f[1], count, {}});
    } else if (f[0] == "property") {
      if (h.elements.empty()) throw IoError(file, r.lineno, "property before any element");
      h.elements.back().properties.push_back(ply_parse_property(f, file, r.lineno));
    } else if (f[0] == "end_header") {
      done = true;
      break;
    } else {
      throw IoError(file, r.lineno, "unexpected header line '" + r.line + "'");
    }
  }
  if (!done) throw IoError(file, r.lineno, "header has no 'end_header'");
  if (!have_format) throw IoError(file, r.lineno, "header has no 'format' line");
  ply_find_vertex(h, file, r.lineno);
  return h;
}

/// Checks, before anything is allocated, that the body can hold the announced elements (at
/// least one character and a separator per ASCII value, the fixed sizes in binary).
inline void ply_check_body_size(std::ifstream& in, const PlyHeader& h, const std::string& file,
                                long lineno) {
  // A header whose last line ends the file leaves the stream at its end, where tellg fails:
  // then no byte follows.
  double left = 0;
  if (!in.eof()) {
    const std::streampos body = in.tellg();
    in.seekg(0, std::ios::end);
    const std::streampos end = in.tellg();
    in.clear();
    in.seekg(body);
    if (!(body >= 0 && end >= body)) return;
    left = static_cast<double>(end - body);
  }
  double need = 0;
  for (const auto& e : h.elements) {
    double per = 0;
    for (const auto& p : e.properties)
      per += h.format == PlyFormat::Ascii ? 2 : ply_size(p.is_list() ? p.count_type : p.type);
    need += per * static_cast<double>(e.count);
  }
  // small counts are left to the precise "file ends inside element i" errors of the body
  if (need - 1 > left && need > 65536.0)
    throw IoError(file, lineno,
                  "the header announces " + std::to_string(h.vertex->count) +
                      " vertices (and the other elements) in at least " + format_double(need) +
                      " bytes but only " + format_double(left) + " bytes follow");
}

/// The values of one element instance: `scalars[k]` for scalar property k, `lists[k]` for a
/// list property.
struct PlyValues {
  std::vector<double> scalars;
  std::vector<std::vector<double>> lists;
};

/// Reads element `i` of `e` from the next non-blank line of an ASCII body.
inline void ply_read_ascii_element(PlyLines& r, const PlyElement& e, long i,
                                   const std::string& file, std::vector<std::string>& f,
                                   PlyValues& out) {
  do {
    if (!r.next())
      throw IoError(file, r.lineno,
                    "file ends inside element " + e.name + " " + std::to_string(i) + " of " +
                        std::to_string(e.count));
    split_fields(r.line, f);
  } while (f.empty());
  std::size_t pos = 0;
  auto take = [&](const std::string& what) {
    if (pos >= f.size())
      throw IoError(file, r.lineno, "too few values for " + e.name + " " + std::to_string(i));
    return parse_double(f[pos++], file, r.lineno, what);
  };
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const auto& p = e.properties[k];
    if (p.is_list()) {
      const double c = take(p.name + " count");
      if (c < 0 || c > 1e6 || c != static_cast<double>(static_cast<long>(c)))
        throw IoError(file, r.lineno, "bad list count for " + p.name);
      for (long j = 0; j < static_cast<long>(c); ++j) out.lists[k].push_back(take(p.name));
    } else {
      out.scalars[k] = take(p.name);
    }
  }
  if (pos != f.size())
    throw IoError(file, r.lineno, "too many values for " + e.name + " " + std::to_string(i));
}

/// Reads element `i` of `e` from a binary body; `where` is `file: <element> <i>`.
inline void ply_read_binary_element(std::istream& in, const PlyElement& e, long i, bool swap,
                                    const std::string& where, PlyValues& out) {
  auto read = [&](PlyType t, double& v) {
    if (!ply_read_binary(in, t, swap, v))
      throw IoError(where, "truncated binary PLY (element " + std::to_string(i) + " of " +
                               std::to_string(e.count) + ")");
  };
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const auto& p = e.properties[k];
    double v = 0;
    if (p.is_list()) {
      read(p.count_type, v);
      const long c = static_cast<long>(v);
      for (long j = 0; j < c; ++j) {
        read(p.type, v);
        out.lists[k].push_back(v);
      }
    } else {
      read(p.type, v);
      if (!std::isfinite(v)) throw IoError(where, p.name + " is not a finite number");
      out.scalars[k] = v;
    }
  }
}

/// Appends the face lists (`vertex_indices` / `vertex_index`) of one face as a fan of
/// triangles to `tris`; `at` names the place in the file for errors.
inline void ply_add_face(const PlyElement& e, const PlyValues& val, long vertices,
                         const std::string& at, std::vector<int>& tris) {
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const auto& p = e.properties[k];
    if (!p.is_list() || (p.name != "vertex_indices" && p.name != "vertex_index")) continue;
    const auto& L = val.lists[k];
    if (L.size() < 3) throw IoError(at, "face with fewer than 3 vertices");
    for (double v : L)
      if (!(v >= 0) || v >= static_cast<double>(vertices) ||
          v != static_cast<double>(static_cast<long>(v)))
        throw IoError(at, "face vertex index " + format_double(v) + " out of range [0, " +
                              std::to_string(vertices) + ")");
    for (std::size_t j = 1; j + 1 < L.size(); ++j) {
      tris.push_back(static_cast<int>(L[0]));
      tris.push_back(static_cast<int>(L[j]));
      tris.push_back(static_cast<int>(L[j + 1]));
    }
  }
}

}  // namespace detail

/// Reads the vertices (`x y z`, optional `nx ny nz`) and faces (`vertex_indices` or
/// `vertex_index` lists) of a PLY file in any of the three encodings. Other elements and
/// properties are skipped. Polygons with more than three vertices are split into fans.
///
/// \param file path of the file
/// \return positions `#V × 3`, normals `#V × 3` or empty, triangles `#F × 3`
/// \throws loft::IoError naming `file:line` (ascii, header) or `file: <element> <index>`
///   (binary) for: a missing `ply` magic or `end_header`, an unknown format or property type, no
///   `vertex` element or no `x y z` properties, a number that is not finite, a short line, a
///   truncated binary body, a face with fewer than 3 vertices or an out-of-range index
inline PlyData read_ply(const std::string& file) {
  using namespace detail;
  std::ifstream in = open_input(file, true);
  PlyLines r{in, {}, 0};
  const PlyHeader h = ply_read_header(r, file);
  ply_check_body_size(in, h, file, r.lineno);
  PlyData data;
  data.format = h.format;
  data.vertices.resize(h.vertex->count, 3);
  if (h.has_normals()) data.normals.resize(h.vertex->count, 3);
  std::vector<int> tris;

  const bool ascii = data.format == PlyFormat::Ascii;
  const bool swap = (data.format == PlyFormat::BinaryLittleEndian) != host_is_little_endian();
  PlyValues val;
  std::vector<std::string> f;
  for (const auto& e : h.elements) {
    const bool is_vertex = &e == h.vertex;
    const bool is_face = e.name == "face";
    if (e.properties.empty() && !ascii) continue;  // no bytes in the body
    for (long i = 0; i < e.count; ++i) {
      val.scalars.assign(e.properties.size(), 0.0);
      val.lists.assign(e.properties.size(), {});
      const std::string where = file + ": " + e.name + " " + std::to_string(i);
      if (ascii)
        ply_read_ascii_element(r, e, i, file, f, val);
      else
        ply_read_binary_element(in, e, i, swap, where, val);
      if (is_vertex) {
        for (int d = 0; d < 3; ++d)
          data.vertices(i, d) = val.scalars[static_cast<std::size_t>(h.ix[d])];
        if (h.has_normals())
          for (int d = 0; d < 3; ++d)
            data.normals(i, d) = val.scalars[static_cast<std::size_t>(h.in[d])];
      } else if (is_face) {
        ply_add_face(e, val, h.vertex->count, ascii ? file + ":" + std::to_string(r.lineno) : where,
                     tris);
      }
    }
  }
  data.faces.resize(static_cast<Eigen::Index>(tris.size() / 3), 3);
  for (Eigen::Index t = 0; t < data.faces.rows(); ++t)
    for (int k = 0; k < 3; ++k) data.faces(t, k) = tris[static_cast<std::size_t>(3 * t + k)];
  return data;
}

/// Reads oriented or plain points from a PLY file (`x y z [nx ny nz]`, faces ignored).
/// \param file path of the file
/// \return `#P × 3` points and `#P × 3` normals (or empty), with a note when normals were found
/// \throws loft::IoError as `read_ply`, and when the file has no vertices
inline PointSet read_ply_points(const std::string& file) {
  PlyData d = read_ply(file);
  if (d.vertices.rows() == 0) throw IoError(file, 0, "no points found");
  PointSet ps;
  ps.points = std::move(d.vertices);
  ps.normals = std::move(d.normals);
  if (ps.normals.size() != 0)
    ps.notes.push_back(file + ": vertex normals nx ny nz read (VIPSS ignores them)");
  return ps;
}

namespace detail {
template <class DerivedV>
void ply_check_vertices(const Eigen::MatrixBase<DerivedV>& V, const char* where) {
  if (V.cols() != 3 && V.cols() != 2)
    throw InvalidInput(where, "vertices must have 2 or 3 columns, got " + std::to_string(V.cols()));
}
template <class DerivedV>
double ply_coord(const Eigen::MatrixBase<DerivedV>& V, Eigen::Index i, int d) {
  return d < V.cols() ? static_cast<double>(V(i, d)) : 0.0;
}
}  // namespace detail

/// Writes a triangle mesh as PLY with `double x y z` vertices and `uchar int vertex_indices`
/// faces.
///
/// \param file path to write
/// \param V `#V × 3` (or `#V × 2`, written with z = 0) vertex positions
/// \param F `#F × 3` 0-based triangles (may have 0 rows)
/// \param format `BinaryLittleEndian` (default) or `Ascii` (17 significant digits)
/// \throws loft::InvalidInput for wrong shapes, out-of-range indices or `BinaryBigEndian`
/// \throws loft::IoError if the file cannot be written
template <class DerivedV, class DerivedF>
void write_ply(const std::string& file, const Eigen::MatrixBase<DerivedV>& V,
               const Eigen::MatrixBase<DerivedF>& F,
               PlyFormat format = PlyFormat::BinaryLittleEndian) {
  detail::ply_check_vertices(V, "loft::write_ply");
  if (F.size() != 0 && F.cols() != 3)
    throw InvalidInput("loft::write_ply", "faces must have 3 columns");
  if (format == PlyFormat::BinaryBigEndian)
    throw InvalidInput("loft::write_ply", "writing big-endian PLY is not supported");
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (Eigen::Index k = 0; k < F.cols(); ++k)
      if (F(t, k) < 0 || F(t, k) >= V.rows())
        throw InvalidInput("loft::write_ply",
                           "face " + std::to_string(t) + " has an out-of-range vertex index");
  const bool ascii = format == PlyFormat::Ascii;
  std::ofstream out = detail::open_output(file, !ascii);
  out << "ply\n" << detail::ply_format_line(format) << "\ncomment written by loft\n";
  out << "element vertex " << V.rows() << "\nproperty double x\nproperty double y\n"
      << "property double z\n";
  out << "element face " << F.rows() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int d = 0; d < 3; ++d) {
      const double x = detail::ply_coord(V, i, d);
      if (ascii)
        out << detail::format_double(x) << (d == 2 ? '\n' : ' ');
      else
        detail::ply_put(out, x);
    }
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (ascii) {
      out << "3 " << F(t, 0) << ' ' << F(t, 1) << ' ' << F(t, 2) << '\n';
    } else {
      detail::ply_put(out, static_cast<std::uint8_t>(3));
      for (int k = 0; k < 3; ++k) detail::ply_put(out, static_cast<std::int32_t>(F(t, k)));
    }
  }
  if (!out) throw IoError(file, 0, "write error");
}

/// Writes oriented points as a PLY vertex element `x y z nx ny nz` (doubles), what the published
/// VIPSS program writes as `<name>_normal.ply`.
///
/// \param file path to write
/// \param P `#P × 3` points (or `#P × 2`, written with z = 0)
/// \param N `#P × 3` normals (or `#P × 2`, written with nz = 0)
/// \param format `BinaryLittleEndian` (default) or `Ascii`
/// \throws loft::InvalidInput for mismatched shapes or `BinaryBigEndian`
/// \throws loft::IoError if the file cannot be written
template <class DerivedP, class DerivedN>
void write_ply_points(const std::string& file, const Eigen::MatrixBase<DerivedP>& P,
                      const Eigen::MatrixBase<DerivedN>& N,
                      PlyFormat format = PlyFormat::BinaryLittleEndian) {
  detail::ply_check_vertices(P, "loft::write_ply_points");
  if (N.rows() != P.rows() || N.cols() != P.cols())
    throw InvalidInput("loft::write_ply_points", "normals must have the shape of the points");
  if (format == PlyFormat::BinaryBigEndian)
    throw InvalidInput("loft::write_ply_points", "writing big-endian PLY is not supported");
  const bool ascii = format == PlyFormat::Ascii;
  std::ofstream out = detail::open_output(file, !ascii);
  out << "ply\n" << detail::ply_format_line(format) << "\ncomment written by loft\n";
  out << "element vertex " << P.rows() << "\n";
  for (const char* n : {"x", "y", "z", "nx", "ny", "nz"}) out << "property double " << n << "\n";
  out << "end_header\n";
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (int d = 0; d < 6; ++d) {
      const double x = d < 3 ? detail::ply_coord(P, i, d) : detail::ply_coord(N, i, d - 3);
      if (ascii)
        out << detail::format_double(x) << (d == 5 ? '\n' : ' ');
      else
        detail::ply_put(out, x);
    }
  if (!out) throw IoError(file, 0, "write error");
}

}  // namespace loft

#endif  // LOFT_IO_PLY_HPP
