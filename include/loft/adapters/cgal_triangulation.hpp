/// \file
/// \brief `loft::CgalTriangulator`: constrained Delaunay triangulation and Delaunay refinement
/// of a planar straight-line graph with CGAL (a model of the triangulator concept of
/// `loft/repair/planar_triangulation.hpp`).
///
/// **Licence:** CGAL's 2D triangulation and mesher packages are GPL-3+. Including this header
/// (target `loft::cgal`) makes the program that uses it subject to the GPL; the rest of loft
/// does not depend on it.
#ifndef LOFT_ADAPTERS_CGAL_TRIANGULATION_HPP
#define LOFT_ADAPTERS_CGAL_TRIANGULATION_HPP

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/repair/planar_triangulation.hpp"

namespace loft {

/// Triangulator policy backed by CGAL's `Constrained_Delaunay_triangulation_2` (exact
/// predicates; crossing segments are split at their intersection) and
/// `refine_Delaunay_mesh_2` (size and shape criteria). GPL-3+: see the file documentation.
///
/// The refinement may split input segments (CGAL cannot forbid Steiner points on constraints);
/// `loft::discretize_planes` shares such points between the planes of an intersection line.
struct CgalTriangulator {
  /// Shape bound of CGAL's criteria (`1/(4 sin² θ_min)`; 0.125 is about 20.7°). 0 disables
  /// refinement altogether (plain constrained Delaunay triangulation).
  double shape_bound = 0.125;

  /// \param points `#P × 2` input points
  /// \param segments `#S × 2` constrained segments (indices into `points`)
  /// \param max_area largest triangle area (<= 0: no size bound)
  /// \return the triangulation of the convex hull of the points
  /// \throws loft::InvalidInput on out-of-range segment indices or non-finite points
  template <class Scalar>
  PlanarTriangulation<Scalar> operator()(const Eigen::Matrix<Scalar, Eigen::Dynamic, 2>& points,
                                         const Eigen::Matrix<int, Eigen::Dynamic, 2>& segments,
                                         Scalar max_area) const {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Vb0 = CGAL::Delaunay_mesh_vertex_base_2<K>;
    using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K, Vb0>;
    using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
    using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
    using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
    using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
    using Point = typename K::Point_2;

    const Eigen::Index np = points.rows();
    for (Eigen::Index i = 0; i < np; ++i)
      if (!std::isfinite(double(points(i, 0))) || !std::isfinite(double(points(i, 1))))
        throw InvalidInput("loft::CgalTriangulator",
                           "point " + std::to_string(i) + " is not finite");
    CDT cdt;
    std::vector<typename CDT::Vertex_handle> handles(static_cast<std::size_t>(np));
    for (Eigen::Index i = 0; i < np; ++i)
      handles[static_cast<std::size_t>(i)] =
          cdt.insert(Point(double(points(i, 0)), double(points(i, 1))));
    for (Eigen::Index s = 0; s < segments.rows(); ++s) {
      const int a = segments(s, 0), b = segments(s, 1);
      if (a < 0 || b < 0 || a >= np || b >= np)
        throw InvalidInput("loft::CgalTriangulator",
                           "segment " + std::to_string(s) + " has an index out of range");
      if (handles[std::size_t(a)] != handles[std::size_t(b)])
        cdt.insert_constraint(handles[std::size_t(a)], handles[std::size_t(b)]);
    }
    if (max_area > 0 || shape_bound > 0) {
      const double size = max_area > 0 ? std::sqrt(4.0 * double(max_area) / std::sqrt(3.0)) : 0.0;
      CGAL::refine_Delaunay_mesh_2(cdt, Criteria(shape_bound, size));
    }
    PlanarTriangulation<Scalar> out;
    int n = 0;
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = n++;
    out.vertices.resize(n, 2);
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
      out.vertices(v->info(), 0) = Scalar(v->point().x());
      out.vertices(v->info(), 1) = Scalar(v->point().y());
    }
    std::vector<int> tri;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
      for (int k = 0; k < 3; ++k) tri.push_back(f->vertex(k)->info());
    out.triangles.resize(static_cast<Eigen::Index>(tri.size() / 3), 3);
    for (std::size_t t = 0; t < tri.size() / 3; ++t)
      for (int k = 0; k < 3; ++k) out.triangles(Eigen::Index(t), k) = tri[3 * t + std::size_t(k)];
    std::vector<int> ce;
    for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e)
      if (cdt.is_constrained(*e)) {
        ce.push_back(e->first->vertex(CDT::cw(e->second))->info());
        ce.push_back(e->first->vertex(CDT::ccw(e->second))->info());
      }
    out.constrained_edges.resize(static_cast<Eigen::Index>(ce.size() / 2), 2);
    for (std::size_t c = 0; c < ce.size() / 2; ++c) {
      out.constrained_edges(Eigen::Index(c), 0) = ce[2 * c];
      out.constrained_edges(Eigen::Index(c), 1) = ce[2 * c + 1];
    }
    out.input_vertex.resize(static_cast<std::size_t>(np));
    for (Eigen::Index i = 0; i < np; ++i)
      out.input_vertex[std::size_t(i)] = handles[std::size_t(i)]->info();
    return out;
  }
};

}  // namespace loft

#endif  // LOFT_ADAPTERS_CGAL_TRIANGULATION_HPP
