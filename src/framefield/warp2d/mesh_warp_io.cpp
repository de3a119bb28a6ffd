// Planar meshes in and out (mesh_warp.h): reading with the planarity check, the
// constraints in mesh units, writing a polygon mesh in its format, the --stats JSON.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "framefield/core/error.h"
#include "framefield/core/file_io.h"
#include "framefield/core/mesh_io.h"
#include "framefield/warp2d/mesh_warp.h"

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
  m.N = d.N;
  m.face_n = d.polygon_n;
  m.VC = d.VC;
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

void write_planar_mesh(const std::string& path, const PlanarMesh& m) {
  const std::string e = lower_extension(path);
  const bool colours = m.VC.rows() > 0;
  if (colours && (m.VC.rows() != m.V.rows() || (m.VC.cols() != 3 && m.VC.cols() != 4)))
    throw InvalidInput(path + ": the vertex colours are " + std::to_string(m.VC.rows()) + " x " +
                       std::to_string(m.VC.cols()) + ", not #V x 3 or #V x 4");
  if (m.N.rows() > 0 && m.N.cols() != 3)
    throw InvalidInput(path + ": the normals are not #N x 3");
  auto corner_ids_ok = [&](const std::vector<std::vector<int>>& ids, Eigen::Index count, size_t f) {
    if (f >= ids.size() || ids[f].size() != m.faces[f].size()) return false;
    for (int id : ids[f])
      if (id < 0 || id >= count) return false;
    return true;
  };
  // One normal per vertex (OFF, PLY): when every corner of a vertex has the same one.
  MatXd vertex_n;
  if (m.N.rows() > 0) {
    vertex_n = MatXd::Constant(m.V.rows(), 3, std::numeric_limits<double>::quiet_NaN());
    bool ok = true;
    for (size_t f = 0; f < m.faces.size() && ok; ++f) {
      if (!corner_ids_ok(m.face_n, m.N.rows(), f)) {
        ok = false;
        break;
      }
      for (size_t k = 0; k < m.faces[f].size(); ++k) {
        const int v = m.faces[f][k];
        const Vec3 n = m.N.row(m.face_n[f][k]).transpose();
        if (std::isnan(vertex_n(v, 0)))
          vertex_n.row(v) = n.transpose();
        else if (vertex_n.row(v) != n.transpose())
          ok = false;
      }
    }
    for (int v = 0; v < m.V.rows() && ok; ++v) ok = !std::isnan(vertex_n(v, 0));
    if (!ok) vertex_n.resize(0, 3);
  }
  const bool vn = vertex_n.rows() > 0;
  // Colours as bytes when that loses nothing.
  bool bytes = colours;
  for (Eigen::Index i = 0; i < m.VC.size() && bytes; ++i) {
    const double b = m.VC.data()[i] * 255.0;
    bytes = b >= 0.0 && b <= 255.0 && std::abs(b - std::round(b)) < 1e-9;
  }
  auto byte = [&](int v, int c) { return static_cast<int>(std::lround(m.VC(v, c) * 255.0)); };
  std::ostringstream o;
  o.precision(17);
  // OFF and PLY: one line per vertex (x y z [normal] [colour]), then "n id ..." per face.
  auto vertices_and_faces = [&] {
    for (int v = 0; v < m.V.rows(); ++v) {
      o << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2);
      if (vn) o << ' ' << vertex_n(v, 0) << ' ' << vertex_n(v, 1) << ' ' << vertex_n(v, 2);
      for (int c = 0; c < m.VC.cols() && colours; ++c) {
        if (bytes)
          o << ' ' << byte(v, c);
        else
          o << ' ' << m.VC(v, c);
      }
      o << '\n';
    }
    for (const auto& f : m.faces) {
      o << f.size();
      for (int id : f) o << ' ' << id;
      o << '\n';
    }
  };
  if (e == ".obj") {
    o << "# " << m.V.rows() << " vertices, " << m.faces.size() << " faces\n";
    for (int v = 0; v < m.V.rows(); ++v) {
      o << "v " << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2);
      if (colours) o << ' ' << m.VC(v, 0) << ' ' << m.VC(v, 1) << ' ' << m.VC(v, 2);
      o << '\n';
    }
    for (int t = 0; t < m.TC.rows(); ++t) o << "vt " << m.TC(t, 0) << ' ' << m.TC(t, 1) << '\n';
    for (int n = 0; n < m.N.rows(); ++n)
      o << "vn " << m.N(n, 0) << ' ' << m.N(n, 1) << ' ' << m.N(n, 2) << '\n';
    for (size_t f = 0; f < m.faces.size(); ++f) {
      const bool tc = corner_ids_ok(m.face_tc, m.TC.rows(), f);
      const bool nn = corner_ids_ok(m.face_n, m.N.rows(), f);
      o << 'f';
      for (size_t k = 0; k < m.faces[f].size(); ++k) {
        o << ' ' << m.faces[f][k] + 1;
        if (tc || nn) o << '/';
        if (tc) o << m.face_tc[f][k] + 1;
        if (nn) o << '/' << m.face_n[f][k] + 1;
      }
      o << '\n';
    }
  } else if (e == ".off") {
    o << (vn ? "N" : "") << (colours ? "C" : "") << "OFF\n"
      << m.V.rows() << ' ' << m.faces.size() << " 0\n";
    vertices_and_faces();
  } else if (e == ".ply") {
    o << "ply\nformat ascii 1.0\nelement vertex " << m.V.rows()
      << "\nproperty double x\nproperty double y\nproperty double z\n";
    if (vn) o << "property double nx\nproperty double ny\nproperty double nz\n";
    const char* type = bytes ? "uchar" : "float";
    if (colours) {
      o << "property " << type << " red\nproperty " << type << " green\nproperty " << type
        << " blue\n";
      if (m.VC.cols() == 4) o << "property " << type << " alpha\n";
    }
    o << "element face " << m.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& f : m.faces)
      if (f.size() > 255) throw InvalidInput(path + ": PLY faces have at most 255 corners");
    vertices_and_faces();
  } else {
    throw InvalidInput(path + ": unknown mesh extension (use .obj, .off or .ply)");
  }
  write_file_atomically(path, o.str());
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
