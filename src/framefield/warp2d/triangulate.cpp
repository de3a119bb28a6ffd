#include "framefield/warp2d/triangulate.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "framefield/core/error.h"
#include "framefield/warp2d/region_geometry.h"

namespace framefield {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Delaunay_mesh_vertex_base_2<Kernel>;
using FaceBase = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Exact_predicates_tag: constraints may cross; crossings become vertices.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
using Mesher = CGAL::Delaunay_mesher_2<Cdt, Criteria>;
using Point = Kernel::Point_2;

constexpr double kPiLocal = 3.14159265358979323846;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Checks that p is finite and inside the rectangle (with a tiny tolerance) and
// snaps it onto the rectangle.
Vec2 checked_point(const Vec2& p, double width, double height, const std::string& what) {
  const double tol = 1e-9 * std::max(width, height);
  if (!p.allFinite()) throw InvalidInput("triangulate_image: " + what + " is not finite");
  if (p.x() < -tol || p.x() > width + tol || p.y() < -tol || p.y() > height + tol)
    throw InvalidInput("triangulate_image: " + what + " (" + fmt(p.x()) + ", " + fmt(p.y()) +
                       ") is outside the image [0, " + fmt(width) + "] x [0, " + fmt(height) + "]");
  return Vec2(std::clamp(p.x(), 0.0, width), std::clamp(p.y(), 0.0, height));
}

// The input as a planar straight-line graph without near-coincidences: points
// closer than `eps` are merged, and a segment that passes within `eps` of a point
// is split there. Otherwise such near-coincidences (a disk vertex 1e-15 px off an
// edge of a polygon, say) produce slivers that no refinement can remove.
struct InputGraph {
  std::vector<Vec2> points;
  std::vector<std::pair<int, int>> segments;
};

class PointGrid {
 public:
  PointGrid(double width, double height, double cell)
      : cell_(cell),
        nx_(std::max(1, static_cast<int>(std::ceil(width / cell)))),
        ny_(std::max(1, static_cast<int>(std::ceil(height / cell)))) {}

  int cell_x(double x) const { return std::clamp(static_cast<int>(x / cell_), 0, nx_ - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>(y / cell_), 0, ny_ - 1); }
  long long key(int i, int j) const { return static_cast<long long>(j) * nx_ + i; }

  void add(int id, const Vec2& p) { cells_[key(cell_x(p.x()), cell_y(p.y()))].push_back(id); }

  // Calls f(id) for every point in the cells overlapping [lo, hi].
  template <class F>
  void visit(const Vec2& lo, const Vec2& hi, F&& f) const {
    const int i0 = cell_x(lo.x()), i1 = cell_x(hi.x()), j0 = cell_y(lo.y()), j1 = cell_y(hi.y());
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        auto it = cells_.find(key(i, j));
        if (it == cells_.end()) continue;
        for (int id : it->second) f(id);
      }
  }

 private:
  double cell_;
  int nx_, ny_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

// `base` points come first, with their ids, and none may merge (`who` names them in the
// error): the image's corners, or a mesh's vertices; `base_segments` join them.
InputGraph build_input_graph(double width, double height, const std::vector<Vec2>& base,
                             const std::vector<std::pair<int, int>>& base_segments,
                             const std::vector<std::vector<Vec2>>& outlines,
                             const std::vector<Vec2>& pins, const char* who) {
  const double size = std::max(width, height);
  const double eps = 1e-6 * size;
  size_t total = base.size() + pins.size();
  for (const auto& l : outlines) total += l.size();
  // About one point per cell on average, never finer than the tolerance.
  const double cell = std::max(10.0 * eps, std::sqrt(width * height / static_cast<double>(total)));
  PointGrid grid(width, height, cell);
  InputGraph g;
  auto add_point = [&](const Vec2& p) {
    int found = -1;
    const Vec2 e(eps, eps);
    grid.visit(p - e, p + e, [&](int id) {
      if (found < 0 && (g.points[id] - p).norm() <= eps) found = id;
    });
    if (found >= 0) return found;
    g.points.push_back(p);
    grid.add(static_cast<int>(g.points.size()) - 1, p);
    return static_cast<int>(g.points.size()) - 1;
  };
  std::vector<std::pair<int, int>> raw;
  auto add_segment = [&](int a, int b) {
    if (a != b) raw.emplace_back(a, b);
  };
  for (size_t i = 0; i < base.size(); ++i)
    if (add_point(base[i]) != static_cast<int>(i))
      throw InvalidInput(std::string(who) + ": vertex " + std::to_string(i) + " (" +
                         fmt(base[i].x()) + ", " + fmt(base[i].y()) + ") lies within " + fmt(eps) +
                         " of an earlier vertex; the refinement would merge them");
  for (const auto& [a, b] : base_segments) add_segment(a, b);
  for (size_t i = 0; i < outlines.size(); ++i) {
    const auto& loop = outlines[i];
    std::vector<int> ids;
    for (size_t j = 0; j < loop.size(); ++j)
      ids.push_back(add_point(checked_point(
          loop[j], width, height, "outlines[" + std::to_string(i) + "][" + std::to_string(j) + "]")));
    const size_t n_edges = ids.size() < 2 ? 0 : ids.size() == 2 ? 1 : ids.size();
    for (size_t j = 0; j < n_edges; ++j) add_segment(ids[j], ids[(j + 1) % ids.size()]);
  }
  for (size_t i = 0; i < pins.size(); ++i)
    add_point(checked_point(pins[i], width, height, "points[" + std::to_string(i) + "]"));

  // Crossings of input segments become points too (merged like the others), so
  // that the triangulation gets a planar graph and never constructs an
  // intersection itself: inexact intersection points of many crossing outlines
  // otherwise end as slivers. Near-linear (a uniform grid finds the candidates).
  {
    std::vector<Vec2> sa, sb;
    for (const auto& [i, j] : raw) {
      sa.push_back(g.points[i]);
      sb.push_back(g.points[j]);
    }
    for (const auto& [s, t] : segment_candidate_pairs(sa, sb)) {
      const auto [s0, s1] = raw[s];
      const auto [t0, t1] = raw[t];
      if (s0 == t0 || s0 == t1 || s1 == t0 || s1 == t1) continue;
      const Vec2 &a = sa[s], &b = sb[s], &c = sa[t], &d = sb[t];
      const double o3 = orient(c, d, a), o4 = orient(c, d, b);
      const double o1 = orient(a, b, c), o2 = orient(a, b, d);
      // Proper crossings only: touching and collinear cases put an existing
      // point on a segment, which the splitting below handles.
      if (!((o1 > 0) != (o2 > 0) && o1 != 0 && o2 != 0 && (o3 > 0) != (o4 > 0) && o3 != 0 &&
            o4 != 0))
        continue;
      const Vec2 x = a + (b - a) * (o3 / (o3 - o4));
      add_point(Vec2(std::clamp(x.x(), 0.0, width), std::clamp(x.y(), 0.0, height)));
    }
  }

  // Split every segment at the points within eps of its interior.
  for (const auto& [a, b] : raw) {
    const Vec2 pa = g.points[a], pb = g.points[b];
    const Vec2 d = pb - pa;
    const double len2 = d.squaredNorm();
    const Vec2 e(eps, eps);
    std::vector<std::pair<double, int>> on;
    grid.visit(pa.cwiseMin(pb) - e, pa.cwiseMax(pb) + e, [&](int id) {
      if (id == a || id == b) return;
      const Vec2& q = g.points[id];
      const double t = (q - pa).dot(d) / len2;
      if (t <= 0.0 || t >= 1.0) return;
      if ((pa + t * d - q).norm() <= eps) on.emplace_back(t, id);
    });
    std::sort(on.begin(), on.end());
    int prev = a;
    for (const auto& [t, id] : on) {
      g.segments.emplace_back(prev, id);
      prev = id;
    }
    g.segments.emplace_back(prev, b);
  }
  return g;
}

std::vector<Cdt::Vertex_handle> insert_input(Cdt& cdt, const InputGraph& g) {
  std::vector<Cdt::Vertex_handle> vh(g.points.size());
  for (size_t i = 0; i < g.points.size(); ++i)
    vh[i] = cdt.insert(Point(g.points[i].x(), g.points[i].y()));
  for (const auto& [a, b] : g.segments) cdt.insert_constraint(vh[a], vh[b]);
  return vh;
}

int count_domain_faces(const Cdt& cdt);

// Seeds for the refinement: a triangular lattice with the given spacing, minus
// the points closer than half a spacing to the border or to any input point or
// segment (the refinement fills those bands, graded to the input). Inserting the
// lattice at once (spatially sorted) is several times faster than letting the
// refinement insert the same points one by one, and its equilateral triangles
// already meet the size and angle bounds.
// `inside(p)` says whether a lattice point lies in the domain (a mesh's faces; the whole
// rectangle for an image).
template <class Inside>
std::vector<Point> lattice_seeds(double width, double height, double spacing, const InputGraph& g,
                                 Inside&& inside) {
  const double margin = 0.5 * spacing;
  const double cell = spacing;
  const int nx = std::max(1, static_cast<int>(std::ceil(width / cell)));
  const int ny = std::max(1, static_cast<int>(std::ceil(height / cell)));
  std::vector<std::vector<int>> cells(static_cast<size_t>(nx) * ny);
  auto cx = [&](double x) { return std::clamp(static_cast<int>(x / cell), 0, nx - 1); };
  auto cy = [&](double y) { return std::clamp(static_cast<int>(y / cell), 0, ny - 1); };
  // Segments, then every point as a degenerate segment (pins).
  std::vector<std::pair<int, int>> segs = g.segments;
  for (size_t i = 0; i < g.points.size(); ++i)
    segs.emplace_back(static_cast<int>(i), static_cast<int>(i));
  for (size_t k = 0; k < segs.size(); ++k) {
    const Vec2& a = g.points[segs[k].first];
    const Vec2& b = g.points[segs[k].second];
    const Vec2 lo = a.cwiseMin(b) - Vec2(margin, margin), hi = a.cwiseMax(b) + Vec2(margin, margin);
    // The image border is handled below; skip its four sides.
    if ((a.x() == b.x() && (a.x() == 0.0 || a.x() == width)) ||
        (a.y() == b.y() && (a.y() == 0.0 || a.y() == height)))
      continue;
    for (int j = cy(lo.y()); j <= cy(hi.y()); ++j)
      for (int i = cx(lo.x()); i <= cx(hi.x()); ++i)
        cells[static_cast<size_t>(j) * nx + i].push_back(static_cast<int>(k));
  }
  auto near_input = [&](const Vec2& p) {
    for (int k : cells[static_cast<size_t>(cy(p.y())) * nx + cx(p.x())]) {
      const Vec2& a = g.points[segs[k].first];
      const Vec2 d = g.points[segs[k].second] - a;
      const double len2 = d.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
      if ((a + t * d - p).squaredNorm() < margin * margin) return true;
    }
    return false;
  };
  std::vector<Point> out;
  const double dy = spacing * std::sqrt(3.0) / 2.0;
  int row = 0;
  for (double y = margin; y <= height - margin; y += dy, ++row)
    for (double x = margin + (row % 2 ? 0.5 * spacing : 0.0); x <= width - margin; x += spacing) {
      const Vec2 p(x, y);
      if (!near_input(p) && inside(p)) out.emplace_back(x, y);
    }
  return out;
}

// Builds the constrained triangulation of the input plus a lattice of the given
// spacing and refines it to the size bound.
// With a domain test `inside`, the faces outside it (holes, the convex hull around a
// mesh) are marked out of the domain by seeds before the refinement and left alone.
template <class Inside>
int mesh_once(Cdt& cdt, const InputGraph& input, double width, double height, double spacing,
              double shape_bound, double size_bound, Inside&& inside, bool whole_rectangle,
              std::vector<Cdt::Vertex_handle>* handles = nullptr) {
  cdt.clear();
  std::vector<Cdt::Vertex_handle> vh = insert_input(cdt, input);
  const std::vector<Point> seeds = lattice_seeds(width, height, spacing, input, inside);
  cdt.insert(seeds.begin(), seeds.end());
  Mesher mesher(cdt, Criteria(shape_bound, size_bound));
  if (!whole_rectangle) {
    std::vector<Point> outside;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      const Point c = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(),
                                     f->vertex(2)->point());
      if (!inside(Vec2(c.x(), c.y()))) outside.push_back(c);
    }
    mesher.set_seeds(outside.begin(), outside.end(), false);
  }
  mesher.refine_mesh();
  if (handles) *handles = std::move(vh);
  return count_domain_faces(cdt);
}

int count_domain_faces(const Cdt& cdt) {
  int n = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain()) ++n;
  return n;
}

// The faces in the domain as a mesh (counter-clockwise, z = 0); `index` (if given) gets
// the mesh vertex of every CGAL vertex used.
TriMesh domain_mesh(const Cdt& cdt, int count, const char* name,
                    std::unordered_map<Cdt::Vertex_handle, int>* index_out) {
  std::unordered_map<Cdt::Vertex_handle, int> index;
  index.reserve(cdt.number_of_vertices());
  MatXd V(static_cast<Eigen::Index>(cdt.number_of_vertices()), 3);
  MatXi F(count, 3);
  int nv = 0, nf = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    for (int i = 0; i < 3; ++i) {
      const Cdt::Vertex_handle v = f->vertex(i);
      auto it = index.find(v);
      if (it == index.end()) {
        it = index.emplace(v, nv).first;
        V.row(nv) << v->point().x(), v->point().y(), 0.0;
        ++nv;
      }
      F(nf, i) = it->second;  // CGAL faces are counter-clockwise
    }
    ++nf;
  }
  V.conservativeResize(nv, 3);
  if (index_out) *index_out = std::move(index);
  return make_tri_mesh(V, F, name);
}

// Which triangle of a planar mesh contains a point: a uniform grid of the triangles'
// bounding boxes; the candidate with the largest smallest barycentric coordinate wins.
class TriangleLocator {
 public:
  TriangleLocator(const MatXd& V, const MatXi& F, double width, double height)
      : V_(V), F_(F), grid_(width, height,
                           std::max(1e-12 * std::max(width, height),
                                    std::sqrt(width * height / std::max<Eigen::Index>(1, F.rows())))) {
    for (int t = 0; t < F.rows(); ++t) {
      Vec2 lo = corner(t, 0), hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo = lo.cwiseMin(corner(t, k));
        hi = hi.cwiseMax(corner(t, k));
      }
      for (int j = grid_.cell_y(lo.y()); j <= grid_.cell_y(hi.y()); ++j)
        for (int i = grid_.cell_x(lo.x()); i <= grid_.cell_x(hi.x()); ++i)
          cells_[grid_.key(i, j)].push_back(t);
    }
  }

  // The triangle whose smallest barycentric coordinate of p is largest (-1 if no
  // triangle's box holds p); `margin` gets that coordinate (< 0: p is outside it).
  int locate(const Vec2& p, double* margin) const {
    int best = -1;
    double best_b = -std::numeric_limits<double>::infinity();
    auto it = cells_.find(grid_.key(grid_.cell_x(p.x()), grid_.cell_y(p.y())));
    if (it != cells_.end())
      for (int t : it->second) {
        const Vec2 a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
        const double area = orient(a, b, c);
        if (area == 0.0) continue;
        const double m = std::min({orient(p, b, c), orient(a, p, c), orient(a, b, p)}) / area;
        if (m > best_b) {
          best_b = m;
          best = t;
        }
      }
    if (margin) *margin = best_b;
    return best;
  }

  bool inside(const Vec2& p) const {
    double m = 0.0;
    return locate(p, &m) >= 0 && m >= -1e-12;
  }

 private:
  Vec2 corner(int t, int k) const { return Vec2(V_(F_(t, k), 0), V_(F_(t, k), 1)); }
  const MatXd& V_;
  const MatXi& F_;
  PointGrid grid_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

// The pieces of the outline segments that lie in the mesh: every segment is cut where it
// crosses a boundary edge, and the pieces whose middle is in a triangle are kept (as
// two-point outlines).
std::vector<std::vector<Vec2>> outlines_in_mesh(const std::vector<std::vector<Vec2>>& outlines,
                                                const TriMesh& mesh,
                                                const TriangleLocator& locator) {
  std::vector<Vec2> a, b;
  for (const auto& loop : outlines) {
    const size_t n = loop.size() < 2 ? 0 : loop.size() == 2 ? 1 : loop.size();
    for (size_t j = 0; j < n; ++j) {
      a.push_back(loop[j]);
      b.push_back(loop[(j + 1) % loop.size()]);
    }
  }
  const size_t outline_segments = a.size();
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int u = mesh.F(f, k), v = mesh.F(f, (k + 1) % 3);
      if (!(mesh.boundary_vertex(u) && mesh.boundary_vertex(v))) continue;
      a.emplace_back(mesh.V(u, 0), mesh.V(u, 1));
      b.emplace_back(mesh.V(v, 0), mesh.V(v, 1));
    }
  std::vector<std::vector<double>> cuts(outline_segments);
  for (const auto& [i, j] : segment_candidate_pairs(a, b)) {
    if (static_cast<size_t>(i) >= outline_segments || static_cast<size_t>(j) < outline_segments)
      continue;  // only outline x mesh edge (pairs are sorted, i < j)
    const Vec2 &p = a[i], &q = b[i], &c = a[j], &d = b[j];
    const double o1 = orient(c, d, p), o2 = orient(c, d, q);
    const double o3 = orient(p, q, c), o4 = orient(p, q, d);
    if ((o1 > 0) == (o2 > 0) || (o3 > 0) == (o4 > 0) || o1 == o2) continue;
    cuts[i].push_back(o1 / (o1 - o2));
  }
  std::vector<std::vector<Vec2>> out;
  for (size_t i = 0; i < outline_segments; ++i) {
    std::vector<double>& t = cuts[i];
    t.push_back(0.0);
    t.push_back(1.0);
    std::sort(t.begin(), t.end());
    for (size_t k = 0; k + 1 < t.size(); ++k) {
      if (!(t[k + 1] > t[k])) continue;
      const Vec2 p = a[i] + t[k] * (b[i] - a[i]), q = a[i] + t[k + 1] * (b[i] - a[i]);
      if (locator.inside(0.5 * (p + q))) out.push_back({p, q});
    }
  }
  return out;
}

}  // namespace

int default_triangle_count(double width, double height) {
  const double n = std::clamp(width * height / 100.0, 2000.0, 12000.0);
  return std::isfinite(n) ? static_cast<int>(n) : 2000;
}

TriMesh triangulate_image(double width, double height,
                          const std::vector<std::vector<Vec2>>& outlines,
                          const std::vector<Vec2>& points, const TriangulateOptions& options) {
  if (!(std::isfinite(width) && std::isfinite(height) && width > 0.0 && height > 0.0))
    throw InvalidInput("triangulate_image: image size must be positive and finite (got " +
                       fmt(width) + " x " + fmt(height) + ")");
  options.validate();

  const int target = options.target_triangles > 0 ? options.target_triangles
                                                  : default_triangle_count(width, height);
  const double sine = std::sin(options.min_angle_deg * kPiLocal / 180.0);
  const double shape_bound = sine * sine;
  // Edge length of an equilateral triangle with area (w * h) / target: the
  // lattice spacing. The size bound on the longest edge lets the refinement
  // grade the mesh towards the input without splitting lattice triangles.
  double spacing = std::sqrt(4.0 / std::sqrt(3.0) * width * height / target);
  const std::vector<Vec2> corners = {Vec2(0, 0), Vec2(width, 0), Vec2(width, height),
                                      Vec2(0, height)};
  const InputGraph input = build_input_graph(width, height, corners, {{0, 1}, {1, 2}, {2, 3}, {3, 0}},
                                             outlines, points, "triangulate_image");
  const auto everywhere = [](const Vec2&) { return true; };
  Cdt cdt;
  int count = mesh_once(cdt, input, width, height, spacing, shape_bound, 1.5 * spacing,
                        everywhere, true);
  // Input features (short outline edges, narrow gaps) add triangles: rescale
  // the spacing by the observed ratio, at most twice.
  for (int pass = 0; pass < 2; ++pass) {
    const double ratio = static_cast<double>(count) / target;
    if (ratio > 0.9 && ratio < 1.1) break;
    spacing *= std::sqrt(ratio);
    const int previous = count;
    count = mesh_once(cdt, input, width, height, spacing, shape_bound, 1.5 * spacing,
                      everywhere, true);
    if (count == previous) break;
  }

  return domain_mesh(cdt, count, "triangulate_image", nullptr);
}

RefinedMesh refine_planar_mesh(const MatXd& V, const MatXi& F,
                               const std::vector<std::vector<Vec2>>& outlines,
                               const std::vector<Vec2>& points, const TriangulateOptions& options) {
  options.validate();
  const TriMesh input = make_tri_mesh(V, F, "refine_planar_mesh");
  const double width = V.col(0).maxCoeff(), height = V.col(1).maxCoeff();
  if (!(V.col(0).minCoeff() >= 0.0) || !(V.col(1).minCoeff() >= 0.0) || !(width > 0.0) ||
      !(height > 0.0) || !std::isfinite(width) || !std::isfinite(height))
    throw InvalidInput("refine_planar_mesh: the vertices must lie in [0, w] x [0, h] with w, h > 0 "
                       "and finite, touching x = 0 and y = 0");
  std::vector<char> used(static_cast<size_t>(V.rows()), 0);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(F(f, k))] = 1;
  for (int v = 0; v < V.rows(); ++v)
    if (!used[static_cast<size_t>(v)])
      throw InvalidInput("refine_planar_mesh: vertex " + std::to_string(v) +
                         " is used by no face (the refinement keeps only the faces' vertices)");
  const TriangleLocator locator(V, F, width, height);
  std::vector<Vec2> base(static_cast<size_t>(V.rows()));
  for (int v = 0; v < V.rows(); ++v) base[static_cast<size_t>(v)] = Vec2(V(v, 0), V(v, 1));
  std::vector<std::pair<int, int>> edges;
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      // Each edge once: the inner ones from the face that runs them upwards.
      if (a < b || (input.boundary_vertex(a) && input.boundary_vertex(b))) edges.emplace_back(a, b);
    }
  std::sort(edges.begin(), edges.end(), [](auto p, auto q) {
    return std::minmax(p.first, p.second) < std::minmax(q.first, q.second);
  });
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](auto p, auto q) {
                            return std::minmax(p.first, p.second) == std::minmax(q.first, q.second);
                          }),
              edges.end());
  std::vector<Vec2> pins;
  for (const Vec2& p : points)
    if (locator.inside(p)) pins.push_back(p);
  const InputGraph graph =
      build_input_graph(width, height, base, edges, outlines_in_mesh(outlines, input, locator), pins,
                        "refine_planar_mesh");

  double area = 0.0;
  for (int f = 0; f < input.num_faces(); ++f) area += input.area(f);
  const int target = options.target_triangles > 0
                         ? options.target_triangles
                         : std::clamp(4 * static_cast<int>(F.rows()), 2000, 12000);
  const double sine = std::sin(options.min_angle_deg * kPiLocal / 180.0);
  const double shape_bound = sine * sine;
  double spacing = std::sqrt(4.0 / std::sqrt(3.0) * area / target);
  const auto inside = [&](const Vec2& p) { return locator.inside(p); };
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;
  int count = mesh_once(cdt, graph, width, height, spacing, shape_bound, 1.5 * spacing, inside,
                        false, &handles);
  for (int pass = 0; pass < 2; ++pass) {
    const double ratio = static_cast<double>(count) / target;
    if (ratio > 0.9 && ratio < 1.1) break;
    spacing *= std::sqrt(ratio);
    const int previous = count;
    count = mesh_once(cdt, graph, width, height, spacing, shape_bound, 1.5 * spacing, inside, false,
                      &handles);
    if (count == previous) break;
  }
  std::unordered_map<Cdt::Vertex_handle, int> index;
  RefinedMesh out;
  out.mesh = domain_mesh(cdt, count, "refine_planar_mesh", &index);
  out.input_vertex.resize(static_cast<size_t>(V.rows()));
  for (int v = 0; v < V.rows(); ++v) {
    const auto it = index.find(handles[static_cast<size_t>(v)]);
    if (it == index.end())
      throw SolverError("refine_planar_mesh: vertex " + std::to_string(v) +
                        " is not a vertex of the refined domain");
    out.input_vertex[static_cast<size_t>(v)] = it->second;
  }
  out.face_source.resize(static_cast<size_t>(out.mesh.num_faces()));
  for (int f = 0; f < out.mesh.num_faces(); ++f) {
    Vec2 c = Vec2::Zero();
    for (int k = 0; k < 3; ++k) c += out.mesh.V.row(out.mesh.F(f, k)).head<2>().transpose() / 3.0;
    out.face_source[static_cast<size_t>(f)] = locator.locate(c, nullptr);
  }
  return out;
}

}  // namespace framefield
