/// \file
/// \brief `loft::write_svg`: 2D polylines as an SVG drawing (y axis pointing up).
#ifndef LOFT_IO_SVG_HPP
#define LOFT_IO_SVG_HPP

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/io/xyz.hpp"

namespace loft {

/// Parameters of `write_svg`.
struct SvgParams {
  double width = 512;              ///< width of the drawing in SVG user units (px); height follows
  double margin = 16;              ///< blank border in px
  double stroke_width = 1.5;       ///< line width in px
  std::string stroke = "#1f4e9c";  ///< line colour
  std::string fill = "none";       ///< fill of closed polylines (`"none"` for none)
  /// Throws `loft::InvalidInput` naming the bad field.
  void check() const {
    if (!(width > 0)) throw InvalidInput("loft::SvgParams::width", "must be > 0");
    if (!(margin >= 0)) throw InvalidInput("loft::SvgParams::margin", "must be >= 0");
    if (!(stroke_width > 0)) throw InvalidInput("loft::SvgParams::stroke_width", "must be > 0");
  }
};

/// The old name of `SvgParams` (docs/concepts.md, section 2), kept for one release.
using SvgOptions [[deprecated("renamed loft::SvgParams")]] = SvgParams;

/// Writes 2D polylines as SVG `<polyline>` (open) and `<polygon>` (closed: first index repeated
/// at the end) elements, scaled to fit `opts.width`, with the y axis flipped so that the drawing
/// shows the usual mathematical orientation.
/// \param file path to write
/// \param V `#V × 2` positions
/// \param lines polylines as 0-based vertex index lists (at least 2 entries each)
/// \param opts drawing options
/// \throws loft::InvalidInput for wrong shapes, short lines, out-of-range indices or bad options
/// \throws loft::IoError if the file cannot be written
template <class DerivedV>
void write_svg(const std::string& file, const Eigen::MatrixBase<DerivedV>& V,
               const std::vector<std::vector<int>>& lines, const SvgParams& opts = {}) {
  opts.check();
  if (V.cols() != 2) throw InvalidInput("loft::write_svg", "vertices must have 2 columns");
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (lines[l].size() < 2)
      throw InvalidInput("loft::write_svg", "line " + std::to_string(l) + " has < 2 vertices");
    for (int i : lines[l])
      if (i < 0 || i >= V.rows())
        throw InvalidInput("loft::write_svg",
                           "line " + std::to_string(l) + " has an out-of-range vertex index");
  }
  double lo[2] = {0, 0}, hi[2] = {1, 1};
  // Plain loops: GCC 12 warns (maybe-uninitialized) inside Eigen's AVX-512 min/max reductions.
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int d = 0; d < 2; ++d) {
      const double x = static_cast<double>(V(i, d));
      lo[d] = i == 0 ? x : std::min(lo[d], x);
      hi[d] = i == 0 ? x : std::max(hi[d], x);
    }
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
  const double s = (opts.width - 2 * opts.margin) / span;
  const double height = (hi[1] - lo[1]) * s + 2 * opts.margin;
  std::ofstream out = detail::open_output(file, false);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << opts.width << "\" height=\""
      << height << "\" viewBox=\"0 0 " << opts.width << ' ' << height << "\">\n";
  for (const auto& l : lines) {
    const bool closed = l.size() > 2 && l.front() == l.back();
    out << (closed ? "<polygon" : "<polyline") << " fill=\"" << (closed ? opts.fill : "none")
        << "\" stroke=\"" << opts.stroke << "\" stroke-width=\"" << opts.stroke_width
        << "\" stroke-linejoin=\"round\" points=\"";
    const std::size_t n = closed ? l.size() - 1 : l.size();
    for (std::size_t k = 0; k < n; ++k) {
      const double x = opts.margin + (static_cast<double>(V(l[k], 0)) - lo[0]) * s;
      const double y = height - opts.margin - (static_cast<double>(V(l[k], 1)) - lo[1]) * s;
      out << (k ? " " : "") << detail::format_double(x) << ',' << detail::format_double(y);
    }
    out << "\"/>\n";
  }
  out << "</svg>\n";
  if (!out) throw IoError(file, 0, "write error");
}

}  // namespace loft

#endif  // LOFT_IO_SVG_HPP
