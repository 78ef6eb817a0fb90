/// \file
/// \brief `loft::SimplexMesh`: the default model of the mesh-traits concept.
#ifndef LOFT_CORE_SIMPLEX_MESH_HPP
#define LOFT_CORE_SIMPLEX_MESH_HPP

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "loft/core/constants.hpp"
#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"

namespace loft {

/// A simplicial complex given by Eigen matrices, wrapped without copying.
///
/// \tparam Scalar_ coordinate type
/// \tparam Dim ambient dimension, or `loft::Dynamic`
/// \tparam K simplex dimension (1 edges, 2 triangles, 3 tetrahedra); fixed
/// \tparam Index_ integer type of the simplex matrix
///
/// The vertex matrix is `#V × Dim` and the simplex matrix `#S × (K+1)`, both column-major (Eigen's
/// default). They are held through `Eigen::Ref`, so passing matrices of exactly those types (for
/// example `Eigen::MatrixXd` / `Eigen::MatrixXi`, or `Eigen::Matrix<double, Eigen::Dynamic, 3>`)
/// costs no copy; the caller must keep them alive while the mesh is used. An expression of another
/// type is evaluated once into storage owned by the `Ref`.
///
/// The constructor checks the shapes, that coordinates are finite and that indices are in range,
/// and throws `loft::InvalidInput` otherwise.
template <class Scalar_ = double, int Dim = 3, int K = 2, class Index_ = int>
class SimplexMesh {
  static_assert(K >= 1, "loft::SimplexMesh: the simplex dimension K must be fixed and >= 1");
  static_assert(Dim == Dynamic || Dim >= K, "loft::SimplexMesh: need Dim >= K");

 public:
  using Scalar = Scalar_;  ///< coordinate type
  using Index = Index_;    ///< integer type of vertex and simplex indices
  /// `#V × Dim` vertex positions.
  using VertexMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Dim>;
  /// `#S × (K+1)` simplex vertex indices.
  using SimplexMatrix = Eigen::Matrix<Index, Eigen::Dynamic, K + 1>;
  using VertexRef = Eigen::Ref<const VertexMatrix>;    ///< how the vertices are held (no copy)
  using SimplexRef = Eigen::Ref<const SimplexMatrix>;  ///< how the simplices are held (no copy)
  static constexpr int dimension = Dim;                ///< ambient dimension, or `loft::Dynamic`
  static constexpr int simplex_dimension = K;          ///< `K`: 2 triangles, 3 tetrahedra

  /// \param V `#V × Dim` vertex positions
  /// \param S `#S × (K+1)` vertex indices of each simplex, 0-based
  /// \throws loft::InvalidInput on wrong shapes, non-finite coordinates or out-of-range indices
  SimplexMesh(const VertexRef& V, const SimplexRef& S) : m_V(V), m_S(S) {
    if (m_V.cols() < K)
      throw InvalidInput("loft::SimplexMesh", "vertex matrix has " + std::to_string(m_V.cols()) +
                                                  " columns, fewer than the simplex dimension " +
                                                  std::to_string(K));
    for (Eigen::Index i = 0; i < m_V.rows(); ++i)
      for (Eigen::Index d = 0; d < m_V.cols(); ++d)
        if (!std::isfinite(static_cast<double>(m_V(i, d))))
          throw InvalidInput("loft::SimplexMesh",
                             "vertex " + std::to_string(i) + " has a non-finite coordinate");
    for (Eigen::Index s = 0; s < m_S.rows(); ++s)
      for (int k = 0; k <= K; ++k) {
        const Index v = m_S(s, k);
        if (v < 0 || static_cast<Eigen::Index>(v) >= m_V.rows())
          throw InvalidInput("loft::SimplexMesh", "simplex " + std::to_string(s) +
                                                      " refers to vertex " + std::to_string(v) +
                                                      " outside [0, " + std::to_string(m_V.rows()) +
                                                      ")");
      }
  }

  /// `#V × Dim` vertex positions (a view of the caller's matrix).
  const VertexRef& vertices() const noexcept { return m_V; }
  /// `#S × (K+1)` simplex indices (a view of the caller's matrix).
  const SimplexRef& simplices() const noexcept { return m_S; }
  /// Number of vertices `#V`.
  Index num_vertices() const noexcept { return static_cast<Index>(m_V.rows()); }
  /// Number of top simplices `#S`.
  Index num_simplices() const noexcept { return static_cast<Index>(m_S.rows()); }
  /// The run-time ambient dimension (the number of columns of the vertex matrix).
  int ambient_dimension() const noexcept { return static_cast<int>(m_V.cols()); }

 private:
  VertexRef m_V;
  SimplexRef m_S;
};

/// `mesh_traits` for `SimplexMesh`.
template <class Scalar_, int Dim, int K, class Index_>
struct mesh_traits<SimplexMesh<Scalar_, Dim, K, Index_>> {
  using Mesh = SimplexMesh<Scalar_, Dim, K, Index_>;  ///< the modelled type
  using Scalar = Scalar_;                             ///< coordinate type
  using Index = Index_;                               ///< index type
  static constexpr int dimension = Dim;               ///< ambient dimension, or `loft::Dynamic`
  static constexpr int simplex_dimension = K;         ///< `K`
  /// The run-time ambient dimension.
  static int ambient_dimension(const Mesh& m) noexcept { return m.ambient_dimension(); }
  /// `#V`.
  static Index num_vertices(const Mesh& m) noexcept { return m.num_vertices(); }
  /// `#S`.
  static Index num_simplices(const Mesh& m) noexcept { return m.num_simplices(); }
  /// Vertex `k` (0..K) of simplex `s`.
  static Index simplex_vertex(const Mesh& m, Index s, int k) noexcept {
    return m.simplices()(s, k);
  }
  /// Coordinate `d` of vertex `v`.
  static Scalar coordinate(const Mesh& m, Index v, int d) noexcept { return m.vertices()(v, d); }
};

}  // namespace loft

#endif  // LOFT_CORE_SIMPLEX_MESH_HPP
