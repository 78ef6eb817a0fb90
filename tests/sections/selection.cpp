// CandidateSelection (dissertation 2.4.2, 2.5): exhaustive search over all candidate
// combinations on random synthetic instances, with an independent topology of the assembled
// surfaces (an explicit cell complex per label); pins; closest topologies; a ring torus.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "candidates_fixture.hpp"
#include "loft/sections/candidates.hpp"
#include "loft/sections/candidates_io.hpp"
#include "loft/sections/cell_field.hpp"
#include "loft/sections/frontier.hpp"
#include "loft/sections/mesh_labels.hpp"
#include "loft/sections/selection.hpp"

namespace selection_test {

// ---- a synthetic instance: columns of cells, labels from balls, frontier and loops ----------
struct Instance {
  loft::FrontierNetwork net;
  std::vector<loft::CellCandidates> cells;
};

struct Ball {
  double x, y, z, r;
  int label;
};

// Cells are the NX x NY columns of the box [0, NX w] x [0, NY w] x [0, H] cut by the planes
// x = i w and y = j w; the plane vertices (integer lattice) are labelled by the first ball
// containing them (0 on the box). The frontier on each face is built on its triangulated lattice
// (squares split along (u, z)-(u+1, z+1)): an edge node per bichromatic lattice edge, a junction
// per three-label triangle; points are the edge nodes on the vertical lines (shared by the faces
// around a line) and the junctions; segments are the chains between points. Loops per cell and
// label chain the cell's segments at their points.
inline Instance columns(int NX, int NY, int w, int H, const std::vector<Ball>& balls) {
  Instance in;
  const int X = NX * w, Y = NY * w;
  const auto label = [&](int x, int y, int z) {
    if (x == 0 || x == X || y == 0 || y == Y || z == 0 || z == H) return 0;
    for (const Ball& b : balls)
      if ((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) + (z - b.z) * (z - b.z) < b.r * b.r)
        return b.label;
    return 0;
  };
  using P3 = std::array<int, 3>;
  std::map<std::pair<P3, P3>, int> line_point;  // lattice edge on a vertical line -> point id
  struct Face {
    int neg, pos;
    std::vector<int> segs;
  };
  std::vector<Face> faces;
  // faces: on x = i w between cells (i-1, j) and (i, j); on y = j w between (i, j-1) and (i, j)
  for (int dir = 0; dir < 2; ++dir)
    for (int a = 1; a < (dir == 0 ? NX : NY); ++a)
      for (int b = 0; b < (dir == 0 ? NY : NX); ++b) {
        Face f;
        f.neg = dir == 0 ? (a - 1) * NY + b : b * NY + (a - 1);
        f.pos = dir == 0 ? a * NY + b : b * NY + a;
        const int fid = static_cast<int>(faces.size());
        const auto pt = [&](int u, int z) -> P3 {
          return dir == 0 ? P3{{a * w, b * w + u, z}} : P3{{b * w + u, a * w, z}};
        };
        const auto lab = [&](const P3& p) { return label(p[0], p[1], p[2]); };
        // nodes: edges keyed by their two lattice points; junction triangles
        std::map<std::pair<P3, P3>, int> edge_node;
        std::vector<std::array<int, 2>> node_labels;
        std::vector<int> node_point;  // global point id or -1 (interior edge node)
        std::vector<std::vector<int>> adj;
        const auto node_of_edge = [&](P3 p, P3 q) {
          if (q < p) std::swap(p, q);
          auto it = edge_node.find({p, q});
          if (it != edge_node.end()) return it->second;
          const int id = static_cast<int>(node_labels.size());
          edge_node[{p, q}] = id;
          int la = lab(p), lb = lab(q);
          node_labels.push_back({{std::min(la, lb), std::max(la, lb)}});
          int point = -1;
          const bool on_line =
              dir == 0 ? (p[1] % w == 0 && q[1] == p[1]) : (p[0] % w == 0 && q[0] == p[0]);
          if (on_line) {
            auto lp = line_point.find({p, q});
            if (lp == line_point.end()) {
              loft::FrontierPoint fp;
              fp.edge = 0;
              lp = line_point.emplace(std::make_pair(p, q), static_cast<int>(in.net.points.size()))
                       .first;
              in.net.points.push_back(fp);
            }
            point = lp->second;
          }
          node_point.push_back(point);
          adj.emplace_back();
          return id;
        };
        for (int u = 0; u < w; ++u)
          for (int z = 0; z < H; ++z) {
            const P3 p00 = pt(u, z), p10 = pt(u + 1, z), p01 = pt(u, z + 1), p11 = pt(u + 1, z + 1);
            for (const std::array<P3, 3>& t :
                 {std::array<P3, 3>{{p00, p10, p11}}, std::array<P3, 3>{{p00, p11, p01}}}) {
              const int l0 = lab(t[0]), l1 = lab(t[1]), l2 = lab(t[2]);
              std::vector<int> bich;
              for (int e = 0; e < 3; ++e)
                if (lab(t[std::size_t(e)]) != lab(t[std::size_t((e + 1) % 3)]))
                  bich.push_back(node_of_edge(t[std::size_t(e)], t[std::size_t((e + 1) % 3)]));
              if (bich.empty()) continue;
              if (l0 != l1 && l1 != l2 && l0 != l2) {  // junction
                const int j = static_cast<int>(node_labels.size());
                node_labels.push_back({{-1, -1}});
                loft::FrontierPoint fp;
                fp.face = fid;
                node_point.push_back(static_cast<int>(in.net.points.size()));
                in.net.points.push_back(fp);
                adj.emplace_back();
                for (int e : bich) {
                  adj[std::size_t(j)].push_back(e);
                  adj[std::size_t(e)].push_back(j);
                }
              } else {
                adj[std::size_t(bich[0])].push_back(bich[1]);
                adj[std::size_t(bich[1])].push_back(bich[0]);
              }
            }
          }
        // chains between points
        const int nn = static_cast<int>(adj.size());
        std::set<std::pair<int, int>> used;  // directed dual edges
        const auto add_segment = [&](int start_node, int first) {
          loft::FrontierSegment s;
          s.face = fid;
          s.start = node_point[std::size_t(start_node)];
          int prev = start_node, cur = first;
          used.insert({prev, cur});
          const std::array<int, 2> labs = node_labels[std::size_t(start_node)][0] >= 0
                                              ? node_labels[std::size_t(start_node)]
                                              : node_labels[std::size_t(first)];
          while (node_point[std::size_t(cur)] < 0) {
            const auto& a2 = adj[std::size_t(cur)];
            const int nxt = a2[0] == prev ? a2[1] : a2[0];
            prev = cur;
            cur = nxt;
            used.insert({prev, cur});
          }
          used.insert({cur, prev});
          s.end = node_point[std::size_t(cur)];
          s.labels = labs;
          f.segs.push_back(static_cast<int>(in.net.segments.size()));
          in.net.segments.push_back(s);
        };
        for (int v = 0; v < nn; ++v) {
          if (node_point[std::size_t(v)] < 0) continue;
          for (int u2 : adj[std::size_t(v)])
            if (!used.count({v, u2})) add_segment(v, u2);
        }
        std::vector<char> seen(std::size_t(nn), 0);
        for (const auto& e : used) {
          seen[std::size_t(e.first)] = 1;
          seen[std::size_t(e.second)] = 1;
        }
        for (int v = 0; v < nn; ++v) {
          if (seen[std::size_t(v)] || node_point[std::size_t(v)] >= 0) continue;
          loft::FrontierSegment s;  // a closed curve inside the face
          s.face = fid;
          s.closed = true;
          s.labels = node_labels[std::size_t(v)];
          int prev = -1, cur = v;
          do {
            seen[std::size_t(cur)] = 1;
            const auto& a2 = adj[std::size_t(cur)];
            const int nxt = prev < 0 || a2[0] != prev ? a2[0] : a2[1];
            prev = cur;
            cur = nxt;
          } while (cur != v);
          f.segs.push_back(static_cast<int>(in.net.segments.size()));
          in.net.segments.push_back(s);
        }
        faces.push_back(f);
      }
  // cells: labels on the boundary, loops per label
  for (int c = 0; c < NX * NY; ++c) {
    const int ci = c / NY, cj = c % NY;
    loft::CellCandidates cc;
    cc.cell = c;
    std::set<int> labs{0};  // the box faces
    for (int x = ci * w; x <= (ci + 1) * w; ++x)
      for (int y = cj * w; y <= (cj + 1) * w; ++y)
        for (int z = 0; z <= H; ++z)
          if (x == ci * w || x == (ci + 1) * w || y == cj * w || y == (cj + 1) * w)
            labs.insert(label(x, y, z));
    cc.labels.assign(labs.begin(), labs.end());
    std::vector<int> segs;
    for (const Face& f : faces)
      if (f.neg == c || f.pos == c) segs.insert(segs.end(), f.segs.begin(), f.segs.end());
    for (int k = 0; k < cc.num_labels(); ++k) {
      const int L = cc.labels[std::size_t(k)];
      std::vector<int> mine;
      for (int s : segs)
        if (in.net.segments[std::size_t(s)].labels[0] == L ||
            in.net.segments[std::size_t(s)].labels[1] == L)
          mine.push_back(s);
      std::map<int, std::vector<int>> at;  // point -> segments (once per end)
      for (int s : mine) {
        const auto& sg = in.net.segments[std::size_t(s)];
        if (sg.closed) continue;
        at[sg.start].push_back(s);
        at[sg.end].push_back(s);
      }
      std::set<int> done;
      for (int s0 : mine) {
        if (done.count(s0)) continue;
        loft::CellLoop loop;
        loop.label = k;
        const auto& sg0 = in.net.segments[std::size_t(s0)];
        if (sg0.closed) {
          loop.segments = std::vector<int>{s0};
          done.insert(s0);
          cc.loops.push_back(loop);
          continue;
        }
        int s = s0, p = sg0.end;
        while (true) {
          done.insert(s);
          loop.segments.push_back(s);
          const auto& ends = at[p];
          REQUIRE(ends.size() == 2);
          const int t = ends[0] == s ? ends[1] : ends[0];
          if (t == s0) break;
          const auto& st = in.net.segments[std::size_t(t)];
          p = st.start == p ? st.end : st.start;
          s = t;
        }
        cc.loops.push_back(loop);
      }
    }
    in.cells.push_back(cc);
  }
  return in;
}

// Random candidates: per label a random grouping of its loops into patches, genus 0 (or 1 with
// probability `p1`), integer scores; distinct groupings only, ranked by score.
inline void random_candidates(Instance& in, std::mt19937& rng, int max_cand, double p1 = 0.15) {
  for (auto& cc : in.cells) {
    cc.candidates.clear();
    if (cc.single_label()) continue;
    const int want = 1 + int(rng() % unsigned(max_cand));
    std::set<std::vector<std::vector<int>>> seen;
    std::vector<loft::CellCandidate> cs;
    for (int tries = 0; tries < 40 && int(cs.size()) < want; ++tries) {
      loft::CellCandidate cand;
      cand.patches.resize(std::size_t(cc.num_labels()));
      std::vector<std::vector<int>> ident;
      for (int k = 0; k < cc.num_labels(); ++k) {
        std::vector<int> loops;
        for (int l = 0; l < int(cc.loops.size()); ++l)
          if (cc.loops[std::size_t(l)].label == k) loops.push_back(l);
        const int nl = int(loops.size());
        std::vector<int> grp(static_cast<std::size_t>(nl));
        for (int i = 0; i < nl; ++i) grp[std::size_t(i)] = int(rng() % unsigned(std::max(1, nl)));
        std::map<int, loft::CandidatePatch> by;
        for (int i = 0; i < nl; ++i) by[grp[std::size_t(i)]].loops.push_back(loops[std::size_t(i)]);
        std::vector<loft::CandidatePatch> ps;
        for (auto& e : by) {
          const int g = std::uniform_real_distribution<double>(0, 1)(rng) < p1 ? 1 : 0;
          e.second.euler = 2 - 2 * g - int(e.second.loops.size());
          ps.push_back(e.second);
        }
        std::sort(ps.begin(), ps.end(),
                  [](const auto& a, const auto& b) { return a.loops < b.loops; });
        for (const auto& p : ps) {
          std::vector<int> id = p.loops;
          id.push_back(p.euler);
          id.push_back(-100 - k);
          ident.push_back(id);
        }
        cand.patches[std::size_t(k)] = ps;
      }
      if (!seen.insert(ident).second) continue;
      cand.score = double(rng() % 10);
      cs.push_back(cand);
    }
    std::stable_sort(cs.begin(), cs.end(),
                     [](const auto& a, const auto& b) { return a.score > b.score; });
    for (std::size_t r = 0; r < cs.size(); ++r) cs[r].rank = int(r);
    cc.candidates = cs;
  }
}

// ---- independent topology: an explicit cell complex per label --------------------------------
// Vertices: points, a midpoint per open segment, three per closed segment, one per patch. Edges:
// two per open segment, three per closed one, per patch one spoke to each of its loops and 2g
// handle loops. Faces: one per patch (glued along spoke, loop, spoke^-1, ..., handles). Components
// by union-find over vertices along the edges; genus (2 - V + E - F) / 2 per component.
inline std::vector<std::vector<int>> brute_topology(const Instance& in,
                                                    const std::vector<int>& picks, int num_labels) {
  std::vector<std::vector<int>> out(static_cast<std::size_t>(num_labels));
  const int np = int(in.net.points.size()), ns = int(in.net.segments.size());
  for (int L = 0; L < num_labels; ++L) {
    // vertex ids: points [0, np), segment vertices np + 3 s + {0,1,2}, patches after
    std::vector<std::array<int, 2>> edges;   // (u, v) incl. loops
    std::set<std::array<int, 3>> seg_edges;  // dedup of segment edges (segment, index)
    std::set<int> verts;
    int faces = 0;
    int next_vertex = np + 3 * ns;
    std::vector<int> patch_vertex;
    const auto seg_vertex = [&](int s, int i) { return np + 3 * s + i; };
    for (std::size_t c = 0; c < in.cells.size(); ++c) {
      const auto& cc = in.cells[c];
      const int k = cc.local_label(L);
      if (k < 0 || picks[c] < 0) continue;
      for (const auto& patch : cc.candidates[std::size_t(picks[c])].patches[std::size_t(k)]) {
        const int v = next_vertex++;
        verts.insert(v);
        ++faces;
        const int b = int(patch.loops.size());
        const int g = (2 - patch.euler - b) / 2;
        for (int l : patch.loops) {
          const auto& loop = cc.loops[std::size_t(l)];
          int first = -1;
          for (int s : loop.segments) {
            const auto& sg = in.net.segments[std::size_t(s)];
            if (sg.closed) {
              for (int i = 0; i < 3; ++i) {
                verts.insert(seg_vertex(s, i));
                if (seg_edges.insert(std::array<int, 3>{{s, i, 0}}).second)
                  edges.push_back({{seg_vertex(s, i), seg_vertex(s, (i + 1) % 3)}});
              }
              if (first < 0) first = seg_vertex(s, 0);
            } else {
              verts.insert(sg.start);
              verts.insert(sg.end);
              verts.insert(seg_vertex(s, 0));
              if (seg_edges.insert(std::array<int, 3>{{s, 0, 0}}).second)
                edges.push_back({{sg.start, seg_vertex(s, 0)}});
              if (seg_edges.insert(std::array<int, 3>{{s, 1, 0}}).second)
                edges.push_back({{seg_vertex(s, 0), sg.end}});
              if (first < 0) first = sg.start;
            }
          }
          edges.push_back({{v, first}});  // spoke
        }
        for (int h = 0; h < 2 * g; ++h) edges.push_back({{v, v}});
        patch_vertex.push_back(v);
      }
      // closed components inside the cell: one vertex, 2g handle loops, one face each
      for (int g : cc.candidates[std::size_t(picks[c])].closed_of(k)) {
        const int v = next_vertex++;
        verts.insert(v);
        ++faces;
        for (int h = 0; h < 2 * g; ++h) edges.push_back({{v, v}});
        patch_vertex.push_back(v);
      }
    }
    std::map<int, int> parent;
    for (int v : verts) parent[v] = v;
    std::function<int(int)> find = [&](int x) {
      return parent[x] == x ? x : parent[x] = find(parent[x]);
    };
    for (const auto& e : edges) parent[find(e[0])] = find(e[1]);
    std::map<int, int> chi;
    for (int v : verts) chi[find(v)] += 1;
    for (const auto& e : edges) chi[find(e[0])] -= 1;
    for (int v : patch_vertex) chi[find(v)] += 1;
    for (const auto& e : chi) out[std::size_t(L)].push_back((2 - e.second) / 2);
    std::sort(out[std::size_t(L)].begin(), out[std::size_t(L)].end());
  }
  return out;
}

// Distance by brute force: pad both with absent (-2 here) to the same size, try every matching.
inline int brute_distance(const std::vector<int>& a, const std::vector<int>& t) {
  const std::size_t n = std::max(a.size(), t.size());
  std::vector<int> A = a, T = t;
  A.resize(n, -2);
  T.resize(n, -2);
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  int best = 1 << 30;
  do {
    int c = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const int x = A[i], y = T[std::size_t(perm[i])];
      if (x == -2 && y == -2) continue;
      if (x == -2)
        c += y == -1 ? 1 : 1 + y;
      else if (y == -2)
        c += 1 + x;
      else if (y == -1)
        c += 0;
      else
        c += std::abs(x - y);
    }
    best = std::min(best, c);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

struct Combo {
  std::vector<int> picks;
  double score;
  std::vector<std::vector<int>> topo;
};

inline std::vector<Combo> all_combos(const Instance& in, int num_labels) {
  std::vector<Combo> out;
  std::vector<int> picks(in.cells.size(), -1);
  std::function<void(std::size_t, double)> rec = [&](std::size_t c, double s) {
    if (c == in.cells.size()) {
      out.push_back({picks, s, brute_topology(in, picks, num_labels)});
      return;
    }
    const auto& cc = in.cells[c];
    if (cc.single_label()) {
      picks[c] = -1;
      rec(c + 1, s);
      return;
    }
    for (std::size_t r = 0; r < cc.candidates.size(); ++r) {
      picks[c] = int(r);
      rec(c + 1, s + cc.candidates[r].score);
    }
  };
  rec(0, 0);
  return out;
}

inline int combo_distance(const Combo& cb, const loft::TopologyConstraints& tc) {
  int d = 0;
  for (const auto& c : tc.labels) d += brute_distance(cb.topo[std::size_t(c.label)], c.genera);
  return d;
}

// ---- tests (inside the namespace: the test executable is a unity build) --------------------

TEST_CASE("selection: exhaustive search on random column instances", "[sections][selection]") {
  std::mt19937 rng(12345);
  int instances = 0, feasible_runs = 0, infeasible_runs = 0, pinned_runs = 0, with_points = 0,
      closed_checked = 0;
  for (int trial = 0; trial < 120 && instances < 40; ++trial) {
    const int NX = 2 + int(rng() % 2), NY = 2 + int(rng() % 2);
    std::vector<Ball> balls;
    const int nb = 2 + int(rng() % 3);
    for (int b = 0; b < nb; ++b) {
      std::uniform_real_distribution<double> ux(1, NX * 4 - 1), uy(1, NY * 4 - 1), uz(1.5, 4.5),
          ur(1.2, 2.8);
      balls.push_back({ux(rng), uy(rng), uz(rng), ur(rng), 1 + int(rng() % 3)});
    }
    Instance in = columns(NX, NY, 4, 6, balls);
    random_candidates(in, rng, NX * NY > 6 ? 2 : 3, trial % 3 == 0 ? 0.35 : 0.15);
    double combos = 1;
    for (const auto& cc : in.cells) combos *= std::max<std::size_t>(1, cc.candidates.size());
    if (combos > 600 || in.net.segments.empty()) continue;
    ++instances;
    bool pts = false;
    for (const auto& s : in.net.segments) pts |= !s.closed;
    with_points += pts;
    loft::CandidateSelection sel(in.net, in.cells);
    const int nl = sel.num_labels();
    const auto combos_all = all_combos(in, nl);
    // unconstrained: best per cell, and topology() agrees with the explicit complex
    {
      const auto res = sel.solve({});
      double best = 0;
      for (const auto& cc : in.cells)
        if (!cc.single_label()) {
          double m = -1e300;
          for (const auto& c : cc.candidates) m = std::max(m, c.score);
          best += m;
        }
      CHECK(res.constraints_met);
      CHECK(res.score == best);
      const auto topo = brute_topology(in, res.picks, nl);
      for (int l = 0; l < nl; ++l) CHECK(res.labels[std::size_t(l)].genera == topo[std::size_t(l)]);
      for (const auto& cb : combos_all) {  // topology() on every combination
        const auto t = sel.topology(cb.picks);
        for (int l = 0; l < nl; ++l) REQUIRE(t[std::size_t(l)].genera == cb.topo[std::size_t(l)]);
      }
    }
    // constraint sets: exact topologies of random combinations (with free entries), two labels,
    // random ones (often infeasible); some with a pin
    for (int set = 0; set < 6; ++set) {
      loft::TopologyConstraints tc;
      const int nlab = 1 + int(rng() % 2);
      for (int q = 0; q < nlab; ++q) {
        const int L = int(rng() % unsigned(nl));
        loft::LabelConstraint lc;
        lc.label = L;
        if (set < 3) {
          lc.genera = combos_all[rng() % combos_all.size()].topo[std::size_t(L)];
          if (lc.genera.empty()) lc.genera.push_back(0);
          if (rng() % 3 == 0) lc.genera[rng() % lc.genera.size()] = -1;
        } else {
          const int cnt = 1 + int(rng() % 2);
          for (int i = 0; i < cnt; ++i) lc.genera.push_back(int(rng() % 3) - 1);
        }
        tc.set(lc);
      }
      std::vector<loft::CellPin> pins;
      std::vector<int> pin_rank(in.cells.size(), -1);
      if (set % 2 == 1) {
        const std::size_t c = rng() % in.cells.size();
        if (!in.cells[c].single_label()) {
          pins.push_back({in.cells[c].cell, int(rng() % in.cells[c].candidates.size())});
          pin_rank[c] = pins[0].rank;
          ++pinned_runs;
        }
      }
      const auto res = sel.solve(tc, pins);
      // brute force
      int dmin = 1 << 30;
      double best = -1e300;
      for (const auto& cb : combos_all) {
        bool ok = true;
        for (std::size_t c = 0; c < in.cells.size(); ++c)
          ok &= pin_rank[c] < 0 || cb.picks[c] == pin_rank[c];
        if (!ok) continue;
        const int d = combo_distance(cb, tc);
        if (d < dmin || (d == dmin && cb.score > best)) {
          dmin = d;
          best = cb.score;
        }
      }
      INFO("trial " << trial << " set " << set);
      CHECK(res.constraints_met == (dmin == 0));
      CHECK(res.distance == dmin);
      CHECK(res.score == best);
      CHECK(!res.truncated);
      for (std::size_t c = 0; c < in.cells.size(); ++c)
        if (pin_rank[c] >= 0) CHECK(res.picks[c] == pin_rank[c]);
      // the picks really have that score and distance (independent topology)
      Combo mine{res.picks, 0, brute_topology(in, res.picks, nl)};
      double s = 0;
      for (std::size_t c = 0; c < in.cells.size(); ++c)
        if (res.picks[c] >= 0) s += in.cells[c].candidates[std::size_t(res.picks[c])].score;
      CHECK(s == best);
      CHECK(combo_distance(mine, tc) == dmin);
      if (dmin == 0) {
        ++feasible_runs;
        CHECK(res.closest.empty());
      } else {
        ++infeasible_runs;
        REQUIRE(!res.closest.empty());
        CHECK(res.closest[0].distance == dmin);
        CHECK(res.closest[0].score == best);
        // every reported topology is reachable with its score and distance, best first
        for (std::size_t i = 0; i < res.closest.size(); ++i) {
          const auto& ct = res.closest[i];
          Combo cb{ct.picks, 0, brute_topology(in, ct.picks, nl)};
          CHECK(combo_distance(cb, tc) == ct.distance);
          for (const auto& ls : ct.labels) CHECK(ls.genera == cb.topo[std::size_t(ls.label)]);
          if (i > 0) CHECK(ct.distance >= res.closest[i - 1].distance);
        }
        // the number of distinct closest topologies (constrained labels) matches
        std::set<std::vector<std::vector<int>>> tops;
        for (const auto& cb : combos_all) {
          bool ok = true;
          for (std::size_t c = 0; c < in.cells.size(); ++c)
            ok &= pin_rank[c] < 0 || cb.picks[c] == pin_rank[c];
          if (!ok || combo_distance(cb, tc) != dmin) continue;
          std::vector<std::vector<int>> t;
          for (const auto& c : tc.labels) t.push_back(cb.topo[std::size_t(c.label)]);
          tops.insert(t);
        }
        std::size_t at_min = 0;
        for (const auto& ct : res.closest) at_min += ct.distance == dmin;
        CHECK(at_min == std::min<std::size_t>(tops.size(), 8));
      }
    }
    // the same instance with closed components (fallbacks with islands or cavities) in about a
    // quarter of the candidates: topology() and the optimum against the explicit complex
    {
      std::mt19937 rng2(unsigned(trial) + 777u);
      Instance cl = in;
      for (auto& cc : cl.cells)
        for (auto& cand : cc.candidates) {
          if (rng2() % 4 != 0) continue;
          cand.fallback = true;
          cand.closed_genera.assign(std::size_t(cc.num_labels()), {});
          const int n = 1 + int(rng2() % 2);
          for (int q = 0; q < n; ++q)
            cand.closed_genera[rng2() % unsigned(cc.num_labels())].push_back(int(rng2() % 2));
          for (auto& g : cand.closed_genera) std::sort(g.begin(), g.end());
        }
      loft::CandidateSelection s2(cl.net, cl.cells);
      const auto combos2 = all_combos(cl, nl);
      for (const auto& cb : combos2) {
        const auto t = s2.topology(cb.picks);
        for (int l = 0; l < nl; ++l) REQUIRE(t[std::size_t(l)].genera == cb.topo[std::size_t(l)]);
      }
      for (int set = 0; set < 3; ++set) {
        loft::TopologyConstraints tc;
        const int L = int(rng2() % unsigned(nl));
        loft::LabelConstraint lc;
        lc.label = L;
        lc.genera = combos2[rng2() % combos2.size()].topo[std::size_t(L)];
        if (lc.genera.empty()) lc.genera.push_back(0);
        tc.set(lc);
        int dmin = 1 << 30;
        double best = -1e300;
        for (const auto& cb : combos2) {
          const int d = combo_distance(cb, tc);
          if (d < dmin || (d == dmin && cb.score > best)) {
            dmin = d;
            best = cb.score;
          }
        }
        const auto res = s2.solve(tc);
        INFO("closed variant, trial " << trial << " set " << set);
        CHECK(res.constraints_met == (dmin == 0));
        CHECK(res.distance == dmin);
        CHECK(res.score == best);
        Combo mine{res.picks, 0, brute_topology(cl, res.picks, nl)};
        CHECK(combo_distance(mine, tc) == dmin);
      }
      ++closed_checked;
    }
  }
  CHECK(instances >= 35);
  CHECK(closed_checked >= 30);
  CHECK(with_points >= 25);
  CHECK(feasible_runs >= 60);
  CHECK(infeasible_runs >= 40);
  CHECK(pinned_runs >= 40);
}

// A ring of n cells; the face between cell i and i + 1 (mod n) holds one closed curve (a disk
// of label 1 in label 0). Each cell has a tube candidate (both loops of each label in one
// annulus) and a caps candidate (two disks per label).
inline Instance ring(int n, const std::vector<double>& tube, const std::vector<double>& caps) {
  Instance in;
  for (int i = 0; i < n; ++i) {
    loft::FrontierSegment s;
    s.face = i;
    s.labels = {{0, 1}};
    s.closed = true;
    in.net.segments.push_back(s);
  }
  for (int i = 0; i < n; ++i) {
    loft::CellCandidates cc;
    cc.cell = i;
    cc.labels = std::vector<int>{0, 1};
    const int a = (i + n - 1) % n, b = i;  // the faces before and after
    cc.loops = {{0, {a}}, {0, {b}}, {1, {a}}, {1, {b}}};
    loft::CellCandidate t, c;
    t.patches = {{{{0, 1}, 0}}, {{{2, 3}, 0}}};
    c.patches = {{{{0}, 1}, {{1}, 1}}, {{{2}, 1}, {{3}, 1}}};
    t.score = tube[std::size_t(i)];
    c.score = caps[std::size_t(i)];
    if (t.score >= c.score) {
      t.rank = 0, c.rank = 1;
      cc.candidates = {t, c};
    } else {
      c.rank = 0, t.rank = 1;
      cc.candidates = {c, t};
    }
    in.cells.push_back(cc);
  }
  return in;
}

inline loft::TopologyConstraints constrain(const std::string& a, const std::string& b = "") {
  loft::TopologyConstraints tc;
  for (const std::string& s : {a, b}) {
    if (s.empty()) continue;
    const auto eq = s.find('=');
    loft::LabelConstraint c;
    c.label = std::stoi(s.substr(0, eq));
    std::string rest = s.substr(eq + 1);
    std::size_t pos = 0;
    while (pos <= rest.size()) {
      const auto comma = rest.find(',', pos);
      c.genera.push_back(std::stoi(rest.substr(pos, comma - pos)));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    tc.set(c);
  }
  return tc;
}

// the rank of the tube candidate of cell i
inline int tube_rank(const Instance& in, int i) {
  return in.cells[std::size_t(i)].candidates[0].patches[1].size() == 1 ? 0 : 1;
}

TEST_CASE("selection: a ring of cells is a torus or, constrained to genus 0, breaks once",
          "[sections][selection]") {
  const std::vector<double> tube{10, 10, 10, 10, 10, 10}, caps{5, 5, 4, 7, 5, 6};
  const Instance in = ring(6, tube, caps);
  loft::CandidateSelection sel(in.net, in.cells);
  CHECK(sel.label_manifold(0));
  CHECK_THROWS_AS(sel.label_manifold(-1), loft::InvalidInput);
  CHECK_THROWS_AS(sel.label_manifold(sel.num_labels()), loft::InvalidInput);
  // unconstrained and genus 1: all tubes, label 1 (and 0) one torus
  for (const auto& tc : {loft::TopologyConstraints{}, constrain("1=1")}) {
    const auto r = sel.solve(tc);
    CHECK(r.constraints_met);
    CHECK(r.score == 60);
    for (int i = 0; i < 6; ++i) CHECK(r.picks[std::size_t(i)] == tube_rank(in, i));
    CHECK(r.labels[1].genera == std::vector<int>{1});
    CHECK(r.labels[0].genera == std::vector<int>{1});
  }
  // genus 0: one break, in the cell where caps lose least (cell 3: 10 - 7)
  const auto g0 = sel.solve(constrain("1=0"));
  CHECK(g0.constraints_met);
  CHECK(g0.score == 57);
  for (int i = 0; i < 6; ++i) CHECK((g0.picks[std::size_t(i)] == tube_rank(in, i)) == (i != 3));
  CHECK(g0.labels[1].genera == std::vector<int>{0});
  CHECK(g0.labels[0].genera == std::vector<int>{0});
  // two spheres: two breaks (cells 3 and 5)
  const auto two = sel.solve(constrain("1=0,0"));
  CHECK(two.constraints_met);
  CHECK(two.score == 53);
  CHECK(two.labels[1].genera == std::vector<int>{0, 0});
  for (int i = 0; i < 6; ++i)
    CHECK((two.picks[std::size_t(i)] == tube_rank(in, i)) == (i != 3 && i != 5));
  // any genus, one surface: the torus; both labels constrained
  CHECK(sel.solve(constrain("1=-1")).score == 60);
  CHECK(sel.solve(constrain("1=0", "0=0")).score == 57);
  CHECK(!sel.solve(constrain("1=0", "0=1")).constraints_met);
  // a pin moves the break (2.5): caps pinned in cell 0
  const int caps0 = 1 - tube_rank(in, 0);
  const auto pinned = sel.solve(constrain("1=0"), {{0, caps0}});
  CHECK(pinned.constraints_met);
  CHECK(pinned.score == 55);
  for (int i = 0; i < 6; ++i) CHECK((pinned.picks[std::size_t(i)] == tube_rank(in, i)) == (i != 0));
  // two pins that break twice cannot be one sphere: closest reported
  const auto pin2 = sel.solve(constrain("1=0"), {{0, caps0}, {2, 1 - tube_rank(in, 2)}});
  CHECK(!pin2.constraints_met);
  CHECK(pin2.distance == 1);  // two spheres vs one: one surface of genus 0 too many
  REQUIRE(!pin2.closest.empty());
  CHECK(pin2.closest[0].labels[0].genera == std::vector<int>{0, 0});
  CHECK(pin2.score == 10 * 4 + 5 + 4);
  // infeasible genus 2: the torus is the only topology within distance 1 (one sphere is at 2)
  const auto g2 = sel.solve(constrain("1=2"));
  CHECK(!g2.constraints_met);
  CHECK(g2.distance == 1);
  REQUIRE(g2.closest.size() == 1);
  CHECK(g2.closest[0].distance == 1);
  CHECK(g2.closest[0].labels[0].genera == std::vector<int>{1});
  CHECK(g2.closest[0].score == 60);
  // seven spheres: at most six (every cell caps), one missing sphere = distance 1
  const auto seven = sel.solve(constrain("1=0,0,0,0,0,0,0"));
  CHECK(!seven.constraints_met);
  CHECK(seven.distance == 1);
  CHECK(seven.score == 32);
  CHECK(seven.labels[1].genera == std::vector<int>(6, 0));
  CHECK(g2.picks == g2.closest[0].picks);
  // no topology within the distance limit: not met, nothing closest, the best picks
  {
    loft::SelectionParams near;
    near.max_distance = 1;
    const auto far = sel.solve(constrain("1=5"), {}, near);
    CHECK(!far.constraints_met);
    CHECK(far.closest.empty());
    CHECK(far.score == 60);
    CHECK(far.distance == 4);
  }
  // a fallback candidate is usable, and reported when picked
  {
    Instance fb = in;
    fb.cells[3].candidates[std::size_t(1 - tube_rank(in, 3))].fallback = true;
    loft::CandidateSelection s2(fb.net, fb.cells);
    CHECK(s2.solve(constrain("1=0")).fallback_cells == std::vector<int>{3});
    CHECK(s2.solve(constrain("1=1")).fallback_cells.empty());
  }
  // the memory guard: one state per step is not exact, and says so
  loft::SelectionParams few;
  few.max_states = 1;
  CHECK(sel.solve(constrain("1=0"), {}, few).truncated);
  CHECK(!g0.truncated);
  // new candidates for one cell (e.g. after scribbles): cell 5's caps become the cheapest break
  loft::CellCandidates c5 = in.cells[5];
  for (auto& c : c5.candidates)
    if (c.patches[1].size() == 2) c.score = 9.5;
  std::stable_sort(c5.candidates.begin(), c5.candidates.end(),
                   [](const auto& a, const auto& b) { return a.score > b.score; });
  for (std::size_t r = 0; r < c5.candidates.size(); ++r) c5.candidates[r].rank = int(r);
  sel.set_candidates(c5);
  const auto again = sel.solve(constrain("1=0"));
  CHECK(again.score == 59.5);
  CHECK(again.labels[1].genera == std::vector<int>{0});
  Instance fresh = in;
  fresh.cells[5] = c5;
  const auto ref = loft::CandidateSelection(fresh.net, fresh.cells).solve(constrain("1=0"));
  CHECK(ref.picks == again.picks);
  CHECK(ref.score == again.score);
}

TEST_CASE("selection: inconsistent input, pins and constraints are rejected by name",
          "[sections][selection]") {
  const std::vector<double> t(4, 2.0), c(4, 1.0);
  const Instance in = ring(4, t, c);
  const auto msg = [](const Instance& x) -> std::string {
    try {
      loft::CandidateSelection s(x.net, x.cells);
    } catch (const loft::InvalidInput& e) {
      return e.what();
    }
    return "";
  };
  CHECK(msg(in).empty());
  {  // a segment in one cell only: the surface would be open
    Instance x = in;
    x.net.segments.push_back(x.net.segments[0]);
    x.cells[0].loops[0].segments = std::vector<int>{4};
    x.cells[0].loops[2].segments = std::vector<int>{4};
    CHECK(msg(x).find("segment") != std::string::npos);
  }
  {  // a loop in no patch
    Instance x = in;
    x.cells[1].candidates[0].patches[0].pop_back();
    CHECK(msg(x).find("cell 1 candidate 0") != std::string::npos);
  }
  {  // Euler characteristic of the wrong parity
    Instance x = in;
    x.cells[2].candidates[0].patches[1][0].euler = -1;
    CHECK(msg(x).find("Euler") != std::string::npos);
  }
  {  // a loop whose segment lacks its label
    Instance x = in;
    x.net.segments[1].labels = {{0, 2}};
    CHECK(msg(x).find("does not carry label 1") != std::string::npos);
  }
  {  // open segments that do not close up
    Instance x = in;
    x.net.points.resize(3);
    x.net.segments[0].closed = false;
    x.net.segments[0].start = 0;
    x.net.segments[0].end = 1;
    CHECK(msg(x).find("not a closed loop") != std::string::npos);
  }
  {  // duplicate cell id
    Instance x = in;
    x.cells[1].cell = 0;
    CHECK(msg(x).find("twice") != std::string::npos);
  }
  loft::CandidateSelection sel(in.net, in.cells);
  CHECK_THROWS_AS(sel.solve({}, {{7, 0}}), loft::InvalidInput);
  CHECK_THROWS_AS(sel.solve({}, {{1, 2}}), loft::InvalidInput);
  CHECK_THROWS_AS(sel.solve({}, {{1, 0}, {1, 1}}), loft::InvalidInput);
  CHECK_THROWS_AS(sel.solve(constrain("2=0")), loft::InvalidInput);
  loft::TopologyConstraints wrong = constrain("1=0");
  wrong.num_labels = 3;
  CHECK_THROWS_AS(sel.solve(wrong), loft::InvalidInput);
  Instance other = in;
  other.cells[0].loops[0].segments = std::vector<int>{1};
  CHECK_THROWS_AS(sel.set_candidates(other.cells[0]), loft::InvalidInput);
  CHECK_THROWS_AS(sel.topology({0, 0, 0}), loft::InvalidInput);
}

TEST_CASE("selection: the cut torus of part 2 constrained to genus 1 and to genus 0",
          "[sections][selection]") {
  // the whole pipeline on a torus cut by three planes (as the part-2 gluing test)
  const auto torus =
      candidates_test::cell_case(candidates_test::torus_sections({0.42, 0.5, 0.58}), 20);
  const auto& net = torus.net;
  const auto& fields = torus.fields;
  const auto cells = loft::enumerate_cells(fields, net, loft::CandidateParams{});
  loft::CandidateSelection sel(net, cells);
  const auto g1 = sel.solve(constrain("1=1"));
  const auto g0 = sel.solve(constrain("1=0"));
  REQUIRE(g1.constraints_met);
  REQUIRE(g0.constraints_met);
  CHECK(g1.labels[1].genera == std::vector<int>{1});
  CHECK(g0.labels[1].genera == std::vector<int>{0});
  CHECK(g1.picks != g0.picks);
  // each is the best of its kind: exhaustive over the candidate combinations
  std::vector<int> pick(cells.size(), 0);
  double best1 = -1e300, best0 = -1e300;
  for (;;) {
    std::vector<int> p = pick;
    double s = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].single_label()) {
        p[c] = -1;
        continue;
      }
      s += cells[c].candidates[std::size_t(p[c])].score;
    }
    const auto t = sel.topology(p);
    if (t[1].genera == std::vector<int>{1}) best1 = std::max(best1, s);
    if (t[1].genera == std::vector<int>{0}) best0 = std::max(best0, s);
    std::size_t k = 0;
    while (k < cells.size() && ++pick[k] >= std::max<int>(1, int(cells[k].candidates.size())))
      pick[k++] = 0;
    if (k == cells.size()) break;
  }
  CHECK(g1.score == Approx(best1).epsilon(1e-12));
  CHECK(g0.score == Approx(best0).epsilon(1e-12));
}

namespace {
// The frontier of the pinch-point cases, no cells yet: the points p, q, r and the segments
// s0 p->q, s1 q->p, s2 p->r, s3 r->p between labels 0 and 1.
Instance pinch_instance() {
  Instance in;
  in.net.points.resize(3);  // p, q, r
  const int ends[4][2] = {{0, 1}, {1, 0}, {0, 2}, {2, 0}};
  for (const auto& e : ends) {
    loft::FrontierSegment s;
    s.labels = {{0, 1}};
    s.start = e[0];
    s.end = e[1];
    in.net.segments.push_back(s);
  }
  return in;
}
}  // namespace

TEST_CASE("selection: a pinch point (two wedge cycles) joins the surfaces that touch there",
          "[sections][selection]") {
  // two cells sharing four segments between labels 0 and 1: loops [s0 p->q, s1 q->p] and
  // [s2 p->r, s3 r->p] on both sides; the two loops touch at p only (not a manifold there)
  Instance in = pinch_instance();
  for (int c = 0; c < 2; ++c) {
    loft::CellCandidates cc;
    cc.cell = c;
    cc.labels = std::vector<int>{0, 1};
    cc.loops = {{0, {0, 1}}, {0, {2, 3}}, {1, {0, 1}}, {1, {2, 3}}};
    loft::CellCandidate disks, annulus;
    disks.patches = {{{{0}, 1}, {{1}, 1}}, {{{2}, 1}, {{3}, 1}}};
    annulus.patches = {{{{0, 1}, 0}}, {{{2, 3}, 0}}};
    disks.score = 1;
    disks.rank = 0;
    annulus.score = 0;
    annulus.rank = 1;
    cc.candidates = {disks, annulus};
    in.cells.push_back(cc);
  }
  loft::CandidateSelection sel(in.net, in.cells);
  CHECK(!sel.label_manifold(1));
  // one component each time (the pieces share p): chi = sum of patches - 4 segments + 3 points
  CHECK(sel.topology({0, 0})[1].euler == std::vector<int>{3});  // two spheres wedged at p
  CHECK(sel.topology({1, 0})[1].euler == std::vector<int>{1});
  CHECK(sel.topology({1, 1})[1].euler == std::vector<int>{-1});
  CHECK(brute_topology(in, {0, 0}, 2)[1].size() == 1);
  // the dynamic program sees the same: one surface; with the euler 3 surface best
  const auto r = sel.solve(constrain("1=-1"));
  CHECK(r.constraints_met);
  CHECK(r.picks == std::vector<int>{0, 0});
  CHECK(r.labels[1].euler == std::vector<int>{3});
  CHECK(!sel.solve(constrain("1=-1,-1")).constraints_met);  // never two surfaces
}

TEST_CASE("selection: a pinch point that stays on the front after its first cycle closes",
          "[sections][selection]") {
  // cells 0, 1 share [s0 p->q, s1 q->p]; cells 2, 3 share [s2 p->r, s3 r->p]: two spheres that
  // touch at p only. Once cells 0 and 1 are in the known volume, p is a front anchor of its own
  // (one wedge cycle complete, the other missing) that must join the second sphere.
  Instance in = pinch_instance();
  for (int c = 0; c < 4; ++c) {
    loft::CellCandidates cc;
    cc.cell = c;
    cc.labels = std::vector<int>{0, 1};
    const int a = c < 2 ? 0 : 2;
    cc.loops = {{0, {a, a + 1}}, {1, {a, a + 1}}};
    loft::CellCandidate disk, handle;  // a disk, or a disk with a handle (genus 1)
    disk.patches = {{{{0}, 1}}, {{{1}, 1}}};
    handle.patches = {{{{0}, -1}}, {{{1}, -1}}};
    disk.score = 1;
    handle.score = c == 1 ? 2 : 0;
    if (c == 1) {
      handle.rank = 0, disk.rank = 1;
      cc.candidates = {handle, disk};
    } else {
      disk.rank = 0, handle.rank = 1;
      cc.candidates = {disk, handle};
    }
    in.cells.push_back(cc);
  }
  loft::CandidateSelection sel(in.net, in.cells);
  CHECK(!sel.label_manifold(1));
  const auto all = all_combos(in, 2);
  for (const auto& cb : all) REQUIRE(cb.topo[1].size() == 1);  // always one surface (via p)
  const auto one = sel.solve(constrain("1=-1"));
  CHECK(one.constraints_met);
  CHECK(one.score == 5);
  CHECK(one.labels[1].euler == std::vector<int>{1});  // 1 - 1 + 1 + 1 - 4 segments + 3 points
  CHECK(!sel.solve(constrain("1=-1,-1")).constraints_met);
  CHECK(sel.solve(constrain("1=-1,-1")).distance == 1);
}

// A fallback candidate may contain closed components (an island or cavity inside its cell,
// `CellCandidate::closed_genera`): each is a closed surface of its label of its own. The ring of
// six cells (tube 10, caps 5 5 4 7 5 6), with a third candidate in cell 2, "tube + a sphere of
// label 1 inside" (score 11), and in cell 4, "caps + a torus of label 1 inside" (score 9); the
// sphere / torus bound label 0 too (a cavity). The answers, counted by hand: all tubes = one
// torus; breaking the ring once = one sphere; each closed component adds its surface.
TEST_CASE("selection: closed components of a fallback are surfaces of their own",
          "[sections][selection]") {
  const std::vector<double> tube{10, 10, 10, 10, 10, 10}, caps{5, 5, 4, 7, 5, 6};
  Instance in = ring(6, tube, caps);
  const int t2 = tube_rank(in, 2), t4 = tube_rank(in, 4);
  {
    loft::CellCandidate fb = in.cells[2].candidates[std::size_t(t2)];
    fb.closed_genera = {{0}, {0}};
    fb.score = 11;
    fb.fallback = true;
    fb.rank = 2;
    in.cells[2].candidates.push_back(fb);
    loft::CellCandidate fc = in.cells[4].candidates[std::size_t(1 - t4)];
    fc.closed_genera = {{1}, {1}};
    fc.score = 9;
    fc.fallback = true;
    fc.rank = 2;
    in.cells[4].candidates.push_back(fc);
  }
  loft::CandidateSelection sel(in.net, in.cells);
  // topology() of hand-picked choices
  std::vector<int> picks(6);
  for (int i = 0; i < 6; ++i) picks[std::size_t(i)] = tube_rank(in, i);
  CHECK(sel.topology(picks)[1].genera == std::vector<int>{1});
  picks[2] = 2;
  CHECK(sel.topology(picks)[1].genera == (std::vector<int>{0, 1}));
  CHECK(sel.topology(picks)[0].genera == (std::vector<int>{0, 1}));
  picks[4] = 2;
  CHECK(sel.topology(picks)[1].genera == (std::vector<int>{0, 0, 1}));
  // unconstrained: the best per cell, the fallback of cell 2 (61): torus + sphere
  const auto u = sel.solve({});
  CHECK(u.score == 61);
  CHECK(u.picks[2] == 2);
  CHECK(u.labels[1].genera == (std::vector<int>{0, 1}));
  CHECK(u.fallback_cells == std::vector<int>{2});
  // one torus: cell 2 must not take its fallback (60)
  const auto g1 = sel.solve(constrain("1=1"));
  CHECK(g1.constraints_met);
  CHECK(g1.score == 60);
  CHECK(g1.picks[2] == t2);
  CHECK(g1.fallback_cells.empty());
  // one sphere: break in cell 3 (57), no fallback
  const auto g0 = sel.solve(constrain("1=0"));
  CHECK(g0.constraints_met);
  CHECK(g0.score == 57);
  CHECK(g0.picks[2] == t2);
  // two spheres: one break (cell 3) + the sphere of cell 2 (10*4 + 7 + 11 = 58) beats two breaks
  // (53)
  const auto s2 = sel.solve(constrain("1=0,0"));
  CHECK(s2.constraints_met);
  CHECK(s2.score == 58);
  CHECK(s2.picks[2] == 2);
  CHECK(s2.picks[3] == 1 - tube_rank(in, 3));
  CHECK(s2.labels[1].genera == (std::vector<int>{0, 0}));
  // the torus of cell 4 needs its caps, so the ring breaks there: sphere + sphere + torus (60)
  const auto st = sel.solve(constrain("1=0,0,1"));
  CHECK(st.constraints_met);
  CHECK(st.score == 60);
  CHECK(st.picks[2] == 2);
  CHECK(st.picks[4] == 2);
  CHECK(st.fallback_cells == (std::vector<int>{2, 4}));
  // two tori cannot be reached (the inner torus breaks the ring)
  const auto tt = sel.solve(constrain("1=1,1"));
  CHECK(!tt.constraints_met);
  CHECK(tt.distance == 1);  // e.g. sphere + torus: one genus off
  // label 0 sees the same closed surfaces (constrained together)
  CHECK(sel.solve(constrain("1=0,1", "0=0,1")).score == 61);
  // invalid closed genera are refused; the candidate file keeps them
  {
    Instance bad = in;
    bad.cells[2].candidates[2].closed_genera = {{0}};
    CHECK_THROWS_AS(loft::CandidateSelection(bad.net, bad.cells), loft::InvalidInput);
    bad.cells[2].candidates[2].closed_genera = {{-1}, {0}};
    CHECK_THROWS_AS(loft::CandidateSelection(bad.net, bad.cells), loft::InvalidInput);
  }
  for (auto& cc : in.cells)  // the file needs offsets
    for (auto& cand : cc.candidates) cand.offset = Eigen::VectorXd::Zero(2);
  std::stringstream io;
  loft::write_cell_candidates(io, in.cells);
  const std::string text = io.str();
  CHECK(text.find("label 1 1 closed 1 0\n") != std::string::npos);  // cell 2: tube + sphere
  CHECK(text.find("label 1 2 closed 1 1\n") != std::string::npos);  // cell 4: caps + torus
  std::istringstream back(text);
  const auto again = loft::read_cell_candidates(back, "ring");
  REQUIRE(again.size() == 6);
  CHECK(again[2].candidates[2].closed_genera == in.cells[2].candidates[2].closed_genera);
  CHECK(again[4].candidates[2].closed_genera == in.cells[4].candidates[2].closed_genera);
  CHECK(again[0].candidates[0].closed_genera.empty());
  CHECK(loft::CandidateSelection(in.net, again).solve(constrain("1=0,0,1")).score == 60);
  for (const std::string& wrong : {std::string("closed 2 1 0"), std::string("closed 0"),
                                   std::string("closed 1 -1"), std::string("shut 1 0")}) {
    std::string b = text;
    const std::string key = "label 1 1 closed 1 0";
    b.replace(b.find(key), key.size(), "label 1 1 " + wrong);
    std::istringstream bs(b);
    CHECK_THROWS_AS(loft::read_cell_candidates(bs, "ring"), loft::IoError);
  }
}

}  // namespace selection_test
