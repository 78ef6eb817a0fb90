#include <iostream>

#include <loft/loft.hpp>

int main() {
  Eigen::MatrixXd V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  const loft::SimplexMesh<double, loft::Dynamic, 2> mesh(V, F);
  if (mesh.num_simplices() != 1) return 1;
  std::cout << "loft " << loft::version_string() << " ok\n";
  return 0;
}
