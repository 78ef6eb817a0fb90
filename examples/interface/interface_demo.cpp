// Labels a small 2D triangulation with a 3-label vector function, prints the topology of each
// label for a few offsets, enumerates the distinct topologies along rays of the offset space,
// and writes the PL interface curves (raw and Taubin-faired) and the dual curves as SVG.
//
// Usage: loft-interface-demo [output.svg]
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface.hpp"
#include "loft/topology.hpp"

namespace {
const char* kColours[] = {"#e6550d", "#3182bd", "#31a354", "#756bb1"};

// Maps [-1, 1]^2 to SVG pixels (y up), one panel of `size` pixels at horizontal offset `x0`.
struct Panel {
  double x0, size;
  double X(double x) const { return x0 + 10 + (x + 1) * 0.5 * (size - 20); }
  double Y(double y) const { return 10 + (1 - y) * 0.5 * (size - 20); }
};

template <class Iface>
void draw_curves(std::ofstream& svg, const Iface& I, const Panel& p, const char* colour,
                 double width) {
  for (int c = 0; c < I.cells.rows(); ++c) {
    const int a = I.cells(c, 0), b = I.cells(c, 1);
    svg << "<line x1='" << p.X(I.vertices(a, 0)) << "' y1='" << p.Y(I.vertices(a, 1)) << "' x2='"
        << p.X(I.vertices(b, 0)) << "' y2='" << p.Y(I.vertices(b, 1)) << "' stroke='" << colour
        << "' stroke-width='" << width << "'/>\n";
  }
}
}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "interface_demo.svg";
  auto g = loft::grid_triangulation<double>(24, 24, Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
  const loft::SimplicialComplex cx(mesh);

  // f_i: normalised Gaussian bumps (probability-like, as the harmonic indicators of 2.4.1).
  const Eigen::Vector2d centre[3] = {{-0.45, -0.3}, {0.5, -0.2}, {0.0, 0.55}};
  Eigen::Matrix<double, Eigen::Dynamic, 3> F(g.V.rows(), 3);
  for (int v = 0; v < g.V.rows(); ++v) {
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d x = g.V.row(v).transpose();
      F(v, i) =
          std::exp(-(x - centre[i]).squaredNorm() / 0.25) + (i == 2 ? 0.25 * x.x() * x.x() : 0);
      sum += F(v, i);
    }
    F.row(v) /= sum;
  }

  const Eigen::Vector3d offsets[] = {{0, 0, 0}, {0.3, 0, 0}, {0, 0, 0.35}, {0, 0.25, 0.25}};
  std::printf("offset                 topology (per label: components, h = holes)\n");
  for (const auto& c : offsets) {
    const Eigen::VectorXi L = loft::labels(F, c);
    const auto t = loft::label_topology(cx, L, 3);
    std::printf("(%.2f, %.2f, %.2f)     %s\n", c(0), c(1), c(2), t.to_string(2).c_str());
  }

  const auto cands = loft::enumerate_topologies(cx, F, loft::vertex_weights(mesh));
  std::printf("\n%zu distinct topologies on %zu rays (b = 1); the best five:\n", cands.size(),
              loft::ray_directions(3).size());
  for (std::size_t k = 0; k < cands.size() && k < 5; ++k)
    std::printf("  score %9.4f  offset (%.3f, %.3f, %.3f)  %s\n", cands[k].score,
                cands[k].offset(0), cands[k].offset(1), cands[k].offset(2),
                cands[k].topology.to_string(2).c_str());

  // SVG: three panels at offsets 0, 0 and offsets[2]: labels + PL curves, faired PL curves,
  // dual (piecewise-constant) curves.
  const double S = 360;
  std::ofstream svg(out);
  if (!svg) {
    std::fprintf(stderr, "loft-interface-demo: cannot write %s\n", out.c_str());
    return 1;
  }
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << 3 * S + 40 << "' height='" << S + 30
      << "'>\n<rect width='100%' height='100%' fill='white'/>\n";
  const Eigen::Vector3d panel_offset[3] = {offsets[0], offsets[0], offsets[2]};
  const char* title[3] = {"PL interface, c = 0", "Taubin-faired, c = 0",
                          "dual (PC), c = (0,0,0.35)"};
  for (int k = 0; k < 3; ++k) {
    const Panel p{k * (S + 20.0), S};
    const Eigen::VectorXi L = loft::labels(F, panel_offset[k]);
    for (int v = 0; v < g.V.rows(); ++v)
      svg << "<circle cx='" << p.X(g.V(v, 0)) << "' cy='" << p.Y(g.V(v, 1)) << "' r='2' fill='"
          << kColours[L(v)] << "'/>\n";
    if (k < 2) {
      auto I = loft::pl_interface(mesh, F, panel_offset[k]);
      if (k == 1) loft::taubin_fair(mesh, I);
      draw_curves(svg, I, p, "black", 2);
    } else {
      auto D = loft::dual_interface(mesh, L);
      for (int q = 0; q < D.num_polygons(); ++q) {
        const int a = D.polygon_vertices[D.polygon_offsets[q]];
        const int b = D.polygon_vertices[D.polygon_offsets[q] + 1];
        svg << "<line x1='" << p.X(D.vertices(a, 0)) << "' y1='" << p.Y(D.vertices(a, 1))
            << "' x2='" << p.X(D.vertices(b, 0)) << "' y2='" << p.Y(D.vertices(b, 1))
            << "' stroke='black' stroke-width='2'/>\n";
      }
    }
    svg << "<text x='" << p.x0 + 8 << "' y='" << S + 22
        << "' font-family='sans-serif' font-size='14'>" << title[k] << "</text>\n";
  }
  svg << "</svg>\n";
  std::printf("\nwrote %s\n", out.c_str());
  return 0;
}
