// loft-repair-demo: repairs a synthetic inconsistent curve network and draws one plane before
// and after the repair as SVG (docs/images/repair_plane_before_after.svg).
//
// The shape: a shell (label 1) around an off-centre core (label 2), and a separate ball
// (label 3). Four planes cut it; each plane's circles are perturbed independently, so the
// planes disagree along their intersection lines. loft::CurveNetworkRepair makes them agree;
// loft::repair_report measures how far each plane's curves moved and whether a label's
// components or holes changed.
//
// usage: loft-repair-demo [OUT.svg] [PLANE]
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "loft/repair.hpp"
#include "loft/repair/native_triangulation.hpp"
#include "loft/repair/repair_report.hpp"
#include "loft/repair/synthetic_network.hpp"

namespace {
const char* const kFill[] = {"#f2f2f2", "#9ecae1", "#fdae6b", "#a1d99b", "#dadaeb"};
const char* const kName[] = {"0 (outside)", "1 (shell)", "2 (core)", "3 (ball)", "4"};

using Matrix = Eigen::MatrixXd;

// label of each mesh vertex: argmax of the vector function
std::vector<int> vertex_labels(const Matrix& F) {
  std::vector<int> L(std::size_t(F.rows()));
  for (Eigen::Index v = 0; v < F.rows(); ++v) {
    Eigen::Index arg = 0;
    F.row(v).maxCoeff(&arg);
    L[std::size_t(v)] = int(arg);
  }
  return L;
}

struct Panel {
  double x0, y0, scale;  // svg = (x0 + scale (u - umin), y0 + scale (vmax - v))
  double umin, vmax;
  std::string pt(double u, double v) const {
    char b[64];
    std::snprintf(b, sizeof b, "%.1f,%.1f", x0 + scale * (u - umin), y0 + scale * (vmax - v));
    return b;
  }
};

// Curves of a network plane, projected into the mesh frame, as one SVG path.
std::string curve_path(const loft::CurvePlane<double>& c, const loft::PlaneMesh<double>& pm,
                       const Panel& P) {
  std::string d;
  for (Eigen::Index e = 0; e < c.edges.rows(); ++e) {
    const Eigen::Vector2d a = pm.to_plane(c.vertices.row(c.edges(e, 0)).transpose());
    const Eigen::Vector2d b = pm.to_plane(c.vertices.row(c.edges(e, 1)).transpose());
    d += "M" + P.pt(a(0), a(1)) + "L" + P.pt(b(0), b(1));
  }
  return d;
}
// The region of `label` as one SVG path: its boundary edges (those with `label` on one side)
// chained into closed loops; filled with the even-odd rule it is exactly the region.
std::string region_path(const loft::CurvePlane<double>& c, int label,
                        const loft::PlaneMesh<double>& pm, const Panel& P) {
  std::vector<std::vector<std::pair<int, int>>> adj(std::size_t(c.vertices.rows()));
  std::vector<char> used(std::size_t(c.edges.rows()), 1);
  for (Eigen::Index e = 0; e < c.edges.rows(); ++e)
    if (c.labels(e, 0) == label || c.labels(e, 1) == label) {
      used[std::size_t(e)] = 0;
      adj[std::size_t(c.edges(e, 0))].push_back({int(e), c.edges(e, 1)});
      adj[std::size_t(c.edges(e, 1))].push_back({int(e), c.edges(e, 0)});
    }
  auto pt = [&](int v) {
    const Eigen::Vector2d q = pm.to_plane(c.vertices.row(v).transpose());
    return P.pt(q(0), q(1));
  };
  std::string d;
  for (Eigen::Index e0 = 0; e0 < c.edges.rows(); ++e0) {
    if (used[std::size_t(e0)]) continue;
    used[std::size_t(e0)] = 1;
    const int start = c.edges(e0, 0);
    int v = c.edges(e0, 1);
    d += "M" + pt(start) + "L" + pt(v);
    for (bool moved = true; moved && v != start;) {
      moved = false;
      for (const auto& [e, w] : adj[std::size_t(v)])
        if (!used[std::size_t(e)]) {
          used[std::size_t(e)] = 1;
          v = w;
          d += "L" + pt(v);
          moved = true;
          break;
        }
    }
    d += "Z";
  }
  return d;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string svg_file = argc > 1 ? argv[1] : "repair_plane_before_after.svg";
  const int show = argc > 2 ? std::atoi(argv[2]) : 0;
  try {
    const std::vector<loft::SyntheticSphere> shape = {{Eigen::Vector3d(0, 0, 0), 1.0, 1, 0},
                                                      {Eigen::Vector3d(0.15, 0, 0), 0.5, 2, 1},
                                                      {Eigen::Vector3d(1.55, 0, 0), 0.4, 3, 0}};
    const std::vector<loft::SyntheticPlane> planes = {{Eigen::Vector3d(0, 0, 1), 0.1},
                                                      {Eigen::Vector3d(1, 0, 0.1), -0.05},
                                                      {Eigen::Vector3d(0, 1, 1), 0.05},
                                                      {Eigen::Vector3d(0.3, 1, -0.2), 0.2}};
    auto net0 = loft::synthetic_sphere_network(shape, planes, 0.08, 7, 48);
    loft::normalize_curve_network(net0, "synthetic");
    const loft::CurveNetwork<double>& net = net0;

    loft::RepairParams<double> params;
    params.step = 0.1;
    params.max_area = 0.01;
    params.lambda = 0.005;
    loft::CurveNetworkRepair<double> repair;  // loft::NativeTriangulator (MIT)
    repair.compute(net, params);
    const auto& s = repair.stats();
    const auto report = loft::repair_report(net, repair.result(), s.labels);
    std::printf("planes %d, labels %d, |I| = %d, inconsistent %d -> %d, energy %.4g -> %.4g\n",
                s.planes, s.labels, s.intersection_vertices, s.inconsistent_before,
                s.inconsistent_after, s.energy_initial, s.energy_final);
    for (std::size_t k = 0; k < report.planes.size(); ++k) {
      const auto& pr = report.planes[k];
      std::printf("plane %zu: Hausdorff %.4f, topology %s -> %s%s\n", k, pr.hausdorff,
                  pr.before.to_string(2).c_str(), pr.after.to_string(2).c_str(),
                  pr.changed() ? " (changed)" : "");
    }
    std::printf("topology changes: %d\n", report.topology_changes);

    // ---- the figure: plane `show`, before (left) and after (right) ----
    const auto& disc = repair.discretization();
    if (show < 0 || show >= int(disc.planes.size()))
      throw loft::InvalidInput("PLANE", "no such plane");
    const auto& pm = disc.planes[std::size_t(show)];
    const Matrix F0 = repair.initial_function(show);
    const Matrix F1 = F0 + repair.change(show);
    // the labels of the absent labels are -inf in F0; the change is 0 there, so F1 keeps -inf
    const auto L0 = vertex_labels(F0), L1 = vertex_labels(F1);
    // extent: the curves of both networks
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (const auto* c :
         {&net.planes[std::size_t(show)], &repair.result().planes[std::size_t(show)]})
      for (Eigen::Index i = 0; i < c->vertices.rows(); ++i) {
        const Eigen::Vector2d q = pm.to_plane(c->vertices.row(i).transpose());
        umin = std::min(umin, q(0));
        umax = std::max(umax, q(0));
        vmin = std::min(vmin, q(1));
        vmax = std::max(vmax, q(1));
      }
    const double pad = 0.08 * std::max(umax - umin, vmax - vmin);
    umin -= pad;
    umax += pad;
    vmin -= pad;
    vmax += pad;
    const double scale = 380 / std::max(umax - umin, vmax - vmin);
    const double W = scale * (umax - umin), H = scale * (vmax - vmin);
    const Panel panels[2] = {{20, 40, scale, umin, vmax}, {40 + W, 40, scale, umin, vmax}};
    std::ofstream out(svg_file);
    if (!out) throw loft::IoError(svg_file, 0, "cannot open the file for writing");
    const double width = std::max(60 + 2 * W, 820.0), height = 40 + H + 70;
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
        << "\" viewBox=\"0 0 " << width << " " << height
        << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    char buf[256];
    for (int side = 0; side < 2; ++side) {
      const Panel& P = panels[side];
      const auto& L = side == 0 ? L0 : L1;
      out << "<defs><clipPath id=\"c" << side << "\"><rect x=\"" << P.x0 << "\" y=\"" << P.y0
          << "\" width=\"" << W << "\" height=\"" << H << "\"/></clipPath></defs>\n";
      out << "<g clip-path=\"url(#c" << side << ")\">\n";
      // regions: the background in label 0's colour, then the region of every other label
      // bounded by the curves (input on the left, output on the right)
      out << "<rect x=\"" << P.x0 << "\" y=\"" << P.y0 << "\" width=\"" << W << "\" height=\"" << H
          << "\" fill=\"" << kFill[0] << "\"/>\n";
      const auto& curves =
          side == 0 ? net.planes[std::size_t(show)] : repair.result().planes[std::size_t(show)];
      for (int lab = 1; lab < s.labels && lab < 5; ++lab) {
        const std::string d = region_path(curves, lab, pm, P);
        if (!d.empty())
          out << "<path d=\"" << d << "\" fill=\"" << kFill[lab] << "\" fill-rule=\"evenodd\"/>\n";
      }
      // intersection lines through this plane
      for (const auto& line : disc.lines) {
        if ((line.plane_a != show && line.plane_b != show) || line.points.size() < 2) continue;
        const Eigen::Vector2d a = pm.to_plane(disc.points.row(line.points.front()).transpose());
        const Eigen::Vector2d b = pm.to_plane(disc.points.row(line.points.back()).transpose());
        out << "<path d=\"M" << P.pt(a(0), a(1)) << "L" << P.pt(b(0), b(1))
            << "\" stroke=\"#555\" stroke-width=\"1\" stroke-dasharray=\"5,3\" fill=\"none\"/>\n";
      }
      // shared vertices whose planes disagree on the label
      std::string bad;
      int nbad = 0;
      for (Eigen::Index v = 0; v < pm.vertices.rows(); ++v) {
        const int g = pm.shared[std::size_t(v)];
        if (g < 0) continue;
        bool disagree = false;
        for (const auto& h : disc.holders[std::size_t(g)]) {
          Eigen::RowVectorXd f = repair.initial_function(h.first).row(h.second);
          if (side == 1) f += repair.change(h.first).row(h.second);
          Eigen::Index arg = 0;
          f.maxCoeff(&arg);
          disagree = disagree || int(arg) != L[std::size_t(v)];
        }
        if (disagree) {
          ++nbad;
          const std::string p = P.pt(pm.vertices(v, 0), pm.vertices(v, 1));
          const auto comma = p.find(',');
          bad += "<circle cx=\"" + p.substr(0, comma) + "\" cy=\"" + p.substr(comma + 1) +
                 "\" r=\"3\"/>";
        }
      }
      if (!bad.empty()) out << "<g fill=\"#d62728\">" << bad << "</g>\n";
      // curves: input dashed-dark on the left solid, output solid on the right over the input
      const std::string din = curve_path(net.planes[std::size_t(show)], pm, P);
      const std::string dout = curve_path(repair.result().planes[std::size_t(show)], pm, P);
      if (side == 0) {
        out << "<path d=\"" << din << "\" stroke=\"#111\" stroke-width=\"1.6\" fill=\"none\"/>\n";
      } else {
        out << "<path d=\"" << din
            << "\" stroke=\"#888\" stroke-width=\"1\" stroke-dasharray=\"3,2\" fill=\"none\"/>\n";
        out << "<path d=\"" << dout << "\" stroke=\"#111\" stroke-width=\"1.6\" fill=\"none\"/>\n";
      }
      out << "</g>\n<rect x=\"" << P.x0 << "\" y=\"" << P.y0 << "\" width=\"" << W << "\" height=\""
          << H << "\" fill=\"none\" stroke=\"#333\"/>\n";
      const auto& pr = report.planes[std::size_t(show)];
      if (side == 0)
        std::snprintf(buf, sizeof buf, "plane %d, input: %d vertices disagree", show, nbad);
      else
        std::snprintf(buf, sizeof buf, "repaired: Hausdorff %.3f, %d disagree%s", pr.hausdorff,
                      nbad, pr.changed() ? ", topology changed" : "");
      out << "<text x=\"" << P.x0 << "\" y=\"" << P.y0 - 10 << "\">" << buf << "</text>\n";
    }
    // legend
    double lx = 20;
    const double ly = 40 + H + 25;
    for (int lab = 0; lab < s.labels && lab < 5; ++lab) {
      out << "<rect x=\"" << lx << "\" y=\"" << ly - 11 << "\" width=\"14\" height=\"14\" fill=\""
          << kFill[lab] << "\" stroke=\"#333\"/><text x=\"" << lx + 20 << "\" y=\"" << ly
          << "\">label " << kName[lab] << "</text>\n";
      lx += 130;
    }
    const double ly2 = ly + 25;
    out << "<path d=\"M20," << ly2 - 4 << "h30\" stroke=\"#111\" stroke-width=\"1.6\"/>"
        << "<text x=\"56\" y=\"" << ly2 << "\">curves</text>"
        << "<path d=\"M130," << ly2 - 4
        << "h30\" stroke=\"#888\" stroke-dasharray=\"3,2\"/><text x=\"166\" y=\"" << ly2
        << "\">input curves (right)</text>"
        << "<path d=\"M330," << ly2 - 4
        << "h30\" stroke=\"#555\" stroke-dasharray=\"5,3\"/><text x=\"366\" y=\"" << ly2
        << "\">intersection lines</text>"
        << "<circle cx=\"540\" cy=\"" << ly2 - 4
        << "\" r=\"3\" fill=\"#d62728\"/><text x=\"550\" y=\"" << ly2
        << "\">labels disagree with another plane</text>\n";
    out << "</svg>\n";
    std::printf("wrote %s (plane %d)\n", svg_file.c_str(), show);
    return s.inconsistent_after == 0 ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loft-repair-demo: %s\n", e.what());
    return 1;
  }
}
