// Part 2 on the TetGen mesh (adapters/tetgen_mesher.hpp, AGPL; built into test_sections only
// with loft::tetgen): liver with the published program's setup (TetGen, its ray lattice `-d 2`
// and its curve-vertex rule) against its candidate counts per cell
// (Viewer/TestData/liver/suf/Cell2NTopo_vec.txt). Cells cannot be matched one to one, so the
// cell count, the one-label cells, the sorted counts and the maximum are compared
// (docs/sections.md, part 2, "Liver against the published program"). Skipped visibly without
// ../shared. The native-mesher comparison is in candidates.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "loft/adapters/tetgen_mesher.hpp"
#include "loft/io/contour.hpp"
#include "loft/sections/candidates.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/frontier.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "mesh_checks.hpp"
#include "sections_fixture.hpp"

namespace {

// The published program's curve-vertex rule (docs/sections.md; its `-m 0`, the default of its
// code, takes the max, `-m 1` the min): each plane triangle gets the label of its region (point
// location at its centroid: the curves are mesh edges of the TetGen mesh, so no triangle
// straddles one away from the plane-plane lines), and each plane vertex the max (min) of the
// labels of its triangles on its lowest-numbered plane. Off the curves that is the vertex's own
// region; on a curve it is the larger (smaller) of the two sides instead of loft's ray rule.
// Returns the number of vertices whose label changed.
int tg_published_vertex_rule(loft::SectionMesh<double>& m, const loft::SectionInput<double>& in,
                             bool use_max) {
  const auto& planes = in.network.planes;
  std::vector<int> pick(std::size_t(m.num_vertices()), -1);
  for (Eigen::Index t = 0; t < m.plane_triangles.rows(); ++t) {
    const int k = m.triangle_plane(t);
    const auto& p = planes[std::size_t(k)];
    const Eigen::Vector3d c = (m.V.row(m.plane_triangles(t, 0)) + m.V.row(m.plane_triangles(t, 1)) +
                               m.V.row(m.plane_triangles(t, 2)))
                                  .transpose() /
                              3.0;
    const int l = p.edges.rows() == 0 ? 0 : loft::plane_label_at(p, c);
    for (int i = 0; i < 3; ++i) {
      const int v = m.plane_triangles(t, i);
      if (m.vertex_planes[std::size_t(v)].front() != k) continue;
      int& q = pick[std::size_t(v)];
      q = q < 0 ? l : use_max ? std::max(q, l) : std::min(q, l);
    }
  }
  int changed = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    const int q = pick[std::size_t(v)];
    if (q < 0 || m.vertex_planes[std::size_t(v)].empty()) continue;
    changed += m.vertex_label(v) != q;
    m.vertex_label(v) = q;
  }
  return changed;
}

struct TgCounts {
  std::vector<int> sorted;  // candidates per enumerated cell, ascending (0: a one-label cell)
  int cells = 0;            // cells of the mesh
  int single = 0;           // one-label cells
  int skipped = 0;          // cells with more than `max_labels` labels (not enumerated)
  int fallbacks = 0;        // cells whose candidates include the fallback
  int max = 0;
};

// The candidates of every cell with at most `max_labels` labels (published lattice), counted.
TgCounts tg_candidate_counts(const loft::PlaneArrangement<double>& arr,
                             const loft::SectionMesh<double>& m, int max_labels) {
  const auto net = loft::frontier_network(arr, m);
  const auto fields = loft::cell_fields(arr, m, net, {}, 0);
  loft::CandidateParams p;
  p.rays = loft::RayLattice::published;
  TgCounts r;
  r.cells = int(fields.size());
  for (const auto& f : fields) {
    if (f.num_labels() > max_labels) {
      ++r.skipped;
      continue;
    }
    const auto cc = loft::enumerate_cell(f, net, p);
    r.sorted.push_back(int(cc.candidates.size()));
    r.single += cc.single_label();
    bool fb = false;
    for (const auto& c : cc.candidates) fb = fb || c.fallback;
    r.fallbacks += fb;
    // what makes the counts comparable: each loop in exactly one patch of its label
    for (const auto& c : cc.candidates)
      for (std::size_t l = 0; l < c.patches.size(); ++l) {
        std::vector<int> seen(cc.loops.size(), 0);
        for (const auto& patch : c.patches[l])
          for (int loop : patch.loops) ++seen[std::size_t(loop)];
        for (std::size_t i = 0; i < cc.loops.size(); ++i)
          if (cc.loops[i].label == int(l)) CHECK(seen[i] == 1);
      }
  }
  std::sort(r.sorted.begin(), r.sorted.end());
  r.max = r.sorted.empty() ? 0 : r.sorted.back();
  return r;
}

int tg_l1(const std::vector<int>& a, const std::vector<int>& b) {
  int d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d += std::abs(a[i] - b[i]);
  return d + 100 * int(std::max(a.size(), b.size()) - std::min(a.size(), b.size()));
}

// The liver TetGen mesh (defaults; TetGen falls back without the crossing points) relabelled
// by the published rule, with the published counts sorted; false when the data is absent.
bool tg_liver(sections_test::ShippedMeshing& s, std::vector<int>& theirs) {
  theirs = sections_test::published_liver_counts();
  if (theirs.empty()) {
    WARN("skipped: Cell2NTopo_vec.txt not found under ../shared");
    return false;
  }
  s = sections_test::shipped_meshing(sections_test::multitopo_contour("liver"), "liver",
                                     loft::TetgenMesher<double>());
  if (!s.in) return false;
  REQUIRE(s.r.ok());
  std::sort(theirs.begin(), theirs.end());
  return true;
}

}  // namespace

// The published setup on the cells with up to 4 labels (cheap, about 1.5 s of CPU); the two
// six-label cells are in the hidden case below (about 20 s). They are taken to be the cells of
// the published program's two largest counts (10 and 18): its file does not say which cells
// have six labels, but those two stand far above the others (<= 5), as loft's six-label cells
// do in every run (6-16 against <= 5).
TEST_CASE("candidates: liver with TetGen, the published lattice and vertex rule vs. published",
          "[sections][candidates][tetgen][data]") {
  sections_test::ShippedMeshing s;
  std::vector<int> theirs;
  if (!tg_liver(s, theirs)) return;
  auto m = s.r.mesh;
  CHECK(tg_published_vertex_rule(m, *s.in, true) > 0);  // the rule matters on the curves
  // with the max rule the labelled planes keep the input topology (the per-plane check)
  for (const auto& c : loft::section_plane_check(m, *s.in)) CHECK(c.ok);
  const auto ours = tg_candidate_counts(s.arr, m, 4);
  INFO("ours (up to 4 labels) " << Catch::Detail::stringify(ours.sorted) << ", published "
                                << Catch::Detail::stringify(theirs));
  CHECK(ours.cells == int(theirs.size()));  // 15 cells, as the published program
  CHECK(ours.single == int(std::count(theirs.begin(), theirs.end(), 0)));  // 2 one-label cells
  CHECK(ours.skipped == 2);                                                // the six-label cells
  CHECK(ours.fallbacks == 0);
  // the other 13 cells against the published 13 smallest counts: equal up to 2 candidates in
  // all (measured: 1, a 4 against a 3; the mesh moves small cells by one, docs/sections.md)
  const std::vector<int> smaller(theirs.begin(), theirs.end() - 2);
  CHECK(tg_l1(ours.sorted, smaller) <= 2);
}

// All cells (six-label ones too), loft's point-location rule and the published max and min
// rules: the table of docs/sections.md. Hidden and not registered with ctest (about 20 s of CPU,
// more than the [slow] cases of the Release run): run it by hand with `test_sections "[manual]"`.
TEST_CASE("candidates: liver with TetGen, all cells and vertex rules vs. published (slow)",
          "[.][manual][sections][candidates][tetgen][data]") {
  sections_test::ShippedMeshing s;
  std::vector<int> theirs;
  if (!tg_liver(s, theirs)) return;
  const int their_single = int(std::count(theirs.begin(), theirs.end(), 0));
  for (int rule = 0; rule < 3; ++rule) {  // point location, max (-m 0), min (-m 1)
    auto m = s.r.mesh;
    const int changed = rule == 0 ? 0 : tg_published_vertex_rule(m, *s.in, rule == 1);
    int failing = 0;
    for (const auto& c : loft::section_plane_check(m, *s.in)) failing += !c.ok;
    const auto ours = tg_candidate_counts(s.arr, m, 1 << 20);
    WARN("rule " << (rule == 0   ? "point location"
                     : rule == 1 ? "max"
                                 : "min")
                 << " (" << changed << " vertices changed, " << failing
                 << " planes fail): " << Catch::Detail::stringify(ours.sorted) << " fallbacks "
                 << ours.fallbacks << "; published " << Catch::Detail::stringify(theirs));
    CHECK(failing == 0);
    CHECK(ours.sorted.size() == theirs.size());
    CHECK(ours.single == their_single);
    CHECK(ours.fallbacks == 0);
    // the richest cell: within a factor 2 of the published 18 (its count moves with the mesh:
    // native resolutions 16/20/24/32 gave 14/18/17/16-17)
    CHECK(2 * ours.max >= theirs.back());
    CHECK(ours.max <= 2 * theirs.back());
    // the 13 smaller counts (see above)
    CHECK(tg_l1(std::vector<int>(ours.sorted.begin(), ours.sorted.end() - 2),
                std::vector<int>(theirs.begin(), theirs.end() - 2)) <= 2);
  }
}
