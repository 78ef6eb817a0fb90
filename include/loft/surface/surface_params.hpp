/// \file
/// \brief `loft::SurfaceParams` and `loft::SurfaceStats`: parameters and counters of marching
/// cubes / squares.
#ifndef LOFT_SURFACE_SURFACE_PARAMS_HPP
#define LOFT_SURFACE_SURFACE_PARAMS_HPP

#include <cmath>
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "loft/core/error.hpp"
#include "loft/core/progress.hpp"

namespace loft {

/// Which cells of the grid are examined.
enum class SurfaceMode {
  /// Start at the cells holding the seed points and walk over the cells the surface crosses
  /// (continuation): cost grows with the surface area, and every component that passes within
  /// `seed_search_radius` cells of a seed is found. The walk may leave the padded box by
  /// `walk_margin` so that surfaces are closed even when they bulge out of it.
  FollowSeeds,
  /// Evaluate every lattice point of the padded box and polygonise every crossed cell: finds
  /// every component inside the box (completeness checks); cost grows with the box volume.
  FullGrid
};

/// Parameters of `loft::marching_cubes` and `loft::marching_squares` (plain struct; `check()`
/// names the offending field).
template <class Scalar = double>
struct SurfaceParams {
  /// Cells along the longest side of the padded bounding box (the published VIPSS program's
  /// `-s`, default 100). The cells are cubes (squares) of side `longest side / resolution`.
  int resolution = 100;
  /// Padding added on each side of the seeds' bounding box, relative to its longest side.
  Scalar padding = Scalar(0.05);
  /// `FollowSeeds` (default) or `FullGrid`.
  SurfaceMode mode = SurfaceMode::FollowSeeds;
  /// Regula-falsi (Illinois) steps that move each vertex along its grid edge towards the zero set
  /// after linear interpolation; each step costs one evaluation per vertex (there are about 1.5
  /// vertices per lattice point the walk evaluates, so one step more than doubles the cost of a
  /// run). 0 = linear only; 1 (default) cuts the mean distance to the zero set about 20-fold.
  int refine_iterations = 1;
  /// `FollowSeeds`: a seed whose cell the surface does not cross looks for crossed cells up to
  /// this many cells away (Chebyshev distance).
  int seed_search_radius = 2;
  /// `FollowSeeds`: how far the walk may leave the padded box, relative to its longest side.
  Scalar walk_margin = Scalar(1);
  /// Explicit box: lower corner (`Dim` entries). When `box_min` and `box_max` are both set, they
  /// replace the padded bounding box of the seeds (no padding is added).
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> box_min;
  /// Explicit box: upper corner (`Dim` entries); see `box_min`.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> box_max;
  /// Threads for the evaluation (0 = all cores).
  int threads = 0;
  /// Progress callback, stages `"surface.walk"`, `"surface.grid"` and `"surface.refine"`.
  ProgressCallback progress;

  /// Throws `loft::InvalidInput` naming the bad field.
  void check() const {
    const std::string w = "loft::SurfaceParams::";
    if (resolution < 1 || resolution > 100000)
      throw InvalidInput(w + "resolution",
                         "must be in [1, 100000], got " + std::to_string(resolution));
    if (!(padding >= 0) || !std::isfinite(static_cast<double>(padding)))
      throw InvalidInput(w + "padding", "must be finite and >= 0");
    if (refine_iterations < 0 || refine_iterations > 50)
      throw InvalidInput(w + "refine_iterations", "must be in [0, 50]");
    if (seed_search_radius < 0 || seed_search_radius > 16)
      throw InvalidInput(w + "seed_search_radius", "must be in [0, 16]");
    if (!(walk_margin >= 0) || !(walk_margin <= 100))
      throw InvalidInput(w + "walk_margin", "must be in [0, 100]");
    if (box_min.size() != box_max.size())
      throw InvalidInput(w + "box_min", "box_min and box_max must both be set or both empty");
    for (Eigen::Index d = 0; d < box_min.size(); ++d)
      if (!std::isfinite(static_cast<double>(box_min(d))) ||
          !std::isfinite(static_cast<double>(box_max(d))) || !(box_min(d) < box_max(d)))
        throw InvalidInput(w + "box_min", "need finite box_min < box_max in every coordinate");
  }
};

/// Counters of one surfacing run.
struct SurfaceStats {
  std::size_t evaluations = 0;       ///< function values computed (grid points + refinement)
  std::size_t grid_evaluations = 0;  ///< of which at lattice points
  std::size_t cells = 0;             ///< cells crossed by the surface (polygonised)
  std::size_t layers = 0;            ///< evaluation batches of the walk (cell layers)
  std::size_t unresolved_seeds = 0;  ///< seeds with no crossed cell within the search radius
  bool hit_limit = false;  ///< the walk reached the edge of the allowed region (mesh may be open)
  double seconds = 0;      ///< wall time
};

}  // namespace loft

#endif  // LOFT_SURFACE_SURFACE_PARAMS_HPP
