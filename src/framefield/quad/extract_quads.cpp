#include "framefield/quad/extract_quads.h"

#include "framefield/core/error.h"
#include "framefield/quad/grid_graph.h"

namespace framefield {

using namespace quad_detail;

namespace {

// Traces every grid slot; keeps the edges whose two ends trace to each other.
int trace_edges(const TriMesh& mesh, const GridMap& map, GridGraph& graph) {
  const int max_steps = mesh.num_faces() + 8;
  auto& vs = graph.vertices;
  for (size_t v = 0; v < vs.size(); ++v)
    for (Slot& s : vs[v].slots) {
      if (s.kind != Slot::kGrid) continue;
      const IPoint target = slot_target(mesh, map, vs[v], s);
      const Landing l = trace_grid_edge(mesh, map, s.face, s.dir, target, max_steps);
      int dv, ds;
      if (resolve_landing(mesh, map, graph, l, dv, ds)) {
        s.dest_vertex = dv;
        s.dest_slot = ds;
      }
    }
  int broken = 0;
  for (size_t v = 0; v < vs.size(); ++v)
    for (size_t i = 0; i < vs[v].slots.size(); ++i) {
      Slot& s = vs[v].slots[i];
      if (s.kind != Slot::kGrid) continue;
      bool ok = s.dest_vertex >= 0;
      if (ok) {
        const Slot& back = vs[s.dest_vertex].slots[s.dest_slot];
        ok = back.dest_vertex == static_cast<int>(v) && back.dest_slot == static_cast<int>(i);
      }
      if (!ok) {
        ++broken;
        s.dest_vertex = -2;  // refused; the other end, if it pointed here, is refused too
      }
    }
  for (auto& g : vs)
    for (Slot& s : g.slots)
      if (s.dest_vertex == -2) s.dest_vertex = s.dest_slot = -1;
  return broken;
}

int slot_of_kind(const GraphVertex& g, Slot::Kind kind) {
  for (size_t i = 0; i < g.slots.size(); ++i)
    if (g.slots[i].kind == kind) return static_cast<int>(i);
  return -1;
}

// Links consecutive graph vertices along every boundary loop of the mesh.
void link_boundary(const TriMesh& mesh, GridGraph& graph) {
  const int ne = mesh.num_edges();
  std::vector<int> leaving(mesh.num_vertices(), -1);  // boundary edge leaving each vertex
  for (int e = 0; e < ne; ++e)
    if (mesh.is_boundary_edge(e)) leaving[mesh.EV(e, 0)] = e;
  std::vector<char> seen(ne, 0);
  std::vector<int> loop;
  for (int e0 = 0; e0 < ne; ++e0) {
    if (!mesh.is_boundary_edge(e0) || seen[e0]) continue;
    loop.clear();
    int e = e0;
    for (int guard = 0; guard < ne && e >= 0 && !seen[e]; ++guard) {
      seen[e] = 1;
      const int at = graph.vertex_node[mesh.EV(e, 0)];
      if (at >= 0) loop.push_back(at);
      const auto& inside = graph.boundary_points[e];
      loop.insert(loop.end(), inside.begin(), inside.end());
      e = leaving[mesh.EV(e, 1)];
    }
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
      const int p = loop[i], q = loop[(i + 1) % n];
      const int sp = slot_of_kind(graph.vertices[p], Slot::kForward);
      const int sq = slot_of_kind(graph.vertices[q], Slot::kBackward);
      if (sp < 0 || sq < 0) continue;
      graph.vertices[p].slots[sp].dest_vertex = q;
      graph.vertices[p].slots[sp].dest_slot = sq;
      graph.vertices[q].slots[sq].dest_vertex = p;
      graph.vertices[q].slots[sq].dest_slot = sp;
    }
  }
}

// Walks the faces of the graph (face on the left of each half-edge): from a half-edge into
// vertex w, the next one leaves w by the slot just clockwise of the way back. Faces that
// use a boundary edge against the mesh orientation are the outside and are dropped.
void walk_faces(const GridGraph& graph, std::vector<std::vector<int>>& faces) {
  const auto& vs = graph.vertices;
  const int nv = static_cast<int>(vs.size());
  // Half-edge ids: the linked slots of every vertex, in ring order.
  std::vector<int> base(nv + 1, 0);
  std::vector<std::vector<int>> rank(nv);
  for (int v = 0; v < nv; ++v) {
    rank[v].assign(vs[v].slots.size(), -1);
    int r = 0;
    for (size_t i = 0; i < vs[v].slots.size(); ++i)
      if (vs[v].slots[i].dest_vertex >= 0) rank[v][i] = r++;
    base[v + 1] = base[v] + r;
  }
  const int nh = base[nv];
  std::vector<int> origin(nh), twin(nh), ring_prev(nh);
  std::vector<char> outside(nh, 0);
  for (int v = 0; v < nv; ++v) {
    const int count = base[v + 1] - base[v];
    for (size_t i = 0; i < vs[v].slots.size(); ++i) {
      const int r = rank[v][i];
      if (r < 0) continue;
      const Slot& s = vs[v].slots[i];
      const int h = base[v] + r;
      origin[h] = v;
      twin[h] = base[s.dest_vertex] + rank[s.dest_vertex][s.dest_slot];
      ring_prev[h] = base[v] + (r + count - 1) % count;
      outside[h] = s.kind == Slot::kBackward;
    }
  }
  std::vector<char> visited(nh, 0);
  std::vector<int> cycle;
  for (int h0 = 0; h0 < nh; ++h0) {
    if (visited[h0]) continue;
    cycle.clear();
    bool out = false;
    int h = h0;
    while (!visited[h]) {
      visited[h] = 1;
      cycle.push_back(origin[h]);
      out = out || outside[h];
      h = ring_prev[twin[h]];
    }
    if (!out) faces.push_back(cycle);
  }
}

}  // namespace

QuadExtraction extract_quads(const TriMesh& mesh, const MatXd& corner_uv,
                             const QuadExtractionOptions& options) {
  options.validate();
  const GridMap map = make_grid_map(mesh, corner_uv, options.seam_tolerance);
  GridGraph graph =
      build_grid_graph(mesh, map, options.max_grid_points, options.boundary_corner_degrees);
  QuadExtraction out;
  out.stats.flipped_uv_triangles = map.flipped;
  out.stats.degenerate_uv_triangles = map.degenerate;
  out.stats.cone_vertices = map.singular;
  out.stats.broken_edge_traces = trace_edges(mesh, map, graph);
  link_boundary(mesh, graph);
  std::vector<std::vector<int>> faces;
  walk_faces(graph, faces);

  // Keep the graph vertices some face uses, in order of first use.
  std::vector<int> new_id(graph.vertices.size(), -1);
  int nv = 0;
  for (auto& f : faces)
    for (int& v : f) {
      if (new_id[v] < 0) new_id[v] = nv++;
      v = new_id[v];
    }
  QuadMesh& q = out.mesh;
  q.V.resize(nv, 3);
  q.uv.resize(nv, 2);
  q.location.resize(nv);
  for (size_t g = 0; g < graph.vertices.size(); ++g) {
    const int i = new_id[g];
    if (i < 0) continue;
    Vec2 uv;
    const SurfacePoint p = locate(mesh, map, graph.vertices[g], uv);
    q.location[i] = p;
    q.uv.row(i) = uv.transpose();
    Vec3 x = Vec3::Zero();
    for (int k = 0; k < 3; ++k) x += p.bary(k) * mesh.V.row(mesh.F(p.face, k)).transpose();
    q.V.row(i) = x.transpose();
  }
  for (auto& f : faces) {
    bool quad = f.size() == 4;
    for (size_t i = 0; i < f.size() && quad; ++i)
      for (size_t j = 0; j < i && quad; ++j) quad = f[i] != f[j];
    if (quad)
      q.quads.push_back({f[0], f[1], f[2], f[3]});
    else
      q.polygons.push_back(std::move(f));
  }
  out.stats.quads = static_cast<int>(q.quads.size());
  out.stats.non_quads = static_cast<int>(q.polygons.size());
  out.stats.vertices = nv;
  out.stats.irregular_vertices = count_irregular_vertices(q);
  return out;
}

}  // namespace framefield
