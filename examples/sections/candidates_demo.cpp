// candidates_demo: draws the candidates of one arrangement cell as SVG: per candidate a slice of
// the cell through its centroid, parallel to its first plane face, each tetrahedron's cut
// coloured by the candidate's label at the tet vertex nearest the slice (the interface sets are
// piecewise constant on the dual), with its rank, score and per label the number of patches;
// the 12 best candidates.
//
// usage: candidates_demo IN.contour [CELL|-1] [OUT.svg]   (-1, the default: the cell with the
// most candidates; default output: sections_candidates.svg). docs/images/
// sections_liver_candidates.svg was made with it from the shipped liver at the defaults.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "loft/io/contour.hpp"
#include "loft/sections.hpp"
#include "loft/sections/candidates.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/frontier.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: candidates_demo IN.contour [CELL|-1] [OUT.svg]\n");
    return 2;
  }
  const std::string in_file = argv[1];
  int cell = argc > 2 ? std::atoi(argv[2]) : -1;
  const std::string out_file = argc > 3 ? argv[3] : "sections_candidates.svg";
  try {
    const auto in = loft::validate_sections_input(loft::read_contour<double>(in_file), {}, in_file);
    loft::PlaneArrangement<double> arr;
    arr.compute(in);
    const auto r = loft::mesh_and_check(arr, in, loft::NativeMesher<double>());
    const auto net = loft::frontier_network(arr, r.mesh);
    const auto fields = loft::cell_fields(arr, r.mesh, net);
    const auto cells = loft::enumerate_cells(fields, net, loft::CandidateParams());
    if (cell < 0)
      for (std::size_t c = 0; c < cells.size(); ++c)
        if (cell < 0 || cells[c].candidates.size() > cells[std::size_t(cell)].candidates.size())
          cell = int(c);
    if (cell < 0 || cell >= int(cells.size())) throw loft::InvalidInput("CELL", "no such cell");
    const auto& f = fields[std::size_t(cell)];
    const auto& cc = cells[std::size_t(cell)];
    // the slice: through the centroid, parallel to the cell's first plane face
    int wall = -1;
    for (int fc : arr.cells()[std::size_t(cell)].faces)
      if (arr.faces()[std::size_t(fc)].wall >= 0) {
        wall = arr.faces()[std::size_t(fc)].wall;
        break;
      }
    const Eigen::Vector3d n = wall >= 0 ? arr.wall_normal(wall) : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d c0 = arr.cells()[std::size_t(cell)].centroid;
    const loft::PlaneFrame<double> fr(n);
    // per tet crossing the slice: its cut polygon and the local vertex nearest the slice
    struct Cut {
      std::vector<Eigen::Vector2d> pts;
      int vertex;
    };
    std::vector<Cut> cuts;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
    for (Eigen::Index t = 0; t < f.T.rows(); ++t) {
      double s[4];
      for (int k = 0; k < 4; ++k) s[k] = n.dot(f.V.row(f.T(t, k)).transpose() - c0);
      Cut cut;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          if ((s[a] < 0) != (s[b] < 0)) {
            const double w = s[a] / (s[a] - s[b]);
            const Eigen::Vector3d x =
                (1 - w) * f.V.row(f.T(t, a)).transpose() + w * f.V.row(f.T(t, b)).transpose();
            cut.pts.push_back(fr.project(x));
          }
      if (cut.pts.size() < 3) continue;
      // order the 3 or 4 points around their mean
      Eigen::Vector2d m = Eigen::Vector2d::Zero();
      for (const auto& p : cut.pts) m += p;
      m /= double(cut.pts.size());
      std::sort(
          cut.pts.begin(), cut.pts.end(), [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
            return std::atan2(a(1) - m(1), a(0) - m(0)) < std::atan2(b(1) - m(1), b(0) - m(0));
          });
      int best = 0;
      for (int k = 1; k < 4; ++k)
        if (std::abs(s[k]) < std::abs(s[best])) best = k;
      cut.vertex = f.T(t, best);
      for (const auto& p : cut.pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      cuts.push_back(std::move(cut));
    }
    // convex hull of the cut points (monotone chain)
    std::vector<Eigen::Vector2d> all, hull;
    for (const auto& cut : cuts) all.insert(all.end(), cut.pts.begin(), cut.pts.end());
    std::sort(all.begin(), all.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return a(0) < b(0) || (a(0) == b(0) && a(1) < b(1));
    });
    auto turn = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a(0) - o(0)) * (b(1) - o(1)) - (a(1) - o(1)) * (b(0) - o(0));
    };
    for (int pass = 0; pass < 2; ++pass) {
      const std::size_t start = hull.size();
      for (std::size_t i = 0; i < all.size(); ++i) {
        const auto& p = pass ? all[all.size() - 1 - i] : all[i];
        while (hull.size() >= start + 2 && turn(hull[hull.size() - 2], hull.back(), p) <= 0)
          hull.pop_back();
        hull.push_back(p);
      }
      hull.pop_back();
    }
    const std::size_t shown = std::min<std::size_t>(cc.candidates.size(), 12);
    const std::size_t nk = std::max<std::size_t>(shown, 1);
    const double panel = 220, pad = 16, text = 34;
    const int cols = int(std::min<std::size_t>(nk, 6));
    const int rows = int((nk + std::size_t(cols) - 1) / std::size_t(cols));
    const double scale = panel / std::max(hi(0) - lo(0), hi(1) - lo(1));
    std::ofstream out(out_file);
    if (!out) throw loft::IoError(out_file, 0, "cannot open the file for writing");
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << cols * (panel + pad) + pad
        << "\" height=\"" << rows * (panel + pad + text) + pad + 20
        << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    static const char* colours[] = {"#dddddd", "#e41a1c", "#377eb8", "#4daf4a",
                                    "#984ea3", "#ff7f00", "#a65628", "#f781bf"};
    char buf[256];
    std::string labels;
    for (int l : cc.labels) labels += (labels.empty() ? "" : ",") + std::to_string(l);
    std::snprintf(buf, sizeof buf,
                  "<text x=\"%g\" y=\"%g\" font-size=\"13\">%s, cell %d: labels {%s}, %zu loops, "
                  "%zu candidates</text>\n",
                  pad, pad + 4, in_file.substr(in_file.find_last_of('/') + 1).c_str(), cell,
                  labels.c_str(), cc.loops.size(), cc.candidates.size());
    out << buf;
    for (std::size_t k = 0; k < shown; ++k) {
      const auto& cand = cc.candidates[k];
      const Eigen::VectorXi L = loft::candidate_labels(f, cand);
      const double x0 = pad + double(k % std::size_t(cols)) * (panel + pad);
      const double y0 = 20 + pad + double(k / std::size_t(cols)) * (panel + pad + text);
      out << "<g>\n";
      // the cell's section (convex: the hull of the cut points) in label 0's colour, then per
      // other label one path of its cuts
      out << "<polygon fill=\"" << colours[0] << "\" points=\"";
      for (const auto& p : hull) {
        std::snprintf(buf, sizeof buf, "%.0f,%.0f ", x0 + (p(0) - lo(0)) * scale,
                      y0 + (hi(1) - p(1)) * scale);
        out << buf;
      }
      out << "\"/>\n";
      for (std::size_t li = 0; li < cc.labels.size(); ++li) {
        const int g = cc.labels[li];
        if (g == 0) continue;
        out << "<path fill=\"" << colours[g % 8] << "\" d=\"";
        for (const auto& cut : cuts) {
          if (L(cut.vertex) != g) continue;
          for (std::size_t q = 0; q < cut.pts.size(); ++q) {
            std::snprintf(buf, sizeof buf, "%c%.0f %.0f", q ? 'L' : 'M',
                          x0 + (cut.pts[q](0) - lo(0)) * scale,
                          y0 + (hi(1) - cut.pts[q](1)) * scale);
            out << buf;
          }
          out << 'Z';
        }
        out << "\"/>\n";
      }
      std::string patches;
      for (std::size_t i = 0; i < cand.patches.size(); ++i)
        patches += (i ? " " : "") + std::to_string(cc.labels[i]) + ":" +
                   std::to_string(cand.patches[i].size());
      std::snprintf(buf, sizeof buf,
                    "<text x=\"%g\" y=\"%g\">#%d  score %.4g%s</text>\n<text x=\"%g\" y=\"%g\">"
                    "patches %s</text>\n",
                    x0, y0 + panel + 13, cand.rank, cand.score, cand.fallback ? " (fallback)" : "",
                    x0, y0 + panel + 27, patches.c_str());
      out << buf << "</g>\n";
    }
    out << "</svg>\n";
    std::printf("cell %d: %zu candidates -> %s\n", cell, cc.candidates.size(), out_file.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "candidates_demo: %s\n", e.what());
    return 1;
  }
  return 0;
}
