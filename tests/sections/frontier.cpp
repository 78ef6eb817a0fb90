// frontier_network: every bichromatic plane-mesh edge is crossed by one segment of each face it
// lies on, segment ends are points of the right kind, and per face the segments match the curve
// arcs of the arrangement (count, label pairs, closed ones) on synthetic and shipped inputs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "candidates_fixture.hpp"
#include "loft/io/contour.hpp"
#include "loft/sections/frontier.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "sections_fixture.hpp"

namespace {

using candidates_test::meshed;

// The invariants of a frontier network; with `match_arcs`, per face the segments have the
// arcs' label pairs (as multisets) and as many are closed.
void check_frontier(const loft::PlaneArrangement<double>& arr, const loft::SectionMesh<double>& m,
                    const loft::FrontierNetwork& net, bool match_arcs) {
  REQUIRE(net.face_segments.size() == arr.faces().size());
  REQUIRE(net.triangle_face.size() == m.plane_triangles.rows());
  // each triangle's face lies on its plane
  for (Eigen::Index t = 0; t < m.plane_triangles.rows(); ++t)
    CHECK(arr.faces()[std::size_t(net.triangle_face(t))].wall == m.triangle_plane(t));
  // (face, mesh edge) -> how many segments of that face cross it
  std::map<std::pair<int, std::array<int, 2>>, int> crossed;
  for (std::size_t s = 0; s < net.segments.size(); ++s) {
    const auto& seg = net.segments[s];
    REQUIRE(seg.face >= 0);
    CHECK(std::count(net.face_segments[std::size_t(seg.face)].begin(),
                     net.face_segments[std::size_t(seg.face)].end(), int(s)) == 1);
    CHECK(seg.labels[0] < seg.labels[1]);
    REQUIRE(!seg.mesh_edges.empty());
    for (const auto& e : seg.mesh_edges) {
      CHECK(e[0] < e[1]);
      const int a = m.vertex_label(e[0]), b = m.vertex_label(e[1]);
      CHECK(std::min(a, b) == seg.labels[0]);
      CHECK(std::max(a, b) == seg.labels[1]);
      ++crossed[{seg.face, e}];
    }
    if (seg.closed) {
      CHECK(seg.start == -1);
      CHECK(seg.end == -1);
      continue;
    }
    for (int end = 0; end < 2; ++end) {
      const int p = end ? seg.end : seg.start;
      REQUIRE(p >= 0);
      REQUIRE(p < int(net.points.size()));
      const auto& pt = net.points[std::size_t(p)];
      if (pt.edge >= 0) {  // on an arrangement edge of the face, halving the end edge
        const auto& fe = arr.faces()[std::size_t(seg.face)].edges;
        CHECK(std::count(fe.begin(), fe.end(), pt.edge) == 1);
        CHECK(pt.mesh_edge == (end ? seg.mesh_edges.back() : seg.mesh_edges.front()));
        CHECK(m.vertex_planes[std::size_t(pt.mesh_edge[0])].size() >= 2);
      } else {  // a junction of this face
        CHECK(pt.face == seg.face);
        REQUIRE(pt.triangle >= 0);
        std::set<int> ls;
        for (int c = 0; c < 3; ++c) ls.insert(m.vertex_label(m.plane_triangles(pt.triangle, c)));
        CHECK(ls.size() == 3);
      }
    }
  }
  // every bichromatic edge of a face's triangles is crossed by exactly one of its segments
  std::set<std::pair<int, std::array<int, 2>>> bichromatic;
  for (Eigen::Index t = 0; t < m.plane_triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = m.plane_triangles(t, c), b = m.plane_triangles(t, (c + 1) % 3);
      if (m.vertex_label(a) != m.vertex_label(b))
        bichromatic.insert({net.triangle_face(t), {std::min(a, b), std::max(a, b)}});
    }
  CHECK(bichromatic.size() == crossed.size());
  for (const auto& kv : crossed) {
    CHECK(kv.second == 1);
    CHECK(bichromatic.count(kv.first) == 1);
  }
  if (!match_arcs) return;
  for (std::size_t f = 0; f < arr.faces().size(); ++f) {
    std::multiset<std::pair<int, int>> from_arcs, from_segments;
    int closed_arcs = 0, closed_segments = 0;
    for (int a : arr.faces()[f].arcs) {
      const auto& arc = arr.arcs()[std::size_t(a)];
      from_arcs.insert({std::min(arc.left, arc.right), std::max(arc.left, arc.right)});
      closed_arcs += arc.closed;
    }
    for (int s : net.face_segments[f]) {
      const auto& seg = net.segments[std::size_t(s)];
      from_segments.insert({seg.labels[0], seg.labels[1]});
      closed_segments += seg.closed;
    }
    INFO("face " << f);
    CHECK(from_segments == from_arcs);
    CHECK(closed_segments == closed_arcs);
  }
}

}  // namespace

TEST_CASE("frontier_network: synthetic inputs match the arcs", "[sections][frontier]") {
  SECTION("two orthogonal squares") {
    loft::CurveNetwork<double> net;
    net.planes.push_back(sections_test::square_z(0.2, 0.8, 0.2, 0.8, 0.5));
    net.planes.push_back(sections_test::square_x(0.5, 0.2, 0.8, 0.2, 0.8));
    const auto c = meshed(net, 12);
    REQUIRE(c.meshing.ok());
    const auto fn = loft::frontier_network(c.arr, c.meshing.mesh);
    check_frontier(c.arr, c.meshing.mesh, fn, true);
    // 4 plane faces with one U-shaped arc each; the 4 points on the line of the planes are shared
    CHECK(fn.segments.size() == 4);
    int edge_points = 0;
    for (const auto& p : fn.points) edge_points += p.edge >= 0;
    CHECK(edge_points == 2);
  }
  SECTION("a disk: one closed segment") {
    loft::CurveNetwork<double> net;
    net.planes.push_back(candidates_test::disk_z(0.5, 0.5, 0.3, 0.5));
    net.planes.push_back(candidates_test::disk_z(0.5, 0.5, 0.3, 0.6));
    const auto c = meshed(net, 12);
    REQUIRE(c.meshing.ok());
    const auto fn = loft::frontier_network(c.arr, c.meshing.mesh);
    check_frontier(c.arr, c.meshing.mesh, fn, true);
    CHECK(fn.segments.size() == 2);
    CHECK(fn.points.empty());
  }
  SECTION("three labels with junctions and a closed loop") {
    loft::CurveNetwork<double> net;
    net.planes.push_back(sections_test::split_rectangle_and_square());
    const auto c = meshed(net, 24);
    REQUIRE(c.meshing.ok());
    const auto fn = loft::frontier_network(c.arr, c.meshing.mesh);
    check_frontier(c.arr, c.meshing.mesh, fn, true);
    int junctions = 0;
    for (const auto& q : fn.points) junctions += q.edge < 0;
    CHECK(junctions == 2);
  }
  SECTION("nested disks (figure 2.2) and a torus") {
    for (const auto& net :
         {candidates_test::nested_disks(), candidates_test::torus_sections({0.44, 0.56})}) {
      const auto c = meshed(net, 16);
      REQUIRE(c.meshing.ok());
      const auto fn = loft::frontier_network(c.arr, c.meshing.mesh);
      check_frontier(c.arr, c.meshing.mesh, fn, true);
    }
  }
}

namespace {
void check_shipped_frontier(const std::string& name) {
  const std::string file = sections_test::multitopo_contour(name);
  if (file.empty()) {
    WARN("skipped: " << name << ".contour not found under ../shared");
    return;
  }
  const auto c = meshed(loft::read_contour<double>(file), 32);
  REQUIRE(c.meshing.ok());
  const auto fn = loft::frontier_network(c.arr, c.meshing.mesh);
  check_frontier(c.arr, c.meshing.mesh, fn, true);
}
}  // namespace

TEST_CASE("frontier_network: mug", "[sections][frontier][data]") {
  check_shipped_frontier("mug");
}
TEST_CASE("frontier_network: liver", "[sections][frontier][data]") {
  check_shipped_frontier("liver");
}
TEST_CASE("frontier_network: ringc", "[sections][frontier][data]") {
  check_shipped_frontier("ringc");
}
