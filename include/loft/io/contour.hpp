/// \file
/// \brief Reading and writing `.contour` curve-network files (Ctr2Suf format, see
/// docs/repair.md), and an OBJ view of a network.
#ifndef LOFT_IO_CONTOUR_HPP
#define LOFT_IO_CONTOUR_HPP

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/curves/curve_network.hpp"

namespace loft {

namespace detail {
/// Counts that need more bytes than this are checked against the bytes left in the stream
/// before anything is allocated for them.
constexpr long long kContourCheckBytes = 1LL << 16;

/// Whitespace tokenizer that remembers the line of each token (for error messages).
class ContourTokens {
 public:
  ContourTokens(std::istream& in, std::string name) : m_in(in), m_name(std::move(name)) {
    // the size of a seekable stream bounds the counts a header may announce
    const std::streampos cur = m_in.tellg();
    if (cur >= 0 && m_in.seekg(0, std::ios::end)) {
      const std::streampos end = m_in.tellg();
      if (end >= cur) m_size = static_cast<long long>(end);
    }
    m_in.clear();
    if (cur >= 0) m_in.seekg(cur);
  }
  /// Bytes left in the stream, or -1 when unknown (not seekable).
  long long remaining() {
    if (m_size < 0) return -1;
    if (m_in.eof()) return 0;  // the last token ended the stream (tellg would fail)
    const std::streampos p = m_in.tellg();
    if (p < 0) {
      m_in.clear(m_in.rdstate() & ~std::ios::failbit);
      return -1;
    }
    return m_size - static_cast<long long>(p);
  }
  long line() const { return m_line; }
  const std::string& name() const { return m_name; }
  std::string next(const std::string& what) {
    std::string tok;
    int c;
    while ((c = m_in.get()) != EOF) {
      if (c == '\n') {
        if (!tok.empty()) {
          m_pending_newline = true;
          break;
        }
        ++m_line;
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        if (!tok.empty()) break;
        continue;
      }
      tok.push_back(static_cast<char>(c));
    }
    m_tok_line = m_line;
    if (m_pending_newline) {
      ++m_line;
      m_pending_newline = false;
    }
    if (tok.empty()) throw IoError(m_name, m_line, "unexpected end of file, expected " + what);
    return tok;
  }
  long token_line() const { return m_tok_line; }
  template <class T>
  T number(const std::string& what) {
    const std::string tok = next(what);
    std::istringstream ss(tok);
    T v{};
    ss >> v;
    if (ss.fail() || !ss.eof())
      throw IoError(m_name, m_tok_line, "expected " + what + ", found '" + tok + "'");
    if constexpr (std::is_floating_point_v<T>)
      if (!std::isfinite(v)) throw IoError(m_name, m_tok_line, what + " is not finite");
    return v;
  }
  bool at_end() {
    int c;
    while ((c = m_in.peek()) != EOF && std::isspace(c)) m_in.get();
    return c == EOF;
  }

 private:
  std::istream& m_in;
  std::string m_name;
  long long m_size = -1;
  long m_line = 1;
  long m_tok_line = 1;
  bool m_pending_newline = false;
};
}  // namespace detail

/// Reads a `.contour` network from a stream.
///
/// Accepts both plane sign conventions (`a x + b y + c z + d = 0` and `= d`) and non-unit
/// normals: `d` is ignored and the offset recomputed from the vertices. The side labels are then
/// checked and normalised by `loft::normalize_curve_network` (labels(e, 0) on the left of
/// `normal × (x_b − x_a)`).
///
/// **Empty planes.** A plane with no edges (the format allows 0 vertices and 0 edges) is
/// returned with a unit normal, no vertices and no edges (for the reconstruction from cross
/// sections it is all label 0). Its offset comes from its vertices if it has any (they must lie
/// on one plane within the tolerance of `normalize_curve_network`); otherwise from `d`, in the
/// sign convention of the file's planes with curves (the one that their `d` and vertices
/// agree with best), `a x + b y + c z + d = 0` if that is undecided. At least one plane must
/// have curves. Networks with empty planes are valid input of `validate_sections_input`; the
/// repair (`CurveNetworkRepair`) rejects them.
/// \param in the stream
/// \param name the file name used in error messages
/// \param flipped if not null, receives for each plane whether its labels were swapped
/// \return the network
/// \throws loft::IoError naming the file, line, plane and record of a malformed record;
///         loft::InvalidInput (from `normalize_curve_network`) for a semantically bad network
template <class Scalar = double>
CurveNetwork<Scalar> read_contour(std::istream& in, const std::string& name = "<stream>",
                                  std::vector<bool>* flipped = nullptr) {
  detail::ContourTokens t(in, name);
  CurveNetwork<Scalar> net;
  const long np = t.number<long>("the number of planes");
  if (np <= 0) throw IoError(name, t.token_line(), "the number of planes must be positive");
  if (np > 100000) throw IoError(name, t.token_line(), "implausible number of planes");
  // a plane takes at least 6 numbers (normal, offset, two counts): 12 bytes, 11 for the last.
  // Checked when the allocation is not small (a short file with a few planes gets the precise
  // end-of-file error of the record that is missing).
  const long long left = t.remaining();
  if (left >= 0 && 12LL * np - 1 > left && 12LL * np > detail::kContourCheckBytes)
    throw IoError(name, t.token_line(),
                  "the file announces " + std::to_string(np) + " planes but has only " +
                      std::to_string(left) + " bytes left (at least 12 per plane)");
  net.planes.resize(static_cast<std::size_t>(np));
  std::vector<Scalar> d_hint(static_cast<std::size_t>(np), Scalar(0));
  for (long k = 0; k < np; ++k) {
    auto& p = net.planes[static_cast<std::size_t>(k)];
    const std::string pk = "plane " + std::to_string(k) + " ";
    for (int d = 0; d < 3; ++d) p.normal(d) = t.number<Scalar>(pk + "normal coefficient");
    const long line = t.token_line();
    if (p.normal.norm() == Scalar(0)) throw IoError(name, line, pk + "has a zero normal");
    d_hint[static_cast<std::size_t>(k)] = t.number<Scalar>(pk + "offset");
    const long nv = t.number<long>(pk + "vertex count");
    const long ne = t.number<long>(pk + "edge count");
    if (nv < 0 || ne < 0 || nv > 100000000 || ne > 100000000)
      throw IoError(name, t.token_line(), pk + "has an invalid vertex or edge count");
    {  // a vertex takes at least 6 bytes ("0 0 0\n"), an edge 8: check before allocating
      const long long rest = t.remaining();
      if (rest >= 0 && 6LL * nv + 8LL * ne - 1 > rest &&
          6LL * nv + 8LL * ne > detail::kContourCheckBytes)
        throw IoError(name, t.token_line(),
                      pk + "announces " + std::to_string(nv) + " vertices and " +
                          std::to_string(ne) + " edges but the file has only " +
                          std::to_string(rest) + " bytes left");
    }
    p.vertices.resize(nv, 3);
    p.edges.resize(ne, 2);
    p.labels.resize(ne, 2);
    for (long i = 0; i < nv; ++i)
      for (int d = 0; d < 3; ++d)
        p.vertices(i, d) = t.number<Scalar>(pk + "vertex " + std::to_string(i) + " coordinate");
    for (long e = 0; e < ne; ++e) {
      const std::string er = pk + "edge " + std::to_string(e);
      for (int s = 0; s < 2; ++s) {
        const long v = t.number<long>(er + " vertex index");
        if (v < 0 || v >= nv)
          throw IoError(name, t.token_line(),
                        er + " refers to vertex " + std::to_string(v) + " outside [0, " +
                            std::to_string(nv) + ")");
        p.edges(e, s) = static_cast<int>(v);
      }
      for (int s = 0; s < 2; ++s) {
        const long l = t.number<long>(er + " label");
        if (l < 0 || l > 1000000) throw IoError(name, t.token_line(), er + " has an invalid label");
        p.labels(e, s) = static_cast<int>(l);
      }
    }
  }
  if (!t.at_end()) throw IoError(name, t.line(), "unexpected data after the last plane");
  // the planes with curves are normalised together; errors name the plane of the file
  CurveNetwork<Scalar> curves;
  std::vector<std::size_t> index;
  for (std::size_t k = 0; k < net.planes.size(); ++k)
    if (net.planes[k].edges.rows() > 0) {
      curves.planes.push_back(net.planes[k]);
      index.push_back(k);
    }
  if (curves.planes.empty()) throw InvalidInput(name, "no curves on any plane");
  std::vector<bool> f;
  try {
    f = normalize_curve_network(curves, name);
  } catch (const InvalidInput& e) {
    std::string w = e.where();
    const std::string key = name + ": plane ";
    if (w.compare(0, key.size(), key) == 0) {
      const std::size_t j = std::stoul(w.substr(key.size()));
      if (j < index.size()) w = key + std::to_string(index[j]);
    }
    throw InvalidInput(w, e.message());
  }
  // the sign convention of d: n.x + d = 0 (sum of |n.v + d|) or n.x = d (sum of |n.v - d|)
  Scalar plus = 0, minus = 0;
  for (std::size_t j = 0; j < index.size(); ++j) {
    const auto& raw = net.planes[index[j]];
    const Scalar len = raw.normal.norm();
    const Scalar c = curves.planes[j].offset * len;  // n_raw . x on the plane
    plus += std::abs(c + d_hint[index[j]]);
    minus += std::abs(c - d_hint[index[j]]);
  }
  const Scalar sign = minus < plus ? Scalar(1) : Scalar(-1);
  // the bounding box diagonal of the curves (tolerance of vertices on an empty plane)
  Eigen::Matrix<Scalar, 3, 1> lo = curves.planes[0].vertices.row(0).transpose(), hi = lo;
  for (const auto& p : curves.planes)
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      lo = lo.cwiseMin(p.vertices.row(i).transpose());
      hi = hi.cwiseMax(p.vertices.row(i).transpose());
    }
  const Scalar diag = (hi - lo).norm();
  for (std::size_t k = 0; k < net.planes.size(); ++k) {
    auto& p = net.planes[k];
    if (p.edges.rows() > 0) continue;
    const Scalar len = p.normal.norm();
    p.normal /= len;
    if (p.vertices.rows() > 0) {
      Eigen::Matrix<Scalar, 3, 1> c = Eigen::Matrix<Scalar, 3, 1>::Zero();
      for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) c += p.vertices.row(i).transpose();
      p.offset = p.normal.dot(c / Scalar(p.vertices.rows()));
      for (Eigen::Index i = 0; i < p.vertices.rows(); ++i)
        if (std::abs(p.normal.dot(p.vertices.row(i).transpose()) - p.offset) > Scalar(1e-4) * diag)
          throw InvalidInput(name + ": plane " + std::to_string(k),
                             "vertex " + std::to_string(i) + " lies away from the plane");
    } else {
      p.offset = sign * d_hint[k] / len;
    }
    p.vertices.resize(0, 3);
    p.edges.resize(0, 2);
    p.labels.resize(0, 2);
  }
  for (std::size_t j = 0; j < index.size(); ++j) net.planes[index[j]] = curves.planes[j];
  if (flipped) {
    flipped->assign(net.planes.size(), false);
    for (std::size_t j = 0; j < index.size(); ++j) (*flipped)[index[j]] = f[j];
  }
  return net;
}

/// Reads a `.contour` file; see the stream overload.
/// \throws loft::IoError if the file cannot be opened or is malformed; loft::InvalidInput
template <class Scalar = double>
CurveNetwork<Scalar> read_contour(const std::string& file, std::vector<bool>* flipped = nullptr) {
  std::ifstream in(file);
  if (!in) throw IoError(file, 0, "cannot open the file for reading");
  return read_contour<Scalar>(in, file, flipped);
}

/// Writes a network in `.contour` format, in the `a x + b y + c z + d = 0` convention with unit
/// normals, `labels(e, 0)` on the left of `normal × (x_b − x_a)`, with 17 significant digits.
/// \throws loft::IoError if the stream fails
template <class Scalar>
void write_contour(std::ostream& out, const CurveNetwork<Scalar>& net,
                   const std::string& name = "<stream>") {
  char buf[256];
  out << net.planes.size() << "\n";
  for (const auto& p : net.planes) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g\n", double(p.normal(0)),
                  double(p.normal(1)), double(p.normal(2)), -double(p.offset));
    out << buf << p.vertices.rows() << " " << p.edges.rows() << "\n";
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", double(p.vertices(i, 0)),
                    double(p.vertices(i, 1)), double(p.vertices(i, 2)));
      out << buf;
    }
    for (Eigen::Index e = 0; e < p.edges.rows(); ++e)
      out << p.edges(e, 0) << " " << p.edges(e, 1) << " " << p.labels(e, 0) << " " << p.labels(e, 1)
          << "\n";
  }
  if (!out) throw IoError(name, 0, "write failed");
}

/// Writes a `.contour` file; see the stream overload.
/// \throws loft::IoError if the file cannot be written
template <class Scalar>
void write_contour(const std::string& file, const CurveNetwork<Scalar>& net) {
  std::ofstream out(file);
  if (!out) throw IoError(file, 0, "cannot open the file for writing");
  write_contour(out, net, file);
}

/// Writes the curves of a network as OBJ polylines (`v` and `l` records) for viewing; one `o`
/// group per plane.
/// \throws loft::IoError if the file cannot be written
template <class Scalar>
void write_contour_obj(const std::string& file, const CurveNetwork<Scalar>& net) {
  std::ofstream out(file);
  if (!out) throw IoError(file, 0, "cannot open the file for writing");
  char buf[256];
  long base = 1;
  for (std::size_t k = 0; k < net.planes.size(); ++k) {
    const auto& p = net.planes[k];
    out << "o plane" << k << "\n";
    for (Eigen::Index i = 0; i < p.vertices.rows(); ++i) {
      std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", double(p.vertices(i, 0)),
                    double(p.vertices(i, 1)), double(p.vertices(i, 2)));
      out << buf;
    }
    for (Eigen::Index e = 0; e < p.edges.rows(); ++e)
      out << "l " << base + p.edges(e, 0) << " " << base + p.edges(e, 1) << "\n";
    base += static_cast<long>(p.vertices.rows());
  }
  if (!out) throw IoError(file, 0, "write failed");
}

}  // namespace loft

#endif  // LOFT_IO_CONTOUR_HPP
