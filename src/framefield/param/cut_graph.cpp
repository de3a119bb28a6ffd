#include "framefield/param/cut_graph.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <queue>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/frame.h"

namespace framefield {
namespace {

int mod4(int k) { return ((k % 4) + 4) % 4; }

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

int corner_of(const TriMesh& mesh, int f, int v) {
  for (int k = 0; k < 3; ++k)
    if (mesh.F(f, k) == v) return k;
  return -1;
}

// Angle in f = angle in g + transport_to(f) when g is unfolded onto f across e.
double transport_into(const TriMesh& mesh, int e, int f) {
  return mesh.EF(e, 0) == f ? mesh.transport(e) : -mesh.transport(e);
}

// Vertex -> incident edges, compressed rows.
struct VertexEdges {
  std::vector<int> start, edges;
  VertexEdges(const TriMesh& mesh) : start(mesh.num_vertices() + 1, 0) {
    for (int e = 0; e < mesh.num_edges(); ++e) {
      ++start[mesh.EV(e, 0) + 1];
      ++start[mesh.EV(e, 1) + 1];
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    edges.resize(start.back());
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int e = 0; e < mesh.num_edges(); ++e) {
      edges[fill[mesh.EV(e, 0)]++] = e;
      edges[fill[mesh.EV(e, 1)]++] = e;
    }
  }
};

// Breadth-first spanning forest of the faces across edges for which `crossable` holds;
// combs theta along it (so that the chart rotation is 0 on tree edges).
// `jump` (#E) shifts the matching of an edge by that many quarter turns (0 = the nearest
// cross; see cancel_adjacent_pairs).
void comb_forest(const TriMesh& mesh, const VecXd& theta, const VecXi& jump, CombedCut& out,
                 std::vector<char>& tree_edge) {
  const int nf = mesh.num_faces();
  out.theta = theta;
  out.component = VecXi::Constant(nf, -1);
  tree_edge.assign(mesh.num_edges(), 0);
  std::deque<int> queue;
  for (int seed = 0; seed < nf; ++seed) {
    if (out.component(seed) >= 0) continue;
    const int c = out.num_components++;
    out.component(seed) = c;
    queue.push_back(seed);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        const int g = mesh.TT(f, i);
        if (g < 0 || out.component(g) >= 0) continue;
        const int e = mesh.FE(f, i);
        const double a = theta(g) + transport_into(mesh, e, f);  // g's cross seen in f
        const double m = std::round((a - out.theta(f)) / (0.5 * kPi)) +
                         (mesh.EF(e, 0) == f ? jump(e) : -jump(e));
        out.theta(g) = theta(g) - m * 0.5 * kPi;
        out.component(g) = c;
        tree_edge[e] = 1;
        queue.push_back(g);
      }
    }
  }
}

void compute_rotations(const TriMesh& mesh, const VecXi& jump, CombedCut& out) {
  out.edge_rotation = VecXi::Zero(mesh.num_edges());
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (mesh.is_boundary_edge(e)) continue;
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    const double q =
        std::round((out.theta(f1) + mesh.transport(e) - out.theta(f0)) / (0.5 * kPi)) + jump(e);
    out.edge_rotation(e) = mod4(-static_cast<int>(q));
  }
}

// Index of every interior vertex (the convention of field/singularities.h, computed here so
// that this module depends on core only) and the consistency of the chart rotations with it.
// Accumulated per edge rather than by walking rings: walking counter-clockwise around v, a
// face f is left across its edge that ends at v, so an interior edge e is crossed from
// EF(e, 0) to EF(e, 1) around EV(e, 1) and the other way around EV(e, 0).
void compute_indices(const TriMesh& mesh, const VecXd& theta, const VecXi& jump,
                     CombedCut& out) {
  const int nf = mesh.num_faces(), nv = mesh.num_vertices();
  // Corner angles from each face's edges in its own basis (counter-clockwise: det > 0).
  VecXd angle_sum = VecXd::Zero(nv);
  std::vector<char> used(nv, 0);
  for (int f = 0; f < nf; ++f) {
    const Mat2 E = mesh.local_edges(f);
    const Vec2 p[3] = {Vec2::Zero(), E.col(0), E.col(1)};
    for (int i = 0; i < 3; ++i) {
      const Vec2 u = p[(i + 1) % 3] - p[i], w = p[(i + 2) % 3] - p[i];
      angle_sum(mesh.F(f, i)) += std::atan2(u.x() * w.y() - u.y() * w.x(), u.dot(w));
      used[mesh.F(f, i)] = 1;
    }
  }
  VecXd turning = VecXd::Zero(nv);
  std::vector<int> rotation_sum(nv, 0);
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (mesh.is_boundary_edge(e)) continue;
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    // Residual turning from f0 to f1: the angle in f1 is the angle in f0 - transport(e).
    const double d = wrap_centered(theta(f1) - theta(f0) + mesh.transport(e), 0.5 * kPi) -
                     0.5 * kPi * jump(e);
    turning(mesh.EV(e, 1)) += d;
    turning(mesh.EV(e, 0)) -= d;
    rotation_sum[mesh.EV(e, 1)] += out.edge_rotation(e);
    rotation_sum[mesh.EV(e, 0)] -= out.edge_rotation(e);
  }
  out.index = VecXd::Zero(nv);
  out.singular = VecXi::Zero(nv);
  for (int v = 0; v < nv; ++v) {
    if (!used[v] || mesh.boundary_vertex(v)) continue;
    const double raw = (2.0 * kPi - angle_sum(v) + turning(v)) / (2.0 * kPi);
    out.index(v) = std::round(4.0 * raw) / 4.0;
    const int quarter = static_cast<int>(std::lround(4.0 * out.index(v)));
    if (mod4(rotation_sum[v] - quarter) != 0)
      throw SolverError("comb_and_cut: the chart rotations around vertex " + std::to_string(v) +
                        " disagree with its index " + std::to_string(out.index(v)) +
                        " (inconsistent transport)");
    out.singular(v) = quarter != 0 ? 1 : 0;
  }
}

void check_euler(const TriMesh& mesh, const CombedCut& out) {
  const int nc = out.num_components;
  std::vector<long> chi(nc, 0);
  std::vector<double> sum(nc, 0.0);
  std::vector<char> closed(nc, 1);
  for (int f = 0; f < mesh.num_faces(); ++f) ++chi[out.component(f)];
  for (int e = 0; e < mesh.num_edges(); ++e) {
    const int c = out.component(mesh.EF(e, 0));
    --chi[c];
    if (mesh.is_boundary_edge(e)) closed[c] = 0;
  }
  std::vector<int> vertex_component(mesh.num_vertices(), -1);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) vertex_component[mesh.F(f, k)] = out.component(f);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (vertex_component[v] < 0) continue;
    ++chi[vertex_component[v]];
    sum[vertex_component[v]] += out.index(v);
  }
  for (int c = 0; c < nc; ++c)
    if (closed[c] && std::abs(sum[c] - static_cast<double>(chi[c])) > 1e-9)
      throw SolverError("comb_and_cut: the singularity indices of component " +
                        std::to_string(c) + " sum to " + std::to_string(sum[c]) +
                        ", not to its Euler characteristic " + std::to_string(chi[c]));
}

// Cut graph: the edges off the spanning tree, pruned of dangling chains that end at a
// regular vertex. What remains passes through every singularity and around every handle.
void cut_mesh(const TriMesh& mesh, const std::vector<char>& tree_edge, CombedCut& out) {
  const int ne = mesh.num_edges(), nv = mesh.num_vertices();
  const VertexEdges ve(mesh);
  out.cut_edge = VecXi::Zero(ne);
  std::vector<int> degree(nv, 0);
  for (int e = 0; e < ne; ++e) {
    const bool boundary = mesh.is_boundary_edge(e);
    if (!boundary && !tree_edge[e]) out.cut_edge(e) = 1;
    if (boundary || !tree_edge[e]) {
      ++degree[mesh.EV(e, 0)];
      ++degree[mesh.EV(e, 1)];
    }
  }
  std::vector<int> stack;
  for (int v = 0; v < nv; ++v)
    if (degree[v] == 1 && !out.singular(v)) stack.push_back(v);
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (degree[v] != 1 || out.singular(v)) continue;
    for (int j = ve.start[v]; j < ve.start[v + 1]; ++j) {
      const int e = ve.edges[j];
      if (!out.cut_edge(e)) continue;
      out.cut_edge(e) = 0;
      const int w = mesh.EV(e, 0) == v ? mesh.EV(e, 1) : mesh.EV(e, 0);
      --degree[v];
      if (--degree[w] == 1 && !out.singular(w)) stack.push_back(w);
      break;
    }
  }
  for (int e = 0; e < ne; ++e)
    if (!out.cut_edge(e) && out.edge_rotation(e) != 0)
      throw SolverError("comb_and_cut: edge " + std::to_string(e) +
                        " off the cut graph has a period jump (inconsistent combing)");

  // Vertex copies: corners joined across every interior edge off the cut.
  const int nf = mesh.num_faces();
  std::vector<int> parent(3 * nf);
  std::iota(parent.begin(), parent.end(), 0);
  for (int e = 0; e < ne; ++e) {
    if (mesh.is_boundary_edge(e) || out.cut_edge(e)) continue;
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    for (int s = 0; s < 2; ++s) {
      const int v = mesh.EV(e, s);
      unite(parent, 3 * f0 + corner_of(mesh, f0, v), 3 * f1 + corner_of(mesh, f1, v));
    }
  }
  out.corner_copy = VecXi::Constant(3 * nf, -1);
  std::vector<int> copy_of_root(3 * nf, -1), copy_vertex;
  for (int c = 0; c < 3 * nf; ++c) {
    const int r = find_root(parent, c);
    if (copy_of_root[r] < 0) {
      copy_of_root[r] = static_cast<int>(copy_vertex.size());
      copy_vertex.push_back(mesh.F(c / 3, c % 3));
    }
    out.corner_copy(c) = copy_of_root[r];
  }
  out.copy_vertex = Eigen::Map<VecXi>(copy_vertex.data(), copy_vertex.size());

  // Branches: cut edges chained through regular vertices of cut degree 2.
  std::vector<int> cut_degree(nv, 0);
  for (int e = 0; e < ne; ++e)
    if (out.cut_edge(e)) {
      ++cut_degree[mesh.EV(e, 0)];
      ++cut_degree[mesh.EV(e, 1)];
    }
  auto is_node = [&](int v) {
    return out.singular(v) || mesh.boundary_vertex(v) || cut_degree[v] != 2;
  };
  auto copies_at = [&](int e, int v) {
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    return std::pair<int, int>(out.corner_copy(3 * f0 + corner_of(mesh, f0, v)),
                               out.corner_copy(3 * f1 + corner_of(mesh, f1, v)));
  };
  out.edge_branch = VecXi::Constant(ne, -1);
  out.edge_branch_reversed = VecXi::Zero(ne);
  for (int seed = 0; seed < ne; ++seed) {
    if (!out.cut_edge(seed) || out.edge_branch(seed) >= 0) continue;
    const int b = out.num_branches++;
    out.edge_branch(seed) = b;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int e = stack.back();
      stack.pop_back();
      for (int s = 0; s < 2; ++s) {
        const int v = mesh.EV(e, s);
        if (is_node(v)) continue;
        for (int j = ve.start[v]; j < ve.start[v + 1]; ++j) {
          const int e2 = ve.edges[j];
          if (e2 == e || !out.cut_edge(e2) || out.edge_branch(e2) >= 0) continue;
          const auto [a, bcopy] = copies_at(e, v);
          const auto [a2, b2] = copies_at(e2, v);
          const bool same = a2 == a && b2 == bcopy;
          const bool swapped = a2 == bcopy && b2 == a;
          const int k = out.edge_rotation(e), k2 = out.edge_rotation(e2);
          if ((!same && !swapped) || (same && k2 != k) || (swapped && k2 != mod4(-k)))
            throw SolverError("comb_and_cut: cut edges " + std::to_string(e) + " and " +
                              std::to_string(e2) + " disagree at vertex " + std::to_string(v) +
                              " (inconsistent cut)");
          out.edge_branch(e2) = b;
          out.edge_branch_reversed(e2) = out.edge_branch_reversed(e) ^ (swapped ? 1 : 0);
          stack.push_back(e2);
        }
      }
    }
  }
}

// Adjacent singular vertices of index +1/4 and -1/4 cancel if the matching across their
// shared edge takes the other quarter turn (docs/parametrization.md §2): index(EV(e, 1))
// drops and index(EV(e, 0)) rises by 1/4 per unit of jump(e). Only edges whose residual
// turning stays below 67.5 degrees with the other matching are used (the pair then comes
// from an ambiguous matching, about 45 degrees either way). Each vertex in one pair at most.
int cancel_adjacent_pairs(const TriMesh& mesh, const VecXd& theta, const CombedCut& c,
                          VecXi& jump) {
  std::vector<char> used(mesh.num_vertices(), 0);
  int pairs = 0;
  for (int e = 0; e < mesh.num_edges(); ++e) {
    if (mesh.is_boundary_edge(e)) continue;
    const int a = mesh.EV(e, 0), b = mesh.EV(e, 1);
    if (!c.singular(a) || !c.singular(b) || used[a] || used[b]) continue;
    const double ia = c.index(a), ib = c.index(b);
    if (std::abs(std::abs(ib) - 0.25) > 1e-9 || std::abs(ia + ib) > 1e-9) continue;
    const int o = ib > 0.0 ? 1 : -1;
    const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
    const double d = wrap_centered(theta(f1) - theta(f0) + mesh.transport(e), 0.5 * kPi);
    if (std::abs(d - 0.5 * kPi * o) > 0.375 * kPi) continue;
    jump(e) = o;
    used[a] = used[b] = 1;
    ++pairs;
  }
  return pairs;
}

// Singular vertices of opposite sign joined by a path of interior edges no longer than
// `max_length` (docs/parametrization.md §2): the jump of every edge of the path shifts by
// one quarter turn, which moves 1/4 of index from one end to the other and leaves the
// vertices inside the path as they were. Nearest pairs first, each vertex in one pair per
// pass, passes repeated while some pair is found (a vertex of index +-1/2 can take two).
// Returns the number of pairs; `quarter` (#V, 4 index) is updated.
//
// With `merge`, the same move joins two negative singular vertices instead: the index of the
// nearer one... (see below) goes to the other, up to -1/2 (6 edges at the merged vertex).
int cancel_near_pairs(const TriMesh& mesh, double max_length, bool merge,
                      std::vector<int>& quarter, VecXi& jump) {
  // a gives 1/4 of index away (its index drops), b takes it (its index rises).
  auto source = [&](int v) { return merge ? quarter[v] < 0 && quarter[v] > -2 : quarter[v] > 0; };
  auto target = [&](int v, int a) { return v != a && quarter[v] < 0 && (!merge || quarter[v] == -1); };
  const int nv = mesh.num_vertices();
  const VertexEdges ve(mesh);
  struct Pair {
    double length;
    int a, b;
    std::vector<int> path;  ///< edges from a (index > 0) to b (index < 0)
  };
  std::vector<double> dist(nv, -1.0);
  std::vector<int> via(nv, -1), touched;
  int pairs = 0;
  for (int pass = 0; pass < 16; ++pass) {
    std::vector<Pair> found;
    for (int a = 0; a < nv; ++a) {
      if (!source(a)) continue;
      // Dijkstra from a, bounded by max_length, to the nearest target.
      using Item = std::pair<double, int>;
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
      dist[a] = 0.0;
      touched.assign(1, a);
      heap.push({0.0, a});
      int b = -1;
      while (!heap.empty()) {
        const auto [d, v] = heap.top();
        heap.pop();
        if (d > dist[v]) continue;
        if (target(v, a)) {
          b = v;
          break;
        }
        for (int j = ve.start[v]; j < ve.start[v + 1]; ++j) {
          const int e = ve.edges[j];
          if (mesh.is_boundary_edge(e)) continue;
          const int w = mesh.EV(e, 0) == v ? mesh.EV(e, 1) : mesh.EV(e, 0);
          if (mesh.boundary_vertex(w)) continue;
          const double dw = d + (mesh.V.row(w) - mesh.V.row(v)).norm();
          if (dw > max_length || (dist[w] >= 0.0 && dw >= dist[w])) continue;
          if (dist[w] < 0.0) touched.push_back(w);
          dist[w] = dw;
          via[w] = e;
          heap.push({dw, w});
        }
      }
      if (b >= 0) {
        Pair p{dist[b], a, b, {}};
        for (int v = b; v != a;) {
          const int e = via[v];
          p.path.push_back(e);
          v = mesh.EV(e, 0) == v ? mesh.EV(e, 1) : mesh.EV(e, 0);
        }
        found.push_back(std::move(p));
      }
      for (int v : touched) dist[v] = -1.0, via[v] = -1;
    }
    std::sort(found.begin(), found.end(),
              [](const Pair& x, const Pair& y) { return x.length < y.length; });
    std::vector<char> used(nv, 0);
    int applied = 0;
    for (const Pair& p : found) {
      if (used[p.a] || used[p.b] || !source(p.a) || !target(p.b, p.a)) continue;
      // Walking from b back to a: each edge moves 1/4 from its end nearer a to the other.
      int v = p.b;
      for (int e : p.path) {
        const int w = mesh.EV(e, 0) == v ? mesh.EV(e, 1) : mesh.EV(e, 0);  // nearer a
        // jump(e) += 1 lowers index(EV(e, 1)) and raises index(EV(e, 0)).
        jump(e) += mesh.EV(e, 1) == w ? 1 : -1;
        v = w;
      }
      --quarter[p.a];
      ++quarter[p.b];
      used[p.a] = used[p.b] = 1;
      ++applied;
    }
    pairs += applied;
    if (applied == 0) break;
  }
  return pairs;
}

}  // namespace

CombedCut comb_and_cut(const TriMesh& mesh, const VecXd& theta, bool cancel_pairs,
                       double cancel_length, double merge_length) {
  const int nf = mesh.num_faces();
  if (theta.size() != nf)
    throw InvalidInput("comb_and_cut: theta must have #F = " + std::to_string(nf) +
                       " entries, got " + std::to_string(theta.size()));
  for (int f = 0; f < nf; ++f)
    if (!std::isfinite(theta(f)))
      throw InvalidInput("comb_and_cut: theta(" + std::to_string(f) + ") is not finite");
  if (!std::isfinite(cancel_length) || cancel_length < 0.0)
    throw InvalidInput("comb_and_cut: cancel_length must be finite and >= 0, got " +
                       std::to_string(cancel_length));
  if (!std::isfinite(merge_length) || merge_length < 0.0)
    throw InvalidInput("comb_and_cut: merge_length must be finite and >= 0, got " +
                       std::to_string(merge_length));
  VecXi jump = VecXi::Zero(mesh.num_edges());
  int cancelled = 0;
  for (int pass = 0;; ++pass) {
    CombedCut out;
    std::vector<char> tree_edge;
    comb_forest(mesh, theta, jump, out, tree_edge);
    compute_rotations(mesh, jump, out);
    compute_indices(mesh, theta, jump, out);
    if (pass == 0 && cancel_pairs) {
      cancelled = cancel_adjacent_pairs(mesh, theta, out, jump);
      if (cancel_length > 0.0 || merge_length > 0.0) {
        std::vector<int> quarter(mesh.num_vertices());
        for (int v = 0; v < mesh.num_vertices(); ++v)
          quarter[v] = static_cast<int>(std::lround(4.0 * out.index(v)));
        // The adjacent pairs just cancelled are regular now.
        for (int e = 0; e < mesh.num_edges(); ++e) {
          quarter[mesh.EV(e, 1)] -= jump(e);
          quarter[mesh.EV(e, 0)] += jump(e);
        }
        cancelled += cancel_near_pairs(mesh, cancel_length, false, quarter, jump);
        cancelled += cancel_near_pairs(mesh, merge_length, true, quarter, jump);
      }
      if (cancelled > 0) continue;
    }
    check_euler(mesh, out);
    cut_mesh(mesh, tree_edge, out);
    out.cancelled_pairs = cancelled;
    return out;
  }
}

}  // namespace framefield
