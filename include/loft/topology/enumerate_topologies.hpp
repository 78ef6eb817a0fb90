/// \file
/// \brief `loft::enumerate_topologies`: topologically distinct interface sets sampled along rays
/// of the offset space, scored by eq. 2.4 and ranked (dissertation 2.4.1, "Enumeration").
#ifndef LOFT_TOPOLOGY_ENUMERATE_TOPOLOGIES_HPP
#define LOFT_TOPOLOGY_ENUMERATE_TOPOLOGIES_HPP

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "loft/core/error.hpp"
#include "loft/core/mesh_traits.hpp"
#include "loft/core/progress.hpp"
#include "loft/interface/labels.hpp"
#include "loft/topology/label_topology.hpp"
#include "loft/topology/ray_sampling.hpp"
#include "loft/topology/simplicial_complex.hpp"

namespace loft {

/// Per-vertex weights w(v) of eq. 2.4: the total volume (K = 3) or area (K = 2) of the simplices
/// incident on v, \f$|s| = \sqrt{\det(E^T E)}/K!\f$ with E the edge vectors of s.
/// \param interior_only give boundary vertices weight 0 (2.4.1 sums over interior vertices)
/// \return `#V` weights
template <class Mesh>
Eigen::VectorXd vertex_weights(const Mesh& mesh, bool interior_only = true) {
  LOFT_ASSERT_MESH(Mesh);
  using T = mesh_traits<Mesh>;
  constexpr int K = T::simplex_dimension;
  static_assert(K == 2 || K == 3, "loft::vertex_weights: simplex_dimension must be 2 or 3");
  const SimplicialComplex cx(mesh);
  const int dim = T::ambient_dimension(mesh);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(cx.num_vertices());
  for (int s = 0; s < cx.num_simplices(); ++s) {
    Eigen::Matrix<double, K, K> G;
    for (int a = 0; a < K; ++a)
      for (int b = 0; b < K; ++b) {
        double sum = 0;
        for (int d = 0; d < dim; ++d) {
          const double x0 = static_cast<double>(T::coordinate(mesh, cx.vertex(s, 0), d));
          sum += (static_cast<double>(T::coordinate(mesh, cx.vertex(s, a + 1), d)) - x0) *
                 (static_cast<double>(T::coordinate(mesh, cx.vertex(s, b + 1), d)) - x0);
        }
        G(a, b) = sum;
      }
    const double vol = std::sqrt(std::max(0.0, G.determinant())) / (K == 2 ? 2.0 : 6.0);
    for (int k = 0; k <= K; ++k) w(cx.vertex(s, k)) += vol;
  }
  if (interior_only)
    for (int v = 0; v < cx.num_vertices(); ++v)
      if (cx.is_boundary_vertex(v)) w(v) = 0;
  return w;
}

/// The score of a labelling (eq. 2.4): \f$h = \sum_v w(v) \log F(v, L(v))\f$, reading F as
/// per-label probabilities; values below `min_value` are clamped to it.
/// \param F `#V × n`, \param L `#V` labels, \param w `#V` weights
/// \throws loft::InvalidInput on mismatched sizes, labels out of range or `min_value <= 0`
template <class DerivedF>
double labelling_score(const Eigen::MatrixBase<DerivedF>& F, const Eigen::VectorXi& L,
                       const Eigen::VectorXd& w, double min_value = 1e-12) {
  const char* where = "loft::labelling_score";
  if (L.size() != F.rows() || w.size() != F.rows())
    throw InvalidInput(where, "F, labels and weights differ in length");
  if (!(min_value > 0)) throw InvalidInput(where, "min_value must be > 0");
  double h = 0;
  for (Eigen::Index v = 0; v < F.rows(); ++v) {
    if (L(v) < 0 || L(v) >= F.cols())
      throw InvalidInput(where, "label of vertex " + std::to_string(v) + " out of range");
    if (w(v) == 0) continue;
    h += w(v) * std::log(std::max(min_value, static_cast<double>(F(v, L(v)))));
  }
  return h;
}

/// Options of `loft::enumerate_topologies`.
struct EnumerationOptions {
  RaySamplingOptions rays;   ///< rays (b, box, threads, progress)
  double min_value = 1e-12;  ///< clamp of F in the log of eq. 2.4, > 0
  /// Drop the first interval of each ray (the one whose closure holds the zero offset), as
  /// 2.4.1 does; the default keeps it so that the zero-offset topology is a candidate too.
  bool skip_zero_interval = false;
  /// \throws loft::InvalidInput naming the bad field
  void check() const {
    rays.check();
    if (!(min_value > 0)) throw InvalidInput("loft::EnumerationOptions::min_value", "must be > 0");
  }
};

/// One enumerated interface set: the best-scored sample of a distinct per-label topology.
struct TopologyCandidate {
  LabelTopology topology;  ///< per-label components and genus
  Eigen::VectorXd offset;  ///< the offset c (interval midpoint, in the box)
  Eigen::VectorXi labels;  ///< `#V` labels at `offset`
  double score = 0;        ///< h(c), eq. 2.4
  int ray = -1;            ///< index of the ray (in `ray_directions` order) it came from
  int interval = -1;       ///< index of the interval on that ray
  int samples = 0;         ///< how many sampled intervals had this topology
};

/// Enumerates topologically distinct interface sets of `F` (dissertation 2.4.1): samples the
/// rays of `opts.rays`, takes the labelling at the midpoint of every interval, computes its
/// per-label topology (`loft::label_topology`) and its score h (eq. 2.4, weights `w`), and keeps
/// each distinct topology once with its best score. Returned ranked by decreasing score.
///
/// \param cx the complex (K = 2 or 3)
/// \param F `#V × n` vector function, n ≥ 2 (F read as probabilities in the score)
/// \param w `#V` vertex weights (for example `loft::vertex_weights(mesh)`)
/// \throws loft::InvalidInput on bad sizes/options; loft::Cancelled if the callback asks
template <class DerivedF>
std::vector<TopologyCandidate> enumerate_topologies(const SimplicialComplex& cx,
                                                    const Eigen::MatrixBase<DerivedF>& F,
                                                    const Eigen::VectorXd& w,
                                                    const EnumerationOptions& opts = {}) {
  opts.check();
  if (w.size() != cx.num_vertices())
    throw InvalidInput("loft::enumerate_topologies", "weights have " + std::to_string(w.size()) +
                                                         " entries, the complex " +
                                                         std::to_string(cx.num_vertices()));
  const auto rays = sample_rays(cx, F, opts.rays);
  const int n = static_cast<int>(F.cols());
  // Flatten the intervals, then evaluate them in parallel.
  struct Job {
    int ray, interval;
  };
  std::vector<Job> jobs;
  for (std::size_t r = 0; r < rays.size(); ++r)
    for (std::size_t i = (opts.skip_zero_interval ? 1 : 0); i < rays[r].intervals.size(); ++i)
      jobs.push_back({static_cast<int>(r), static_cast<int>(i)});
  std::vector<LabelTopology> topo(jobs.size());
  std::vector<double> score(jobs.size());
  const int threads = opts.rays.threads > 0 ? opts.rays.threads : default_thread_count();
  const std::ptrdiff_t batch = std::max(1, 8 * threads);
  for (std::ptrdiff_t b0 = 0; b0 < static_cast<std::ptrdiff_t>(jobs.size()); b0 += batch) {
    report_progress(opts.rays.progress, "topology.enumerate", double(b0) / double(jobs.size()));
    const std::ptrdiff_t b1 = std::min<std::ptrdiff_t>(b0 + batch, jobs.size());
    parallel_for(
        b0, b1,
        [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {
          for (std::ptrdiff_t j = lo; j < hi; ++j) {
            const auto& iv = rays[static_cast<std::size_t>(jobs[j].ray)]
                                 .intervals[static_cast<std::size_t>(jobs[j].interval)];
            Eigen::VectorXi L(cx.num_vertices());
            for (int v = 0; v < cx.num_vertices(); ++v) L(v) = detail::label_of(F, iv.offset, v);
            topo[static_cast<std::size_t>(j)] = cx.simplex_dimension() == 2
                                                    ? detail::label_topology_2(cx, L.data(), n)
                                                    : detail::label_topology_3(cx, L.data(), n);
            score[static_cast<std::size_t>(j)] = labelling_score(F, L, w, opts.min_value);
          }
        },
        threads, 1);
  }
  report_progress(opts.rays.progress, "topology.enumerate", 1.0);
  std::map<std::vector<std::vector<std::array<int, 3>>>, TopologyCandidate> best;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    auto key = topo[j].signature();
    auto it = best.find(key);
    if (it == best.end()) {
      TopologyCandidate c;
      c.topology = topo[j];
      c.score = score[j];
      c.ray = jobs[j].ray;
      c.interval = jobs[j].interval;
      it = best.emplace(std::move(key), std::move(c)).first;
    } else if (score[j] > it->second.score) {
      it->second.score = score[j];
      it->second.ray = jobs[j].ray;
      it->second.interval = jobs[j].interval;
    }
    ++it->second.samples;
  }
  std::vector<TopologyCandidate> out;
  for (auto& kv : best) {
    auto c = std::move(kv.second);
    c.offset = rays[static_cast<std::size_t>(c.ray)]
                   .intervals[static_cast<std::size_t>(c.interval)]
                   .offset;
    c.labels.resize(cx.num_vertices());
    for (int v = 0; v < cx.num_vertices(); ++v) c.labels(v) = detail::label_of(F, c.offset, v);
    out.push_back(std::move(c));
  }
  std::sort(out.begin(), out.end(), [](const TopologyCandidate& a, const TopologyCandidate& b) {
    return a.score > b.score;
  });
  return out;
}

}  // namespace loft

#endif  // LOFT_TOPOLOGY_ENUMERATE_TOPOLOGIES_HPP
