#include "framefield/warp2d/mesh_warp.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/mesh_io.h"
#include "framefield/core/polygon_triangulation.h"
#include "framefield/warp2d/detail/constraint_items.h"

#include <nlohmann/json.hpp>

namespace framefield {
namespace {

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// Signed area of a triangle of positions (x, y) in rows of V.
double signed_area(const MatXd& V, int a, int b, int c) {
  return 0.5 * ((V(b, 0) - V(a, 0)) * (V(c, 1) - V(a, 1)) -
                (V(b, 1) - V(a, 1)) * (V(c, 0) - V(a, 0)));
}

/// Shifts every [x, y] the file format defines by -(x0, y0); leaves anything else for
/// the parser to refuse.
void shift_point(nlohmann::json& p, double x0, double y0) {
  if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number()) {
    p[0] = p[0].get<double>() - x0;
    p[1] = p[1].get<double>() - y0;
  }
}

void shift_points(nlohmann::json& list, double x0, double y0) {
  if (!list.is_array()) return;
  for (auto& p : list) shift_point(p, x0, y0);
}

}  // namespace

bool is_mesh_path(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == ".obj" || e == ".off" || e == ".ply";
}

PlanarMesh read_planar_mesh(const std::string& path) {
  const MeshData d = read_mesh_data(path);
  PlanarMesh m;
  m.source = path;
  m.V = d.V;
  m.faces = d.polygons;
  m.TC = d.TC;
  m.face_tc = d.polygon_tc;
  if (m.V.rows() == 0 || m.faces.empty())
    throw InvalidInput(path + ": the mesh has no vertices or no faces");
  for (int v = 0; v < m.V.rows(); ++v)
    if (!m.V.row(v).allFinite())
      throw InvalidInput(path + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
  const double diag = (m.V.leftCols(2).colwise().maxCoeff() - m.V.leftCols(2).colwise().minCoeff())
                          .norm();
  const double z0 = m.V(0, 2);
  for (int v = 0; v < m.V.rows(); ++v)
    if (std::abs(m.V(v, 2) - z0) > 1e-9 * diag)
      throw InvalidInput(path + ": the mesh is not planar: vertex " + std::to_string(v) +
                         " has z = " + num(m.V(v, 2)) + " but vertex 0 has z = " + num(z0) +
                         " (framewarp warps flat meshes with all z equal; for frame fields on "
                         "a curved surface use framequad)");
  mesh_domain(m);
  // The validation framequad's reader does: zero-area faces, manifoldness, orientation.
  MatXd V2 = m.V;
  V2.col(2).setConstant(0.0);
  make_tri_mesh(V2, d.F, path);
  return m;
}

MeshDomain mesh_domain(const PlanarMesh& mesh) {
  MeshDomain dom;
  if (mesh.V.rows() == 0) throw InvalidInput(mesh.source + ": the mesh has no vertices");
  const Vec2 lo = mesh.V.leftCols(2).colwise().minCoeff().transpose();
  const Vec2 hi = mesh.V.leftCols(2).colwise().maxCoeff().transpose();
  dom.x0 = lo.x();
  dom.y0 = lo.y();
  dom.width = hi.x() - lo.x();
  dom.height = hi.y() - lo.y();
  if (!(dom.width > 0.0) || !(dom.height > 0.0))
    throw InvalidInput(mesh.source + ": the mesh is degenerate: its bounding box is " +
                       num(dom.width) + " x " + num(dom.height) + " (all vertices on a line)");
  return dom;
}

ConstraintSet parse_mesh_constraints(const std::string& json_text, const std::string& source,
                                     const MeshDomain& dom) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception&) {
    return parse_constraints(json_text, source, dom.width, dom.height);  // its message
  }
  if (j.is_object()) {
    if (j.contains("pins")) shift_points(j["pins"], dom.x0, dom.y0);
    if (j.contains("constraints") && j["constraints"].is_array())
      for (auto& item : j["constraints"]) {
        if (!item.is_object()) continue;
        if (item.contains("point")) shift_point(item["point"], dom.x0, dom.y0);
        for (const char* key : {"polygon", "stroke", "pins"})
          if (item.contains(key)) shift_points(item[key], dom.x0, dom.y0);
      }
  }
  try {
    return parse_constraints(j.dump(), source, dom.width, dom.height);
  } catch (const InvalidInput& e) {
    std::string msg = e.what();
    const auto at = msg.find("is outside the image");
    if (at == std::string::npos) throw;
    msg = msg.substr(0, at) + "(relative to the lower corner) is outside the mesh's bounding box [" +
          num(dom.x0) + ", " + num(dom.x0 + dom.width) + "] x [" + num(dom.y0) + ", " +
          num(dom.y0 + dom.height) + "] (mesh units, y up)";
    throw InvalidInput(msg);
  }
}

ConstraintSet read_mesh_constraints(const std::string& path, const MeshDomain& domain) {
  return parse_mesh_constraints(read_file(path, "constraints file"), path, domain);
}

MeshWarpSolution solve_mesh_warp(const PlanarMesh& mesh, const ConstraintSet& constraints,
                                 const WarpOptions& options) {
  options.validate();
  MeshWarpSolution out;
  out.domain = mesh_domain(mesh);
  const MeshDomain& dom = out.domain;
  WarpSolution& s = out.warp;
  s.width = dom.width;
  s.height = dom.height;
  s.border = constraints.border;
  const auto t0 = std::chrono::steady_clock::now();
  if (options.progress) options.progress("triangulate", 0.0, options.progress_user);

  // Triangulate the file faces as the readers do, in domain coordinates.
  MatXd V(mesh.V.rows(), 3);
  V.col(0) = mesh.V.col(0).array() - dom.x0;
  V.col(1) = mesh.V.col(1).array() - dom.y0;
  V.col(2).setZero();
  std::vector<std::array<int, 3>> tris;
  std::vector<int> tri_face;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const std::vector<int>& c = mesh.faces[f];
    for (int id : c)
      if (id < 0 || id >= V.rows())
        throw InvalidInput(mesh.source + ": face " + std::to_string(f) + " refers to vertex " +
                           std::to_string(id) + " out of range");
    if (c.size() < 3)
      throw InvalidInput(mesh.source + ": face " + std::to_string(f) + " has fewer than 3 corners");
    std::vector<Vec3> P;
    for (int id : c) P.push_back(V.row(id).transpose());
    const PolygonTriangulation split = triangulate_polygon(P);
    if (split.status != PolygonTriangulation::Status::ok)
      throw InvalidInput(mesh.source + ": face " + std::to_string(f) +
                         " cannot be triangulated (degenerate or self-intersecting)");
    for (const auto& t : split.triangles) {
      tris.push_back({c[t[0]], c[t[1]], c[t[2]]});
      tri_face.push_back(static_cast<int>(f));
    }
  }
  MatXi F(static_cast<int>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) F(t, k) = tris[t][k];
  s.mesh = make_tri_mesh(V, F, mesh.source);
  out.boundary_loops = count_boundary_loops(s.mesh);

  // Owner of each file face by covered area: 9 equal-area samples per triangle.
  const int nf = static_cast<int>(mesh.faces.size());
  const int ni = static_cast<int>(constraints.items.size());
  std::vector<std::vector<double>> cover(nf, std::vector<double>(ni + 1, 0.0));
  std::vector<double> face_area(nf, 0.0);
  std::vector<Vec2> centroid(nf, Vec2::Zero());
  for (int t = 0; t < s.mesh.num_faces(); ++t) {
    const int f = tri_face[t];
    const Vec2 a = V.row(F(t, 0)).head<2>().transpose(), b = V.row(F(t, 1)).head<2>().transpose(),
               c = V.row(F(t, 2)).head<2>().transpose();
    const double area = std::abs(signed_area(V, F(t, 0), F(t, 1), F(t, 2)));
    face_area[f] += area;
    centroid[f] += area * (a + b + c) / 3.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; i + j < 3; ++j) {
        // Centroids of the 9 sub-triangles of the 3 x 3 subdivision.
        for (int up = 0; up < 2; ++up) {
          if (up == 1 && i + j + 1 >= 3) continue;
          const double u = (up == 0) ? (i + 1.0 / 3.0) / 3.0 : (i + 2.0 / 3.0) / 3.0;
          const double w = (up == 0) ? (j + 1.0 / 3.0) / 3.0 : (j + 2.0 / 3.0) / 3.0;
          const Vec2 p = a + u * (b - a) + w * (c - a);
          int owner = ni;  // none
          for (int k = ni - 1; k >= 0; --k)
            if (detail::region_contains(constraints.items[k].where, p)) {
              owner = k;
              break;
            }
          cover[f][owner] += area / 9.0;
        }
      }
  }
  const bool keep_border = constraints.border != ConstraintSet::Border::free;
  std::vector<char> face_on_boundary(nf, 0);
  for (int t = 0; t < s.mesh.num_faces(); ++t)
    for (int k = 0; k < 3; ++k)
      if (s.mesh.boundary_vertex(F(t, k))) face_on_boundary[tri_face[t]] = 1;
  out.face_item.assign(nf, -1);
  out.coverage.assign(nf, 0.0);
  std::vector<Mat2> face_S(nf, Mat2::Identity());
  for (int f = 0; f < nf; ++f) {
    centroid[f] /= face_area[f];
    int best = -1;
    double best_area = 0.0;
    for (int k = 0; k < ni; ++k)
      if (cover[f][k] > best_area) {
        best_area = cover[f][k];
        best = k;
      }
    if (best >= 0 && best_area >= 0.5 * face_area[f]) {
      out.face_item[f] = best;
      out.coverage[f] = best_area / face_area[f];
      const ConstraintItem& item = constraints.items[best];
      face_S[f] = detail::stretch_at_point(item, detail::arc_lengths(item.where.points), centroid[f]);
    } else if (keep_border && face_on_boundary[f]) {
      out.face_item[f] = -2;
    }
  }
  FaceStretch& fs = s.face_stretch;
  for (int t = 0; t < s.mesh.num_faces(); ++t) {
    const int f = tri_face[t];
    if (out.face_item[f] == -1) continue;
    fs.faces.push_back(t);
    fs.stretch.push_back(face_S[f]);
    fs.item.push_back(out.face_item[f] >= 0 ? out.face_item[f] : -1);
  }
  for (const Vec2& p : constraints.pins) {
    int best = 0;
    double d = std::numeric_limits<double>::infinity();
    for (int v = 0; v < V.rows(); ++v) {
      const double e = (V.row(v).head<2>().transpose() - p).norm();
      if (e < d) {
        d = e;
        best = v;
      }
    }
    fs.pin_vertex.push_back(best);
    out.pin_vertex.push_back(best);
    out.pin_snap.push_back(d);
  }
  std::vector<int> boundary;
  for (int v = 0; v < s.mesh.num_vertices(); ++v)
    if (s.mesh.boundary_vertex(v)) boundary.push_back(v);
  if (constraints.border == ConstraintSet::Border::fixed) fs.border_vertices = boundary;
  s.timings.triangulate = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.progress) options.progress("triangulate", 1.0, options.progress_user);

  finish_warp(s, constraints, options, boundary);

  out.deformed = mesh;
  out.deformed.V.col(0) = s.deformation.V.col(0).array() + dom.x0;
  out.deformed.V.col(1) = s.deformation.V.col(1).array() + dom.y0;
  std::vector<char> flipped(nf, 0);
  for (int t = 0; t < s.mesh.num_faces(); ++t) {
    const double before = signed_area(V, F(t, 0), F(t, 1), F(t, 2));
    const double after = signed_area(s.deformation.V, F(t, 0), F(t, 1), F(t, 2));
    if (!(before * after > 0.0)) flipped[tri_face[t]] = 1;
  }
  out.flipped_faces = static_cast<int>(std::count(flipped.begin(), flipped.end(), 1));
  return out;
}

void write_planar_mesh(const std::string& path, const PlanarMesh& m) {
  const std::string e = lower_extension(path);
  std::ostringstream o;
  o.precision(17);
  if (e == ".obj") {
    o << "# " << m.V.rows() << " vertices, " << m.faces.size() << " faces\n";
    for (int v = 0; v < m.V.rows(); ++v)
      o << "v " << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
    for (int t = 0; t < m.TC.rows(); ++t) o << "vt " << m.TC(t, 0) << ' ' << m.TC(t, 1) << '\n';
    for (size_t f = 0; f < m.faces.size(); ++f) {
      const bool tc = f < m.face_tc.size() && m.face_tc[f].size() == m.faces[f].size();
      o << 'f';
      for (size_t k = 0; k < m.faces[f].size(); ++k) {
        o << ' ' << m.faces[f][k] + 1;
        if (tc) o << '/' << m.face_tc[f][k] + 1;
      }
      o << '\n';
    }
    write_file_atomically(path, o.str());
  } else if (e == ".off") {
    o << "OFF\n" << m.V.rows() << ' ' << m.faces.size() << " 0\n";
    for (int v = 0; v < m.V.rows(); ++v)
      o << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
    for (const auto& f : m.faces) {
      o << f.size();
      for (int id : f) o << ' ' << id;
      o << '\n';
    }
    write_file_atomically(path, o.str());
  } else if (e == ".ply") {
    o << "ply\nformat ascii 1.0\nelement vertex " << m.V.rows()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
      << m.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (int v = 0; v < m.V.rows(); ++v)
      o << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
    for (const auto& f : m.faces) {
      if (f.size() > 255) throw InvalidInput(path + ": PLY faces have at most 255 corners");
      o << f.size();
      for (int id : f) o << ' ' << id;
      o << '\n';
    }
    write_file_atomically(path, o.str());
  } else {
    throw InvalidInput(path + ": unknown mesh extension (use .obj, .off or .ply)");
  }
}

void write_mesh_warp_stats(const std::string& path, const MeshWarpSolution& s, double io_seconds) {
  Canvas canvas;  // unused figures for a mesh: no pixels
  write_warp_stats(path, s.warp, canvas, io_seconds);
  nlohmann::json j = nlohmann::json::parse(read_file(path, "stats file"));
  j.erase("output");
  j.erase("pixels_per_second");
  j["faces"] = s.deformed.faces.size();
  j["boundary_loops"] = s.boundary_loops;
  j["flipped_faces"] = s.flipped_faces;
  j["domain"] = {{"x0", s.domain.x0}, {"y0", s.domain.y0},
                 {"width", s.domain.width}, {"height", s.domain.height}};
  nlohmann::json pins = nlohmann::json::array();
  for (size_t i = 0; i < s.pin_vertex.size(); ++i) {
    nlohmann::json p = {{"vertex", s.pin_vertex[i]}, {"snap_distance", s.pin_snap[i]}};
    pins.push_back(p);
  }
  j["pins"] = pins;
  write_file_atomically(path, j.dump(2) + "\n");
}

}  // namespace framefield
