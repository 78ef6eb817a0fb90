// Part 2 per cell: local labels, the harmonic vector function (bounds, partition of unity,
// one-hot boundary, discrete harmonicity, a slab with a known answer), the loops, and the
// candidates of synthetic cells with known answers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "candidates_fixture.hpp"
#include "loft/io/contour.hpp"
#include "loft/io/topology_protocol.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "sections_fixture.hpp"

namespace {

using candidates_test::cell_case;
using candidates_test::CellCase;

// The field invariants: one-hot fixed rows, 0 < f < 1 at free vertices of multi-label cells,
// rows summing to 1, and the graph Laplacian (recomputed from the tets) zero at free vertices.
void check_field(const loft::CellField& f) {
  const int K = f.num_labels();
  REQUIRE(f.F.rows() == f.V.rows());
  REQUIRE(f.F.cols() == std::max(K, 1));
  std::vector<std::set<int>> nb(std::size_t(f.V.rows()));
  for (Eigen::Index t = 0; t < f.T.rows(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        if (a != b) nb[std::size_t(f.T(t, a))].insert(f.T(t, b));
  double worst_residual = 0, worst_sum = 0;
  int out_of_range = 0, bad_fixed = 0;
  for (Eigen::Index v = 0; v < f.V.rows(); ++v) {
    worst_sum = std::max(worst_sum, std::abs(f.F.row(v).sum() - 1));
    if (f.fixed(v) >= 0) {
      for (int l = 0; l < K; ++l) bad_fixed += f.F(v, l) != (l == f.fixed(v) ? 1.0 : 0.0);
      continue;
    }
    if (K > 1)
      for (int l = 0; l < K; ++l) out_of_range += !(f.F(v, l) > 0 && f.F(v, l) < 1);
    for (int l = 0; l < K; ++l) {
      double r = double(nb[std::size_t(v)].size()) * f.F(v, l);
      for (int u : nb[std::size_t(v)]) r -= f.F(u, l);
      worst_residual = std::max(worst_residual, std::abs(r));
    }
  }
  CHECK(bad_fixed == 0);
  CHECK(out_of_range == 0);
  CHECK(worst_sum < 1e-12);
  CHECK(worst_residual < 1e-9);
  // weights: the volume of the incident tets at free vertices, 0 at fixed ones
  for (Eigen::Index v = 0; v < f.V.rows(); ++v)
    if (f.fixed(v) >= 0)
      CHECK(f.weights(v) == 0);
    else
      CHECK(f.weights(v) > 0);
}

// Loops: per label, each segment of the cell's faces with that label in exactly one loop of
// it; consecutive segments of a loop share a point; every loop label is a cell label.
void check_loops(const CellCase& c, const loft::CellField& f) {
  std::map<std::pair<int, int>, int> count;  // (segment, local label) -> loops
  std::set<int> cell_segments;
  for (int face : c.arr.cells()[std::size_t(f.cell)].faces)
    for (int s : c.net.face_segments[std::size_t(face)]) cell_segments.insert(s);
  for (const auto& loop : f.loops) {
    REQUIRE(loop.label >= 0);
    REQUIRE(loop.label < f.num_labels());
    REQUIRE(!loop.segments.empty());
    const int g = f.labels[std::size_t(loop.label)];
    for (std::size_t k = 0; k < loop.segments.size(); ++k) {
      const auto& s = c.net.segments[std::size_t(loop.segments[k])];
      CHECK(cell_segments.count(loop.segments[k]) == 1);
      CHECK((s.labels[0] == g || s.labels[1] == g));
      ++count[{loop.segments[k], loop.label}];
      if (s.closed) {
        CHECK(loop.segments.size() == 1);
        continue;
      }
      const auto& t = c.net.segments[std::size_t(loop.segments[(k + 1) % loop.segments.size()])];
      const std::set<int> a{s.start, s.end}, b{t.start, t.end};
      std::vector<int> common;
      std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
      CHECK(!common.empty());
    }
  }
  for (int s : cell_segments) {
    const auto& seg = c.net.segments[std::size_t(s)];
    for (int g : seg.labels) {
      const int l = f.local_label(g);
      REQUIRE(l >= 0);
      CHECK(count[{s, l}] == 1);
    }
  }
}

int loops_of(const loft::CellField& f, int local_label) {
  int n = 0;
  for (const auto& l : f.loops) n += l.label == local_label;
  return n;
}

}  // namespace

TEST_CASE("cell fields: invariants and loops on synthetic inputs", "[sections][fields]") {
  for (const auto& net :
       {candidates_test::two_disks(), candidates_test::two_and_one(),
        candidates_test::nested_disks(), candidates_test::torus_sections({0.44, 0.56})}) {
    const auto c = cell_case(net, 12);
    REQUIRE(c.fields.size() == c.arr.cells().size());
    for (const auto& f : c.fields) {
      INFO("cell " << f.cell);
      CHECK(f.cell >= 0);
      // the labels are those of the boundary vertices
      std::set<int> boundary_labels;
      for (Eigen::Index v = 0; v < f.fixed.size(); ++v)
        if (f.fixed(v) >= 0) boundary_labels.insert(f.labels[std::size_t(f.fixed(v))]);
      CHECK(std::vector<int>(boundary_labels.begin(), boundary_labels.end()) == f.labels);
      check_field(f);
      check_loops(c, f);
    }
  }
}

TEST_CASE("cell fields: the loops of known cells", "[sections][fields]") {
  SECTION("two disks: the middle cell has two loops of each label") {
    const auto c = cell_case(candidates_test::two_disks(), 12);
    REQUIRE(c.fields.size() == 3);
    CHECK(c.fields[1].labels == std::vector<int>{0, 1});
    CHECK(loops_of(c.fields[1], 0) == 2);
    CHECK(loops_of(c.fields[1], 1) == 2);
    CHECK(loops_of(c.fields[0], 1) == 1);
    CHECK(loops_of(c.fields[2], 1) == 1);
  }
  SECTION("nested disks: label 2 (blue annulus) has two loops per side") {
    const auto c = cell_case(candidates_test::nested_disks(), 16);
    const auto& mid = c.fields[1];
    CHECK(mid.labels == std::vector<int>{0, 1, 2});
    CHECK(loops_of(mid, 0) == 2);
    CHECK(loops_of(mid, 1) == 2);
    CHECK(loops_of(mid, 2) == 4);
  }
}

TEST_CASE("cell fields: a thin slab is linear in the height", "[sections][fields]") {
  // In the unit box, plane 0: z = 0.3 all label 1 (a square beyond the box); plane 1: z = 0.6
  // without curves. The cell between them is 1 at the bottom, 0 at the top and on its sides:
  // near its centre f_1 is (0.6 - z) / 0.3 up to the sides' influence (about e^(-pi 0.5 / 0.3)
  // = 0.5 %) and the discrete walk.
  loft::CurveNetwork<double> net;
  net.planes.push_back(sections_test::square_z(-1, 2, -1, 2, 0.3));
  net.planes.push_back(sections_test::bare_plane(Eigen::Vector3d::UnitZ(), 0.6));
  const auto c = cell_case(net, 24, 0, true);
  const int mid = c.arr.cell_of(Eigen::Vector3d(0.5, 0.5, 0.45));
  REQUIRE(mid >= 0);
  const auto& f = c.fields[std::size_t(mid)];
  REQUIRE(f.labels == std::vector<int>{0, 1});
  check_field(f);
  int tested = 0;
  double worst = 0;
  for (Eigen::Index v = 0; v < f.V.rows(); ++v) {
    if (f.fixed(v) >= 0 || std::abs(f.V(v, 0) - 0.5) > 0.1 || std::abs(f.V(v, 1) - 0.5) > 0.1)
      continue;
    ++tested;
    worst = std::max(worst, std::abs(f.F(v, 1) - (0.6 - f.V(v, 2)) / 0.3));
  }
  CHECK(tested > 10);
  CHECK(worst < 0.05);
}

// ---------------------------------------------------------------------------------------------
// Candidates

#include "loft/sections/candidates.hpp"

namespace {

std::vector<loft::CellCandidates> all_candidates(const CellCase& c,
                                                 const loft::CandidateParams& p = {}) {
  return loft::enumerate_cells(c.fields, c.net, p);
}

// The invariants of a cell's candidates: ranked, distinct identities, each loop in exactly
// one patch of its label, patches of genus 0 (unless fallback), boundary labels kept.
void check_candidates(const loft::CellField& f, const loft::CellCandidates& cc) {
  CHECK(cc.cell == f.cell);
  CHECK(cc.labels == f.labels);
  CHECK(cc.loops.size() == f.loops.size());
  if (f.num_labels() < 2) {
    CHECK(cc.candidates.empty());
    return;
  }
  REQUIRE(!cc.candidates.empty());
  std::set<std::vector<std::vector<std::pair<std::vector<int>, int>>>> seen;
  for (std::size_t r = 0; r < cc.candidates.size(); ++r) {
    const auto& c = cc.candidates[r];
    CHECK(c.rank == int(r));
    if (r > 0) CHECK(cc.candidates[r - 1].score >= c.score);
    CHECK(c.offset.size() == f.num_labels());
    REQUIRE(c.patches.size() == std::size_t(f.num_labels()));
    std::vector<std::vector<std::pair<std::vector<int>, int>>> id(c.patches.size());
    for (int i = 0; i < f.num_labels(); ++i) {
      std::vector<int> count(f.loops.size(), 0);
      int prev_first = -1;
      for (const auto& p : c.patches[std::size_t(i)]) {
        REQUIRE(!p.loops.empty());
        CHECK(std::is_sorted(p.loops.begin(), p.loops.end()));
        CHECK(p.loops.front() > prev_first);
        prev_first = p.loops.front();
        if (!c.fallback) CHECK(p.euler == 2 - int(p.loops.size()));
        for (int l : p.loops) {
          REQUIRE(l >= 0);
          REQUIRE(l < int(f.loops.size()));
          CHECK(f.loops[std::size_t(l)].label == i);
          ++count[std::size_t(l)];
        }
        id[std::size_t(i)].push_back({p.loops, p.euler});
      }
      for (std::size_t l = 0; l < f.loops.size(); ++l)
        CHECK(count[l] == (f.loops[l].label == i ? 1 : 0));
    }
    CHECK(seen.insert(id).second);
    // the labelling keeps every boundary vertex's label
    const Eigen::VectorXi L = loft::candidate_labels(f, c);
    int changed = 0;
    for (Eigen::Index v = 0; v < L.size(); ++v)
      if (f.fixed(v) >= 0) changed += L(v) != f.labels[std::size_t(f.fixed(v))];
    CHECK(changed == 0);
  }
}

// The patches of one label of a candidate as loop sets.
std::set<std::vector<int>> grouping(const loft::CellCandidate& c, int label) {
  std::set<std::vector<int>> g;
  for (const auto& p : c.patches[std::size_t(label)]) g.insert(p.loops);
  return g;
}

// The loops of a local label, in order.
std::vector<int> loop_ids(const loft::CellField& f, int label) {
  std::vector<int> out;
  for (std::size_t l = 0; l < f.loops.size(); ++l)
    if (f.loops[l].label == label) out.push_back(int(l));
  return out;
}

// Glues one candidate per cell along the shared frontier segments and returns, for global label
// g, the genus of each closed component (-1 for a component that stays open). Euler
// characteristic of the union: the patches' sum, minus one per shared open segment, plus
// (multiplicity - 1) per point (a point lies on one loop per cell around it).
std::vector<int> glued_genera(const CellCase& cs, const std::vector<loft::CellCandidates>& cc,
                              const std::vector<int>& pick, int g) {
  // nodes: (cell, patch) of label g
  std::vector<int> parent;
  std::vector<int> euler;
  std::map<int, std::vector<int>> seg_nodes;  // segment -> nodes containing it
  std::map<int, std::set<int>> point_nodes;   // point -> nodes (count with multiplicity)
  std::map<int, int> point_mult;
  auto find = [&](int x) {
    while (parent[std::size_t(x)] != x)
      x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
    return x;
  };
  for (std::size_t c = 0; c < cc.size(); ++c) {
    const int l = cc[c].local_label(g);
    if (l < 0) continue;
    const auto& cand = cc[c].candidates[std::size_t(pick[c])];
    for (const auto& p : cand.patches[std::size_t(l)]) {
      const int node = int(parent.size());
      parent.push_back(node);
      euler.push_back(p.euler);
      for (int loop : p.loops)
        for (int s : cc[c].loops[std::size_t(loop)].segments) {
          seg_nodes[s].push_back(node);
          const auto& seg = cs.net.segments[std::size_t(s)];
          if (!seg.closed)
            for (int q : {seg.start, seg.end}) point_nodes[q].insert(node);
        }
    }
    // each loop passes each of its points once: multiplicity = loops through the point
    for (const auto& loop : cc[c].loops) {
      if (loop.label != l) continue;
      std::set<int> pts;
      for (int s : loop.segments) {
        const auto& seg = cs.net.segments[std::size_t(s)];
        if (!seg.closed) pts.insert({seg.start, seg.end});
      }
      for (int q : pts) ++point_mult[q];
    }
  }
  for (const auto& kv : seg_nodes)
    for (std::size_t k = 1; k < kv.second.size(); ++k) {
      const int a = find(kv.second[0]), b = find(kv.second[k]);
      if (a != b) parent[std::size_t(a)] = b;
    }
  std::map<int, int> chi;
  std::map<int, bool> open;
  for (std::size_t x = 0; x < parent.size(); ++x) chi[find(int(x))] += euler[x];
  for (const auto& kv : seg_nodes) {
    const int root = find(kv.second[0]);
    if (kv.second.size() != 2) open[root] = true;
    if (!cs.net.segments[std::size_t(kv.first)].closed) chi[root] -= 1;
  }
  for (const auto& kv : point_mult) chi[find(*point_nodes[kv.first].begin())] += kv.second - 1;
  std::vector<int> out;
  for (const auto& kv : chi) out.push_back(open[kv.first] ? -1 : (2 - kv.second) / 2);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("ray lattices: counts, symmetry, deduplication", "[sections][candidates]") {
  CHECK(loft::symmetric_ray_directions(2).size() == 2);
  CHECK(loft::symmetric_ray_directions(3).size() == 6);
  CHECK(loft::symmetric_ray_directions(4).size() == 18);
  CHECK(loft::symmetric_ray_directions(6).size() == 140);
  // (1,-1,0) x 6, (2,-1,-1) x 3, (-2,1,1) x 3; (2,-2,0) is not primitive
  CHECK(loft::symmetric_ray_directions(3, 2).size() == 12);
  CHECK(loft::orthant_ray_directions(3, 2).size() == 12);
  CHECK(loft::orthant_ray_directions(6, 2).size() == 602);
  CHECK(loft::orthant_ray_directions(3, 1).size() == 6);
  for (const auto& dirs :
       {loft::symmetric_ray_directions(4, 2), loft::orthant_ray_directions(4, 3)}) {
    // a permutation of the labels maps the set onto itself; no two are parallel
    std::set<std::vector<double>> set;
    for (const auto& d : loft::unique_directions(dirs, 4)) {
      const Eigen::VectorXd u = d.normalized();
      set.insert({u(0), u(1), u(2), u(3)});
    }
    CHECK(set.size() == dirs.size());
    for (const auto& d : loft::unique_directions(dirs, 4)) {
      const Eigen::VectorXd u = d.normalized();
      bool found = false;
      for (const auto& s : set)
        found = found || (std::abs(s[0] - u(2)) + std::abs(s[1] - u(0)) + std::abs(s[2] - u(3)) +
                          std::abs(s[3] - u(1))) < 1e-12;
      CHECK(found);
    }
  }
  Eigen::VectorXd d(3);
  d << 1, -1, 0;
  CHECK(loft::unique_directions({d, 2 * d, -d, d + Eigen::VectorXd::Ones(3)}, 3).size() == 2);
  CHECK_THROWS_AS(loft::unique_directions({Eigen::VectorXd::Ones(3)}, 3), loft::InvalidInput);
}

TEST_CASE("candidates: two disks give a tube and two caps", "[sections][candidates]") {
  const auto c = cell_case(candidates_test::two_disks(), 12);
  const auto cc = all_candidates(c);
  for (std::size_t k = 0; k < cc.size(); ++k) check_candidates(c.fields[k], cc[k]);
  const auto& f = c.fields[1];
  const auto& mid = cc[1];
  const auto a = loop_ids(f, 1);
  REQUIRE(a.size() == 2);
  REQUIRE(mid.candidates.size() == 2);
  std::set<std::set<std::vector<int>>> groupings;
  for (const auto& cand : mid.candidates) {
    CHECK(!cand.fallback);
    groupings.insert(grouping(cand, 1));
    CHECK(grouping(cand, 0).size() == grouping(cand, 1).size());
  }
  CHECK(groupings.count({{a[0], a[1]}}) == 1);    // the tube
  CHECK(groupings.count({{a[0]}, {a[1]}}) == 1);  // two caps
  // the outer cells: one disk (cap) each
  for (int k : {0, 2}) {
    REQUIRE(cc[std::size_t(k)].candidates.size() == 1);
    CHECK(cc[std::size_t(k)].candidates[0].patches[1].size() == 1);
    CHECK(cc[std::size_t(k)].candidates[0].patches[1][0].euler == 1);
  }
}

TEST_CASE("candidates: two disks below one join both or one", "[sections][candidates]") {
  const auto c = cell_case(candidates_test::two_and_one(), 16);
  const auto cc = all_candidates(c);
  for (std::size_t k = 0; k < cc.size(); ++k) check_candidates(c.fields[k], cc[k]);
  const auto& f = c.fields[1];
  const auto a = loop_ids(f, 1);
  REQUIRE(a.size() == 3);
  // which loop is the upper disk: the one on plane 1's face
  int top = -1;
  for (int l : a)
    if (c.arr
            .faces()[std::size_t(
                c.net.segments[std::size_t(f.loops[std::size_t(l)].segments[0])].face)]
            .wall == 1)
      top = l;
  REQUIRE(top >= 0);
  std::vector<int> low;
  for (int l : a)
    if (l != top) low.push_back(l);
  std::set<std::set<std::vector<int>>> groupings;
  for (const auto& cand : cc[1].candidates) groupings.insert(grouping(cand, 1));
  CHECK(groupings.count({{a[0], a[1], a[2]}}) == 1);  // pants: both lower disks join the upper
  const bool one = groupings.count({{std::min(low[0], top), std::max(low[0], top)}, {low[1]}}) ||
                   groupings.count({{std::min(low[1], top), std::max(low[1], top)}, {low[0]}});
  CHECK(one);  // only one of them joins
}

TEST_CASE("candidates: three labels as in figure 2.2", "[sections][candidates]") {
  const auto c = cell_case(candidates_test::nested_disks(), 16);
  const auto cc = all_candidates(c);
  for (std::size_t k = 0; k < cc.size(); ++k) check_candidates(c.fields[k], cc[k]);
  const auto& mid = cc[1];
  REQUIRE(mid.labels == std::vector<int>{0, 1, 2});
  // red (1) a tube, blue (2) two annuli (inner and outer wall), outside (0) a tube
  bool tunnel = false, caps = false;
  for (const auto& cand : mid.candidates) {
    const auto red = grouping(cand, 1), blue = grouping(cand, 2), out = grouping(cand, 0);
    if (red.size() == 1 && blue.size() == 2 && out.size() == 1) tunnel = true;
    if (red.size() == 2) caps = true;
  }
  CHECK(tunnel);
  CHECK(caps);
}

TEST_CASE("candidates: gluing the cells of a cut torus reaches genus 1", "[sections][candidates]") {
  const auto c = cell_case(candidates_test::torus_sections({0.42, 0.5, 0.58}), 20);
  const auto cc = all_candidates(c);
  REQUIRE(cc.size() == 4);
  for (std::size_t k = 0; k < cc.size(); ++k) {
    check_candidates(c.fields[k], cc[k]);
    for (const auto& cand : cc[k].candidates)  // genus never appears inside one cell
      for (const auto& P : cand.patches)
        for (const auto& p : P) CHECK(p.euler == 2 - int(p.loops.size()));
  }
  // exhaustive gluing
  std::vector<int> pick(cc.size(), 0);
  std::set<std::vector<int>> reached;
  for (;;) {
    reached.insert(glued_genera(c, cc, pick, 1));
    std::size_t k = 0;
    while (k < cc.size() && ++pick[k] == int(cc[k].candidates.size())) pick[k++] = 0;
    if (k == cc.size()) break;
  }
  CHECK(reached.count({1}) == 1);  // one closed component of genus 1: the torus
  for (const auto& r : reached)
    for (int g : r) CHECK(g >= 0);  // every gluing closes up
}

TEST_CASE("candidates: relabelling a cell and the thread count do not change them",
          "[sections][candidates]") {
  const auto c = cell_case(candidates_test::nested_disks(), 12);
  const auto& f = c.fields[1];
  REQUIRE(f.num_labels() == 3);
  loft::CandidateParams p;
  const auto base = loft::enumerate_cell(f, c.net, p);
  // permute the local labels: 0 -> 2, 1 -> 0, 2 -> 1
  const int perm[3] = {2, 0, 1};
  loft::CellField g = f;
  for (Eigen::Index v = 0; v < g.F.rows(); ++v)
    for (int l = 0; l < 3; ++l) g.F(v, perm[l]) = f.F(v, l);
  for (Eigen::Index v = 0; v < g.fixed.size(); ++v)
    if (f.fixed(v) >= 0) g.fixed(v) = perm[f.fixed(v)];
  for (auto& loop : g.loops) loop.label = perm[loop.label];
  for (int l = 0; l < 3; ++l) g.labels[std::size_t(perm[l])] = f.labels[std::size_t(l)];
  for (const auto lattice : {loft::RayLattice::dissertation, loft::RayLattice::published}) {
    p.rays = lattice;
    const auto x = loft::enumerate_cell(f, c.net, p);
    const auto y = loft::enumerate_cell(g, c.net, p);
    REQUIRE(x.candidates.size() == y.candidates.size());
    for (std::size_t r = 0; r < x.candidates.size(); ++r) {
      CHECK(x.candidates[r].score == Approx(y.candidates[r].score).epsilon(1e-9));
      for (int l = 0; l < 3; ++l) {
        const auto& px = x.candidates[r].patches[std::size_t(l)];
        const auto& py = y.candidates[r].patches[std::size_t(perm[l])];
        REQUIRE(px.size() == py.size());
        for (std::size_t k = 0; k < px.size(); ++k) {
          CHECK(px[k].loops == py[k].loops);
          CHECK(px[k].euler == py[k].euler);
        }
      }
    }
  }
  // threads
  loft::CandidateParams p1, p2;
  p1.threads = 1;
  p2.threads = 3;
  const auto a = loft::enumerate_cells(c.fields, c.net, p1);
  const auto b = loft::enumerate_cells(c.fields, c.net, p2);
  for (std::size_t k = 0; k < a.size(); ++k) {
    REQUIRE(a[k].candidates.size() == b[k].candidates.size());
    for (std::size_t r = 0; r < a[k].candidates.size(); ++r) {
      CHECK(a[k].candidates[r].score == b[k].candidates[r].score);
      CHECK(a[k].candidates[r].offset == b[k].candidates[r].offset);
      for (std::size_t l = 0; l < a[k].candidates[r].patches.size(); ++l)
        CHECK(grouping(a[k].candidates[r], int(l)) == grouping(b[k].candidates[r], int(l)));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Scribbles and the candidate file

#include <sstream>

#include "loft/sections/candidates_io.hpp"
#include "loft/sections/selection.hpp"

TEST_CASE("scribbles: only their cell changes, loops stay, the constraint holds",
          "[sections][candidates][scribbles]") {
  auto c = cell_case(candidates_test::two_disks(), 12);
  const loft::CandidateParams p;
  auto cells = all_candidates(c, p);
  const auto before_fields = c.fields;
  const auto before = cells;
  REQUIRE(before[1].candidates.size() == 2);
  // a label-1 point at the centre of the middle cell: the two caps would leave it an island
  const std::vector<loft::Scribble> s{{Eigen::Vector3d(0.5, 0.5, 0.5), 1}};
  const auto touched = loft::apply_scribbles(c.arr, c.meshing.mesh, c.net, s, p, c.fields, cells);
  CHECK(touched == std::vector<int>{1});
  const auto& f = c.fields[1];
  REQUIRE(f.scribble_vertices.size() == 1);
  const int v = f.scribble_vertices[0];
  CHECK(f.fixed(v) == 1);
  CHECK((f.V.row(v).transpose() - s[0].point).norm() < 0.1);
  check_field(f);
  check_candidates(f, cells[1]);
  // the loops do not change, the other cells are untouched
  REQUIRE(cells[1].loops.size() == before[1].loops.size());
  for (std::size_t l = 0; l < cells[1].loops.size(); ++l) {
    CHECK(cells[1].loops[l].label == before[1].loops[l].label);
    CHECK(cells[1].loops[l].segments == before[1].loops[l].segments);
  }
  for (int k : {0, 2}) {
    CHECK(cells[std::size_t(k)].candidates.size() == before[std::size_t(k)].candidates.size());
    CHECK(c.fields[std::size_t(k)].F == before_fields[std::size_t(k)].F);
  }
  // every candidate has label 1 at the scribble (a cap may bulge up to it, an island is not
  // admissible); the tube is still there
  const auto a = loop_ids(f, 1);
  REQUIRE(!cells[1].candidates.empty());
  bool tube = false;
  for (const auto& cand : cells[1].candidates) {
    CHECK(!cand.fallback);
    CHECK(loft::candidate_labels(f, cand)(v) == 1);
    tube = tube || grouping(cand, 1) == std::set<std::vector<int>>{{a[0], a[1]}};
  }
  CHECK(tube);
  CHECK(f.F != before_fields[1].F);
  // a label that is not on the cell's boundary adds a column; it can only be an island there
  const std::vector<loft::Scribble> s2{{Eigen::Vector3d(0.5, 0.5, 0.5), 2}};
  loft::apply_scribbles(c.arr, c.meshing.mesh, c.net, s2, p, c.fields, cells);
  CHECK(c.fields[1].labels == std::vector<int>{0, 1, 2});
  CHECK(c.fields[1].num_labels() == 3);
  check_field(c.fields[1]);
  REQUIRE(cells[1].candidates.size() == 1);
  CHECK(cells[1].candidates[0].fallback);
  // the island is a closed component of label 2 (local 2), a sphere around one vertex; the
  // selection counts it: label 2 is one sphere, whatever the other cells pick
  REQUIRE(cells[1].candidates[0].closed_genera.size() == 3);
  CHECK(cells[1].candidates[0].closed_genera[2] == std::vector<int>{0});
  CHECK(cells[1].candidates[0].patches[2].empty());
  {
    loft::CandidateSelection sel(c.net, cells);
    REQUIRE(sel.num_labels() == 3);
    const auto r = sel.solve({});
    CHECK(r.labels[2].genera == std::vector<int>{0});
    CHECK(r.fallback_cells == std::vector<int>{1});
  }
  // on the boundary (plane z = 0.3) or outside the box: rejected
  const std::vector<loft::Scribble> bad{{Eigen::Vector3d(0.5, 0.5, 0.3), 1}};
  CHECK_THROWS_AS(loft::apply_scribbles(c.arr, c.meshing.mesh, c.net, bad, p, c.fields, cells),
                  loft::InvalidInput);
  const std::vector<loft::Scribble> out{{Eigen::Vector3d(5, 5, 5), 1}};
  CHECK_THROWS_AS(loft::apply_scribbles(c.arr, c.meshing.mesh, c.net, out, p, c.fields, cells),
                  loft::InvalidInput);
}

TEST_CASE("candidate file: round trip and malformed input", "[sections][candidates][io]") {
  const auto c = cell_case(candidates_test::nested_disks(), 12);
  const auto cells = all_candidates(c);
  std::stringstream ss;
  loft::write_cell_candidates(ss, cells);
  const std::string text = ss.str();
  std::istringstream in(text);
  const auto back = loft::read_cell_candidates(in, "x.cand");
  REQUIRE(back.size() == cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    CHECK(back[k].cell == cells[k].cell);
    CHECK(back[k].labels == cells[k].labels);
    REQUIRE(back[k].loops.size() == cells[k].loops.size());
    for (std::size_t l = 0; l < cells[k].loops.size(); ++l) {
      CHECK(back[k].loops[l].label == cells[k].loops[l].label);
      CHECK(back[k].loops[l].segments == cells[k].loops[l].segments);
    }
    REQUIRE(back[k].candidates.size() == cells[k].candidates.size());
    for (std::size_t r = 0; r < cells[k].candidates.size(); ++r) {
      const auto& x = cells[k].candidates[r];
      const auto& y = back[k].candidates[r];
      CHECK(x.score == y.score);  // 17 digits: exact
      CHECK(x.offset == y.offset);
      CHECK(x.rank == y.rank);
      CHECK(x.fallback == y.fallback);
      REQUIRE(x.patches.size() == y.patches.size());
      for (std::size_t i = 0; i < x.patches.size(); ++i) {
        REQUIRE(x.patches[i].size() == y.patches[i].size());
        for (std::size_t q = 0; q < x.patches[i].size(); ++q) {
          CHECK(x.patches[i][q].loops == y.patches[i][q].loops);
          CHECK(x.patches[i][q].euler == y.patches[i][q].euler);
        }
      }
    }
  }
  // malformed: each error names the file and the line
  auto line_of = [&](const std::string& needle) {
    const auto pos = text.find(needle);
    REQUIRE(pos != std::string::npos);
    return 1 + std::count(text.begin(), text.begin() + long(pos), '\n');
  };
  auto expect = [&](const std::string& bad, long line) {
    std::istringstream b(bad);
    try {
      loft::read_cell_candidates(b, "x.cand");
      FAIL("no error for line " << line);
    } catch (const loft::IoError& e) {
      CHECK(e.where() == "x.cand:" + std::to_string(line));
    }
  };
  {
    std::string bad = text;
    bad.replace(0, std::string("loft-cell-candidates 1").size(), "loft-cell-candidates 2");
    expect(bad, 1);
  }
  {
    std::string bad = text;
    const auto pos = bad.find("patch ");
    bad.replace(pos, 5, "ptach");
    expect(bad, line_of("patch "));
  }
  {
    std::string bad = text;
    const auto pos = bad.find("candidate 0 ");
    const auto eol = bad.find('\n', pos);
    bad.replace(pos, eol - pos, "candidate 0 nan 0 offset 0 0 0");
    expect(bad, line_of("candidate 0 "));
  }
  {  // truncated: the end of the file is the line after the last
    const std::string bad = text.substr(0, text.size() - 4);
    expect(bad, std::count(bad.begin(), bad.end(), '\n') + 1);
  }
  {  // a patch loop of another label
    std::string bad = text;
    const auto pos = bad.find("label 1 ");
    const auto p2 = bad.find("patch ", pos);
    const auto eol = bad.find('\n', p2);
    bad.replace(p2, eol - p2, "patch 1 1 0");  // loop 0 is a loop of label 0
    expect(bad, 1 + std::count(bad.begin(), bad.begin() + long(p2), '\n'));
  }
  CHECK_THROWS_AS(loft::read_cell_candidates(std::string("/nonexistent/x.cand")), loft::IoError);
}

// docs/formats.md, "What each reader accepts and rejects": one check per row of the candidate
// file table, on a hand-written one-cell file.
TEST_CASE("candidate file: the docs/formats.md table, row by row", "[sections][candidates][io]") {
  const std::string good =
      "loft-cell-candidates 1\ncells 1\ncell 4 labels 2 0 3 loops 2 candidates 1\n"
      "loop 0 3 0 1 2\nloop 1 3 5 6 7\ncandidate 0 0.5 0 offset 0.25 -1e-3\nlabel 0 1\n"
      "patch 1 1 0\nlabel 1 1 closed 2 0 1\npatch 1 1 1\nend\n";
  const auto read = [](const std::string& text) {
    std::istringstream in(text);
    return loft::read_cell_candidates(in, "c.cand");
  };
  // reading `text` throws a loft::IoError whose message contains `message`
  const auto expect_read_error = [&](const std::string& text, const std::string& message) {
    INFO(text);
    std::string what;
    try {
      read(text);
    } catch (const loft::IoError& e) {
      what = e.what();
    }
    CHECK_THAT(what, Catch::Matchers::Contains(message));
  };
  const auto check_good = [](const std::vector<loft::CellCandidates>& cells) {
    REQUIRE(cells.size() == 1);
    CHECK(cells[0].cell == 4);
    CHECK(cells[0].labels == std::vector<int>{0, 3});
    REQUIRE(cells[0].loops.size() == 2);
    CHECK(cells[0].loops[1].segments == std::vector<int>{5, 6, 7});
    REQUIRE(cells[0].candidates.size() == 1);
    const auto& k = cells[0].candidates[0];
    CHECK(k.score == 0.5);
    CHECK(k.offset(1) == -1e-3);
    CHECK(k.closed_of(1) == std::vector<int>{0, 1});
    REQUIRE(k.patches.size() == 2);
    CHECK(k.patches[1][0].loops == std::vector<int>{1});
  };
  check_good(read(good));
  {  // blank lines, blanks and tabs, CRLF
    std::string t = "\n";
    for (char c : good)
      t += c == '\n' ? std::string("\r\n\r\n") : c == ' ' ? std::string(" \t ") : std::string(1, c);
    check_good(read(t));
  }
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto pos = t.find(from);
    REQUIRE(pos != std::string::npos);
    return t.replace(pos, from.size(), to);
  };
  expect_read_error(with("patch 1 1 0", "ptach 1 1 0"),
                    "c.cand:8: expected 'patch', found 'ptach'");
  expect_read_error(good.substr(0, good.size() - 4),
                    "c.cand:11: unexpected end of file, expected 'end'");
  expect_read_error(with("cells 1", "cells 1 x"),
                    "c.cand:2: unexpected 'x' at the end of the line");
  expect_read_error(with("loft-cell-candidates 1", "loft-cell-candidates 2"),
                    "c.cand:1: unsupported version (1 expected)");
  expect_read_error(with("0.5 0 offset", "nan 0 offset"), "c.cand:6: bad number 'nan' (score)");
  expect_read_error(with("0.25 -1e-3", "0.25 1e999"), "bad number '1e999' (offset)");
  expect_read_error(with("cells 1", "cells -1"),
                    "c.cand:2: cell count -1 out of range [0, 1073741824]");
  expect_read_error(with("labels 2 0 3", "labels 0"), "label count 0 out of range [1, 65536]");
  expect_read_error(with("loop 1 3 5", "loop 2 3 5"), "c.cand:5: loop label 2 out of range [0, 1]");
  expect_read_error(with("candidate 0 ", "candidate 1 "), "rank 1 out of range [0, 0]");
  expect_read_error(with("labels 2 0 3", "labels 2 3 0"), "c.cand:3: labels are not ascending");
  expect_read_error(with("patch 1 1 1", "patch 1 1 0"),
                    "c.cand:10: loop 0 is not a loop of label 1");
  expect_read_error(with("closed 2 0 1", "closed 2 1 0"),
                    "c.cand:9: closed genera are not ascending");
  expect_read_error(with("closed 2 0 1", "open 2 0 1"),
                    "expected 'closed' or the end of the line, found 'open'");
  {  // patch loops ascending: a second loop of label 0 listed before the first
    std::string t = with("loop 1 3 5 6 7", "loop 0 3 5 6 7\nloop 1 1 8");
    t.replace(t.find("loops 2"), 7, "loops 3");
    t.replace(t.find("patch 1 1 0"), 11, "patch 1 2 1 0");
    t.replace(t.find("patch 1 1 1"), 11, "patch 1 1 2");
    expect_read_error(t, "patch loops are not ascending");
  }
  // hostile counts allocate nothing: every announced item needs its own line
  expect_read_error("loft-cell-candidates 1\ncells 1073741824\nend\n",
                    "c.cand:3: expected 'cell', found 'end'");
  expect_read_error("loft-cell-candidates 1\ncells 1073741824\n",
                    "unexpected end of file, expected 'cell'");
  expect_read_error(with("loops 2 candidates 1", "loops 2 candidates 1073741824"),
                    "c.cand:11: expected 'candidate', found 'end'");
  expect_read_error(with("loop 0 3 0 1 2", "loop 0 1073741824 0 1 2"),
                    "c.cand:4: expected an integer (segment)");
}

// ---------------------------------------------------------------------------------------------
// The shipped inputs

// The whole mesh labelled by one candidate per cell (`picks` per cell, -1 for single-label
// cells): every cell's labelling written into the SectionMesh's vertices (boundary vertices are
// fixed, so cells agree on them), then per label the closed surfaces of the assembled labelling
// counted by label_topology_3 on the whole box — independent of the selection's gluing model
// (frontier segments, loops, patches).
// `whole`: the SimplicialComplex of the whole mesh (built once per test).
std::vector<std::vector<int>> assembled_genera(const CellCase& c,
                                               const std::vector<loft::CellCandidates>& cc,
                                               const std::vector<int>& picks, int num_labels,
                                               const loft::SimplicialComplex& whole) {
  const auto& m = c.meshing.mesh;
  Eigen::VectorXi L = Eigen::VectorXi::Constant(m.num_vertices(), -1);
  for (int v = 0; v < m.num_vertices(); ++v) L(v) = m.vertex_label(v);
  for (std::size_t k = 0; k < cc.size(); ++k) {
    const auto& f = c.fields[k];
    Eigen::VectorXi lk;
    if (picks[k] < 0)
      lk = loft::candidate_labels(f, loft::CellCandidate{});
    else
      lk = loft::candidate_labels(f, cc[k].candidates[std::size_t(picks[k])]);
    for (std::size_t v = 0; v < f.vertices.size(); ++v) {
      int& g = L(f.vertices[v]);
      if (g < 0) g = lk(Eigen::Index(v));
      REQUIRE(g == lk(Eigen::Index(v)));  // fixed vertices keep their label
    }
  }
  REQUIRE(L.minCoeff() >= 0);
  const auto t = loft::label_topology(whole, L, num_labels);
  std::vector<std::vector<int>> out(static_cast<std::size_t>(num_labels));
  for (int l = 0; l < num_labels; ++l) {
    for (const auto& comp : t.labels[std::size_t(l)]) {
      CHECK(comp.boundary_loops == 0);  // the box is label 0: every surface is closed
      out[std::size_t(l)].push_back(comp.genus);
    }
    std::sort(out[std::size_t(l)].begin(), out[std::size_t(l)].end());
  }
  return out;
}

// The selection's achieved genera of every label.
std::vector<std::vector<int>> achieved(const loft::SelectionResult& r) {
  std::vector<std::vector<int>> out;
  for (const auto& l : r.labels) out.push_back(l.genera);
  return out;
}

// A protocol file of Multitopo (../shared/data/anchor-xsec/Multitopo/protocal/NAME.txt), or "".
std::string multitopo_protocol(const std::string& name) {
  const std::string file =
      std::string(LOFT_SHARED_DIR) + "/data/anchor-xsec/Multitopo/protocal/" + name + ".txt";
  std::ifstream probe(file);
  return probe ? file : std::string();
}

// mug and liver below: with `assembled`, also the achieved genera recomputed independently
// (the picked candidates' labellings written into the whole SectionMesh): the [.slow] cases,
// Release only (tests/sections/CMakeLists.txt), a few seconds under the sanitizers
void mug_selection(bool assembled) {
  const std::string file = sections_test::multitopo_contour("mug");
  const std::string protocol = multitopo_protocol("mug");
  if (file.empty() || protocol.empty()) {
    WARN("skipped: mug.contour or protocal/mug.txt not found under ../shared");
    return;
  }
  const auto c = cell_case(loft::read_contour<double>(file), 16);
  const auto cc = all_candidates(c);
  REQUIRE(cc.size() == 16);
  std::vector<int> counts;
  for (std::size_t k = 0; k < cc.size(); ++k) {
    check_candidates(c.fields[k], cc[k]);
    counts.push_back(int(cc[k].candidates.size()));
  }
  std::sort(counts.begin(), counts.end());
  // Multitopo on mug: 8 cells with 1 candidate, 8 with 2 (docs/sections.md)
  CHECK(counts == std::vector<int>{1, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2});
  // part 3: mug.txt asks label 1 to be one surface of genus 1. Multitopo picks rank 1 in the 8
  // two-candidate cells and rank 0 elsewhere (its picks 0x8, 1x8, label 1 = 1 x g1); the
  // unconstrained best differs in exactly those cells
  const loft::CandidateSelection sel(c.net, cc);
  const int nl = sel.num_labels();
  REQUIRE(nl == 2);
  const auto tc = loft::read_topology_protocol(protocol, nl);
  const auto con = sel.solve(tc);
  CHECK(con.constraints_met);
  CHECK(con.labels[1].genera == std::vector<int>{1});
  const auto unc = sel.solve({});
  CHECK(unc.labels[1].genera != std::vector<int>{1});
  int differ = 0;
  for (std::size_t k = 0; k < cc.size(); ++k) {
    INFO("cell " << cc[k].cell);
    CHECK(unc.picks[k] == 0);
    CHECK(con.picks[k] == (cc[k].candidates.size() == 2 ? 1 : 0));
    differ += unc.picks[k] != con.picks[k];
  }
  CHECK(differ == 8);
  CHECK(con.fallback_cells.empty());
  // the assembled labellings have the reported topology
  if (assembled) {
    const loft::SimplicialComplex whole(c.meshing.mesh.view());
    CHECK(assembled_genera(c, cc, con.picks, nl, whole) == achieved(con));
    CHECK(assembled_genera(c, cc, unc.picks, nl, whole) == achieved(unc));
  }
}

void liver_selection(bool assembled) {
  const std::string file = sections_test::multitopo_contour("liver");
  const auto published = sections_test::published_liver_counts();
  const std::string protocol = multitopo_protocol("liver");
  if (file.empty() || published.empty() || protocol.empty()) {
    WARN(
        "skipped: liver.contour, Cell2NTopo_vec.txt or protocal/liver.txt not found under "
        "../shared");
    return;
  }
  // resolution 16 keeps the case cheap; docs/sections.md has the counts at the defaults
  const auto c = cell_case(loft::read_contour<double>(file), 16);
  const auto cc = all_candidates(c);
  REQUIRE(cc.size() == published.size());  // 15 cells, as the published program
  std::vector<int> ours;
  int single = 0, fallback = 0;
  for (std::size_t k = 0; k < cc.size(); ++k) {
    check_candidates(c.fields[k], cc[k]);
    ours.push_back(int(cc[k].candidates.size()));
    single += cc[k].single_label();
    for (const auto& cand : cc[k].candidates) fallback += cand.fallback;
  }
  std::vector<int> theirs = published;
  std::sort(ours.begin(), ours.end());
  std::sort(theirs.begin(), theirs.end());
  INFO("ours " << Catch::Detail::stringify(ours) << " published "
               << Catch::Detail::stringify(theirs));
  // cells cannot be matched one to one: the one-label cells (0 candidates) agree in number,
  // nothing falls back, the maxima and the sorted counts are close
  CHECK(single == int(std::count(theirs.begin(), theirs.end(), 0)));
  CHECK(std::count(ours.begin(), ours.end(), 0) == single);
  CHECK(fallback == 0);
  CHECK(ours.back() >= theirs.back() / 2);
  CHECK(ours.back() <= 2 * theirs.back());
  int l1 = 0;
  for (std::size_t k = 0; k < ours.size(); ++k) l1 += std::abs(ours[k] - theirs[k]);
  CHECK(l1 <= 10);
  // part 3: liver.txt (first block) is met, and the result has the topology of the published
  // liver.suf: labels 0, 1, 2, 4, 5 one sphere each, label 3 two spheres
  const loft::CandidateSelection sel(c.net, cc);
  const int nl = sel.num_labels();
  REQUIRE(nl == 6);
  const auto tc = loft::read_topology_protocol(protocol, nl);
  const auto con = sel.solve(tc);
  CHECK(con.constraints_met);
  CHECK(con.distance == 0);
  for (const auto& lc : tc.labels) {
    INFO("label " << lc.label);
    CHECK(loft::CandidateSelection::distance(con.labels[std::size_t(lc.label)].genera, lc) == 0);
  }
  const std::vector<std::vector<int>> suf{{0}, {0}, {0}, {0, 0}, {0}, {0}};
  CHECK(achieved(con) == suf);
  const auto unc = sel.solve({});
  CHECK(achieved(unc) != suf);  // unconstrained, the best candidates add tunnels/components
  if (assembled) {
    const loft::SimplicialComplex whole(c.meshing.mesh.view());
    CHECK(assembled_genera(c, cc, con.picks, nl, whole) == achieved(con));
    CHECK(assembled_genera(c, cc, unc.picks, nl, whole) == achieved(unc));
  }
}

TEST_CASE("candidates and selection: mug (resolution 16), the published counts and picks",
          "[sections][candidates][selection][data]") {
  mug_selection(false);
}

TEST_CASE("candidates and selection: mug, the assembled labellings have the achieved genera",
          "[sections][candidates][selection][data][.slow]") {
  mug_selection(true);
}

TEST_CASE("candidates and selection: liver (native mesher), the published counts and topology",
          "[sections][candidates][selection][data]") {
  liver_selection(false);
}

TEST_CASE("candidates and selection: liver, the assembled labellings have the achieved genera",
          "[sections][candidates][selection][data][.slow]") {
  liver_selection(true);
}

// Release only: [.slow] (a few seconds in Release)
TEST_CASE("candidates and selection: ringc unconstrained and with the published genera",
          "[sections][candidates][selection][data][.slow]") {
  const std::string file = sections_test::multitopo_contour("ringc");
  if (file.empty()) {
    WARN("skipped: ringc.contour not found under ../shared");
    return;
  }
  const auto c = cell_case(loft::read_contour<double>(file), 16);
  const auto cc = all_candidates(c);
  for (std::size_t k = 0; k < cc.size(); ++k) check_candidates(c.fields[k], cc[k]);
  const loft::CandidateSelection sel(c.net, cc);
  const int nl = sel.num_labels();
  REQUIRE(nl == 3);
  // every reported topology is that of the assembled labelling
  const loft::SimplicialComplex whole(c.meshing.mesh.view());
  const auto unc = sel.solve({});
  CHECK(unc.constraints_met);
  CHECK(assembled_genera(c, cc, unc.picks, nl, whole) == achieved(unc));
  // the published ringc.suf: 0 = one torus, 1 = one sphere, 2 = one torus
  loft::TopologyConstraints pub;
  pub.set({0, {1}});
  pub.set({1, {0}});
  pub.set({2, {1}});
  const auto p = sel.solve(pub);
  CHECK(p.constraints_met);
  CHECK(achieved(p) == (std::vector<std::vector<int>>{{1}, {0}, {1}}));
  CHECK(assembled_genera(c, cc, p.picks, nl, whole) == achieved(p));
  // changing a label's genus: label 2 a sphere
  loft::TopologyConstraints g0;
  g0.set({2, {0}});
  const auto q = sel.solve(g0);
  CHECK(q.constraints_met);
  CHECK(q.labels[2].genera == std::vector<int>{0});
  CHECK(q.picks != p.picks);
  CHECK(assembled_genera(c, cc, q.picks, nl, whole) == achieved(q));
}
