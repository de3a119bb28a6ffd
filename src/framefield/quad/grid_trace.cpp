#include "framefield/quad/grid_trace.h"

namespace framefield {
namespace quad_detail {

namespace {

// Where a line leaves a face. The line is v = c in normalised coordinates (the face's
// chart rotated so that the direction of travel is +u); corners counter-clockwise.
struct Exit {
  int corner = -1;        // leaves through this corner
  int edge = -1;          // or through the interior of edge (edge, edge + 1)
  i128 num = 0, den = 1;  // u of the crossing with that edge, num / den, den > 0
};

bool face_exit(const IPoint a[3], int64_t c, Exit& out) {
  int s[3], zeros = 0;
  for (int i = 0; i < 3; ++i) {
    s[i] = (a[i].v > c) - (a[i].v < c);
    zeros += s[i] == 0;
  }
  out = Exit{};
  if (zeros == 3) return false;
  if (zeros == 2) {  // the line runs along an edge: leave through its far corner
    const int j = s[0] != 0 ? 1 : 0, l = s[2] != 0 ? 1 : 2;
    out.corner = a[j].u > a[l].u ? j : l;
    return true;
  }
  int edge = -1;
  if (zeros == 1) {
    const int j = s[0] == 0 ? 0 : (s[1] == 0 ? 1 : 2);
    const int p = (j + 1) % 3, q = (j + 2) % 3;
    if (s[p] < 0 && s[q] > 0)
      edge = p;  // the opposite edge is where the line leaves
    else {
      out.corner = j;
      return true;
    }
  } else {
    // The interior lies left of every edge; moving +u leaves through an edge going up.
    for (int i = 0; i < 3; ++i)
      if (s[i] < 0 && s[(i + 1) % 3] > 0) edge = i;
    if (edge < 0) return false;
  }
  const IPoint& p = a[edge];
  const IPoint& q = a[(edge + 1) % 3];
  out.edge = edge;
  out.den = static_cast<i128>(q.v) - p.v;
  out.num = static_cast<i128>(p.u) * out.den + (static_cast<i128>(c) - p.v) * (q.u - p.u);
  return true;
}

}  // namespace

bool in_sector(const GridMap& map, int face, int corner, int dir) {
  const IPoint o = map.corner_uv(face, corner);
  const IPoint next = map.corner_uv(face, (corner + 1) % 3) - o;
  const IPoint prev = map.corner_uv(face, (corner + 2) % 3) - o;
  const IPoint d = direction(dir, 1);
  const i128 cn = cross(next, d);
  const bool after_start = cn > 0 || (cn == 0 && dot(next, d) > 0);
  return after_start && cross(d, prev) > 0;
}

bool along_prev_edge(const GridMap& map, int face, int corner, int dir) {
  const IPoint prev = map.corner_uv(face, (corner + 2) % 3) - map.corner_uv(face, corner);
  const IPoint d = direction(dir, 1);
  return cross(prev, d) == 0 && dot(prev, d) > 0;
}

bool along_next_edge(const GridMap& map, int face, int corner, int dir) {
  const IPoint next = map.corner_uv(face, (corner + 1) % 3) - map.corner_uv(face, corner);
  const IPoint d = direction(dir, 1);
  return cross(next, d) == 0 && dot(next, d) > 0;
}

Landing trace_grid_edge(const TriMesh& mesh, const GridMap& map, int face, int dir, IPoint target,
                        int max_steps) {
  Landing out;
  int g = face, d = dir;
  IPoint q = target;
  for (int step = 0; step < max_steps; ++step) {
    if (!map.usable(g)) return out;
    IPoint a[3];
    for (int i = 0; i < 3; ++i) a[i] = rotate(map.corner_uv(g, i), -d);
    const IPoint qn = rotate(q, -d);
    Exit ex;
    if (!face_exit(a, qn.v, ex)) return out;
    const bool reached =
        ex.corner >= 0 ? a[ex.corner].u >= qn.u : ex.num >= static_cast<i128>(qn.u) * ex.den;
    out.face = g;
    out.dir = d;
    if (reached) {  // the target is in the closure of g
      for (int i = 0; i < 3; ++i)
        if (a[i] == qn) {
          out.kind = Landing::kVertex;
          out.element = mesh.F(g, i);
          out.corner = i;
          return out;
        }
      for (int i = 0; i < 3; ++i)
        if (orient(a[i], a[(i + 1) % 3], qn) == 0) {
          const int e = mesh.FE(g, i);
          out.kind = Landing::kEdge;
          out.element = e;
          out.point = mesh.EF(e, 0) == g ? q : map.across(mesh, e, g).apply(q);
          return out;
        }
      out.kind = Landing::kFace;
      out.element = g;
      out.point = q;
      return out;
    }
    if (ex.edge >= 0) {
      const int e = mesh.FE(g, ex.edge);
      if (mesh.is_boundary_edge(e)) {
        out.kind = Landing::kBoundaryEdge;
        out.element = e;
        out.point = q;
        return out;
      }
      const int h = mesh.TT(g, ex.edge);
      const ChartMap m = map.across(mesh, e, g);
      q = m.apply(q);
      d = m.apply_dir(d);
      g = h;
      continue;
    }
    // Through a mesh vertex: stop on the boundary, else continue in the fan face whose
    // sector holds the direction (the sectors of a regular vertex tile the plane).
    const int w = mesh.F(g, ex.corner);
    if (mesh.boundary_vertex(w)) {
      out.kind = Landing::kBoundaryVertex;
      out.element = w;
      out.corner = ex.corner;
      return out;
    }
    const int b = map.fan_begin[w], n = map.fan_begin[w + 1] - b;
    int pos = 0;
    while (pos < n && map.fan[b + pos].face != g) ++pos;
    if (pos == n) return out;
    FanCorner c = map.fan[b + pos];
    bool found = false;
    for (int i = 1; i <= n && !found; ++i) {
      const int e = mesh.FE(c.face, (c.corner + 2) % 3);
      const ChartMap m = map.across(mesh, e, c.face);
      q = m.apply(q);
      d = m.apply_dir(d);
      c = map.fan[b + (pos + i) % n];
      found = map.usable(c.face) && in_sector(map, c.face, c.corner, d);
    }
    if (!found) return out;
    g = c.face;
  }
  return out;
}

}  // namespace quad_detail
}  // namespace framefield
