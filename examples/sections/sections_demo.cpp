// sections_demo: the labelled planes and the arrangement cells of a cross-section input.
//
// usage: sections_demo IN.contour [OUT.svg]   (default output: sections_planes.svg)
//
// Runs loft-sections part 1 (checks, arrangement, native mesh with local refinement, labels,
// per-plane check) and draws one panel per plane in the plane's frame: the mesh triangles whose
// three vertices carry a bounded label, filled in that label's colour; the arrangement faces on
// the plane, outlined, each marked with the ids of the two cells it separates; and the input
// curves in black. docs/images/sections_mug_planes.svg was made with it from
// ../shared/data/anchor-xsec/Multitopo/data/mug.contour.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "loft/io/contour.hpp"
#include "loft/sections.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: sections_demo IN.contour [OUT.svg]\n");
    return 2;
  }
  const std::string in_file = argv[1];
  const std::string out_file = argc > 2 ? argv[2] : "sections_planes.svg";
  try {
    const auto in = loft::validate_sections_input(loft::read_contour<double>(in_file), {}, in_file);
    loft::require_consistent(loft::section_consistency(in), in_file);
    loft::PlaneArrangement<double> arr;
    arr.compute(in);
    const auto r = loft::mesh_and_check(arr, in, loft::NativeMesher<double>());
    const auto& m = r.mesh;
    const std::size_t np = in.num_planes();
    const double panel = 320, pad = 24;
    const int cols = int(std::min<std::size_t>(np, 3));
    const int rows = int((np + std::size_t(cols) - 1) / std::size_t(cols));
    std::ofstream f(out_file);
    if (!f) throw loft::IoError(out_file, 0, "cannot open the file for writing");
    f << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << cols * (panel + pad) + pad
      << "\" height=\"" << rows * (panel + pad + 18) + pad << "\" font-family=\"sans-serif\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    static const char* colours[] = {"#dddddd", "#e41a1c", "#377eb8", "#4daf4a",
                                    "#984ea3", "#ff7f00", "#a65628", "#f781bf"};
    char buf[256];
    for (std::size_t k = 0; k < np; ++k) {
      const auto& p = in.network.planes[k];
      const loft::PlaneFrame<double> fr(p.normal);
      // the plane's section of the box: the arrangement faces on it
      Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
      for (const auto& af : arr.faces())
        if (af.wall == int(k))
          for (int v : af.vertices) {
            const Eigen::Vector2d q = fr.project(arr.vertices()[std::size_t(v)].position);
            lo = lo.cwiseMin(q);
            hi = hi.cwiseMax(q);
          }
      if (!(hi(0) > lo(0))) continue;
      const double s = panel / (hi - lo).maxCoeff();
      const double ox = pad + double(int(k) % cols) * (panel + pad);
      const double oy = pad + 18 + double(int(k) / cols) * (panel + pad + 18);
      auto X = [&](const Eigen::Vector3d& x) {
        const Eigen::Vector2d q = fr.project(x);
        return Eigen::Vector2d(ox + (q(0) - lo(0)) * s, oy + panel - (q(1) - lo(1)) * s);
      };
      std::snprintf(buf, sizeof buf,
                    "<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\">plane %zu%s</text>\n", ox, oy - 6,
                    k, r.checks[k].ok ? "" : " (check fails)");
      f << buf;
      // labelled triangles, one path per label, whole pixels
      for (int l = 1; l < in.num_labels; ++l) {
        std::string d;
        std::set<std::array<long, 6>> drawn;
        for (Eigen::Index t = 0; t < m.plane_triangles.rows(); ++t) {
          if (m.triangle_plane(t) != int(k)) continue;
          if (m.vertex_label(m.plane_triangles(t, 0)) != l ||
              m.vertex_label(m.plane_triangles(t, 1)) != l ||
              m.vertex_label(m.plane_triangles(t, 2)) != l)
            continue;
          // whole pixels; triangles that round to nothing or to a drawn one are skipped (the
          // stroke closes the gaps)
          std::array<long, 6> key;
          for (int c = 0; c < 3; ++c) {
            const Eigen::Vector2d q = X(m.V.row(m.plane_triangles(t, c)).transpose());
            key[std::size_t(2 * c)] = std::lround(q(0));
            key[std::size_t(2 * c + 1)] = std::lround(q(1));
          }
          const long area =
              (key[2] - key[0]) * (key[5] - key[1]) - (key[3] - key[1]) * (key[4] - key[0]);
          if (area == 0 || !drawn.insert(key).second) continue;
          for (int c = 0; c < 3; ++c) {
            std::snprintf(buf, sizeof buf, "%c%ld %ld", c == 0 ? 'M' : 'L', key[std::size_t(2 * c)],
                          key[std::size_t(2 * c + 1)]);
            d += buf;
          }
          d += 'Z';
        }
        if (!d.empty())
          f << "<path fill=\"" << colours[l % 8] << "\" stroke=\"" << colours[l % 8]
            << "\" stroke-width=\"0.6\" d=\"" << d << "\"/>\n";
      }
      // input curves, one path
      {
        std::string d;
        for (Eigen::Index e = 0; e < p.edges.rows(); ++e) {
          const Eigen::Vector2d a = X(p.vertices.row(p.edges(e, 0)).transpose());
          const Eigen::Vector2d b = X(p.vertices.row(p.edges(e, 1)).transpose());
          std::snprintf(buf, sizeof buf, "M%.1f %.1fL%.1f %.1f", a(0), a(1), b(0), b(1));
          d += buf;
        }
        f << "<path fill=\"none\" stroke=\"black\" stroke-width=\"0.8\" d=\"" << d << "\"/>\n";
      }
      // arrangement faces with their two cells
      for (const auto& af : arr.faces()) {
        if (af.wall != int(k)) continue;
        f << "<polygon fill=\"none\" stroke=\"#555555\" stroke-width=\"1.2\" points=\"";
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (int v : af.vertices) {
          const Eigen::Vector2d q = X(arr.vertices()[std::size_t(v)].position);
          c += q / double(af.vertices.size());
          std::snprintf(buf, sizeof buf, "%.1f,%.1f ", q(0), q(1));
          f << buf;
        }
        f << "\"/>\n";
        std::snprintf(buf, sizeof buf,
                      "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" fill=\"#333333\" "
                      "text-anchor=\"middle\">%d|%d</text>\n",
                      c(0), c(1), af.negative_cell, af.positive_cell);
        f << buf;
      }
    }
    f << "</svg>\n";
    if (!f) throw loft::IoError(out_file, 0, "write failed");
    std::printf("%s: %zu planes, %zu cells, %d tets, per-plane check %s; wrote %s\n",
                in_file.c_str(), np, arr.cells().size(), m.num_tets(), r.ok() ? "ok" : "FAILED",
                out_file.c_str());
    return r.ok() ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sections_demo: %s\n", e.what());
    return 1;
  }
}
