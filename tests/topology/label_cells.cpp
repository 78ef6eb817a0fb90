// Brute force for the one count of the per-label topology (single_label_topology.hpp), as used by
// loft::label_topology, single_label_topology on the border vertices only, and the floods of the
// incremental updates: on random labellings of small complexes, every component equals an
// independent count — cells listed directly from the complex, components by a breadth-first
// search over a cell graph built here, chi = V - E + F counted per component, boundary curves as
// the components of the boundary graph — and the invariants of appendix A hold.
#include <catch2/catch.hpp>

#include <map>
#include <random>
#include <set>
#include <tuple>

#include "loft/core/simplex_mesh.hpp"
#include "loft/interface/grid_mesh.hpp"
#include "loft/topology/detail/incremental_topology.hpp"
#include "loft/topology/detail/single_label_topology.hpp"
#include "loft/topology/label_topology.hpp"

namespace one_count {
using Key = std::tuple<int, int, int, int, int, int, int>;  // V, E, F, chi, b, genus, holes

Key key(const loft::TopologyComponent& c) {
  return Key{c.vertices, c.edges, c.faces, c.euler, c.boundary_loops, c.genus, c.holes};
}
std::vector<Key> keys(const std::vector<loft::TopologyComponent>& comps) {
  std::vector<Key> k;
  for (const auto& c : comps) k.push_back(key(c));
  std::sort(k.begin(), k.end());
  return k;
}

// Components of an undirected graph on [0, n) by breadth-first search.
std::vector<int> bfs_components(int n, const std::vector<std::pair<int, int>>& edges) {
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
  for (const auto& e : edges) {
    adj[static_cast<std::size_t>(e.first)].push_back(e.second);
    adj[static_cast<std::size_t>(e.second)].push_back(e.first);
  }
  std::vector<int> comp(static_cast<std::size_t>(n), -1);
  int c = 0;
  for (int s = 0; s < n; ++s) {
    if (comp[static_cast<std::size_t>(s)] >= 0) continue;
    std::vector<int> queue{s};
    comp[static_cast<std::size_t>(s)] = c;
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (int w : adj[static_cast<std::size_t>(queue[q])])
        if (comp[static_cast<std::size_t>(w)] < 0) {
          comp[static_cast<std::size_t>(w)] = c;
          queue.push_back(w);
        }
    ++c;
  }
  return comp;
}

struct Brute {
  std::vector<loft::TopologyComponent> comps;
  std::vector<int> node_comp;  // K = 3: per separating edge (by edge id), its component; K = 2:
                               // per vertex of the label
};

// K = 2: the region of label i: its vertices, the edges and triangles with all vertices in i;
// components by BFS over those edges.
Brute brute_region(const loft::SimplicialComplex& cx, const Eigen::VectorXi& L, int i) {
  std::vector<int> verts, local(static_cast<std::size_t>(cx.num_vertices()), -1);
  for (int v = 0; v < cx.num_vertices(); ++v)
    if (L(v) == i) {
      local[static_cast<std::size_t>(v)] = static_cast<int>(verts.size());
      verts.push_back(v);
    }
  std::vector<std::pair<int, int>> edges;
  for (int e = 0; e < cx.num_edges(); ++e)
    if (L(cx.edge(e)[0]) == i && L(cx.edge(e)[1]) == i)
      edges.emplace_back(local[static_cast<std::size_t>(cx.edge(e)[0])],
                         local[static_cast<std::size_t>(cx.edge(e)[1])]);
  const std::vector<int> comp = bfs_components(static_cast<int>(verts.size()), edges);
  Brute out;
  out.node_comp.assign(static_cast<std::size_t>(cx.num_vertices()), -1);
  int nc = 0;
  for (int c : comp) nc = std::max(nc, c + 1);
  out.comps.resize(static_cast<std::size_t>(nc));
  for (std::size_t k = 0; k < verts.size(); ++k) {
    ++out.comps[static_cast<std::size_t>(comp[k])].vertices;
    out.node_comp[static_cast<std::size_t>(verts[k])] = comp[k];
  }
  for (const auto& e : edges) ++out.comps[static_cast<std::size_t>(comp[e.first])].edges;
  for (int s = 0; s < cx.num_simplices(); ++s)
    if (L(cx.vertex(s, 0)) == i && L(cx.vertex(s, 1)) == i && L(cx.vertex(s, 2)) == i)
      ++out.comps[static_cast<std::size_t>(comp[local[cx.vertex(s, 0)]])].faces;
  for (auto& c : out.comps) {
    c.euler = c.vertices - c.edges + c.faces;
    c.holes = 1 - c.euler;
    c.boundary_loops = c.holes + 1;
  }
  return out;
}

// K = 3: the marching-tetrahedra surface of label i: a vertex per separating edge, a segment per
// (face, label) with one or two of the face's vertices in i, a polygon per tet mixed for i.
// Components by BFS over the segments; boundary curves are the components of the graph of the
// segments on boundary faces, each counted in its surface component.
Brute brute_surface(const loft::SimplicialComplex& cx, const Eigen::VectorXi& L, int i) {
  auto in = [&](int v) { return L(v) == i; };
  std::vector<int> node(static_cast<std::size_t>(cx.num_edges()), -1);
  int nn = 0;
  for (int e = 0; e < cx.num_edges(); ++e)
    if (in(cx.edge(e)[0]) != in(cx.edge(e)[1])) node[static_cast<std::size_t>(e)] = nn++;
  // Faces: each face once, as its three vertices; its edges by vertex pair.
  std::map<std::pair<int, int>, int> edge_of;
  for (int e = 0; e < cx.num_edges(); ++e)
    edge_of[{std::min(cx.edge(e)[0], cx.edge(e)[1]), std::max(cx.edge(e)[0], cx.edge(e)[1])}] = e;
  auto edge = [&](int a, int b) { return edge_of.at({std::min(a, b), std::max(a, b)}); };
  std::map<std::array<int, 3>, int> face_count;
  for (int s = 0; s < cx.num_simplices(); ++s)
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> f;
      int m = 0;
      for (int j = 0; j < 4; ++j)
        if (j != k) f[static_cast<std::size_t>(m++)] = cx.vertex(s, j);
      std::sort(f.begin(), f.end());
      ++face_count[f];
    }
  std::vector<std::pair<int, int>> segs, bsegs;
  for (const auto& fc : face_count) {
    const auto& f = fc.first;
    const int cnt = in(f[0]) + in(f[1]) + in(f[2]);
    if (cnt == 0 || cnt == 3) continue;
    std::vector<int> sep;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        if (in(f[static_cast<std::size_t>(a)]) != in(f[static_cast<std::size_t>(b)]))
          sep.push_back(node[static_cast<std::size_t>(
              edge(f[static_cast<std::size_t>(a)], f[static_cast<std::size_t>(b)]))]);
    REQUIRE(sep.size() == 2);
    segs.emplace_back(sep[0], sep[1]);
    if (fc.second == 1) bsegs.emplace_back(sep[0], sep[1]);
  }
  const std::vector<int> comp = bfs_components(nn, segs);
  Brute out;
  out.node_comp.assign(static_cast<std::size_t>(cx.num_edges()), -1);
  int nc = 0;
  for (int c : comp) nc = std::max(nc, c + 1);
  out.comps.resize(static_cast<std::size_t>(nc));
  for (int e = 0; e < cx.num_edges(); ++e)
    if (node[static_cast<std::size_t>(e)] >= 0) {
      out.node_comp[static_cast<std::size_t>(e)] = comp[static_cast<std::size_t>(node[e])];
      ++out.comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(node[e])])].vertices;
    }
  for (const auto& sg : segs) ++out.comps[static_cast<std::size_t>(comp[sg.first])].edges;
  for (int s = 0; s < cx.num_simplices(); ++s)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        if (in(cx.vertex(s, a)) == in(cx.vertex(s, b))) continue;
        ++out.comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(
                        node[static_cast<std::size_t>(edge(cx.vertex(s, a), cx.vertex(s, b)))])])]
              .faces;
        a = b = 4;  // one polygon per mixed tet
      }
  // Boundary curves: BFS over the boundary segments, among the nodes they touch.
  const std::vector<int> bcomp = bfs_components(nn, bsegs);
  std::set<int> touched;
  for (const auto& sg : bsegs) touched.insert(sg.first), touched.insert(sg.second);
  std::set<int> curves;
  for (int x : touched)
    if (curves.insert(bcomp[static_cast<std::size_t>(x)]).second)
      ++out.comps[static_cast<std::size_t>(comp[static_cast<std::size_t>(x)])].boundary_loops;
  for (auto& c : out.comps) {
    c.euler = c.vertices - c.edges + c.faces;
    c.genus = (2 - c.euler - c.boundary_loops) / 2;
  }
  return out;
}

Brute brute(const loft::SimplicialComplex& cx, const Eigen::VectorXi& L, int i) {
  return cx.simplex_dimension() == 2 ? brute_region(cx, L, i) : brute_surface(cx, L, i);
}

Eigen::VectorXi random_labels(int nv, int n, std::mt19937& rng) {
  Eigen::VectorXi L(nv);
  for (int v = 0; v < nv; ++v) L(v) = static_cast<int>(rng() % static_cast<unsigned>(n));
  return L;
}

// Blocky random labels: a coarse random label per cell of a 2x2(x2) split of the box, with some
// vertices changed at random (larger components with handles and cavities appear).
Eigen::VectorXi blocky_labels(const Eigen::MatrixXd& V, int n, double p, std::mt19937& rng) {
  std::vector<int> coarse(8);
  for (auto& c : coarse) c = static_cast<int>(rng() % static_cast<unsigned>(n));
  std::uniform_real_distribution<double> U(0, 1);
  Eigen::VectorXi L(V.rows());
  for (int v = 0; v < V.rows(); ++v) {
    int cell = 0;
    for (int k = 0; k < V.cols(); ++k) cell = 2 * cell + (V(v, k) > 0.1 ? 1 : 0);
    L(v) = U(rng) < p ? static_cast<int>(rng() % static_cast<unsigned>(n))
                      : coarse[static_cast<std::size_t>(cell)];
  }
  return L;
}

// The vertices of label i with a neighbour of another label.
std::vector<int> border_of(const loft::SimplicialComplex& cx, const Eigen::VectorXi& L, int i) {
  std::set<int> b;
  for (int e = 0; e < cx.num_edges(); ++e) {
    const int x = cx.edge(e)[0], y = cx.edge(e)[1];
    if (L(x) == i && L(y) != i) b.insert(x);
    if (L(y) == i && L(x) != i) b.insert(y);
  }
  return {b.begin(), b.end()};
}

// label_topology, single_label_topology (all members, border members, node_comp) and the
// floods at random vertices against the brute force; returns the number of components checked.
int check_labelling(const loft::SimplicialComplex& cx, const Eigen::VectorXi& L, int n,
                    bool manifold, std::mt19937& rng) {
  const bool k3 = cx.simplex_dimension() == 3;
  const loft::LabelTopology t = loft::label_topology(cx, L, n);
  loft::detail::SingleLabelScratch sc;
  sc.init(cx);
  loft::detail::IncrementalTopology inc(cx);
  int checked = 0;
  for (int i = 0; i < n; ++i) {
    const Brute b = brute(cx, L, i);
    REQUIRE(keys(t.labels[static_cast<std::size_t>(i)]) == keys(b.comps));
    for (const auto& c : b.comps) {
      if (k3 && manifold) {
        // Appendix A: chi = 2 - 2g - b for a compact orientable surface with b boundary curves
        // (the surface is one when the complex is a 3-manifold with boundary; with tetrahedra
        // removed it may be pinched, and only the counts above are compared).
        CHECK((2 - c.euler - c.boundary_loops) % 2 == 0);
        CHECK(c.genus >= 0);
        CHECK(c.euler == 2 - 2 * c.genus - c.boundary_loops);
      } else if (!k3) {
        CHECK(c.holes >= 0);  // a planar region: chi = 1 - holes <= 1
      }
      ++checked;
    }
    std::vector<int> members;
    for (int v = 0; v < cx.num_vertices(); ++v)
      if (L(v) == i) members.push_back(v);
    CHECK(keys(loft::detail::single_label_topology(cx, L.data(), i, members, sc)) == keys(b.comps));
    if (k3) {
      // The border suffices, and node_comp induces the brute-force partition.
      std::vector<int> nc(2 * static_cast<std::size_t>(cx.num_edges()), -1);
      const auto comps =
          loft::detail::single_label_topology(cx, L.data(), i, border_of(cx, L, i), sc, nc.data());
      CHECK(keys(comps) == keys(b.comps));
      std::map<int, int> mine_to_brute, brute_to_mine;
      for (int e = 0; e < cx.num_edges(); ++e) {
        const int bc = b.node_comp[static_cast<std::size_t>(e)];
        if (bc < 0) continue;
        const int mc = nc[static_cast<std::size_t>(loft::detail::surface_node(cx, L.data(), e, i))];
        REQUIRE(mc >= 0);
        REQUIRE(mine_to_brute.emplace(mc, bc).first->second == bc);
        REQUIRE(brute_to_mine.emplace(bc, mc).first->second == mc);
        REQUIRE(key(comps[static_cast<std::size_t>(mc)]) ==
                key(b.comps[static_cast<std::size_t>(bc)]));
      }
    }
    // Floods at a few vertices: exactly the brute-force components meeting the star.
    for (int trial = 0; trial < 4; ++trial) {
      const int v = static_cast<int>(rng() % static_cast<unsigned>(cx.num_vertices()));
      std::set<int> meet;
      const auto star = cx.star(v);
      for (const int* p = star.first; p != star.second; ++p)
        for (int k = 0; k <= cx.simplex_dimension(); ++k) {
          const int u = cx.vertex(*p, k);
          if (!k3 && L(u) == i) meet.insert(b.node_comp[static_cast<std::size_t>(u)]);
          if (k3 && u != v && (L(u) == i) != (L(v) == i))
            for (int e = 0; e < cx.num_edges(); ++e)
              if ((cx.edge(e)[0] == u && cx.edge(e)[1] == v) ||
                  (cx.edge(e)[0] == v && cx.edge(e)[1] == u))
                meet.insert(b.node_comp[static_cast<std::size_t>(e)]);
        }
      std::vector<loft::TopologyComponent> expect;
      for (int c : meet) expect.push_back(b.comps[static_cast<std::size_t>(c)]);
      std::vector<loft::TopologyComponent> got;
      REQUIRE(inc.flood(L.data(), v, i, 1 << 30, got));
      CHECK(keys(got) == keys(expect));
      // The open flood with min_open large enough to finish everything gives the same.
      bool open = true;
      REQUIRE(inc.flood_open(L.data(), v, i, 1 << 30, 1 << 30, got, open));
      CHECK_FALSE(open);
      CHECK(keys(got) == keys(expect));
    }
  }
  return checked;
}
// 12 random labellings (uniform and blocky, 2 to 4 labels) of the complex of `mesh`, checked by
// check_labelling; counts the region components with holes into `with_holes`.
template <class Mesh>
int check_trials(const Mesh& mesh, const Eigen::MatrixXd& V, double p, std::mt19937& rng,
                 int& with_holes) {
  const loft::SimplicialComplex cx(mesh);
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 2 + trial % 3;
    const Eigen::VectorXi L =
        trial % 2 ? random_labels(cx.num_vertices(), n, rng) : blocky_labels(V, n, p, rng);
    checked += check_labelling(cx, L, n, true, rng);
    for (const auto& comps : loft::label_topology(cx, L, n).labels)
      for (const auto& c : comps) with_holes += c.holes > 0;
  }
  return checked;
}
}  // namespace one_count

using one_count::check_labelling;
using one_count::check_trials;
using one_count::random_labels;

TEST_CASE("one count K=3: random labellings of small grids equal the brute-force surfaces",
          "[topology]") {
  std::mt19937 rng(31);
  int checked = 0, with_holes = 0;
  for (const auto& dims :
       {std::array<int, 3>{2, 2, 2}, std::array<int, 3>{3, 2, 4}, std::array<int, 3>{4, 4, 4}}) {
    auto g = loft::grid_tetrahedralization<double>(
        dims[0], dims[1], dims[2], Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
    loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
    checked += check_trials(mesh, g.V, 0.15, rng, with_holes);
  }
  CHECK(checked > 100);
  CHECK(with_holes == 0);  // holes are a K = 2 count
}

TEST_CASE("one count K=3: a box with random tetrahedra removed (irregular boundary)",
          "[topology]") {
  std::mt19937 rng(32);
  auto g = loft::grid_tetrahedralization<double>(4, 3, 3, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<int> keep;
    for (int s = 0; s < static_cast<int>(g.S.rows()); ++s)
      if (rng() % 4 != 0) keep.push_back(s);
    Eigen::MatrixXi S(static_cast<Eigen::Index>(keep.size()), 4);
    for (std::size_t k = 0; k < keep.size(); ++k)
      S.row(static_cast<Eigen::Index>(k)) = g.S.row(keep[k]);
    // Drop unused vertices so every vertex is in the complex.
    std::vector<int> remap(static_cast<std::size_t>(g.V.rows()), -1);
    int nv = 0;
    for (Eigen::Index r = 0; r < S.rows(); ++r)
      for (int k = 0; k < 4; ++k) {
        int& m = remap[static_cast<std::size_t>(S(r, k))];
        if (m < 0) m = nv++;
        S(r, k) = m;
      }
    Eigen::MatrixXd V(nv, 3);
    for (std::size_t v = 0; v < remap.size(); ++v)
      if (remap[v] >= 0) V.row(remap[v]) = g.V.row(static_cast<Eigen::Index>(v));
    loft::SimplexMesh<double, 3, 3> mesh(V, S);
    const loft::SimplicialComplex cx(mesh);
    const int n = 2 + trial % 2;
    checked += check_labelling(cx, random_labels(cx.num_vertices(), n, rng), n, false, rng);
  }
  CHECK(checked > 20);
}

TEST_CASE("one count K=2: random labellings of small grids equal the brute-force regions",
          "[topology]") {
  std::mt19937 rng(33);
  int checked = 0, with_holes = 0;
  for (const auto& dims :
       {std::array<int, 2>{2, 2}, std::array<int, 2>{5, 3}, std::array<int, 2>{7, 7}}) {
    auto g = loft::grid_triangulation<double>(dims[0], dims[1], Eigen::Vector2d(-1, -1),
                                              Eigen::Vector2d(1, 1));
    loft::SimplexMesh<double, 2, 2> mesh(g.V, g.S);
    checked += check_trials(mesh, g.V, 0.2, rng, with_holes);
  }
  CHECK(checked > 100);
  CHECK(with_holes > 0);  // the brute force saw regions with holes
}

TEST_CASE("flood_open rejects a negative min_open", "[topology]") {
  auto g = loft::grid_tetrahedralization<double>(2, 2, 2, Eigen::Vector3d(-1, -1, -1),
                                                 Eigen::Vector3d(1, 1, 1));
  loft::SimplexMesh<double, 3, 3> mesh(g.V, g.S);
  const loft::SimplicialComplex cx(mesh);
  loft::detail::IncrementalTopology inc(cx);
  Eigen::VectorXi L = Eigen::VectorXi::Zero(cx.num_vertices());
  L(0) = 1;
  std::vector<loft::TopologyComponent> out;
  bool open = false;
  CHECK_THROWS_AS(inc.flood_open(L.data(), 0, 1, 100, -1, out, open), loft::InvalidInput);
  CHECK(inc.flood_open(L.data(), 0, 1, 100, 0, out, open));
  CHECK_THROWS_AS(inc.update(L.data(), 0, 1, 0, 1, out, 100), loft::LogicError);
}
