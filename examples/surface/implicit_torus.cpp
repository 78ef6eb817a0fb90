// Marching cubes on a user-written implicit function: a torus given as a lambda, wrapped by
// loft::make_pointwise_function, meshed from one seed point and written as binary PLY.
//   loft-example-implicit-torus [OUT.ply]
#include <cmath>
#include <cstdio>

#include "loft/io/ply.hpp"
#include "loft/surface.hpp"

int main(int argc, char** argv) {
  const char* out = argc > 1 ? argv[1] : "torus.ply";
  // f < 0 inside, f > 0 outside (loft's sign convention).
  const auto torus = loft::make_pointwise_function<3, double>([](const Eigen::Vector3d& x) {
    const double q = std::hypot(x.x(), x.y()) - 1.0;
    return std::hypot(q, x.z()) - 0.35;
  });
  Eigen::MatrixXd seeds(1, 3);
  seeds << 1.35, 0, 0;  // one point on the surface: the walk finds the rest
  loft::SurfaceParams<double> p;
  p.resolution = 60;
  p.box_min = Eigen::Vector3d(-1.5, -1.5, -0.5);
  p.box_max = Eigen::Vector3d(1.5, 1.5, 0.5);
  loft::SurfaceStats stats;
  const auto mesh = loft::marching_cubes(torus, seeds, p, &stats);
  const auto topo = loft::mesh_topology(mesh.vertices, mesh.faces);
  loft::write_ply(out, mesh.vertices, mesh.faces);
  std::printf(
      "%s: %ld vertices, %ld faces, %d component(s), genus %d, closed %d, %zu evaluations\n", out,
      static_cast<long>(mesh.vertices.rows()), static_cast<long>(mesh.faces.rows()),
      topo.components, topo.genus.empty() ? -1 : topo.genus[0], topo.closed ? 1 : 0,
      stats.evaluations);
  return topo.closed && topo.genus == std::vector<int>{1} ? 0 : 1;
}
