// Reconstructs a closed 2D curve from unoriented, unevenly spaced points with loft::Vipss<2>
// (default policies) and writes an SVG of the points, the computed normals and the zero set of
// the implicit function (extracted here by marching squares on a grid).
//   loft-vipss-curve-svg [out.svg] [lambda]
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "loft/vipss.hpp"

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "vipss_curve.svg";
  const double lambda = argc > 2 ? std::stod(argv[2]) : 0.0;
  // A five-petal curve r = 1 + 0.35 cos 5t, sampled unevenly (denser on one side).
  const int n = 60;
  Eigen::MatrixXd P(n, 2);
  for (int i = 0; i < n; ++i) {
    const double u = double(i) / n, t = 2 * M_PI * (u + 0.08 * std::sin(2 * M_PI * u));
    const double r = 1 + 0.35 * std::cos(5 * t);
    P.row(i) << r * std::cos(t), r * std::sin(t);
  }
  loft::VipssParams<double> params;
  params.lambda = lambda;
  loft::Vipss<2> vipss;
  try {
    vipss.compute(P, params);
  } catch (const loft::Error& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  const auto& f = vipss.function();

  // Sample f on a grid and extract the zero set by marching squares.
  const int G = 240;
  const double lo = -1.6, hi = 1.6, h = (hi - lo) / G;
  Eigen::Matrix<double, Eigen::Dynamic, 2> Q((G + 1) * (G + 1), 2);
  for (int j = 0; j <= G; ++j)
    for (int i = 0; i <= G; ++i) Q.row(j * (G + 1) + i) << lo + i * h, lo + j * h;
  Eigen::VectorXd F(Q.rows());
  f.evaluate(Q, F);
  auto val = [&](int i, int j) { return F(j * (G + 1) + i); };
  std::vector<Eigen::Vector4d> segments;
  for (int j = 0; j < G; ++j)
    for (int i = 0; i < G; ++i) {
      const double v[4] = {val(i, j), val(i + 1, j), val(i + 1, j + 1), val(i, j + 1)};
      const Eigen::Vector2d c[4] = {{lo + i * h, lo + j * h},
                                    {lo + (i + 1) * h, lo + j * h},
                                    {lo + (i + 1) * h, lo + (j + 1) * h},
                                    {lo + i * h, lo + (j + 1) * h}};
      std::vector<Eigen::Vector2d> cuts;
      for (int e = 0; e < 4; ++e) {
        const double a = v[e], b = v[(e + 1) % 4];
        if ((a < 0) != (b < 0)) cuts.push_back(c[e] + (a / (a - b)) * (c[(e + 1) % 4] - c[e]));
      }
      if (cuts.size() == 2)
        segments.push_back({cuts[0].x(), cuts[0].y(), cuts[1].x(), cuts[1].y()});
      if (cuts.size() == 4) {  // saddle: pair by the centre value
        const double mid = 0.25 * (v[0] + v[1] + v[2] + v[3]);
        const bool pair01 = (mid < 0) == (v[0] < 0);
        const int a0 = 0, a1 = pair01 ? 3 : 1, b0 = pair01 ? 1 : 2, b1 = pair01 ? 2 : 3;
        segments.push_back({cuts[a0].x(), cuts[a0].y(), cuts[a1].x(), cuts[a1].y()});
        segments.push_back({cuts[b0].x(), cuts[b0].y(), cuts[b1].x(), cuts[b1].y()});
      }
    }

  std::ofstream svg(out);
  if (!svg) {
    std::cerr << out << ": cannot write\n";
    return 1;
  }
  const double S = 200;  // pixels per unit
  auto X = [&](double x) { return (x - lo) * S; };
  auto Y = [&](double y) { return (hi - y) * S; };
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << (hi - lo) * S << "' height='"
      << (hi - lo) * S << "'>\n<rect width='100%' height='100%' fill='white'/>\n";
  svg << "<g stroke='#1f77b4' stroke-width='2' fill='none'>\n";
  for (const auto& s : segments)
    svg << "<line x1='" << X(s(0)) << "' y1='" << Y(s(1)) << "' x2='" << X(s(2)) << "' y2='"
        << Y(s(3)) << "'/>\n";
  svg << "</g>\n<g stroke='#d62728' stroke-width='1.5'>\n";
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p = P.row(i).transpose(),
                          q = p + 0.15 * vipss.normals().row(i).transpose();
    svg << "<line x1='" << X(p.x()) << "' y1='" << Y(p.y()) << "' x2='" << X(q.x()) << "' y2='"
        << Y(q.y()) << "'/>\n";
  }
  svg << "</g>\n<g fill='black'>\n";
  for (int i = 0; i < n; ++i)
    svg << "<circle cx='" << X(P(i, 0)) << "' cy='" << Y(P(i, 1)) << "' r='3'/>\n";
  svg << "</g>\n</svg>\n";
  std::printf("%d points, energy %.6g, %d iterations, %zu zero-set segments -> %s\n", n,
              vipss.energy(), vipss.iterations(), segments.size(), out.c_str());
  return 0;
}
