/// \file
/// \brief The mesh-traits concept: how loft reads a user's simplicial complex.
///
/// loft never demands a mesh data structure. Algorithms that work on a simplicial complex take
/// any type `Mesh` for which `loft::mesh_traits<Mesh>` is specialised (the nanoflann adaptor
/// style). A specialisation provides:
///
/// | member | meaning |
/// | --- | --- |
/// | `using Scalar` | coordinate type |
/// | `using Index` | integer type of vertex and simplex indices |
/// | `static constexpr int dimension` | ambient dimension `Dim`, or `loft::Dynamic` |
/// | `static constexpr int simplex_dimension` | `K`: 1 edges, 2 triangles, 3 tetrahedra |
/// | `static int ambient_dimension(const Mesh&)` | the run-time ambient dimension |
/// | `static Index num_vertices(const Mesh&)` | `#V` |
/// | `static Index num_simplices(const Mesh&)` | `#S`, the number of top simplices |
/// | `static Index simplex_vertex(const Mesh&, Index s, int k)` | vertex `k` (0..K) of simplex `s` |
/// | `static Scalar coordinate(const Mesh&, Index v, int d)` | coordinate `d` of vertex `v` |
///
/// `loft::SimplexMesh` (simplex_mesh.hpp) is the default model; the OpenMesh adapter is another.
/// `loft::is_mesh_v<Mesh>` tells whether a type models the concept, and `LOFT_ASSERT_MESH(Mesh)`
/// gives a readable compile error when it does not.
#ifndef LOFT_CORE_MESH_TRAITS_HPP
#define LOFT_CORE_MESH_TRAITS_HPP

#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "loft/core/constants.hpp"

namespace loft {

/// Specialise for a mesh type to make it usable by loft; see the file documentation for the
/// required members. The primary template is deliberately empty.
template <class Mesh, class Enable = void>
struct mesh_traits {};

namespace detail {
template <class T, class = void>
struct is_mesh_impl : std::false_type {};

template <class T>
struct is_mesh_impl<
    T,
    std::void_t<typename mesh_traits<T>::Scalar, typename mesh_traits<T>::Index,
                decltype(mesh_traits<T>::dimension), decltype(mesh_traits<T>::simplex_dimension),
                decltype(mesh_traits<T>::ambient_dimension(std::declval<const T&>())),
                decltype(mesh_traits<T>::num_vertices(std::declval<const T&>())),
                decltype(mesh_traits<T>::num_simplices(std::declval<const T&>())),
                decltype(mesh_traits<T>::simplex_vertex(
                    std::declval<const T&>(), std::declval<typename mesh_traits<T>::Index>(), 0)),
                decltype(mesh_traits<T>::coordinate(
                    std::declval<const T&>(), std::declval<typename mesh_traits<T>::Index>(), 0))>>
    : std::true_type {};
}  // namespace detail

/// True when `mesh_traits<Mesh>` provides every member of the mesh-traits concept.
template <class Mesh>
inline constexpr bool is_mesh_v = detail::is_mesh_impl<Mesh>::value;

/// Fails compilation with a readable message when `Mesh` does not model the mesh-traits concept.
#define LOFT_ASSERT_MESH(Mesh)                                                        \
  static_assert(::loft::is_mesh_v<Mesh>,                                              \
                "loft: this type does not model the mesh-traits concept; specialise " \
                "loft::mesh_traits<Mesh> (see loft/core/mesh_traits.hpp)")

/// Position of vertex `v` of `mesh` as an Eigen column vector of the mesh's static dimension.
template <class Mesh>
Eigen::Matrix<typename mesh_traits<Mesh>::Scalar, mesh_traits<Mesh>::dimension, 1> vertex_position(
    const Mesh& mesh, typename mesh_traits<Mesh>::Index v) {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  const int dim = T::ambient_dimension(mesh);
  Eigen::Matrix<typename T::Scalar, T::dimension, 1> p(dim);
  for (int d = 0; d < dim; ++d) p(d) = T::coordinate(mesh, v, d);
  return p;
}

}  // namespace loft

#endif  // LOFT_CORE_MESH_TRAITS_HPP
