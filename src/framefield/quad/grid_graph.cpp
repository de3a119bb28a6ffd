#include "framefield/quad/grid_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "framefield/core/error.h"

namespace framefield {
namespace quad_detail {

namespace {

GraphKey key_of(const GraphVertex& g) {
  if (g.type == GraphVertex::kCrossing) return {g.type, g.element, g.axis, g.value};
  if (g.type == GraphVertex::kAtVertex) return {g.type, g.element, 0, 0};
  return {g.type, g.element, g.p.u, g.p.v};
}

// Order within one element: type, then x, then y.
bool key_less(const GraphKey& a, const GraphKey& b) {
  if (a.type != b.type) return a.type < b.type;
  if (a.x != b.x) return a.x < b.x;
  return a.y < b.y;
}

int edge_in_face(const TriMesh& mesh, int f, int e) {
  for (int i = 0; i < 3; ++i)
    if (mesh.FE(f, i) == e) return i;
  return -1;
}

// Integer values i*S with lo < i*S < hi (fixed point), as the range [first, last] of i.
void open_range(int64_t x0, int64_t x1, int64_t S, int64_t& first, int64_t& last) {
  const int64_t lo = std::min(x0, x1), hi = std::max(x0, x1);
  first = static_cast<int64_t>(floor_div(lo, S)) + 1;
  last = -static_cast<int64_t>(floor_div(-static_cast<i128>(hi), S)) - 1;  // ceil(hi/S) - 1
}

// Candidate grid directions at a point of chart coordinates p: all four at an integer
// point, the two along the iso-line through it otherwise.
int candidates(const IPoint& p, int64_t S, int out[4]) {
  const bool iu = is_multiple(p.u, S), iv = is_multiple(p.v, S);
  int n = 0;
  if (iv) out[n++] = 0;
  if (iu) out[n++] = 1;
  if (iv) out[n++] = 2;
  if (iu) out[n++] = 3;
  return n;
}

class Builder {
 public:
  Builder(const TriMesh& mesh, const GridMap& map, long long max_points, double corner_degrees)
      : mesh_(mesh),
        map_(map),
        S_(map.scale),
        max_points_(max_points),
        corner_radians_(corner_degrees * M_PI / 180.0),
        budget_(max_points > (std::numeric_limits<long long>::max() - 100000000) / 16
                    ? std::numeric_limits<long long>::max()
                    : 16 * max_points + 100000000) {
    graph_.boundary_points.resize(mesh.num_edges());
  }

  GridGraph build() {
    const int nv = mesh_.num_vertices(), ne = mesh_.num_edges(), nf = mesh_.num_faces();
    graph_.vertex_node.assign(nv, -1);
    const double estimate = estimate_points();
    if (estimate > 1.1 * double(max_points_) + 64.0) refuse();
    graph_.vertices.reserve(
        static_cast<size_t>(std::min({estimate, double(max_points_), double(1 << 22)})));
    for (int w = 0; w < nv; ++w) add_vertex_point(w);
    graph_.edge_begin.assign(ne + 1, 0);
    for (int e = 0; e < ne; ++e) {
      const int first = size();
      graph_.edge_begin[e] = static_cast<int>(graph_.edge_nodes.size());
      add_edge_points(e);
      const size_t from = graph_.edge_nodes.size();
      for (int id = first; id < size(); ++id) graph_.edge_nodes.push_back(id);
      std::sort(graph_.edge_nodes.begin() + from, graph_.edge_nodes.end(), [&](int p, int q) {
        return key_less(key_of(graph_.vertices[p]), key_of(graph_.vertices[q]));
      });
    }
    graph_.edge_begin[ne] = static_cast<int>(graph_.edge_nodes.size());
    graph_.face_begin.assign(nf + 1, 0);
    for (int f = 0; f < nf; ++f) {
      graph_.face_begin[f] = size();  // added column by column: in key order
      if (map_.usable(f)) add_face_points(f);
    }
    graph_.face_begin[nf] = size();
    return std::move(graph_);
  }

 private:
  [[noreturn]] void refuse() const {
    throw InvalidInput("extract_quads: the map has more than " + std::to_string(max_points_) +
                       " grid points (max_grid_points); is its scale right?");
  }

  // Counts loop iterations of the point search, so that slivers spanning many grid lines
  // cannot make it run for ever either.
  void charge(int64_t n) {
    work_ += n;
    if (work_ > budget_) refuse();
  }

  // About the number of grid points: UV area plus the boundary length, in cells.
  double estimate_points() const {
    double area = 0.0, boundary = 0.0;
    const double s2 = double(S_) * double(S_);
    for (int f = 0; f < mesh_.num_faces(); ++f)
      area += std::abs(double(
                  orient(map_.corner_uv(f, 0), map_.corner_uv(f, 1), map_.corner_uv(f, 2)))) /
              (2.0 * s2);
    for (int e = 0; e < mesh_.num_edges(); ++e) {
      if (!mesh_.is_boundary_edge(e)) continue;
      const int f = mesh_.EF(e, 0);
      for (int i = 0; i < 3; ++i)
        if (mesh_.FE(f, i) == e) {
          const IPoint d = map_.corner_uv(f, (i + 1) % 3) - map_.corner_uv(f, i);
          boundary += (std::abs(double(d.u)) + std::abs(double(d.v))) / double(S_);
        }
    }
    return area + boundary + 16.0;
  }

  int size() const { return static_cast<int>(graph_.vertices.size()); }

  void add(GraphVertex&& g) {
    if (static_cast<long long>(graph_.vertices.size()) >= max_points_) refuse();
    if (g.type == GraphVertex::kAtVertex) graph_.vertex_node[g.element] = size();
    graph_.vertices.push_back(std::move(g));
  }

  void add_vertex_point(int w) {
    const int b = map_.fan_begin[w], n = map_.fan_begin[w + 1] - b;
    if (n == 0) return;
    GraphVertex g;
    g.type = GraphVertex::kAtVertex;
    g.element = w;
    g.p = map_.corner_uv(map_.fan[b].face, map_.fan[b].corner);
    g.integer = is_multiple(g.p.u, S_) && is_multiple(g.p.v, S_);
    const bool boundary = mesh_.boundary_vertex(w);
    const bool corner = boundary && is_corner(w);
    if (!g.integer && !corner && !(boundary && (is_multiple(g.p.u, S_) || is_multiple(g.p.v, S_))))
      return;
    if (boundary) g.slots.push_back(boundary_slot(Slot::kForward));
    int grid = 0;
    for (int i = 0; i < n; ++i) {
      const FanCorner c = map_.fan[b + i];
      if (!map_.usable(c.face)) continue;
      int dirs[4], in[4], m = 0;
      const int nd = candidates(map_.corner_uv(c.face, c.corner), S_, dirs);
      for (int j = 0; j < nd; ++j)
        if (in_sector(map_, c.face, c.corner, dirs[j]) &&
            !(boundary && i == 0 && along_next_edge(map_, c.face, c.corner, dirs[j])))
          in[m++] = dirs[j];
      // Within a sector (less than a half-turn) angular order is the order of cross().
      for (int j = 1; j < m; ++j)  // insertion sort of at most 4
        for (int l = j; l > 0 && cross(direction(in[l], 1), direction(in[l - 1], 1)) > 0; --l)
          std::swap(in[l], in[l - 1]);
      for (int j = 0; j < m; ++j) {
        Slot s;
        s.face = c.face;
        s.corner = c.corner;
        s.dir = s.dir0 = in[j];
        g.slots.push_back(s);
        ++grid;
      }
    }
    if (boundary) g.slots.push_back(boundary_slot(Slot::kBackward));
    if (!g.integer && !corner && grid == 0) return;  // an iso-line only touching the boundary
    add(std::move(g));
  }

  // A boundary vertex where the boundary turns in UV by more than the corner angle.
  bool is_corner(int w) const {
    double total = 0.0;
    for (int i = map_.fan_begin[w]; i < map_.fan_begin[w + 1]; ++i) {
      const FanCorner c = map_.fan[i];
      const IPoint o = map_.corner_uv(c.face, c.corner);
      const IPoint n = map_.corner_uv(c.face, (c.corner + 1) % 3) - o;
      const IPoint p = map_.corner_uv(c.face, (c.corner + 2) % 3) - o;
      total += std::atan2(double(cross(n, p)), double(dot(n, p)));
    }
    return std::abs(total - M_PI) > corner_radians_;
  }

  static Slot boundary_slot(Slot::Kind kind) {
    Slot s;
    s.kind = kind;
    return s;
  }

  // Slots of a point on edge e; `p` in the chart of EF(e,0).
  void edge_slots(int e, const IPoint& p, GraphVertex& g) {
    const int f0 = mesh_.EF(e, 0), f1 = mesh_.EF(e, 1);
    const int i = edge_in_face(mesh_, f0, e);
    const IPoint ev = map_.corner_uv(f0, (i + 1) % 3) - map_.corner_uv(f0, i);
    const bool boundary = f1 < 0;
    ChartMap to1;
    if (!boundary) to1 = map_.across(mesh_, e, f0);
    int dirs[4];
    const int nd = candidates(p, S_, dirs);
    std::vector<Slot> grid;
    for (int j = 0; j < nd; ++j) {
      const int d0 = dirs[j];
      const int side = sign(cross(ev, direction(d0, 1)));
      // Into f0 (left of the edge), into f1, or along the edge (traced in either face).
      const bool use0 = side > 0 || (side == 0 && !boundary);
      const bool use1 = !boundary && (side < 0 || (side == 0 && !map_.usable(f0)));
      Slot s;
      s.dir0 = d0;
      if (use0 && map_.usable(f0)) {
        s.face = f0;
        s.dir = d0;
      } else if (use1 && map_.usable(f1)) {
        s.face = f1;
        s.dir = to1.apply_dir(d0);
      } else {
        continue;
      }
      grid.push_back(s);
    }
    if (boundary) {
      // All grid slots lie strictly left of the edge: between forward and backward.
      std::sort(grid.begin(), grid.end(), [](const Slot& x, const Slot& y) {
        return cross(direction(x.dir0, 1), direction(y.dir0, 1)) > 0;
      });
      g.slots.push_back(boundary_slot(Slot::kForward));
      g.slots.insert(g.slots.end(), grid.begin(), grid.end());
      g.slots.push_back(boundary_slot(Slot::kBackward));
    } else {
      g.slots = grid;  // already in counter-clockwise order of dir0
    }
  }

  void add_edge_points(int e) {
    const int f0 = mesh_.EF(e, 0);
    const int i = edge_in_face(mesh_, f0, e);
    const IPoint a = map_.corner_uv(f0, i), b = map_.corner_uv(f0, (i + 1) % 3);
    const IPoint d = b - a;
    if (d == IPoint{}) return;
    const bool boundary = mesh_.is_boundary_edge(e);
    std::vector<int>& on_edge = graph_.boundary_points[e];
    // Integer points: iterate the axis with the smaller non-zero extent (or the only one).
    int axis = 0;
    if (d.u == 0)
      axis = 1;
    else if (d.v != 0 && std::abs(d.v) < std::abs(d.u))
      axis = 1;
    for (int ax = 0; ax < 2; ++ax) {
      if (d[ax] == 0) continue;
      if (ax != axis && !boundary) continue;
      const int other = 1 - ax;
      int64_t first, last;
      open_range(a[ax], b[ax], S_, first, last);
      charge(last - first + 1);
      for (int64_t k = first; k <= last; ++k) {
        const int64_t x = k * S_;
        // other coordinate = a[other] + (x - a[ax]) d[other] / d[ax] = num / den
        i128 den = d[ax];
        i128 num = static_cast<i128>(a[other]) * den + static_cast<i128>(x - a[ax]) * d[other];
        if (den < 0) {
          den = -den;
          num = -num;
        }
        const bool integer = num % (den * S_) == 0;
        GraphVertex g;
        g.type = integer ? GraphVertex::kOnEdge : GraphVertex::kCrossing;
        g.element = e;
        if (integer) {
          if (ax != axis) continue;  // found on the other axis' pass
          const int64_t y = static_cast<int64_t>(num / den);
          g.p = ax == 0 ? IPoint{x, y} : IPoint{y, x};
        } else {
          if (!boundary) continue;
          g.integer = false;
          g.axis = ax;
          g.value = x;
          g.num = num;
          g.den = den;
          // Chart point used for candidate directions: on the line, off the grid.
          g.p = ax == 0 ? IPoint{x, 1} : IPoint{1, x};
        }
        edge_slots(e, g.p, g);
        if (!g.integer && g.slots.size() <= 2) continue;  // no grid slot: not a vertex
        if (boundary) on_edge.push_back(size());
        add(std::move(g));
      }
    }
    if (boundary) sort_along_edge(on_edge, a, d);
  }

  // Orders the points of a boundary edge from a along d, exactly.
  void sort_along_edge(std::vector<int>& ids, const IPoint& a, const IPoint& d) const {
    (void)a;
    const int x = std::abs(d.u) >= std::abs(d.v) ? 0 : 1, y = 1 - x;
    const int sx = d[x] > 0 ? 1 : -1, sy = d[y] > 0 ? 1 : -1;
    // Coordinate `axis` of a point as num / den.
    auto coord = [&](const GraphVertex& g, int axis, i128& num, i128& den) {
      if (g.integer) {
        num = g.p[axis];
        den = 1;
      } else if (g.axis == axis) {
        num = g.value;
        den = 1;
      } else {
        num = g.num;
        den = g.den;
      }
    };
    std::sort(ids.begin(), ids.end(), [&](int p, int q) {
      const GraphVertex& gp = graph_.vertices[p];
      const GraphVertex& gq = graph_.vertices[q];
      i128 pxn, pxd, qxn, qxd, pyn, pyd, qyn, qyd;
      coord(gp, x, pxn, pxd);
      coord(gq, x, qxn, qxd);
      coord(gp, y, pyn, pyd);
      coord(gq, y, qyn, qyd);
      if (pxd == 1 && qxd == 1) return sx * (pxn - qxn) < 0;
      if (pyd == 1 && qyd == 1) return sy * (pyn - qyn) < 0;
      return sx * (pxn * qxd - qxn * pxd) < 0;  // one of the denominators is 1
    });
  }

  void add_face_points(int f) {
    IPoint c[3];
    for (int k = 0; k < 3; ++k) c[k] = map_.corner_uv(f, k);
    int64_t first, last;
    const int64_t umin = std::min({c[0].u, c[1].u, c[2].u}),
                  umax = std::max({c[0].u, c[1].u, c[2].u});
    open_range(umin, umax, S_, first, last);
    charge(last - first + 1);
    for (int64_t i = first; i <= last; ++i) {
      const int64_t x = i * S_;
      double lo = 1e300, hi = -1e300;
      for (int k = 0; k < 3; ++k) {
        const IPoint& p = c[k];
        const IPoint& q = c[(k + 1) % 3];
        if ((p.u <= x && x <= q.u) || (q.u <= x && x <= p.u)) {
          const double y =
              p.u == q.u ? double(p.v)
                         : double(p.v) + double(q.v - p.v) * double(x - p.u) / double(q.u - p.u);
          lo = std::min(lo, y);
          hi = std::max(hi, y);
        }
      }
      if (lo > hi) continue;
      const int64_t j0 = static_cast<int64_t>(std::floor(lo / double(S_))) - 1;
      const int64_t j1 = static_cast<int64_t>(std::ceil(hi / double(S_))) + 1;
      charge(j1 - j0 + 1);
      for (int64_t j = j0; j <= j1; ++j) {
        const IPoint q{x, j * S_};
        if (orient(c[0], c[1], q) <= 0 || orient(c[1], c[2], q) <= 0 || orient(c[2], c[0], q) <= 0)
          continue;
        GraphVertex g;
        g.type = GraphVertex::kInFace;
        g.element = f;
        g.p = q;
        for (int d = 0; d < 4; ++d) {
          Slot s;
          s.face = f;
          s.dir = s.dir0 = d;
          g.slots.push_back(s);
        }
        add(std::move(g));
      }
    }
  }

  const TriMesh& mesh_;
  const GridMap& map_;
  const int64_t S_;
  const long long max_points_;
  const double corner_radians_;
  const long long budget_;
  long long work_ = 0;
  GridGraph graph_;
};

int find_slot(const GraphVertex& g, int face, int dir, bool by_dir0) {
  for (size_t i = 0; i < g.slots.size(); ++i) {
    const Slot& s = g.slots[i];
    if (s.kind != Slot::kGrid) continue;
    if (by_dir0 ? s.dir0 == dir : (s.face == face && s.dir == dir)) return static_cast<int>(i);
  }
  return -1;
}

// The next multiple of S strictly beyond x in direction sgn.
int64_t next_multiple(i128 num, i128 den, int64_t S, int sgn) {
  const i128 k = floor_div(num, den * S);
  if (sgn > 0) return static_cast<int64_t>((k + 1) * S);
  if (k * S * den == num) return static_cast<int64_t>((k - 1) * S);
  return static_cast<int64_t>(k * S);
}

}  // namespace

int GridGraph::find(const GraphKey& key) const {
  if (key.type == GraphVertex::kAtVertex) return vertex_node[key.element];
  const auto less = [&](int id, const GraphKey& k) { return key_less(key_of(vertices[id]), k); };
  if (key.type == GraphVertex::kInFace) {
    int lo = face_begin[key.element], hi = face_begin[key.element + 1];
    while (lo < hi) {  // ids are consecutive: binary search on them directly
      const int mid = lo + (hi - lo) / 2;
      if (less(mid, key))
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo < face_begin[key.element + 1] && !key_less(key, key_of(vertices[lo])) ? lo : -1;
  }
  const auto first = edge_nodes.begin() + edge_begin[key.element];
  const auto last = edge_nodes.begin() + edge_begin[key.element + 1];
  const auto it = std::lower_bound(first, last, key, less);
  return it != last && !key_less(key, key_of(vertices[*it])) ? *it : -1;
}

GridGraph build_grid_graph(const TriMesh& mesh, const GridMap& map, long long max_points,
                           double corner_degrees) {
  return Builder(mesh, map, max_points, corner_degrees).build();
}

IPoint slot_target(const TriMesh& mesh, const GridMap& map, const GraphVertex& g, const Slot& s) {
  const int64_t S = map.scale;
  const int moving = s.dir & 1, sgn = s.dir < 2 ? 1 : -1;
  IPoint p;
  switch (g.type) {
    case GraphVertex::kInFace:
      p = g.p;
      break;
    case GraphVertex::kOnEdge:
      p = mesh.EF(g.element, 0) == s.face
              ? g.p
              : map.across(mesh, g.element, mesh.EF(g.element, 0)).apply(g.p);
      break;
    case GraphVertex::kAtVertex:
      p = map.corner_uv(s.face, s.corner);
      break;
    case GraphVertex::kCrossing: {  // boundary edge: s.face is EF(e,0), dir along the line
      const int64_t m = next_multiple(g.num, g.den, S, sgn);
      return g.axis == 0 ? IPoint{g.value, m} : IPoint{m, g.value};
    }
  }
  IPoint q = p;
  const int64_t m = next_multiple(p[moving], 1, S, sgn);
  (moving == 0 ? q.u : q.v) = m;
  return q;
}

bool resolve_landing(const TriMesh& mesh, const GridMap& map, const GridGraph& graph,
                     const Landing& l, int& vertex, int& slot) {
  const int back = (l.dir + 2) & 3;
  GraphKey key{};
  int face = -1, dir = back;
  bool by_dir0 = false;
  switch (l.kind) {
    case Landing::kFail:
      return false;
    case Landing::kFace:
      key = {GraphVertex::kInFace, l.element, l.point.u, l.point.v};
      face = l.face;
      break;
    case Landing::kEdge: {
      key = {GraphVertex::kOnEdge, l.element, l.point.u, l.point.v};
      by_dir0 = true;
      if (mesh.EF(l.element, 0) != l.face)
        dir = map.across(mesh, l.element, l.face).apply_dir(back);
      break;
    }
    case Landing::kBoundaryEdge: {
      const int axis = (l.dir & 1) ? 0 : 1;  // the constant coordinate of the line
      key = {GraphVertex::kCrossing, l.element, axis, l.point[axis]};
      by_dir0 = true;
      break;
    }
    case Landing::kVertex:
    case Landing::kBoundaryVertex: {
      key = {GraphVertex::kAtVertex, l.element, 0, 0};
      face = l.face;
      if (!in_sector(map, l.face, l.corner, back)) {
        if (!along_prev_edge(map, l.face, l.corner, back)) return false;
        const int i = (l.corner + 2) % 3;
        face = mesh.TT(l.face, i);
        if (face < 0) return false;
        dir = map.across(mesh, mesh.FE(l.face, i), l.face).apply_dir(back);
      }
      break;
    }
  }
  vertex = graph.find(key);
  if (vertex < 0) return false;
  slot = find_slot(graph.vertices[vertex], face, dir, by_dir0);
  return slot >= 0;
}

SurfacePoint locate(const TriMesh& mesh, const GridMap& map, const GraphVertex& g, Vec2& uv) {
  SurfacePoint out;
  out.bary.setZero();
  switch (g.type) {
    case GraphVertex::kInFace: {
      out.face = g.element;
      IPoint c[3];
      for (int k = 0; k < 3; ++k) c[k] = map.corner_uv(g.element, k);
      const long double total = static_cast<long double>(orient(c[0], c[1], c[2]));
      for (int k = 0; k < 3; ++k)
        out.bary(k) = static_cast<double>(
            static_cast<long double>(orient(g.p, c[(k + 1) % 3], c[(k + 2) % 3])) / total);
      break;
    }
    case GraphVertex::kOnEdge:
    case GraphVertex::kCrossing: {
      const int e = g.element, f0 = mesh.EF(e, 0);
      const int i = edge_in_face(mesh, f0, e);
      const IPoint a = map.corner_uv(f0, i), b = map.corner_uv(f0, (i + 1) % 3);
      const IPoint d = b - a;
      double t;
      if (g.type == GraphVertex::kCrossing) {
        t = double(g.value - a[g.axis]) / double(d[g.axis]);
      } else {
        const int x = std::abs(d.u) >= std::abs(d.v) ? 0 : 1;
        t = double(g.p[x] - a[x]) / double(d[x]);
      }
      out.face = f0;
      out.bary(i) = 1.0 - t;
      out.bary((i + 1) % 3) = t;
      break;
    }
    case GraphVertex::kAtVertex: {
      const FanCorner c = map.fan[map.fan_begin[g.element]];
      out.face = c.face;
      out.bary(c.corner) = 1.0;
      break;
    }
  }
  Vec2 sum = Vec2::Zero();
  for (int k = 0; k < 3; ++k) {
    const IPoint p = map.corner_uv(out.face, k);
    sum += out.bary(k) * Vec2(double(p.u), double(p.v));
  }
  uv = sum / double(map.scale);
  (void)mesh;
  return out;
}

}  // namespace quad_detail
}  // namespace framefield
