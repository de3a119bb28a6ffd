#include "framefield/quad/grid_map.h"

#include <cmath>
#include <sstream>

#include "framefield/core/error.h"

namespace framefield {
namespace quad_detail {

namespace {

Vec2 rotate_d(const Vec2& p, int k) {
  switch (k & 3) {
    case 0:
      return p;
    case 1:
      return {-p.y(), p.x()};
    case 2:
      return {-p.x(), -p.y()};
    default:
      return {p.y(), -p.x()};
  }
}

int local_index(const TriMesh& mesh, int f, int v) {
  for (int k = 0; k < 3; ++k)
    if (mesh.F(f, k) == v) return k;
  return -1;
}

void check_input(const TriMesh& mesh, const MatXd& uv, double tolerance, const std::string& what) {
  if (mesh.num_faces() == 0) throw InvalidInput(what + ": the mesh has no faces");
  if (uv.rows() != 3 * static_cast<Eigen::Index>(mesh.num_faces()) || uv.cols() != 2)
    throw InvalidInput(what + ": corner_uv must be #F*3 x 2 = " +
                       std::to_string(3 * static_cast<long long>(mesh.num_faces())) + " x 2, got " +
                       std::to_string(uv.rows()) + " x " + std::to_string(uv.cols()));
  if (!(tolerance > 0.0 && tolerance < 0.25))
    throw InvalidInput(what + ": seam_tolerance must be in (0, 0.25), got " +
                       std::to_string(tolerance));
  for (Eigen::Index r = 0; r < uv.rows(); ++r)
    for (int c = 0; c < 2; ++c) {
      const double x = uv(r, c);
      if (std::isfinite(x) && std::abs(x) <= kMaxGridCoordinate) continue;
      const std::string where = "corner_uv row " + std::to_string(r) + " (face " +
                                std::to_string(r / 3) + ", corner " + std::to_string(r % 3) + ")";
      if (!std::isfinite(x)) throw InvalidInput(what + ": " + where + " is not finite");
      {
        std::ostringstream msg;
        msg << what << ": " << where << ": |uv| = " << std::abs(x) << " exceeds "
            << kMaxGridCoordinate << " grid units";
        throw InvalidInput(msg.str());
      }
    }
}

// Transition of interior edge e (chart of f1 -> chart of f0) in grid units, by rounding.
ChartMap derive_transition(const TriMesh& mesh, const MatXd& uv, int e, double tolerance,
                           const std::string& what) {
  const int f0 = mesh.EF(e, 0), f1 = mesh.EF(e, 1);
  const int a = mesh.EV(e, 0), b = mesh.EV(e, 1);
  const Vec2 p0a = uv.row(3 * f0 + local_index(mesh, f0, a)).transpose();
  const Vec2 p0b = uv.row(3 * f0 + local_index(mesh, f0, b)).transpose();
  const Vec2 p1a = uv.row(3 * f1 + local_index(mesh, f1, a)).transpose();
  const Vec2 p1b = uv.row(3 * f1 + local_index(mesh, f1, b)).transpose();
  double best = 1e300;
  ChartMap out;
  for (int k = 0; k < 4; ++k) {
    const Vec2 ra = rotate_d(p1a, k), rb = rotate_d(p1b, k);
    const Vec2 t = (p0a - ra).array().round().matrix();
    const double residual =
        std::max((ra + t - p0a).cwiseAbs().maxCoeff(), (rb + t - p0b).cwiseAbs().maxCoeff());
    if (residual < best) {
      best = residual;
      out.k = k;
      out.t = {static_cast<int64_t>(t.x()), static_cast<int64_t>(t.y())};
    }
  }
  if (best > tolerance) {
    std::ostringstream msg;
    msg << what << ": the map is not seamless across edge " << e << " (vertices " << a << "-" << b
        << ", faces " << f0 << " and " << f1
        << "): no rotation by k*90 degrees and integer translation maps one side onto the "
           "other (best mismatch "
        << best << " > seam_tolerance " << tolerance << ")";
    throw InvalidInput(msg.str());
  }
  return out;
}

// Counter-clockwise fans of every vertex.
void build_fans(const TriMesh& mesh, GridMap& map) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<FanCorner> any(nv, FanCorner{-1, -1});
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) any[mesh.F(f, k)] = {f, k};
  map.fan_begin.assign(nv + 1, 0);
  map.fan.clear();
  map.fan.reserve(3 * nf);
  for (int v = 0; v < nv; ++v) {
    map.fan_begin[v] = static_cast<int>(map.fan.size());
    FanCorner c = any[v];
    if (c.face < 0) continue;
    if (mesh.boundary_vertex(v)) {  // rewind to the face whose edge v -> next is boundary
      for (int guard = 0; guard <= nf; ++guard) {
        const int prev = mesh.TT(c.face, c.corner);
        if (prev < 0) break;
        c = {prev, local_index(mesh, prev, v)};
      }
    }
    const FanCorner first = c;
    for (int guard = 0; guard <= nf; ++guard) {
      map.fan.push_back(c);
      const int next = mesh.TT(c.face, (c.corner + 2) % 3);
      if (next < 0 || next == first.face) break;
      c = {next, local_index(mesh, next, v)};
    }
  }
  map.fan_begin[nv] = static_cast<int>(map.fan.size());
}

// Chart change from fan corner i to fan corner i+1 (across the edge prev -> v of face i).
ChartMap fan_step(const TriMesh& mesh, const GridMap& map, const FanCorner& c) {
  const int e = mesh.FE(c.face, (c.corner + 2) % 3);
  return map.across(mesh, e, c.face);
}

}  // namespace

GridMap make_grid_map(const TriMesh& mesh, const MatXd& corner_uv, double tolerance,
                      const std::string& what) {
  check_input(mesh, corner_uv, tolerance, what);
  GridMap map;
  const int ne = mesh.num_edges(), nv = mesh.num_vertices(), nf = mesh.num_faces();

  // Fixed point: |coordinate| * S < 2^46, translations included.
  const double largest = corner_uv.cwiseAbs().maxCoeff() + 2.0;
  int bits = 46;
  while (bits > 0 && std::ldexp(1.0, 46 - bits) < 2.0 * largest) --bits;
  map.scale = int64_t(1) << bits;
  const int64_t S = map.scale;

  map.transition.assign(ne, ChartMap{});
  for (int e = 0; e < ne; ++e) {
    if (mesh.is_boundary_edge(e)) continue;
    ChartMap t = derive_transition(mesh, corner_uv, e, tolerance, what);
    t.t = {t.t.u * S, t.t.v * S};
    map.transition[e] = t;
  }
  build_fans(mesh, map);

  // Snap: one representative corner per vertex, propagated around its fan by the exact
  // transitions, so that every transition holds exactly at both ends of every edge.
  map.uv.assign(3 * nf, IPoint{});
  map.cone.assign(nv, 0);
  std::vector<ChartMap> to_corner;
  for (int v = 0; v < nv; ++v) {
    const int b = map.fan_begin[v], n = map.fan_begin[v + 1] - b;
    if (n == 0) continue;
    to_corner.assign(n, ChartMap{});
    for (int i = 1; i < n; ++i)
      to_corner[i] = fan_step(mesh, map, map.fan[b + i - 1]).after(to_corner[i - 1]);
    const FanCorner rep = map.fan[b];
    const Vec2 x = corner_uv.row(3 * rep.face + rep.corner).transpose();
    IPoint p{std::llround(x.x() * S), std::llround(x.y() * S)};
    if (!mesh.boundary_vertex(v)) {
      const ChartMap hol = fan_step(mesh, map, map.fan[b + n - 1]).after(to_corner[n - 1]);
      if (hol.k == 0 && hol.t != IPoint{}) {
        std::ostringstream msg;
        msg << what << ": the transitions around vertex " << v << " compose to a translation by ("
            << double(hol.t.u) / S << ", " << double(hol.t.v) / S
            << "): the map is not seamless there";
        throw InvalidInput(msg.str());
      }
      if (hol.k != 0) {
        // Cone point c = R^k c + t: (I - R^k) c = t. Twice c is integral in grid units.
        const IPoint t = hol.t;
        IPoint c2;  // 2c in fixed point
        if (hol.k == 2)
          c2 = t;
        else if (hol.k == 1)
          c2 = {t.u - t.v, t.u + t.v};  // 2 (I - R)^-1 = [[1, -1], [1, 1]]
        else
          c2 = {t.u + t.v, t.v - t.u};  // 2 (I - R^3)^-1 = [[1, 1], [-1, 1]]
        const IPoint c{c2.u / 2, c2.v / 2};
        const double du = std::abs(double(c.u) / S - x.x()), dv = std::abs(double(c.v) / S - x.y());
        std::ostringstream msg;
        msg << what << ": vertex " << v << " is a cone (rotation by " << 90 * hol.k
            << " degrees around it) with cone point (" << double(c2.u) / (2.0 * S) << ", "
            << double(c2.v) / (2.0 * S) << ")";
        if (!is_multiple(c2.u, 2 * S) || !is_multiple(c2.v, 2 * S)) {
          msg << ", which is not an integer point: singular vertices must lie on the grid";
          throw InvalidInput(msg.str());
        }
        if (std::max(du, dv) > tolerance * n) {
          msg << ", but it lies at (" << x.x() << ", " << x.y() << ")";
          throw InvalidInput(msg.str());
        }
        p = c;
        map.cone[v] = hol.k;
        ++map.singular;
      }
    }
    for (int i = 0; i < n; ++i) {
      const FanCorner c = map.fan[b + i];
      map.uv[3 * c.face + c.corner] = to_corner[i].apply(p);
    }
  }

  map.orientation.assign(nf, 0);
  for (int f = 0; f < nf; ++f) {
    const int s = sign(orient(map.corner_uv(f, 0), map.corner_uv(f, 1), map.corner_uv(f, 2)));
    map.orientation[f] = s;
    map.flipped += s < 0;
    map.degenerate += s == 0;
  }
  return map;
}

}  // namespace quad_detail
}  // namespace framefield
