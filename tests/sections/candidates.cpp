// Part 2 per cell: local labels, the harmonic vector function (bounds, partition of unity,
// one-hot boundary, discrete harmonicity, a slab with a known answer), the loops, and the
// candidates of synthetic cells with known answers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "candidates_fixture.hpp"
#include "loft/io/contour.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "sections_fixture.hpp"

namespace {

struct CellCase {
  loft::SectionInput<double> in;
  loft::PlaneArrangement<double> arr;
  loft::SectionMeshing<double> meshing;
  loft::FrontierNetwork net;
  std::vector<loft::CellField> fields;
};

// `unit_box`: the arrangement in [0, 1]^3 instead of the padded box
CellCase cell_case(const loft::CurveNetwork<double>& net, int resolution, int threads = 0,
                   bool unit_box = false) {
  CellCase c;
  c.in = loft::validate_sections_input(net);
  if (unit_box)
    c.arr.compute(c.in.network.planes, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  else
    c.arr.compute(c.in);
  loft::NativeMesherParams<double> p;
  p.resolution = resolution;
  c.meshing = loft::mesh_and_check(c.arr, c.in, loft::NativeMesher<double>(p), 2);
  if (!unit_box) REQUIRE(c.meshing.ok());  // curves beyond the unit box differ from its section
  c.net = loft::frontier_network(c.arr, c.meshing.mesh);
  c.fields = loft::cell_fields(c.arr, c.meshing.mesh, c.net, {}, threads);
  return c;
}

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
