/// \file
/// \brief `loft::synthetic_sphere_network`: curve networks cut by planes through a known
/// multi-label shape made of spheres, each plane perturbed independently (inputs for the repair
/// with a known answer: examples, tool tests, benchmarks).
#ifndef LOFT_GENERATORS_SYNTHETIC_NETWORK_HPP
#define LOFT_GENERATORS_SYNTHETIC_NETWORK_HPP

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/curves/curve_network.hpp"

namespace loft {

/// A ball of the synthetic shape: points within `radius` of `center` carry `label`, the region
/// just outside its sphere carries `outside_label` (e.g. a core nested in a shell).
struct SyntheticSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< centre
  double radius = 1;                                 ///< radius, > 0
  int label = 1;                                     ///< label inside, >= 1
  int outside_label = 0;                             ///< label just outside, != label
};

/// A cutting plane `{x : normal · x = offset}`.
struct SyntheticPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< normal (any length > 0)
  double offset = 0;                                  ///< offset along the unit normal
};

/// Cuts the spheres with the planes: on each plane, every sphere that the plane meets at a
/// distance below `0.9 · radius` from its centre gives one circle (a regular `segments`-gon,
/// counter-clockwise around `label` seen from `+normal`, as `CurvePlane` requires). Each circle
/// is perturbed independently: its radius by the factor `1 + noise · u`, its centre by
/// `noise · (u₁ e₁ + u₂ e₂)` in the plane, with `u, u₁, u₂` uniform in `[−1, 1]` from
/// `std::mt19937(seed)`. With `noise = 0` the planes agree on their intersection lines up to
/// the polygonal approximation. The spheres must be disjoint or nested with margins larger
/// than the noise, so that the circles do not cross.
///
/// \param spheres the shape
/// \param planes the cutting planes (non-parallel or distinct)
/// \param noise perturbation size (relative for radii, absolute for centres), >= 0
/// \param seed random seed
/// \param segments vertices per circle, >= 3
/// \return the network (planes that meet no sphere have no curves)
/// \throws loft::InvalidInput on a non-positive radius, equal inside/outside labels, a zero
///         normal, negative or non-finite noise, or `segments < 3`
inline CurveNetwork<double> synthetic_sphere_network(const std::vector<SyntheticSphere>& spheres,
                                                     const std::vector<SyntheticPlane>& planes,
                                                     double noise, unsigned seed,
                                                     int segments = 32) {
  const std::string w = "loft::synthetic_sphere_network";
  if (!(noise >= 0) || !std::isfinite(noise)) throw InvalidInput(w, "noise must be >= 0");
  if (segments < 3) throw InvalidInput(w, "segments must be >= 3");
  for (std::size_t s = 0; s < spheres.size(); ++s)
    if (!(spheres[s].radius > 0) || spheres[s].label == spheres[s].outside_label ||
        spheres[s].label < 0 || spheres[s].outside_label < 0)
      throw InvalidInput(w, "sphere " + std::to_string(s) +
                                ": radius must be > 0 and the labels distinct and >= 0");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1, 1);
  CurveNetwork<double> net;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (!(planes[k].normal.norm() > 0))
      throw InvalidInput(w, "plane " + std::to_string(k) + " has a zero normal");
    CurvePlane<double> p;
    p.normal = planes[k].normal.normalized();
    p.offset = planes[k].offset;
    const Eigen::Vector3d ax =
        std::abs(p.normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = p.normal.cross(ax).normalized(), e2 = p.normal.cross(e1);
    std::vector<Eigen::Vector3d> verts;
    std::vector<Eigen::Vector4i> edges;
    for (const auto& sp : spheres) {
      const double dist = p.normal.dot(sp.center) - p.offset;
      if (std::abs(dist) >= 0.9 * sp.radius) continue;
      const double r = std::sqrt(sp.radius * sp.radius - dist * dist) * (1 + noise * uni(rng));
      const double du = uni(rng), dv = uni(rng);
      const Eigen::Vector3d c = sp.center - dist * p.normal + noise * (du * e1 + dv * e2);
      const int base = int(verts.size());
      for (int i = 0; i < segments; ++i) {
        const double t = 2 * std::acos(-1.0) * i / segments;
        verts.push_back(c + r * (std::cos(t) * e1 + std::sin(t) * e2));
        edges.push_back(
            Eigen::Vector4i(base + i, base + (i + 1) % segments, sp.label, sp.outside_label));
      }
    }
    p.vertices.resize(Eigen::Index(verts.size()), 3);
    for (std::size_t i = 0; i < verts.size(); ++i)
      p.vertices.row(Eigen::Index(i)) = verts[i].transpose();
    p.edges.resize(Eigen::Index(edges.size()), 2);
    p.labels.resize(Eigen::Index(edges.size()), 2);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      p.edges.row(Eigen::Index(e)) << edges[e](0), edges[e](1);
      p.labels.row(Eigen::Index(e)) << edges[e](2), edges[e](3);
    }
    net.planes.push_back(std::move(p));
  }
  return net;
}

}  // namespace loft

#endif  // LOFT_GENERATORS_SYNTHETIC_NETWORK_HPP
