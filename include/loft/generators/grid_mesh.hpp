/// \file
/// \brief Structured simplicial meshes of boxes: a triangulated 2D grid and the Kuhn
/// (Freudenthal) tetrahedralisation of a 3D grid (6 tetrahedra per cube). Used by tests,
/// benchmarks and examples to build labelled shapes of known topology.
#ifndef LOFT_GENERATORS_GRID_MESH_HPP
#define LOFT_GENERATORS_GRID_MESH_HPP

#include <algorithm>
#include <array>
#include <string>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"

namespace loft {

/// A mesh as two matrices: `#V × Dim` positions and `#S × (Dim+1)` simplices, ready to be
/// wrapped by `loft::SimplexMesh<Scalar, Dim, Dim>`.
template <class Scalar, int Dim>
struct GridMesh {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Dim> V;   ///< `#V × Dim` vertex positions
  Eigen::Matrix<int, Eigen::Dynamic, Dim + 1> S;  ///< `#S × (Dim+1)` positively oriented simplices
};

/// `mesh_traits` for `GridMesh`: a `GridMesh` can be passed to any algorithm that takes a mesh,
/// without wrapping it in a `SimplexMesh`.
template <class Scalar_, int Dim>
struct mesh_traits<GridMesh<Scalar_, Dim>> {
  using Mesh = GridMesh<Scalar_, Dim>;           ///< the modelled type
  using Scalar = Scalar_;                        ///< coordinate type
  using Index = int;                             ///< index type
  static constexpr int dimension = Dim;          ///< ambient dimension
  static constexpr int simplex_dimension = Dim;  ///< triangles in 2D, tetrahedra in 3D
  /// `Dim`.
  static int ambient_dimension(const Mesh&) noexcept { return Dim; }
  /// `#V`.
  static Index num_vertices(const Mesh& m) noexcept { return static_cast<Index>(m.V.rows()); }
  /// `#S`.
  static Index num_simplices(const Mesh& m) noexcept { return static_cast<Index>(m.S.rows()); }
  /// Vertex `k` (0..Dim) of simplex `s`.
  static Index simplex_vertex(const Mesh& m, Index s, int k) noexcept { return m.S(s, k); }
  /// Coordinate `d` of vertex `v`.
  static Scalar coordinate(const Mesh& m, Index v, int d) noexcept { return m.V(v, d); }
};

/// A triangulated `nx × ny` grid of the rectangle `[lo, hi]`: `(nx+1)(ny+1)` vertices, vertex
/// `(i, j)` at index `i + (nx+1) j`, each square split along its `(0,0)–(1,1)` diagonal into two
/// counter-clockwise triangles (`2 nx ny` in all).
/// \throws loft::InvalidInput if `nx < 1`, `ny < 1` or the box is empty
template <class Scalar = double>
GridMesh<Scalar, 2> grid_triangulation(int nx, int ny, const Eigen::Matrix<Scalar, 2, 1>& lo,
                                       const Eigen::Matrix<Scalar, 2, 1>& hi) {
  if (nx < 1 || ny < 1) throw InvalidInput("loft::grid_triangulation", "need nx, ny >= 1");
  if (!(hi.array() > lo.array()).all())
    throw InvalidInput("loft::grid_triangulation", "empty box: need lo < hi");
  GridMesh<Scalar, 2> m;
  m.V.resize((nx + 1) * (ny + 1), 2);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.V(i + (nx + 1) * j, 0) = lo(0) + (hi(0) - lo(0)) * Scalar(i) / Scalar(nx);
      m.V(i + (nx + 1) * j, 1) = lo(1) + (hi(1) - lo(1)) * Scalar(j) / Scalar(ny);
    }
  m.S.resize(2 * nx * ny, 3);
  int t = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v00 = i + (nx + 1) * j, v10 = v00 + 1, v01 = v00 + nx + 1, v11 = v01 + 1;
      m.S.row(t++) << v00, v10, v11;
      m.S.row(t++) << v00, v11, v01;
    }
  return m;
}

/// The Kuhn (Freudenthal) tetrahedralisation of an `nx × ny × nz` grid of the box `[lo, hi]`:
/// vertex `(i, j, k)` at index `i + (nx+1)(j + (ny+1) k)`; each cube is cut into the 6
/// tetrahedra along the monotone paths from its corner `(0,0,0)` to `(1,1,1)`, which conform
/// across cubes. All tetrahedra are positively oriented. `6 nx ny nz` tetrahedra in all.
/// \throws loft::InvalidInput if a count is below 1 or the box is empty
template <class Scalar = double>
GridMesh<Scalar, 3> grid_tetrahedralization(int nx, int ny, int nz,
                                            const Eigen::Matrix<Scalar, 3, 1>& lo,
                                            const Eigen::Matrix<Scalar, 3, 1>& hi) {
  if (nx < 1 || ny < 1 || nz < 1)
    throw InvalidInput("loft::grid_tetrahedralization", "need nx, ny, nz >= 1");
  if (!(hi.array() > lo.array()).all())
    throw InvalidInput("loft::grid_tetrahedralization", "empty box: need lo < hi");
  GridMesh<Scalar, 3> m;
  const int sx = 1, sy = nx + 1, sz = (nx + 1) * (ny + 1);
  m.V.resize(sz * (nz + 1), 3);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int v = i * sx + j * sy + k * sz;
        m.V(v, 0) = lo(0) + (hi(0) - lo(0)) * Scalar(i) / Scalar(nx);
        m.V(v, 1) = lo(1) + (hi(1) - lo(1)) * Scalar(j) / Scalar(ny);
        m.V(v, 2) = lo(2) + (hi(2) - lo(2)) * Scalar(k) / Scalar(nz);
      }
  static constexpr int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                      {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  static constexpr bool odd[6] = {false, true, true, false, false, true};
  const int step[3] = {sx, sy, sz};
  m.S.resize(6 * nx * ny * nz, 4);
  int t = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int base = i * sx + j * sy + k * sz;
        for (int p = 0; p < 6; ++p) {
          std::array<int, 4> v;
          v[0] = base;
          for (int a = 0; a < 3; ++a) v[a + 1] = v[a] + step[perms[p][a]];
          if (odd[p]) std::swap(v[2], v[3]);
          m.S.row(t++) << v[0], v[1], v[2], v[3];
        }
      }
  return m;
}

}  // namespace loft

#endif  // LOFT_GENERATORS_GRID_MESH_HPP
