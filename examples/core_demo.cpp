// loft-core-demo: builds a small triangulated square with loft's core types, checks it, and writes
// it as an OBJ. Usage: loft-core-demo OUT.obj
#include <cstdio>
#include <fstream>
#include <iostream>

#include <loft/core.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: loft-core-demo OUT.obj\n";
    return 2;
  }
  const int n = 8;  // (n+1)^2 vertices, 2 n^2 triangles
  Eigen::MatrixXd V((n + 1) * (n + 1), 2);
  Eigen::MatrixXi F(2 * n * n, 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) V.row(j * (n + 1) + i) << double(i) / n, double(j) / n;
  for (int j = 0, f = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      F.row(f++) << a, b, d;
      F.row(f++) << a, d, c;
    }
  try {
    const loft::SimplexMesh<double, 2, 2> mesh(V, F);
    using Tr = loft::mesh_traits<loft::SimplexMesh<double, 2, 2>>;
    double area = 0;
    for (int s = 0; s < Tr::num_simplices(mesh); ++s) {
      const auto p0 = loft::vertex_position(mesh, Tr::simplex_vertex(mesh, s, 0));
      const auto p1 = loft::vertex_position(mesh, Tr::simplex_vertex(mesh, s, 1));
      const auto p2 = loft::vertex_position(mesh, Tr::simplex_vertex(mesh, s, 2));
      const Eigen::Vector2d e1 = p1 - p0, e2 = p2 - p0;
      area += 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
    }
    std::ofstream out(argv[1]);
    if (!out) throw loft::IoError(argv[1], 0, "cannot open for writing");
    out << "# loft " << loft::version_string() << " core demo: unit square, area " << area << "\n";
    for (int v = 0; v < mesh.num_vertices(); ++v)
      out << "v " << V(v, 0) << ' ' << V(v, 1) << " 0\n";
    for (int f = 0; f < mesh.num_simplices(); ++f)
      out << "f " << F(f, 0) + 1 << ' ' << F(f, 1) + 1 << ' ' << F(f, 2) + 1 << "\n";
    if (!out) throw loft::IoError(argv[1], 0, "write failed");
    std::cout << "loft " << loft::version_string() << ": " << mesh.num_simplices()
              << " triangles, area " << area << "\nwrote " << argv[1] << "\n";
  } catch (const loft::Error& e) {
    std::cerr << "loft-core-demo: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
