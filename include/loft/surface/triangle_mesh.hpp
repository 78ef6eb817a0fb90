/// \file
/// \brief `loft::TriangleMesh`: the mesh that marching cubes returns.
#ifndef LOFT_SURFACE_TRIANGLE_MESH_HPP
#define LOFT_SURFACE_TRIANGLE_MESH_HPP

#include <Eigen/Core>

namespace loft {

/// A triangle mesh in 3D: `#V × 3` positions and `#F × 3` 0-based vertex indices, each triangle
/// counter-clockwise seen from outside (its normal \f$(v_1-v_0)\times(v_2-v_0)\f$ points towards
/// increasing \f$f\f$). Plain value type.
template <class Scalar = double>
struct TriangleMesh {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> vertices;  ///< `#V × 3` positions
  Eigen::Matrix<int, Eigen::Dynamic, 3> faces;        ///< `#F × 3` vertex indices
};

}  // namespace loft

#endif  // LOFT_SURFACE_TRIANGLE_MESH_HPP
